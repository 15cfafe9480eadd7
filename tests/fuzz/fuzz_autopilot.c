/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target for the autopilot module (firmware/autopilot.c) fed random
 * MAVLink. The input is a script of steps, each [op] then its bytes:
 *
 *   op % 5 == 0  [sel][sys][n][n bytes]: a frame of the message sel picks
 *                (those the module reads, or another), its struct filled
 *                from the bytes, sent from sys (1 most of the time);
 *   op % 5 == 1  [n][n bytes]: raw serial bytes;
 *   op % 5 == 2  [dt]: the clock advances dt x 10 ms, a tick, the output
 *                drained;
 *   op % 5 == 3  [16 bytes]: a setpoint (four floats and a mode);
 *   op % 5 == 4  [sev][n][n bytes]: a text to the operator, or a reload.
 *
 * Invariants:
 *   - the fence storage changes only in a tick that reports
 *     VIGIL_AP_EV_AREA, and what it holds is a whole fence: 3..MAX_VERTS
 *     vertices per polygon, the counts adding up, within the limits, every
 *     coordinate finite and within range of home;
 *   - a refused setpoint changes no state; a refused text writes nothing
 *     counted;
 *   - every frame the module writes fits its buffer and parses back as one
 *     frame from component 191; the output of one tick ends within a bound;
 *   - the embedded parser holds at most VIGIL_MAV_FRAME_MAX bytes.
 *
 * Build with libFuzzer: make fuzz-autopilot. Build with
 * -DVIGIL_FUZZ_STANDALONE for a main() that runs the files named on the
 * command line, or writes the seed corpus with `--seeds DIR`.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/autopilot.h"

