/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/agent.c under attack: a patrolling team that takes a
 * burst of hostile frames is back within 1 % segment error within a bound
 * once the burst ends. */
#include "agent_pair.h"

/* A 1-D team: NT agents on a 200 m line, radio range RC along the line,
 * frames delivered one tick (100 ms) later to every agent in range; an
 * attacker heard by everyone. */
#define NT 5
#define RC 8.0f
struct team {
    struct vigil_path path;
    struct vigil_agent ag[NT];
    struct vigil_pose pose[NT];
    float vmax[NT];
};

static void team_init(struct team *t, uint8_t mode)
{
    t->path = line_path(200.0f);
    static const float v[NT] = {0.5f, 1.0f, 0.75f, 1.0f, 0.5f};
    for (int i = 0; i < NT; i++) {
        struct vigil_agent_cfg c = base_cfg((uint16_t)(i + 1), &t->path);
        c.division = mode;
        c.vmax = v[i];
        c.rcomm = RC;
        c.dir0 = (i & 1) ? -1 : 1;
        c.seed = 11u + (uint64_t)i;
        t->vmax[i] = v[i];
        assert_int_equal(vigil_agent_init(&t->ag[i], &c), 0);
        t->pose[i] = (struct vigil_pose){20.0f + 40.0f * (float)i, 0.0f, 5.0f};
    }
}

/* Segment error as in the metrics: max_i |L_i - L v_i / sum v| / L, and
 * the worst gap or overlap between neighbouring segments. */
static float team_error(const struct team *t)
{
    float sum = 0.0f, err = 0.0f, L = 200.0f;
    for (int i = 0; i < NT; i++) {
        sum += t->vmax[i];
    }
    float a[NT], b[NT];
    for (int i = 0; i < NT; i++) {
        const struct vigil_patrol_view *v = vigil_agent_view(&t->ag[i]);
        assert_non_null(v);
        a[i] = v->a;
        b[i] = v->b;
        err = fmaxf(err, fabsf((v->b - v->a) - L * t->vmax[i] / sum) / L);
    }
    for (int i = 0; i < NT; i++) { /* sort by a */
        for (int j = i + 1; j < NT; j++) {
            if (a[j] < a[i]) {
                float x = a[i]; a[i] = a[j]; a[j] = x;
                x = b[i]; b[i] = b[j]; b[j] = x;
            }
        }
    }
    err = fmaxf(err, a[0] / L);
    err = fmaxf(err, (L - b[NT - 1]) / L);
    for (int i = 1; i < NT; i++) {
        err = fmaxf(err, fabsf(a[i] - b[i - 1]) / L);
    }
    return err;
}

/* One hostile frame, drawn from the forgeries that do the most damage to a
 * patrol: extreme counts and sums, whole-path segments at top speed,
 * LEAVING hand-overs, spoofed teammate ids. */
static int hostile_frame(struct vigil_rng *r, float at_s, uint32_t seq, int spoof, uint8_t *f)
{
    struct vigil_beacon b;
    memset(&b, 0, sizeof b);
    b.z = 5.0f;
    b.path_len = 200.0f;
    b.s = fminf(fmaxf(at_s + 2.0f * (vigil_rng_unit(r) - 0.5f), 0.0f), 200.0f);
    b.x = b.s;
    unsigned kind = vigil_rng_below(r, 4);
    b.a = kind == 1 ? 0.0f : b.s;
    b.b = kind == 1 ? 200.0f : b.s;
    b.vmax = kind == 2 ? VIGIL_SPEED_MAX : 0.01f + 2.0f * vigil_rng_unit(r);
    b.nl = (uint16_t)(VIGIL_TEAM_MAX - 1u - vigil_rng_below(r, 3));
    b.nr = (uint16_t)(VIGIL_TEAM_MAX - 1u - b.nl);
    b.vl = (float)b.nl * VIGIL_SPEED_MAX * vigil_rng_unit(r);
    b.vr = (float)b.nr * VIGIL_SPEED_MAX * vigil_rng_unit(r);
    b.dir = vigil_rng_below(r, 2) ? 1 : -1;
    b.flags = (uint8_t)(vigil_rng_below(r, 8));
    uint8_t pl[VIGIL_BEACON_LEN];
    assert_int_equal(vigil_beacon_encode(&b, pl, sizeof pl), VIGIL_BEACON_LEN);
    /* spoof: also under the teammates' own ids */
    uint16_t sender = (uint16_t)(spoof ? 1u + vigil_rng_below(r, NT + 3u)
                                       : NT + 1u + vigil_rng_below(r, 3u));
    return vigil_wire_seal(NULL, VIGIL_FRAME_BEACON, sender, seq, pl, sizeof pl, f,
                           VIGIL_FRAME_MAX);
}

/* Run the team; from t_on to t_off (ms) the attacker sends one frame per
 * tick to every UAV. Returns the recovery time (s): from t_off to the last
 * moment the segment error was above 1 %, over a window of `after_s`; a
 * negative value if it never got below 1 % before t_on. */
