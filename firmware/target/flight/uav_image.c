/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/target/flight/uav_image.c - the flight image: one UAV's firmware for
 * the mps2-an386 board (Cortex-M4F), the reference port of the core.
 *
 * Everything a flight controller must give the agent comes in over one
 * byte stream as framed messages (vigil/link.h,
 * firmware/target/flight/uav_proto.h): a boot message with the mission
 * configuration and the path, then one tick message per control period
 * with the time, the vehicle's pose and the frames the radio heard. Each
 * tick is answered with the setpoint and the frames to send. On a real
 * board the UART link becomes the flight controller's serial port or the
 * radio driver, and the tick a timer interrupt or an RTOS task; the
 * handling of a tick (tick() below) stays as it is.
 *
 * The byte stream is UART0 (CMSDK APB UART at 0x40004000) when built with
 * UAV_LINK_UART = 1, and otherwise two host files opened over semihosting
 * ("vigil-in" read, "vigil-out" written: FIFOs the harness makes in the
 * emulator's working directory). The UART has no FIFO, so each byte costs
 * the emulator a pass of its main loop; a semihosting read or write moves
 * a whole message in one trap, which is what makes an emulated swarm fast.
 * Semihosting needs a debugger or an emulator: a real board builds the
 * UART link.
 *
 * State: one static object (struct uav) in .bss holds the agent, the path
 * and the link buffers; a boot count lives in no-init RAM (the PSRAM, which
 * a reset leaves as it was), so that a rebooted UAV starts its frame sequence
 * numbers past the ones it used before (seq0 = boot << 20) and a keyed
 * team accepts it again. No heap, no C runtime beyond memcpy / memset and
 * the float maths the core calls, no interrupts taken: the UART's receive
 * interrupt only wakes the core from WFI.
 *
 * Measured in the running image: the FPGAIO 25 MHz counter around each
 * tick's work (instructions when QEMU runs with -icount), and the stack
 * high-water mark from painting the stack at reset.
 */
#include <stdbool.h>
#include <stdint.h>
#include <string.h>

#include "uav_proto.h"
#include "vigil/agent.h"
#include "vigil/err.h"
#include "vigil/link.h"

/* ---- the board ------------------------------------------------------------ */

#define REG(a) (*(volatile uint32_t *)(a))
#define UART0 0x40004000u
#define UART_DATA REG(UART0 + 0x00u)
#define UART_STATE REG(UART0 + 0x04u)     /* bit 0 TX full, bit 1 RX full */
#define UART_CTRL REG(UART0 + 0x08u)      /* TX en, RX en, TX int, RX int */
#define UART_INTSTATUS REG(UART0 + 0x0Cu) /* write 1 to clear */
#define UART_BAUDDIV REG(UART0 + 0x10u)
#define FPGAIO_COUNTER REG(0x40028018u)   /* free-running, 25 MHz */
#define NVIC_ISER0 REG(0xE000E100u)
#define NVIC_ICPR0 REG(0xE000E280u)
#define SCB_AIRCR REG(0xE000ED0Cu)
#define SCB_CPACR REG(0xE000ED88u)

#define STACK_PAINT 0xA5A5A5A5u
#define PERSIST_MAGIC 0x56474C42u

extern uint32_t __etext, __data_start__, __data_end__, __bss_start__, __bss_end__;
extern uint32_t __stack, __StackLimit;

/* Survives a reset: neither loaded nor cleared (uav.ld places it at the
 * start of the PSRAM, outside every program header). */
struct persist {
    uint32_t magic;
    uint32_t boot;
    uint32_t check; /* ~magic ^ boot */
};
extern struct persist uav_persist;
#define persist uav_persist

struct uav {
    struct vigil_agent agent;
    struct vigil_path path;
    struct vigil_wire_key key;
    struct vigil_pt pts[VIGIL_PATH_MAX_PTS];
    struct vigil_link_rx rx;
    uint8_t booted;
    uint32_t boot;
    uint32_t link_bad;
    uint32_t ticks;
    uint64_t work_sum;
    uint32_t work_max;
    uint16_t last_seq;   /* number of the last request executed */
    uint8_t have_last;
    uint16_t reply_len;  /* stored reply to last_seq */
    uint8_t rxbuf[VIGIL_LINK_WIRE_MAX(UAV_MSG_MAX)];
    uint8_t reply[UAV_MSG_MAX];
    uint8_t wire[VIGIL_LINK_WIRE_MAX(UAV_MSG_MAX)];
    uint8_t frame[VIGIL_FRAME_MAX];
    uint8_t nev;         /* responders: the events whose life words each tick reports */
    uint16_t ev_id[UAV_MAX_EVENTS];
    struct vigil_agent_grid grid; /* a grid mission's configuration, and */
    uint8_t cells[VIGIL_GRID_MAX_CELLS]; /* its cells, until the agent copied them */
#if !UAV_LINK_UART
    uint32_t sh_in, sh_out; /* semihosting handles of the stream */
    uint16_t in_at, in_n;
    uint8_t inbuf[256];
#endif
};
static struct uav uav;

/* ---- the link: UART0 or semihosting ------------------------------------------ */

#ifndef UAV_LINK_UART
#define UAV_LINK_UART 0
#endif

#if UAV_LINK_UART
static void uart_init(void)
{
    UART_BAUDDIV = 16u;
    UART_CTRL = 0x1u | 0x2u | 0x8u; /* TX, RX, RX interrupt (wakes WFI) */
    NVIC_ICPR0 = 0x3u;
    NVIC_ISER0 = 0x1u;              /* UART0 RX; PRIMASK keeps it from being taken */
}

static uint8_t uart_getc(void)
{
    for (;;) {
        if ((UART_STATE & 0x2u) != 0u) {
            uint8_t b = (uint8_t)UART_DATA;
            UART_INTSTATUS = 0x2u;
            NVIC_ICPR0 = 0x1u;
            return b;
        }
        __asm volatile("wfi" ::: "memory");
    }
}

static void uart_write(const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        while ((UART_STATE & 0x1u) != 0u) {
        }
        UART_DATA = p[i];
    }
}

