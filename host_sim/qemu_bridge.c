/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/qemu_bridge.c - emulated UAVs on qemu-system-arm; see qemu_bridge.h. */
#define _GNU_SOURCE
#include "qemu_bridge.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "uav_proto.h"
#include "vigil/err.h"
#include "vigil/link.h"

#define QB_FRAMES_MAX 256 /* frames heard in one tick (one 'R' batch each 40) */
_Static_assert(QB_FRAMES_MAX <= 256, "a frame's place in its tick is a byte (rxpos)");
/* The image's byte stream: unknown until its first bytes arrive, then the
 * UART (uav-uart.elf) or the semihosting FIFOs (uav.elf). */
enum { QB_LINK_UNKNOWN = 0, QB_LINK_UART = 1, QB_LINK_SEMIHOST = 2 };

struct qb {
    struct qb_opts o;
    int id;
    char log[512];
    pid_t pid;
    int fd;               /* the emulator's UART0 (its stdio): end of file when it exits */
    int fin, fout;        /* the semihosting stream: FIFOs vigil-out (read), vigil-in */
    int link;             /* QB_LINK_*: which one the image talks over */
    char dir[64];         /* the emulator's working directory: the FIFOs, its RAM */
    int lost;
    int ran;              /* the emulator has booted an agent before */
    char err[256];
    char ram[80];         /* the board's PSRAM (.noinit), a file: outlives the emulator */
    uint16_t seq;
    struct vigil_link_rx rx;
    uint8_t rxbuf[VIGIL_LINK_WIRE_MAX(UAV_MSG_MAX)];
    uint8_t req[UAV_MSG_MAX];
    size_t req_len;
    uint8_t wire[VIGIL_LINK_WIRE_MAX(UAV_MSG_MAX)];
    uint8_t reply[UAV_MSG_MAX];
    size_t reply_len;
    /* the next tick */
    int leave;
    float speed;
    uint8_t rxf[QB_FRAMES_MAX][VIGIL_FRAME_MAX];
    uint8_t rxl[QB_FRAMES_MAX];
    uint8_t rxflip[QB_FRAMES_MAX];
    int8_t rxkind[QB_FRAMES_MAX]; /* what the tampering medium made of each (QB_KIND_*) */
    uint8_t rxpos[QB_FRAMES_MAX]; /* each one's place among the tick's qb_rx calls */
    uint8_t last[VIGIL_FRAME_MAX + 1]; /* the last clean frame the image accepted,
                                          [0] = length: the medium's replays */
    int nrx, nsent;       /* frames queued; of them sent in 'R' batches */
    int nev;              /* responders: the events the image reports on */
    int ev_id[UAV_MAX_EVENTS];
    struct resp_agent rs; /* and what its last tick reply said of them */
    int8_t verd[QB_FRAMES_MAX]; /* verdicts of the frames heard */
    uint8_t inbuf[4096];  /* bytes read from the UART, not yet decoded */
    size_t in_at, in_n;
    int flip_next;        /* flip one bit of the next request on the wire */
    int flip_in;          /* flip one bit of the next bytes read */
    int pending;          /* a tick request is out */
    uint64_t ticks, work_sum;
    uint32_t work_max;
    /* counters */
    uint64_t requests, resent, naks_seen, host_bad;
    uint32_t image_bad;
};

/* ---- options ---------------------------------------------------------------- */

int qb_parse_target(struct qb_opts *o, const char *spec, char *err, size_t cap)
{
    if (!strcmp(spec, "all")) {
        o->all = 1;
        return 0;
    }
    const char *p = spec;
    while (*p) {
        char *e;
        long id = strtol(p, &e, 10);
        if (e == p || id < 1 || id > 65534 || (*e != ',' && *e != '\0') ||
            o->n_ids == SIM_MAX_NODES) {
            snprintf(err, cap, "--target %s: expected all or UAV ids like 1,3,5", spec);
            return -1;
        }
        o->ids[o->n_ids++] = (int)id;
        p = *e ? e + 1 : e;
    }
    if (o->n_ids == 0) {
        snprintf(err, cap, "--target: no UAV named");
        return -1;
    }
    return 0;
}

int qb_parse_fault(struct qb_opts *o, const char *spec, int tick_ms, char *err,
                   size_t cap)
{
    int kind = 0, id = 0;
    double at = -1;
    char k[8];
    if (sscanf(spec, "%7[a-z]:%d@%lf", k, &id, &at) == 3) {
        if (!strcmp(k, "kill"))
            kind = QB_FAULT_KILL;
        else if (!strcmp(k, "flip"))
            kind = QB_FAULT_FLIP;
        else if (!strcmp(k, "restart"))
            kind = QB_FAULT_RESTART;
        else if (!strcmp(k, "flipin"))
            kind = QB_FAULT_FLIPIN;
        else if (!strcmp(k, "stop"))
            kind = QB_FAULT_STOP;
    }
    if (!kind || id < 1 || id > 65534 || !(at >= 0) || o->n_fault == QB_MAX_FAULTS) {
        snprintf(err, cap, "--target-fault %s: expected kill|stop|flip|flipin|restart:ID@SECONDS"
                 " (at most %d)", spec, QB_MAX_FAULTS);
        return -1;
    }
    o->fault[o->n_fault++] = (struct qb_fault){ id, (int32_t)(at * 1000.0 / tick_ms + 0.5),
                                               kind };
    return 0;
}