#define CHECK(c)                                                               \
    do {                                                                       \
        if (!(c)) {                                                            \
            fprintf(stderr, "fuzz_autopilot: invariant failed at line %d: %s\n", \
                    __LINE__, #c);                                             \
            abort();                                                           \
        }                                                                      \
    } while (0)

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* home of the frames the harness builds (fence vertices lie about it) */
#define HOME_BIAS_LAT 473977420
#define HOME_BIAS_LON 85455940

static const uint8_t reads[] = {
    VIGIL_MAV_MSG_HEARTBEAT, VIGIL_MAV_MSG_LOCAL_POSITION_NED, VIGIL_MAV_MSG_HOME_POSITION,
    VIGIL_MAV_MSG_COMMAND_ACK, VIGIL_MAV_MSG_MISSION_COUNT, VIGIL_MAV_MSG_MISSION_ITEM_INT,
    VIGIL_MAV_MSG_MISSION_ITEM_INT, VIGIL_MAV_MSG_MISSION_ITEM_INT,
    VIGIL_MAV_MSG_GLOBAL_POSITION_INT, VIGIL_MAV_MSG_EXTENDED_SYS_STATE,
    VIGIL_MAV_MSG_STATUSTEXT, VIGIL_MAV_MSG_MISSION_ACK};

static struct vigil_ap ap;
static struct vigil_ap_fence fence, stage, before;
static struct vigil_mav_rx out_rx;

static void check_fence(const struct vigil_ap_fence *f)
{
    CHECK(f->n_area >= 3 && f->n_area <= VIGIL_POLY_MAX_VERTS);
    CHECK(f->n_obst <= VIGIL_POLY_MAX_OBST);
    unsigned sum = 0;
    for (unsigned i = 0; i < f->n_obst; i++) {
        CHECK(f->obst_n[i] >= 3 && f->obst_n[i] <= VIGIL_POLY_MAX_VERTS);
        sum += f->obst_n[i];
    }
    CHECK(sum == f->n_pts);
    CHECK(f->n_area + sum <= VIGIL_POLY_MAX_TOTAL);
    const float lim = 2.2f * VIGIL_GEO_RANGE_M + 1.0f; /* a circle's vertices */
    for (unsigned i = 0; i < f->n_area; i++) {
        CHECK(isfinite(f->area[i].x) && fabsf(f->area[i].x) <= lim);
        CHECK(isfinite(f->area[i].y) && fabsf(f->area[i].y) <= lim);
    }
    for (unsigned i = 0; i < sum; i++) {
        CHECK(isfinite(f->obst[i].x) && fabsf(f->obst[i].x) <= lim);
        CHECK(isfinite(f->obst[i].y) && fabsf(f->obst[i].y) <= lim);
    }
}

/* Every frame of buf[0..n) parses back, from our component. */
static void check_out(const uint8_t *buf, size_t n)
{
    size_t off = 0, used;
    struct vigil_mav_frame f;
    int rc;
    unsigned frames = 0;
    for (int k = 0; k < 1024; k++) {
        rc = vigil_mav_parse(&out_rx, buf + off, n - off, &used, &f);
        off += used;
        if (rc == 0) {
            break;
        }
        CHECK(rc == VIGIL_MAV_FRAME);
        CHECK(f.comp == VIGIL_AP_COMP);
        frames++;
    }
    CHECK(off == n && out_rx.n == 0);
    CHECK(frames >= 1);
}

static uint32_t now;

static void tick_and_drain(void)
{
    unsigned ev = vigil_ap_tick(&ap, now);
    if (memcmp(&before, &fence, sizeof fence) != 0) {
        CHECK(ev & VIGIL_AP_EV_AREA);
    }
    if (ev & VIGIL_AP_EV_AREA) {
        check_fence(&fence);
        before = fence;
    }
    static uint8_t buf[VIGIL_MAV_FRAME_MAX];
    int k;
    for (k = 0; k < 64; k++) {
        int n = vigil_ap_tx(&ap, buf, sizeof buf, now);
        CHECK(n >= 0 && n <= (int)sizeof buf);
        if (n == 0) {
            break;
        }
        check_out(buf, (size_t)n);
    }
    CHECK(k < 64);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct vigil_ap_cfg cfg = {NULL, 1, (uint8_t)(size > 0 && (data[0] & 1u))};
    memset(&fence, 0xA5, sizeof fence);
    before = fence;
    CHECK(vigil_ap_init(&ap, &cfg, &fence, &stage) == 0);
    vigil_mav_rx_init(&out_rx, NULL);
    now = 0;
    struct vigil_mav_tx tx = {NULL, 1, 1, 0, 0};
    size_t i = size > 0 ? 1 : 0;
    for (int steps = 0; i < size && steps < 4096; steps++) {
        uint8_t op = data[i++];
        switch (op % 5u) {
        case 0: {
            if (i + 3 > size) {
                return 0;
            }
            uint8_t sel = data[i], sys = data[i + 1], n = data[i + 2];
            i += 3;
            size_t take = n < size - i ? n : size - i;
            const struct vigil_mav_msg *m =
                &vigil_mav_msgs[sel < 2 * sizeof reads ? reads[sel % sizeof reads]
                                                       : sel % VIGIL_MAV_MSG_COUNT];
            uint64_t msg[32];
            memset(msg, 0, sizeof msg);
            memcpy(msg, data + i, take < m->size ? take : m->size);
            i += take;
            if (m->id == VIGIL_MAV_ID_MISSION_ITEM_INT) {
                struct vigil_mav_mission_item_int *it = (void *)msg;
                it->mission_type = (uint8_t)(it->mission_type & 1u);
                it->command = (uint16_t)(5000u + it->command % 6u);
                it->x = HOME_BIAS_LAT + it->x % 20000;
                it->y = HOME_BIAS_LON + it->y % 20000;
            }
            tx.sys = sys < 200 ? 1 : sys;
            static uint8_t buf[VIGIL_MAV_FRAME_MAX];
            int w = vigil_mav_send(&tx, m, msg, buf, sizeof buf);
            CHECK(w > 0);
            CHECK(vigil_ap_rx(&ap, buf, (size_t)w, now) >= 0);
            break;
        }
        case 1: {
            if (i >= size) {
                return 0;
            }
            size_t n = data[i++];
            size_t take = n < size - i ? n : size - i;
            CHECK(vigil_ap_rx(&ap, data + i, take, now) >= 0);
            i += take;
            break;
        }
        case 2:
            if (i >= size) {
                return 0;
            }
            now += 10u * data[i++];
            tick_and_drain();
            break;
        case 3: {
            if (i + 17 > size) {
                return 0;
            }
            struct vigil_cmd c;
            memcpy(&c.x, data + i, 4);
            memcpy(&c.y, data + i + 4, 4);
            memcpy(&c.z, data + i + 8, 4);
            memcpy(&c.speed, data + i + 12, 4);
            c.mode = data[i + 16];
            i += 17;
            static struct vigil_ap copy;
            copy = ap;
            int rc = vigil_ap_setpoint(&ap, &c, now);
            if (rc != 0) {
                if (rc == VIGIL_ERR_STALE) {
                    copy.count.held++;
                }
                CHECK(memcmp(copy.sp, ap.sp, sizeof ap.sp) == 0);
                CHECK(copy.has_sp == ap.has_sp);
                CHECK(memcmp(&copy.count, &ap.count, sizeof ap.count) == 0);
            }
            break;
        }
        default: {
            if (i + 2 > size) {
                return 0;
            }
            uint8_t sev = data[i], n = data[i + 1];
            i += 2;
            if (sev == 255) {
                int rc = vigil_ap_fence_reload(&ap, now);
                CHECK(rc == 0 || rc == VIGIL_ERR_STATE);
                break;
            }
            static char text[256];
            size_t take = n < size - i ? n : size - i;
            memcpy(text, data + i, take);
            text[take] = '\0';
            i += take;
            static uint8_t buf[8 * VIGIL_MAV_FRAME_MAX];
            size_t cap = (sev & 0x80u) ? VIGIL_MAV_FRAME_MAX : sizeof buf;
            uint32_t texts = ap.count.texts;
            int rc = vigil_ap_text(&ap, (uint8_t)(sev & 0x7Fu), text, buf, cap);
            if (rc > 0) {
                CHECK((size_t)rc <= cap);
                check_out(buf, (size_t)rc);
            } else {
                CHECK(ap.count.texts == texts);
            }
            break;
        }
        }
        CHECK(ap.rx.n <= VIGIL_MAV_FRAME_MAX);
    }
    now += 5000;
    tick_and_drain();
    return 0;
}

#ifdef VIGIL_FUZZ_STANDALONE
/* ---- standalone driver: run files, or write the seed corpus ------------- */

static int run_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        perror(path);
        return 1;
    }
    static uint8_t tmp[1 << 16];
    size_t n = fread(tmp, 1, sizeof tmp, fp);
    fclose(fp);
    uint8_t *buf = malloc(n > 0 ? n : 1);
    CHECK(buf != NULL);
    memcpy(buf, tmp, n);
    LLVMFuzzerTestOneInput(buf, n);
    free(buf);
    return 0;
}