static void uart_drain(void)
{
    while ((UART_STATE & 0x1u) != 0u) {
    }
}
#else
/* Arm semihosting: operation in r0, a parameter block in r1, BKPT 0xAB
 * (M-profile); the result comes back in r0. */
#define SH_OPEN 0x01u
#define SH_WRITE 0x05u
#define SH_READ 0x06u
#define SH_MODE_RB 1u
#define SH_MODE_WB 5u

static uint32_t sh_call(uint32_t op, const uint32_t *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const uint32_t *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

static uint32_t sh_open(const char *name, uint32_t len, uint32_t mode)
{
    uint32_t a[3] = {(uint32_t)(uintptr_t)name, mode, len};
    return sh_call(SH_OPEN, a);
}

static void uart_init(void)
{
    uav.sh_in = sh_open("vigil-in", 8u, SH_MODE_RB);
    uav.sh_out = sh_open("vigil-out", 9u, SH_MODE_WB);
    uav.in_at = uav.in_n = 0u;
}

/* One byte of the stream; a read takes what the host has written, up to
 * the buffer, and blocks the emulated core until there is some. A closed
 * or failed stream leaves the UAV silent, as a cut UART would. */
static uint8_t uart_getc(void)
{
    while (uav.in_at == uav.in_n) {
        uint32_t a[3] = {uav.sh_in, (uint32_t)(uintptr_t)uav.inbuf, (uint32_t)sizeof uav.inbuf};
        uint32_t left = uav.sh_in == 0xFFFFFFFFu ? 0xFFFFFFFFu : sh_call(SH_READ, a);
        if (left >= (uint32_t)sizeof uav.inbuf) {
            for (;;) {
                __asm volatile("wfi");
            }
        }
        uav.in_at = 0u;
        uav.in_n = (uint16_t)(sizeof uav.inbuf - left);
    }
    return uav.inbuf[uav.in_at++];
}

static void uart_write(const uint8_t *p, size_t n)
{
    while (n > 0u && uav.sh_out != 0xFFFFFFFFu) {
        uint32_t a[3] = {uav.sh_out, (uint32_t)(uintptr_t)p, (uint32_t)n};
        uint32_t left = sh_call(SH_WRITE, a);
        if (left >= n) {
            return; /* the host end is gone */
        }
        p += n - left;
        n = left;
    }
}

static void uart_drain(void)
{
}
#endif

static void send(const uint8_t *p, size_t n)
{
    int w = vigil_link_encode(p, n, uav.wire, sizeof uav.wire);
    if (w > 0) {
        uart_write(uav.wire, (size_t)w);
    }
}

/* ---- message fields ---------------------------------------------------------- */

struct rd {
    const uint8_t *p;
    size_t n, at;
    uint8_t bad;
};

static const uint8_t *rd_take(struct rd *r, size_t k)
{
    if (r->bad != 0u || r->n - r->at < k) {
        r->bad = 1u;
        return NULL;
    }
    const uint8_t *q = r->p + r->at;
    r->at += k;
    return q;
}

static uint32_t rd_u(struct rd *r, size_t k)
{
    const uint8_t *q = rd_take(r, k);
    uint32_t v = 0u;
    for (size_t i = 0; q != NULL && i < k; i++) {
        v |= (uint32_t)q[i] << (8u * i);
    }
    return v;
}

static float rd_f(struct rd *r)
{
    uint32_t u = rd_u(r, 4u);
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

struct wr {
    uint8_t *p;
    size_t cap, n;
    uint8_t full;
};

static void wr_bytes(struct wr *w, const uint8_t *q, size_t k)
{
    if (w->full != 0u || w->cap - w->n < k) {
        w->full = 1u;
        return;
    }
    memcpy(w->p + w->n, q, k);
    w->n += k;
}

static void wr_u(struct wr *w, uint32_t v, size_t k)
{
    uint8_t b[4];
    for (size_t i = 0; i < k; i++) {
        b[i] = (uint8_t)(v >> (8u * i));
    }
    wr_bytes(w, b, k);
}

static void wr_f(struct wr *w, float f)
{
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    wr_u(w, u, 4u);
}

static void wr_head(struct wr *w, uint8_t type, uint16_t seq)
{
    w->p = uav.reply;
    w->cap = sizeof uav.reply;
    w->n = 0u;
    w->full = 0u;
    wr_u(w, type, 1u);
    wr_u(w, seq, 2u);
}

/* ---- requests ------------------------------------------------------------------ */

/* The fields every boot message starts with; false when they do not parse. */
static bool boot_head(struct rd *r, struct vigil_agent_cfg *cfg, const uint8_t **key)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->id = (uint16_t)rd_u(r, 2u);
    cfg->mission = VIGIL_MISSION_PATROL;
    cfg->division = (uint8_t)rd_u(r, 1u);
    cfg->vmax = rd_f(r);
    cfg->z = rd_f(r);
    cfg->rcomm = rd_f(r);
    cfg->s0 = rd_f(r);
    cfg->beacon_ms = rd_u(r, 4u);
    cfg->info_ms = rd_u(r, 4u);
    cfg->contact_ms = rd_u(r, 4u);
    uint32_t has_key = rd_u(r, 1u);
    const uint8_t *k = rd_take(r, 16u);
    uint64_t lo = rd_u(r, 4u), hi = rd_u(r, 4u);
    cfg->seed = lo | (hi << 32);
    cfg->caps = (uint8_t)rd_u(r, 1u);
    cfg->dwell_ms = rd_u(r, 4u);
    cfg->lease_ms = rd_u(r, 4u);
    uint32_t nev = rd_u(r, 1u);
    if (nev > UAV_MAX_EVENTS) {
        r->bad = 1u;
    }
    for (uint32_t i = 0; i < nev && r->bad == 0u; i++) {
        uav.ev_id[i] = (uint16_t)rd_u(r, 2u);
    }
    uav.nev = r->bad == 0u ? (uint8_t)nev : 0u;
    *key = has_key != 0u ? k : NULL;
    return r->bad == 0u;
}

/* 'B' (a path follows) or 'G' (a grid follows); the agent starts with
 * the boot count's sequence numbers. */
static void do_boot(struct rd *r, struct wr *w, bool grid)
{
    struct vigil_agent_cfg cfg;
    const uint8_t *k = NULL;
    int rc = VIGIL_ERR_LENGTH;
    if (boot_head(r, &cfg, &k) && !grid) {
        uint32_t npts = rd_u(r, 2u);
        if (r->bad == 0u && npts <= VIGIL_PATH_MAX_PTS && r->n - r->at == 8u * npts) {
            for (uint32_t i = 0; i < npts; i++) {
                uav.pts[i].x = rd_f(r);
                uav.pts[i].y = rd_f(r);
            }
            rc = vigil_path_init(&uav.path, uav.pts, (uint16_t)npts);
            cfg.path = &uav.path;
        }
    } else if (r->bad == 0u) {
        struct vigil_grid_config *g = &uav.grid.grid;
        memset(&uav.grid, 0, sizeof uav.grid);
        g->w = (uint16_t)rd_u(r, 2u);
        g->h = (uint16_t)rd_u(r, 2u);
        g->start = (uint16_t)rd_u(r, 2u);
        g->d = (uint16_t)rd_u(r, 2u);
        g->alg = (uint8_t)rd_u(r, 1u);
        uint64_t glo = rd_u(r, 4u), ghi = rd_u(r, 4u);
        g->seed = glo | (ghi << 32);
        uav.grid.cell = rd_f(r);
        uav.grid.x0 = rd_f(r);
        uav.grid.y0 = rd_f(r);
        uint32_t nc = (uint32_t)g->w * g->h;
        rc = VIGIL_ERR_LIMIT;
        if (r->bad == 0u && nc <= sizeof uav.cells) {
            rc = VIGIL_ERR_LENGTH;
            const uint8_t *bits = rd_take(r, (nc + 7u) / 8u);
            if (bits != NULL && r->at == r->n) {
                for (uint32_t i = 0; i < nc; i++) {
                    uav.cells[i] = (uint8_t)((bits[i / 8u] >> (i % 8u)) & 1u);
                }
                g->blocked = uav.cells;
                cfg.mission = VIGIL_MISSION_GRID;
                cfg.grid = &uav.grid;
                rc = 0;
            }
        }
    }
    if (rc == 0) {
        if (k != NULL) {
            memcpy(uav.key.k, k, 16u);
            cfg.key = &uav.key;
        }
        cfg.seq0 = uav.boot << UAV_SEQ_SHIFT;
        memset(&uav.agent, 0, sizeof uav.agent);
        rc = vigil_agent_init(&uav.agent, &cfg);
    }
    uav.booted = rc == 0 ? 1u : 0u;
    wr_u(w, (uint32_t)(int32_t)rc, 2u);
    wr_u(w, uav.boot, 4u);
}

/* Frames heard: each to the agent, its verdict into the reply. */
static void rx_frames(struct rd *r, struct wr *w, uint32_t now)
{
    uint32_t n = rd_u(r, 1u);
    wr_u(w, n, 1u);
    for (uint32_t i = 0; i < n && r->bad == 0u; i++) {
        uint32_t len = rd_u(r, 1u);
        const uint8_t *f = rd_take(r, len);
        int rc = VIGIL_ERR_TRUNC;
        if (f != NULL) {
            rc = vigil_agent_rx(&uav.agent, f, len, now);
        }
        wr_u(w, (uint32_t)(int32_t)rc, 1u);
    }
}

static void do_frames(struct rd *r, struct wr *w)
{
    uint32_t now = rd_u(r, 4u);
    rx_frames(r, w, now);
}

/* One control period: commands, frames heard, detection, step, frames out. */
static void do_tick(struct rd *r, struct wr *w)
{
    uint32_t now = rd_u(r, 4u);
    struct vigil_pose pose;
    pose.x = rd_f(r);
    pose.y = rd_f(r);
    pose.z = rd_f(r);
    uint32_t flags = rd_u(r, 1u);
    float speed = (flags & UAV_TICK_SPEED) != 0u ? rd_f(r) : 0.0f;
    int16_t det_id = 0;
    float det_x = 0.0f, det_y = 0.0f;
    if ((flags & UAV_TICK_DETECT) != 0u) {
        det_id = (int16_t)rd_u(r, 2u);
        det_x = rd_f(r);
        det_y = rd_f(r);
    }
    if (r->bad != 0u) {
        return;
    }
    int rc = 0;
    uint8_t what = UAV_WHAT_NONE;
    if ((flags & UAV_TICK_LEAVE) != 0u) {
        vigil_agent_leave(&uav.agent);
    }
    if (speed > 0.0f) {
        rc = vigil_agent_set_speed(&uav.agent, speed);
        what = UAV_WHAT_CMDS;
    }
    if ((flags & UAV_TICK_FRAMES) != 0u) {
        rx_frames(r, w, now);
    } else {
        wr_u(w, 0u, 1u);
    }
    struct vigil_cmd cmd;
    memset(&cmd, 0, sizeof cmd);
    if (rc == 0 && det_id > 0) {
        rc = vigil_agent_detect(&uav.agent, (uint16_t)det_id, det_x, det_y, now);
        what = UAV_WHAT_DETECT;
        rc = rc < 0 ? rc : 0;
    }
    if (rc == 0) {
        rc = vigil_agent_step(&uav.agent, now, &pose, &cmd);
        what = UAV_WHAT_STEP;
        if (rc > 0) {
            rc = VIGIL_ERR_STATE;
        }
    }
    /* frames out go straight into the reply, after their count */
    size_t nf_at = w->n;
    uint32_t nf = 0u;
    wr_u(w, 0u, 1u);
    if (rc == 0) {
        what = UAV_WHAT_TX;
        for (;;) {
            int n = vigil_agent_tx(&uav.agent, uav.frame, sizeof uav.frame, now);
            if (n <= 0) {
                rc = n;
                break;
            }
            if (nf == UAV_MAX_FRAMES) {
                rc = VIGIL_ERR_LIMIT;
                what = UAV_WHAT_TOO_MANY;
                break;
            }
            wr_u(w, (uint32_t)n, 1u);
            wr_bytes(w, uav.frame, (size_t)n);
            nf++;
        }
    }
    if (w->full == 0u) {
        w->p[nf_at] = (uint8_t)nf;
    }
    if (rc == 0) {
        what = UAV_WHAT_NONE;
    }
    wr_u(w, (uint32_t)(int32_t)rc, 2u);
    wr_u(w, what, 1u);
    wr_f(w, cmd.x);
    wr_f(w, cmd.y);
    wr_f(w, cmd.z);
    wr_f(w, cmd.speed);
    wr_u(w, cmd.mode, 1u);
    const struct vigil_patrol_view *v = vigil_agent_view(&uav.agent);
    wr_u(w, v != NULL ? 1u : 0u, 1u);
    wr_f(w, v != NULL ? v->s : 0.0f);
    wr_f(w, v != NULL ? v->a : 0.0f);
    wr_f(w, v != NULL ? v->b : 0.0f);
    wr_f(w, v != NULL ? v->vmax : 0.0f);
    wr_u(w, v != NULL ? (uint32_t)(int32_t)v->dir : 0u, 1u);
    const struct vigil_info *info = vigil_agent_info(&uav.agent);
    uint32_t known = 0u;
    for (uint16_t e = 1u; e < 16u; e++) {
        if (vigil_info_knows(info, e)) {
            known |= 1u << e;
        }
    }
    wr_u(w, known, 4u);
    const struct vigil_agent_stats *st = vigil_agent_stats(&uav.agent);
    wr_u(w, st->rx_ok, 4u);
    wr_u(w, st->rx_rejected, 4u);
    const struct vigil_grid *g = vigil_agent_grid(&uav.agent);
    wr_u(w, g != NULL ? vigil_grid_moves(g) : 0u, 4u);
    wr_u(w, g != NULL ? vigil_grid_home_moves(g) : 0u, 4u);
    uint16_t rev = 0u;
    wr_u(w, (uint32_t)vigil_agent_responding(&uav.agent, &rev), 1u);
    wr_u(w, rev, 2u);
    wr_u(w, st->claims, 4u);
    wr_u(w, st->resolved, 4u);
    wr_u(w, st->yielded, 4u);
    for (uint32_t i = 0; i < uav.nev; i++) {
        const struct vigil_event *e = vigil_info_find(info, uav.ev_id[i]);
        wr_u(w, e != NULL ? e->life : 0xFFFFFFFFu, 4u);
    }
    wr_u(w, 0u, 4u); /* work: the last field, filled in by the caller */
}

static void do_stats(struct wr *w)
{
    const uint32_t *lo = &__StackLimit;
    const uint32_t *p = lo;
    while (p < &__stack && *p == STACK_PAINT) {
        p++;
    }
    uint32_t size = (uint32_t)((uintptr_t)&__stack - (uintptr_t)lo);
    uint32_t used = (uint32_t)((uintptr_t)&__stack - (uintptr_t)p);
    wr_u(w, uav.boot, 4u);
    wr_u(w, uav.link_bad, 4u);
    wr_u(w, used, 4u);
    wr_u(w, size, 4u);
    wr_u(w, uav.ticks, 4u);
    wr_u(w, (uint32_t)uav.work_sum, 4u);
    wr_u(w, (uint32_t)(uav.work_sum >> 32), 4u);
    wr_u(w, uav.work_max, 4u);
}

static void handle(const uint8_t *p, size_t n)
{
    if (n < 3u) {
        return;
    }
    uint8_t type = p[0];
    uint16_t seq = (uint16_t)(p[1] | (p[2] << 8));
    if (uav.have_last != 0u && seq == uav.last_seq) {
        send(uav.reply, uav.reply_len); /* a repeat: the reply was lost */
        return;
    }
    struct rd r = {p, n, 3u, 0u};
    struct wr w;
    uint32_t t0 = FPGAIO_COUNTER;
    int reset = 0;
    switch (type) {
    case 'B':
    case 'G':
        wr_head(&w, 'b', seq);
        do_boot(&r, &w, type == 'G');
        break;
    case 'R':
        wr_head(&w, 'r', seq);
        do_frames(&r, &w);
        break;
    case 'T':
        wr_head(&w, 't', seq);
        if (uav.booted == 0u) {
            wr_u(&w, 0u, 1u);
            wr_u(&w, (uint32_t)(int32_t)VIGIL_ERR_STATE, 2u);
            wr_u(&w, UAV_WHAT_NOBOOT, 1u);
            break;
        }
        do_tick(&r, &w);
        if (r.bad == 0u && w.full == 0u) {
            uint32_t work = FPGAIO_COUNTER - t0;
            uav.ticks++;
            uav.work_sum += work;
            if (work > uav.work_max) {
                uav.work_max = work;
            }
            for (size_t i = 0; i < 4u; i++) { /* the last field */
                uav.reply[w.n - 4u + i] = (uint8_t)(work >> (8u * i));
            }
        }
        break;
    case 'S':
        wr_head(&w, 's', seq);
        do_stats(&w);
        break;
    case 'X':
        wr_head(&w, 'x', seq);
        reset = 1;
        break;
    default:
        wr_head(&w, '?', seq);
        break;
    }
    if (r.bad != 0u || w.full != 0u) {
        wr_head(&w, '!', seq); /* a request that does not parse, a reply too big */
        wr_u(&w, r.bad != 0u ? 1u : 2u, 1u);
    }
    uav.last_seq = seq;
    uav.have_last = 1u;
    uav.reply_len = (uint16_t)w.n;
    send(uav.reply, w.n);
    if (reset != 0) {
        uart_drain();
        __asm volatile("dsb" ::: "memory");
        SCB_AIRCR = 0x05FA0004u; /* VECTKEY | SYSRESETREQ */
        for (;;) {
            __asm volatile("wfi");
        }
    }
}

int main(void);
int main(void)
{
    if (persist.magic == PERSIST_MAGIC && persist.check == (~PERSIST_MAGIC ^ persist.boot)) {
        persist.boot++;
    } else {
        persist.magic = PERSIST_MAGIC;
        persist.boot = 0u;
    }
    persist.check = ~PERSIST_MAGIC ^ persist.boot;
    uav.boot = persist.boot;
    if (vigil_link_rx_init(&uav.rx, uav.rxbuf, sizeof uav.rxbuf) != 0) {
        return 1;
    }
    uart_init();
    uint8_t hello[7] = {'H', 0u, 0u, (uint8_t)uav.boot, (uint8_t)(uav.boot >> 8),
                        (uint8_t)(uav.boot >> 16), (uint8_t)(uav.boot >> 24)};
    send(hello, sizeof hello);
    for (;;) {
        const uint8_t *p = NULL;
        int n = vigil_link_rx_byte(&uav.rx, uart_getc(), &p);
        if (n > 0) {
            handle(p, (size_t)n);
        } else if (n < 0) {
            uav.link_bad++;
            uint8_t nak[9] = {'N', 0u, 0u, (uint8_t)uav.link_bad, (uint8_t)(uav.link_bad >> 8),
                              (uint8_t)(uav.link_bad >> 16), (uint8_t)(uav.link_bad >> 24),
                              (uint8_t)(int8_t)n, 0xFFu};
            send(nak, sizeof nak);
        }
    }
}

/* ---- reset and faults --------------------------------------------------------- */

void uav_reset(void);
void uav_fault(void);

void uav_reset(void)
{
    __asm volatile("cpsid i" ::: "memory");
    const uint32_t *src = &__etext;
    for (uint32_t *dst = &__data_start__; dst < &__data_end__;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &__bss_start__; dst < &__bss_end__;) {
        *dst++ = 0u;
    }
    SCB_CPACR |= 0xFu << 20;
    __asm volatile("dsb\n\tisb" ::: "memory");
    uint32_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (uint32_t *s = &__StackLimit; (uintptr_t)s < sp - 64u; s++) {
        *s = STACK_PAINT;
    }
    (void)main();
    for (;;) {
        __asm volatile("wfi");
    }
}

/* A fault stops the UAV answering: the host sees a silent failure, as a
 * watchdog-less board would give. */
void uav_fault(void)
{
    for (;;) {
        __asm volatile("wfi");
    }
}

typedef void (*uav_vector)(void);

__attribute__((section(".vectors"), used))
static const uav_vector uav_vectors[16] = {
    (uav_vector)(uintptr_t)&__stack, uav_reset,
    uav_fault, uav_fault, uav_fault, uav_fault, uav_fault,
    0, 0, 0, 0,
    uav_fault, uav_fault, 0, uav_fault, uav_fault,
};