int qb_selected(const struct qb_opts *o, int id)
{
    if (o->all)
        return 1;
    for (int i = 0; i < o->n_ids; i++)
        if (o->ids[i] == id)
            return 1;
    return 0;
}

/* ---- the emulator ------------------------------------------------------------- */

static void close_fds(struct qb *b)
{
    int *fds[] = { &b->fd, &b->fin, &b->fout };
    for (int i = 0; i < 3; i++)
        if (*fds[i] >= 0) {
            close(*fds[i]);
            *fds[i] = -1;
        }
}

static int lose(struct qb *b, const char *fmt, ...)
{
    if (!b->lost) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(b->err, sizeof b->err, fmt, ap);
        va_end(ap);
        b->lost = 1;
    }
    if (b->pid > 0) {
        kill(b->pid, SIGKILL);
        waitpid(b->pid, NULL, 0);
        b->pid = -1;
    }
    close_fds(b);
    return QB_LOST;
}

struct qb *qb_new(const struct qb_opts *o, int id, const char *outdir)
{
    struct qb *b = calloc(1, sizeof *b);
    if (!b)
        return NULL;
    b->o = *o;
    b->id = id;
    b->pid = -1;
    b->fd = b->fin = b->fout = -1;
    if (outdir) {
        char abs[PATH_MAX];
        snprintf(b->log, sizeof b->log, "%.400s/qemu_%d.log",
                 realpath(outdir, abs) ? abs : outdir, id);
    }
    /* a fresh directory per run: the first boot finds no boot count */
    const char *tmp = getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp";
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%.40s/vigil-qb.XXXXXX", tmp);
    if (!mkdtemp(dir) || !realpath(dir, b->dir) || strlen(b->dir) >= 48) {
        rmdir(dir);
        free(b);
        return NULL;
    }
    snprintf(b->ram, sizeof b->ram, "%s/psram", b->dir);
    int fd = open(b->ram, O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
    if (fd < 0 || ftruncate(fd, 16 << 20) != 0) {
        if (fd >= 0)
            close(fd);
        unlink(b->ram);
        rmdir(b->dir);
        free(b);
        return NULL;
    }
    close(fd);
    return b;
}

/* The FIFOs of the semihosting stream, new for each emulator (nothing a
 * previous one left is read). Both ends open read-write here: opening never
 * blocks, and the emulator's exit shows on its UART instead. */
static int open_fifos(struct qb *b)
{
    char in[96], out[96];
    snprintf(in, sizeof in, "%s/vigil-in", b->dir);
    snprintf(out, sizeof out, "%s/vigil-out", b->dir);
    unlink(in);
    unlink(out);
    if (mkfifo(in, 0600) != 0 || mkfifo(out, 0600) != 0)
        return -1;
    b->fout = open(in, O_RDWR | O_NONBLOCK | O_CLOEXEC);
    b->fin = open(out, O_RDWR | O_NONBLOCK | O_CLOEXEC);
    return b->fout >= 0 && b->fin >= 0 ? 0 : -1;
}

static int64_t now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * 1000 + t.tv_nsec / 1000000;
}