static size_t put_frame(uint8_t *b, size_t len, unsigned sel_index, const void *msg, size_t sz)
{
    b[len++] = 0;
    b[len++] = (uint8_t)sel_index;
    b[len++] = 1;
    b[len++] = (uint8_t)sz;
    memcpy(b + len, msg, sz);
    return len + sz;
}

static size_t put_tick(uint8_t *b, size_t len, uint8_t dt)
{
    b[len++] = 2;
    b[len++] = dt;
    return len;
}

/* A PX4 that serves a fence of a square and a circle, with acks, ticks. */
static void write_seeds(const char *dir)
{
    static uint8_t b[4096];
    size_t len = 0;
    b[len++] = 1;
    struct vigil_mav_heartbeat hb = {2, 12, 1, 6u << 16, 4, 3};
    struct vigil_mav_home_position home;
    memset(&home, 0, sizeof home);
    home.latitude = HOME_BIAS_LAT;
    home.longitude = HOME_BIAS_LON;
    len = put_frame(b, len, 0, &hb, sizeof hb);
    len = put_frame(b, len, 2, &home, sizeof home);
    len = put_tick(b, len, 10);
    for (unsigned k = 0; k < 4; k++) {
        struct vigil_mav_command_ack a = {511, 0, 0, 0, 1, VIGIL_AP_COMP};
        len = put_frame(b, len, 3, &a, sizeof a);
        len = put_tick(b, len, 1);
    }
    struct vigil_mav_mission_count mc = {1, VIGIL_AP_COMP, 5, 1, 0};
    len = put_frame(b, len, 4, &mc, sizeof mc);
    for (uint16_t k = 0; k < 5; k++) {
        struct vigil_mav_mission_item_int it;
        memset(&it, 0, sizeof it);
        it.seq = k;
        it.command = k < 4 ? 1 : 4; /* 5001, then 5004 after the harness's mapping */
        it.param1 = k < 4 ? 4.0f : 10.0f;
        it.x = (k == 1 || k == 2) ? 2000 : 0;
        it.y = (k >= 2 && k < 4) ? 2000 : 0;
        it.mission_type = 1;
        len = put_frame(b, len, 5, &it, sizeof it);
        len = put_tick(b, len, 1);
    }
    struct vigil_mav_local_position_ned lp = {0, 1, 2, -3, 0, 0, 0};
    len = put_frame(b, len, 1, &lp, sizeof lp);
    b[len++] = 3;
    float c[4] = {5, 5, 5, 2};
    memcpy(b + len, c, sizeof c);
    len += sizeof c;
    b[len++] = VIGIL_CMD_FLY;
    len = put_tick(b, len, 100);
    b[len++] = 4;
    b[len++] = 6;
    b[len++] = 60;
    memset(b + len, 'q', 60);
    len += 60;
    len = put_tick(b, len, 200);
    char path[1024];
    snprintf(path, sizeof path, "%s/px4-fence", dir);
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    CHECK(fwrite(b, 1, len, fp) == len);
    fclose(fp);
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--seeds") == 0) {
        write_seeds(argv[2]);
        return 0;
    }
    int bad = 0;
    for (int i = 1; i < argc; i++) {
        bad |= run_file(argv[i]);
    }
    return bad;
}
#endif