static float team_run(uint8_t mode, uint64_t seed, uint32_t t_on, uint32_t t_off,
                      float after_s, int spoof, float *err_peak)
{
    static struct team t;
    team_init(&t, mode);
    static uint8_t q[2][NT * 8][VIGIL_FRAME_MAX];
    static int qn[2][NT * 8], qs[2][NT * 8], qc[2];
    memset(qc, 0, sizeof qc);
    struct vigil_rng r;
    vigil_rng_seed(&r, seed, mode);
    uint32_t end = t_off + (uint32_t)(after_s * 1000.0f), last_bad = t_off;
    int converged = 0;
    *err_peak = 0.0f;
    for (uint32_t now = 0, k = 0; now <= end; now += 100u, k ^= 1u) {
        /* deliver last tick's frames */
        for (int m = 0; m < qc[k ^ 1u]; m++) {
            int from = qs[k ^ 1u][m];
            for (int j = 0; j < NT; j++) {
                if (j != from && fabsf(t.pose[j].x - t.pose[from].x) <= RC) {
                    int rc = vigil_agent_rx(&t.ag[j], q[k ^ 1u][m], (size_t)qn[k ^ 1u][m], now);
                    (void)rc; /* a teammate's frame may be refused after a spoof */
                }
            }
        }
        qc[k ^ 1u] = 0;
        if (now >= t_on && now < t_off) {
            for (int j = 0; j < NT; j++) {
                uint8_t f[VIGIL_FRAME_MAX];
                int n = hostile_frame(&r, t.pose[j].x, 1000000u + now / 10u + (uint32_t)j,
                                      spoof, f);
                assert_true(n > 0);
                int rc = vigil_agent_rx(&t.ag[j], f, (size_t)n, now);
                (void)rc;
            }
        }
        for (int i = 0; i < NT; i++) {
            struct vigil_cmd cmd;
            assert_int_equal(vigil_agent_step(&t.ag[i], now, &t.pose[i], &cmd), 0);
            float dx = cmd.x - t.pose[i].x, step = cmd.speed * 0.1f;
            t.pose[i].x += fabsf(dx) <= step ? dx : (dx > 0.0f ? step : -step);
            int n;
            uint8_t buf[VIGIL_FRAME_MAX];
            while ((n = vigil_agent_tx(&t.ag[i], buf, sizeof buf, now)) > 0) {
                assert_true(qc[k] < NT * 8);
                memcpy(q[k][qc[k]], buf, (size_t)n);
                qn[k][qc[k]] = n;
                qs[k][qc[k]++] = i;
            }
            assert_int_equal(n, 0); /* never silent, never an error */
        }
        if (now > 1000u) {
            float e = team_error(&t);
            if (now < t_on) {
                converged |= e <= 0.01f;
            } else if (now >= t_off && e > 0.01f) {
                last_bad = now;
            }
            if (now >= t_on) {
                *err_peak = fmaxf(*err_peak, e);
            }
        }
    }
    if (last_bad + 1000u >= end) {
        return 1e9f; /* not recovered within the window */
    }
    return converged ? (float)(last_bad - t_off) * 0.001f : -1.0f;
}

/* Guarantee (docs/security.md, G10): once hostile frames stop, a
 * patrolling team is back within 1 % segment error within a bounded time.
 * A 5-UAV team on a 200 m line (sum of speeds 3.75 m/s, one sweep of the
 * path L / sum v = 53.3 s) converges, then takes a 30 s burst of the worst
 * forgeries known (one per UAV per 100 ms, heard by everyone, keyless).
 * The recovery time is from the end of the burst to the last moment the
 * error was above 1 %, over 2500 s; worst over RECOVERY_SEEDS seeds. The
 * bounds held here are those of docs/security.md: paper mode 1200 s (22.5
 * sweeps) even when the forger uses the teammates' own ids; fast mode
 * 1500 s (28 sweeps) under outsider ids and 2400 s (45 sweeps) under the
 * teammates' own ids. The last row relies on fast-mode sides lapsing
 * (patrol.c, vigil_patrol_advance): without that, counts forged under a
 * teammate's id are taught back and forth between two UAVs squeezed
 * against a path end, and the error can stay above 1 % for the whole
 * window. */
#ifndef RECOVERY_SEEDS
#define RECOVERY_SEEDS 8
#endif
static void patrol_team_recovers_after_hostile_burst(void **state)
{
    (void)state;
    static const struct {
        uint8_t mode;
        int spoof;
        float bound;
        const char *name;
    } runs[3] = {{VIGIL_DIV_PAPER, 1, 1200.0f, "paper, teammate ids forged"},
                 {VIGIL_DIV_FAST, 0, 1500.0f, "fast, outsider ids"},
                 {VIGIL_DIV_FAST, 1, 2400.0f, "fast, teammate ids forged"}};
    for (int k = 0; k < 3; k++) {
        float worst = 0.0f, peak_max = 0.0f;
        for (uint64_t seed = 1; seed <= RECOVERY_SEEDS; seed++) {
            float peak;
            float rec = team_run(runs[k].mode, seed, 400000u, 430000u, 2500.0f,
                                 runs[k].spoof, &peak);
            assert_true(rec >= 0.0f); /* converged before the burst */
            worst = fmaxf(worst, rec);
            peak_max = fmaxf(peak_max, peak);
        }
        if (worst > 1e8f) {
            print_message("recovery after a 30 s hostile burst, %s: not within 2500 s "
                          "(peak segment error %.1f %%)\n", runs[k].name,
                          100.0 * (double)peak_max);
        } else {
            print_message("recovery after a 30 s hostile burst, %s: worst of %d seeds "
                          "%.1f s (%.1f sweeps), peak segment error %.1f %%\n",
                          runs[k].name, RECOVERY_SEEDS, (double)worst,
                          (double)(worst * 3.75f / 200.0f), 100.0 * (double)peak_max);
        }
        assert_true(worst <= runs[k].bound);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(patrol_team_recovers_after_hostile_burst),
    };
    return cmocka_run_group_tests_name("agent_recovery", tests, NULL, NULL);
}