static int launch(struct qb *b)
{
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
        return lose(b, "socketpair: %s", strerror(errno));
    char icount[64], ram[160], image[PATH_MAX];
    close_fds(b);
    if (open_fifos(b) != 0) {
        close(sv[0]);
        close(sv[1]);
        return lose(b, "the semihosting FIFOs in %s: %s", b->dir, strerror(errno));
    }
    b->link = QB_LINK_UNKNOWN;
    if (!realpath(b->o.image, image)) { /* the emulator runs in b->dir */
        close(sv[0]);
        close(sv[1]);
        return lose(b, "flight image %s: %s", b->o.image, strerror(errno));
    }
    snprintf(icount, sizeof icount, "shift=%d,sleep=off", b->o.icount);
    snprintf(ram, sizeof ram, "memory-backend-file,id=psram,size=16M,share=on,mem-path=%s",
             b->ram);
    const char *argv[32];
    int a = 0;
    argv[a++] = b->o.qemu;
    argv[a++] = "-M";
    argv[a++] = "mps2-an386";
    argv[a++] = "-cpu";
    argv[a++] = "cortex-m4";
    argv[a++] = "-display";
    argv[a++] = "none";
    argv[a++] = "-monitor";
    argv[a++] = "none";
    argv[a++] = "-chardev";
    argv[a++] = "stdio,id=uart0,signal=off";
    argv[a++] = "-serial";
    argv[a++] = "chardev:uart0";
    argv[a++] = "-object";
    argv[a++] = ram;
    argv[a++] = "-machine";
    argv[a++] = "memory-backend=psram";
    if (b->o.icount > 0) {
        argv[a++] = "-icount";
        argv[a++] = icount;
    }
    argv[a++] = "-semihosting-config";
    argv[a++] = "enable=on,target=native";
    argv[a++] = "-kernel";
    argv[a++] = image;
    argv[a] = NULL;
    pid_t pid = fork();
    if (pid < 0) {
        close(sv[0]);
        close(sv[1]);
        return lose(b, "fork: %s", strerror(errno));
    }
    if (pid == 0) {
        /* the emulator never outlives the run, whatever ends it */
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() == 1)
            _exit(127);
        dup2(sv[1], 0);
        dup2(sv[1], 1);
        int lg = open(b->log[0] ? b->log : "/dev/null", O_WRONLY | O_CREAT | O_APPEND, 0644);
        if (lg >= 0)
            dup2(lg, 2);
        if (chdir(b->dir) != 0)
            _exit(127);
        execvp(argv[0], (char *const *)argv);
        fprintf(stderr, "cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(sv[1]);
    b->fd = sv[0];
    b->pid = pid;
    fcntl(b->fd, F_SETFL, fcntl(b->fd, F_GETFL) | O_NONBLOCK);
    b->in_at = b->in_n = 0; /* nothing of a previous emulator is kept */
    if (vigil_link_rx_init(&b->rx, b->rxbuf, sizeof b->rxbuf) != 0)
        return lose(b, "link init");
    return 0;
}

static const char *exit_why(struct qb *b)
{
    static char why[96];
    int st;
    pid_t r = 0;
    /* its UART closed: the process is exiting, give it a second to finish */
    for (int k = 0; b->pid > 0 && k < 100 && (r = waitpid(b->pid, &st, WNOHANG)) == 0; k++)
        usleep(10000);
    if (b->pid > 0 && r == b->pid) {
        b->pid = -1;
        if (WIFSIGNALED(st))
            snprintf(why, sizeof why, "the emulator was killed (signal %d)", WTERMSIG(st));
        else
            snprintf(why, sizeof why, "the emulator exited with status %d", WEXITSTATUS(st));
        return why;
    }
    return "the emulator closed its UART";
}

static int write_all(struct qb *b, const uint8_t *p, size_t n)
{
    int64_t t0 = now_ms();
    int sh = b->link == QB_LINK_SEMIHOST;
    while (n > 0) {
        /* a dead emulator: EPIPE, not SIGPIPE (the FIFO keeps our own reader) */
        ssize_t w = sh ? write(b->fout, p, n) : send(b->fd, p, n, MSG_NOSIGNAL);
        if (w > 0) {
            p += w;
            n -= (size_t)w;
            continue;
        }
        if (w < 0 && errno != EAGAIN && errno != EINTR)
            return lose(b, "%s (write: %s)", exit_why(b), strerror(errno));
        int left = (int)(QB_WAIT_MS - (now_ms() - t0));
        if (left <= 0)
            return lose(b, "the emulator took no input for %d ms", QB_WAIT_MS);
        struct pollfd pfd = { sh ? b->fout : b->fd, POLLOUT, 0 };
        poll(&pfd, 1, left);
    }
    return 0;
}

/* Bytes from the emulator, as read(2): from the stream its image uses
 * (fixed by the first bytes that come), and end of file when it exits. */
static ssize_t rd(struct qb *b, uint8_t *buf, size_t cap)
{
    if (b->link != QB_LINK_UART) {
        ssize_t n = read(b->fin, buf, cap);
        if (n > 0) {
            b->link = QB_LINK_SEMIHOST;
            return n;
        }
        if (n < 0 && errno != EAGAIN && errno != EINTR)
            return n;
    }
    ssize_t n = read(b->fd, buf, cap);
    if (n > 0 && b->link == QB_LINK_SEMIHOST) {
        errno = EAGAIN; /* a semihosting image writes nothing on its UART */
        return -1;
    }
    if (n > 0)
        b->link = QB_LINK_UART;
    return n;
}

/* Frame the request and send it; flip one bit in the body when asked. */
static int send_req(struct qb *b)
{
    int w = vigil_link_encode(b->req, b->req_len, b->wire, sizeof b->wire);
    if (w < 0)
        return lose(b, "request of %zu bytes does not fit a frame", b->req_len);
    if (b->flip_next) {
        b->flip_next = 0;
        b->wire[w / 2] ^= 0x10; /* a byte inside the body: never a delimiter */
        if (b->wire[w / 2] == 0)
            b->wire[w / 2] ^= 0x30;
    }
    b->requests++;
    return write_all(b, b->wire, (size_t)w);
}

/* Read until a valid message arrives. A refusal ('N') from the image or a
 * bad frame seen here makes the request go out again. Stale replies
 * (another number) are dropped. want: the reply type; 'H' for a hello. */
static int wait_msg(struct qb *b, uint8_t want)
{
    int64_t t0 = now_ms();
    int retries = 0;
    for (;;) {
        /* bytes left over from the last read first: a reply and the next
         * message (the hello after a reset) often come in one read */
        ssize_t n = 0;
        if (b->in_at < b->in_n) {
            n = (ssize_t)(b->in_n - b->in_at);
        } else {
            b->in_at = b->in_n = 0;
            n = rd(b, b->inbuf, sizeof b->inbuf);
            if (n > 0)
                b->in_n = (size_t)n;
            for (ssize_t k = n / 2; b->flip_in && k < n; k++)
                if (b->inbuf[k] != 0) { /* a body byte: a delimiter flip would only delay */
                    b->inbuf[k] ^= 0x04;
                    b->flip_in = b->inbuf[k] == 0; /* made a delimiter: flip another */
                }
        }
        if (n == 0)
            return lose(b, "%s", exit_why(b));
        if (n < 0) {
            if (errno != EAGAIN && errno != EINTR)
                return lose(b, "%s (read: %s)", exit_why(b), strerror(errno));
            int left = (int)(QB_WAIT_MS - (now_ms() - t0));
            if (left <= 0)
                return lose(b, "the emulator did not answer in %d ms (request '%c' %u)",
                            QB_WAIT_MS, b->req_len ? b->req[0] : '-', b->seq);
            struct pollfd pfd[2] = { { b->fd, POLLIN, 0 }, { b->fin, POLLIN, 0 } };
            poll(pfd, b->link == QB_LINK_UART ? 1 : 2, left);
            continue;
        }
        while (b->in_at < b->in_n) {
            const uint8_t *p = NULL;
            int r = vigil_link_rx_byte(&b->rx, b->inbuf[b->in_at++], &p);
            int resend = 0;
            if (r < 0) {
                b->host_bad++;
                resend = want != 'H';
            } else if (r >= 3) {
                uint16_t seq = (uint16_t)(p[1] | (p[2] << 8));
                if (p[0] == 'N') {
                    b->naks_seen++;
                    if (r >= 7)
                        b->image_bad = (uint32_t)(p[3] | (p[4] << 8) | (p[5] << 16) |
                                                  ((uint32_t)p[6] << 24));
                    resend = want != 'H';
                } else if (p[0] == want && (want == 'H' || seq == b->seq)) {
                    memcpy(b->reply, p, (size_t)r);
                    b->reply_len = (size_t)r;
                    return 0; /* the bytes after it wait for the next call */
                } else if (p[0] == '!' && seq == b->seq) {
                    return lose(b, "the image refused request %u (%s)", seq,
                                r > 3 && p[3] == 2 ? "reply too big" : "malformed");
                }
            }
            if (resend) {
                if (++retries > QB_RETRIES)
                    return lose(b, "the link refused request %u %d times", b->seq, retries);
                b->resent++;
                if (send_req(b) != 0)
                    return -1;
                t0 = now_ms();
            }
        }
    }
}

/* Send the request in b->req and wait for its reply. */
static int transact(struct qb *b, uint8_t want)
{
    if (send_req(b) != 0)
        return -1;
    return wait_msg(b, want);
}

/* ---- message fields ------------------------------------------------------------- */

static void put(struct qb *b, const void *p, size_t n)
{
    if (b->req_len + n <= sizeof b->req)
        memcpy(b->req + b->req_len, p, n);
    b->req_len += n;
}
static void put_u(struct qb *b, uint64_t v, int k)
{
    uint8_t t[8];
    for (int i = 0; i < k; i++)
        t[i] = (uint8_t)(v >> (8 * i));
    put(b, t, (size_t)k);
}
static void put_f(struct qb *b, float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    put_u(b, u, 4);
}
static void begin(struct qb *b, uint8_t type)
{
    b->seq = (uint16_t)(b->seq + 1 ? b->seq + 1 : 1); /* 0 is the image's own */
    if (b->seq == 0)
        b->seq = 1;
    b->req_len = 0;
    put_u(b, type, 1);
    put_u(b, b->seq, 2);
}

struct get { const uint8_t *p; size_t n, at; int bad; };
static uint64_t get_u(struct get *g, int k)
{
    if (g->at + (size_t)k > g->n) {
        g->bad = 1;
        return 0;
    }
    uint64_t v = 0;
    for (int i = 0; i < k; i++)
        v |= (uint64_t)g->p[g->at + (size_t)i] << (8 * i);
    g->at += (size_t)k;
    return v;
}
static float get_f(struct get *g)
{
    uint32_t u = (uint32_t)get_u(g, 4);
    float f;
    memcpy(&f, &u, 4);
    return f;
}

/* ---- boot ------------------------------------------------------------------------ */

int qb_boot(struct qb *b, const struct sim_scenario *sc, int slot,
            const struct vigil_path *path, uint32_t boot)
{
    if (b->lost) { /* a lost emulator is started again; its RAM is new */
        b->lost = 0;
        b->ran = 0;
        b->err[0] = '\0';
    }
    if (b->pid <= 0 && launch(b) != 0)
        return QB_LOST;
    if (b->ran) { /* a rejoin: reset the MCU */
        begin(b, 'X');
        if (transact(b, 'x') != 0)
            return QB_LOST;
    }
    if (wait_msg(b, 'H') != 0)
        return QB_LOST;
    struct get g = { b->reply, b->reply_len, 3, 0 };
    uint32_t img_boot = (uint32_t)get_u(&g, 4);
    if (img_boot != boot) {
        lose(b, "the image's boot count is %u, the world's %u", img_boot, boot);
        return VIGIL_ERR_STATE;
    }
    struct vigil_wire_key key;
    struct vigil_agent_cfg cfg;
    struct sim_grid_scratch gs;
    sim_agent_cfg(sc, slot, path, &key, &gs, &cfg);
    const struct vigil_agent_grid *gr = cfg.mission == VIGIL_MISSION_GRID ? cfg.grid : NULL;
    begin(b, gr ? 'G' : 'B');
    put_u(b, cfg.id, 2);
    put_u(b, cfg.division, 1);
    put_f(b, cfg.vmax);
    put_f(b, cfg.z);
    put_f(b, cfg.rcomm);
    put_f(b, cfg.s0);
    put_u(b, cfg.beacon_ms, 4);
    put_u(b, cfg.info_ms, 4);
    put_u(b, cfg.contact_ms, 4);
    put_u(b, cfg.key != NULL, 1);
    uint8_t k[16] = { 0 };
    if (cfg.key)
        memcpy(k, cfg.key->k, 16);
    put(b, k, 16);
    put_u(b, cfg.seed, 8);
    /* responders: the capability, and the events whose life words the
     * record reads each tick (respond.h: the scenario's intruders) */
    put_u(b, cfg.caps, 1);
    put_u(b, cfg.dwell_ms, 4);
    put_u(b, cfg.lease_ms, 4);
    b->nev = 0;
    for (int e = 0; respond_wanted(sc) && e < sc->n_ev; e++)
        if (sc->ev[e].kind == SIM_EV_INTRUDER && b->nev < UAV_MAX_EVENTS)
            b->ev_id[b->nev++] = sc->ev[e].intruder;
    put_u(b, (uint64_t)b->nev, 1);
    for (int e = 0; e < b->nev; e++)
        put_u(b, (uint64_t)b->ev_id[e], 2);
    if (gr) { /* the grid, its cells as bits (row-major, bit i of byte i / 8) */
        put_u(b, gr->grid.w, 2);
        put_u(b, gr->grid.h, 2);
        put_u(b, gr->grid.start, 2);
        put_u(b, gr->grid.d, 2);
        put_u(b, gr->grid.alg, 1);
        put_u(b, gr->grid.seed, 8);
        put_f(b, gr->cell);
        put_f(b, gr->x0);
        put_f(b, gr->y0);
        unsigned nc = (unsigned)gr->grid.w * gr->grid.h;
        for (unsigned i = 0; i < nc; i += 8) {
            unsigned byte = 0;
            for (unsigned j = 0; j < 8 && i + j < nc; j++)
                byte |= (gr->grid.blocked[i + j] != 0) << j;
            put_u(b, byte, 1);
        }
    } else {
        put_u(b, path->n, 2);
        for (int i = 0; i < path->n; i++) {
            put_f(b, path->pt[i].x);
            put_f(b, path->pt[i].y);
        }
    }
    if (b->req_len > sizeof b->req) {
        lose(b, "the boot message does not fit %u bytes", UAV_MSG_MAX);
        return VIGIL_ERR_NOSPC;
    }
    if (transact(b, 'b') != 0)
        return QB_LOST;
    g = (struct get){ b->reply, b->reply_len, 3, 0 };
    int rc = (int16_t)get_u(&g, 2);
    if (g.bad)
        return lose(b, "short boot reply");
    if (rc != 0)
        snprintf(b->err, sizeof b->err, "the flight image refused its %s configuration (%s)",
                 gr ? "grid mission's" : "patrol mission's", vigil_strerror(rc));
    b->ran = 1;
    b->nrx = b->nsent = 0;
    b->leave = 0;
    b->speed = 0;
    return rc;
}

/* ---- ticks ----------------------------------------------------------------------- */

void qb_cmds(struct qb *b, int leave, float speed)
{
    if (leave)
        b->leave = 1;
    if (speed > 0.0f)
        b->speed = speed;
}

int qb_rx(struct qb *b, const uint8_t *frame, int len, int flipped, int kind)
{
    if (b->nrx == QB_FRAMES_MAX || len < 0 || len > VIGIL_FRAME_MAX || kind < QB_KIND_CLEAN ||
        kind > QB_KIND_REPLAY) {
        snprintf(b->err, sizeof b->err, "more than %d frames heard in one tick", QB_FRAMES_MAX);
        return -1;
    }
    memcpy(b->rxf[b->nrx], frame, (size_t)len);
    b->rxl[b->nrx] = (uint8_t)len;
    b->rxflip[b->nrx] = (uint8_t)flipped;
    b->rxkind[b->nrx] = (int8_t)kind;
    b->rxpos[b->nrx] = (uint8_t)b->nrx; /* no frame is dropped before the tick goes out */
    b->nrx++;
    return 0;
}

/* Frames [from, to) into the request. */
static void put_frames(struct qb *b, int from, int to)
{
    put_u(b, (uint64_t)(to - from), 1);
    for (int i = from; i < to; i++) {
        put_u(b, b->rxl[i], 1);
        put(b, b->rxf[i], b->rxl[i]);
    }
}

/* Verdicts of frames [from, to) from a reply into b->verd. */
static void take_verdicts(struct qb *b, struct get *g, int from, int to)
{
    int n = (int)get_u(g, 1);
    if (n != to - from) {
        g->bad = 1;
        return;
    }
    for (int i = from; i < to; i++) {
        b->verd[i] = (int8_t)get_u(g, 1);
        if (b->verd[i] == 0 && b->rxkind[i] == QB_KIND_CLEAN && !g->bad) {
            b->last[0] = b->rxl[i];
            memcpy(&b->last[1], b->rxf[i], b->rxl[i]);
        }
    }
}

/* Bytes frames [from, to) take in a request. */
static size_t frames_size(const struct qb *b, int from, int to)
{
    size_t n = 1;
    for (int i = from; i < to; i++)
        n += 1u + b->rxl[i];
    return n;
}

#define QB_TICK_HEAD 38 /* 'T' request without its frames */

/* One 'R' batch ahead of the tick: frames from b->nsent, as many before
 * end as a message holds, their verdicts taken. 0 or QB_LOST. */
static int send_batch(struct qb *b, uint32_t now, int end)
{
    int to = b->nsent;
    while (to < end && 8 + frames_size(b, b->nsent, to + 1) <= UAV_MSG_MAX)
        to++;
    begin(b, 'R');
    put_u(b, now, 4);
    put_frames(b, b->nsent, to);
    if (transact(b, 'r') != 0)
        return QB_LOST;
    struct get g = { b->reply, b->reply_len, 3, 0 };
    take_verdicts(b, &g, b->nsent, to);
    if (g.bad)
        return lose(b, "bad reply to a frames request");
    b->nsent = to;
    return 0;
}

int qb_send_tick(struct qb *b, int32_t tick, uint32_t now,
                 const struct vigil_pose *pose, int det_id, float det_x, float det_y)
{
    if (b->lost)
        return QB_LOST;
    for (int f = 0; f < b->o.n_fault; f++) {
        const struct qb_fault *ft = &b->o.fault[f];
        if (ft->id != b->id || ft->tick != tick)
            continue;
        if (ft->kind == QB_FAULT_KILL && b->pid > 0) {
            /* found out by the wait for its reply; wait until it is dead
             * (not reaped: exit_why does that), so it answers nothing more */
            siginfo_t si;
            kill(b->pid, SIGKILL);
            while (waitid(P_PID, (id_t)b->pid, &si, WEXITED | WNOWAIT) < 0 && errno == EINTR) {
            }
        }
        if (ft->kind == QB_FAULT_FLIP)
            b->flip_next = 1;
        if (ft->kind == QB_FAULT_FLIPIN)
            b->flip_in = 1;
        if (ft->kind == QB_FAULT_STOP && b->pid > 0) {
            /* hung: found out by the timeout. Wait until it has stopped, so
             * that it answers no request of this tick (over semihosting it
             * could answer one before the signal takes effect) */
            int st;
            kill(b->pid, SIGSTOP);
            while (waitpid(b->pid, &st, WUNTRACED) < 0 && errno == EINTR) {
            }
        }
    }
    /* frames beyond what one request holds go ahead in 'R' batches, each
     * answered at once; all verdicts are counted with the tick's. A replay
     * request of the tampering medium waits for the verdicts of the frames
     * before it (they go ahead in 'R' batches), then carries the last clean
     * frame the image accepted, or is dropped when there is none */
    b->nsent = 0;
    for (;;) {
        int r = b->nsent;
        while (r < b->nrx && !(b->rxkind[r] == QB_KIND_REPLAY && b->rxl[r] == 0))
            r++;
        if (r == b->nrx)
            break;
        while (b->nsent < r)
            if (send_batch(b, now, r) != 0)
                return QB_LOST;
        if (b->last[0]) {
            b->rxl[r] = b->last[0];
            memcpy(b->rxf[r], &b->last[1], b->last[0]);
        } else { /* nothing to replay yet */
            int k = b->nrx - r - 1;
            memmove(&b->rxf[r], &b->rxf[r + 1], (size_t)k * sizeof b->rxf[0]);
            memmove(&b->rxl[r], &b->rxl[r + 1], (size_t)k);
            memmove(&b->rxflip[r], &b->rxflip[r + 1], (size_t)k);
            memmove(&b->rxkind[r], &b->rxkind[r + 1], (size_t)k);
            memmove(&b->rxpos[r], &b->rxpos[r + 1], (size_t)k);
            b->nrx--;
        }
    }
    while (QB_TICK_HEAD + frames_size(b, b->nsent, b->nrx) > UAV_MSG_MAX)
        if (send_batch(b, now, b->nrx) != 0)
            return QB_LOST;
    begin(b, 'T');
    put_u(b, now, 4);
    put_f(b, pose->x);
    put_f(b, pose->y);
    put_f(b, pose->z);
    unsigned flags = (b->leave ? UAV_TICK_LEAVE : 0u) | (b->speed > 0.0f ? UAV_TICK_SPEED : 0u) |
                     (det_id > 0 ? UAV_TICK_DETECT : 0u) |
                     (b->nrx > b->nsent ? UAV_TICK_FRAMES : 0u);
    put_u(b, flags, 1);
    if (flags & UAV_TICK_SPEED)
        put_f(b, b->speed);
    if (flags & UAV_TICK_DETECT) {
        put_u(b, (uint64_t)(uint16_t)det_id, 2);
        put_f(b, det_x);
        put_f(b, det_y);
    }
    if (flags & UAV_TICK_FRAMES)
        put_frames(b, b->nsent, b->nrx);
    b->leave = 0;
    b->speed = 0;
    b->pending = 1;
    return send_req(b);
}

int qb_finish_tick(struct qb *b, sim_emit_fn emit, void *user, struct sim_view *out,
                   const struct qb_counts *c, const char **what)
{
    static const char *whats[] = { "", "vigil_agent_detect", "vigil_agent_step",
                                   "vigil_agent_tx", "vigil_agent_tx (more than 64 frames "
                                   "in one tick)", "the tick reply (too big)",
                                   "vigil_agent_set_speed", "a tick before the boot" };
    *what = "the emulated UAV";
    if (b->lost || !b->pending)
        return QB_LOST;
    b->pending = 0;
    if (wait_msg(b, 't') != 0)
        return QB_LOST;
    struct get g = { b->reply, b->reply_len, 3, 0 };
    take_verdicts(b, &g, b->nsent, b->nrx);
    int nf = (int)get_u(&g, 1);
    for (int k = 0; k < nf && !g.bad; k++) {
        int len = (int)get_u(&g, 1);
        if (g.at + (size_t)len > g.n) {
            g.bad = 1;
            break;
        }
        if (emit(user, g.p + g.at, len) != 0) {
            *what = "sending a frame";
            return VIGIL_ERR_STATE;
        }
        g.at += (size_t)len;
    }
    int rc = (int16_t)get_u(&g, 2);
    unsigned wh = (unsigned)get_u(&g, 1);
    struct vigil_cmd cmd;
    cmd.x = get_f(&g);
    cmd.y = get_f(&g);
    cmd.z = get_f(&g);
    cmd.speed = get_f(&g);
    cmd.mode = (uint8_t)get_u(&g, 1);
    int has_view = (int)get_u(&g, 1);
    float s = get_f(&g), a = get_f(&g), bb = get_f(&g), vmax = get_f(&g);
    int8_t dir = (int8_t)get_u(&g, 1);
    int32_t known = (int32_t)get_u(&g, 4);
    uint32_t rx_ok = (uint32_t)get_u(&g, 4), rx_rej = (uint32_t)get_u(&g, 4);
    uint32_t moves = (uint32_t)get_u(&g, 4), home_moves = (uint32_t)get_u(&g, 4);
    struct resp_agent rs;
    memset(&rs, 0, sizeof rs);
    rs.phase = (int)get_u(&g, 1);
    rs.ev = (uint16_t)get_u(&g, 2);
    rs.claims = (uint32_t)get_u(&g, 4);
    rs.resolved = (uint32_t)get_u(&g, 4);
    rs.yielded = (uint32_t)get_u(&g, 4);
    for (int e = 0; e < SIM_MAX_INTRUDERS; e++)
        rs.life[e] = e < b->nev ? (int32_t)get_u(&g, 4) : -1;
    uint32_t work = (uint32_t)get_u(&g, 4);
    if (rc != 0) { /* the agent's own error: fatal, like in-process */
        *what = wh < sizeof whats / sizeof whats[0] ? whats[wh] : "the image";
        return rc;
    }
    if (g.bad || g.at != g.n)
        return lose(b, "malformed tick reply (%zu bytes)", b->reply_len);
    for (int i = 0; i < b->nrx; i++) {
        int v = b->verd[i];
        if (v == 0) {
            (*c->ok)++;
            if (b->rxflip[i])
                (*c->corrupt_ok)++;
        } else {
            (*c->rej)++;
            if (-v > 0 && -v < 32)
                c->code[-v]++;
        }
        if (c->medium && b->rxkind[i] != QB_KIND_CLEAN)
            c->medium(c->user, b->rxkind[i], v);
        if (c->verd)
            c->verd[c->at[b->rxpos[i]]] = (int8_t)v;
    }
    b->nrx = b->nsent = 0;
    out->cmd = cmd;
    if (has_view) {
        out->s = s;
        out->a = a;
        out->b = bb;
        out->dir = dir;
        out->vmax = vmax;
    }
    out->known = known;
    out->rx_ok = rx_ok;
    out->rx_rej = rx_rej;
    out->moves = moves;
    out->home_moves = home_moves;
    b->rs = rs;
    b->ticks++;
    b->work_sum += work;
    if (work > b->work_max)
        b->work_max = work;
    return 0;
}

void qb_respond(const struct qb *b, struct resp_agent *out)
{
    *out = b->rs;
}

const char *qb_error(const struct qb *b)
{
    return b->err;
}

int qb_lost(const struct qb *b)
{
    return b->lost;
}

void qb_close(struct qb *b, FILE *f, int tick_ms)
{
    (void)tick_ms;
    if (!b)
        return;
    if (f) {
        fprintf(f, "[uav %d]\n", b->id);
        if (!b->ran && !b->lost)
            fprintf(f, "started = 0\n");
        if (b->lost)
            fprintf(f, "lost = %s\n", b->err);
        if (b->link != QB_LINK_UNKNOWN)
            fprintf(f, "link = %s\n", b->link == QB_LINK_UART ? "uart" : "semihosting");
        if (!b->lost && b->pid > 0) {
            begin(b, 'S');
            if (transact(b, 's') == 0) {
                struct get g = { b->reply, b->reply_len, 3, 0 };
                uint32_t boot = (uint32_t)get_u(&g, 4), bad = (uint32_t)get_u(&g, 4);
                uint32_t used = (uint32_t)get_u(&g, 4), size = (uint32_t)get_u(&g, 4);
                uint32_t ticks = (uint32_t)get_u(&g, 4);
                uint64_t sum = get_u(&g, 8);
                uint32_t mx = (uint32_t)get_u(&g, 4);
                fprintf(f, "boot = %u\nlink_refused_by_image = %u\nstack_used = %u\n"
                           "stack_size = %u\nimage_ticks = %u\n", boot, bad, used, size, ticks);
                /* FPGAIO counter: 25 MHz, 40 ns a count; with -icount shift=S
                 * an instruction takes 2^S ns of virtual time */
                if (b->o.icount > 0 && ticks > 0) {
                    double per = 40.0 / (double)(1 << b->o.icount);
                    fprintf(f, "icount_shift = %d\ninstr_per_tick_mean = %.0f\n"
                               "instr_per_tick_max = %.0f\n", b->o.icount,
                            (double)sum / ticks * per, mx * per);
                }
            } else {
                fprintf(f, "stats = %s\n", b->err);
            }
        }
        fprintf(f, "requests = %llu\nresent = %llu\nrefusals_from_image = %llu\n"
                   "bad_frames_from_image = %llu\n\n",
                (unsigned long long)b->requests, (unsigned long long)b->resent,
                (unsigned long long)b->naks_seen, (unsigned long long)b->host_bad);
    }
    if (b->pid > 0) {
        kill(b->pid, SIGKILL);
        waitpid(b->pid, NULL, 0);
    }
    close_fds(b);
    char fn[96];
    snprintf(fn, sizeof fn, "%s/vigil-in", b->dir);
    unlink(fn);
    snprintf(fn, sizeof fn, "%s/vigil-out", b->dir);
    unlink(fn);
    unlink(b->ram);
    rmdir(b->dir);
    free(b);
}

int qb_fault_due(const struct qb_opts *o, int id, int32_t tick, int kind)
{
    for (int f = 0; f < o->n_fault; f++)
        if (o->fault[f].id == id && o->fault[f].tick == tick && o->fault[f].kind == kind)
            return 1;
    return 0;
}

int32_t qb_fault_next(const struct qb_opts *o, int kind, int32_t after)
{
    int32_t t = INT32_MAX;
    for (int f = 0; f < o->n_fault; f++)
        if (o->fault[f].kind == kind && o->fault[f].tick > after && o->fault[f].tick < t)
            t = o->fault[f].tick;
    return t;
}

int qb_restart_due(const struct qb *b, int32_t tick)
{
    return qb_fault_due(&b->o, b->id, tick, QB_FAULT_RESTART);
}
