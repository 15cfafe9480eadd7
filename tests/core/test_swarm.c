/* SPDX-License-Identifier: BSD-3-Clause */
/* Whole-team test through the real agents and frames, no LCM: a 1-D model
 * of a straight 300 m path, where a frame sent at one tick reaches every
 * live agent with |x_i - x_j| <= Rcomm at the next tick. It checks the
 * paper mode's convergence, idleness against eq. (15), recovery from a join
 * and a silent failure, information spread against eq. (18), and the fast
 * mode's finite-time bound. */
#include "vt.h"
#include "vigil/agent.h"
#include "vigil/err.h"

#define SW_MAX 6
#define SW_QUEUE 64
#define SW_BINS 300
#define SW_DT_MS 200u

struct sw_frame {
    uint8_t from;
    uint8_t len;
    uint8_t bytes[VIGIL_FRAME_MAX];
};

struct sw {
    struct vigil_path path;
    float L, rcomm;
    uint32_t now;
    int n;
    struct vigil_agent ag[SW_MAX];
    float x[SW_MAX], v[SW_MAX];
    int alive[SW_MAX];
    struct sw_frame q[SW_QUEUE];
    int nq;
    float last[SW_BINS];
    float max_gap, gap_from;
    uint32_t rejected; /* frames an agent refused */
    uint32_t full;     /* ticks the frame queue filled up (frames left unsent) */
};

static void sw_init(struct sw *w, float L)
{
    memset(w, 0, sizeof *w);
    w->L = L;
    w->rcomm = 2.0f;
    struct vigil_pt pts[2] = {{0.0f, 0.0f}, {L, 0.0f}};
    assert_int_equal(vigil_path_init(&w->path, pts, 2), 0);
}

static void sw_add(struct sw *w, uint8_t mode, float v, float x, int8_t dir)
{
    int i = w->n++;
    struct vigil_agent_cfg c;
    memset(&c, 0, sizeof c);
    c.id = (uint16_t)(i + 1);
    c.mission = VIGIL_MISSION_PATROL;
    c.division = mode;
    c.vmax = v;
    c.z = 5.0f;
    c.rcomm = w->rcomm;
    c.path = &w->path;
    c.s0 = -1.0f;
    c.dir0 = dir;
    c.beacon_ms = 1000u;
    c.info_ms = 1000u;
    c.contact_ms = 2500u;
    c.seed = (uint64_t)i;
    assert_int_equal(vigil_agent_init(&w->ag[i], &c), 0);
    w->x[i] = x;
    w->v[i] = v;
    w->alive[i] = 1;
}

static float sw_t(const struct sw *w)
{
    return (float)w->now * 0.001f;
}

static void sw_tick(struct sw *w)
{
    /* deliver what was sent at the previous tick */
    for (int k = 0; k < w->nq; k++) {
        const struct sw_frame *f = &w->q[k];
        for (int i = 0; i < w->n; i++) {
            if (i == f->from || !w->alive[i] || fabsf(w->x[i] - w->x[f->from]) > w->rcomm) {
                continue;
            }
            int rc = vigil_agent_rx(&w->ag[i], f->bytes, f->len, w->now);
            w->rejected += (rc < 0);
        }
    }
    w->nq = 0;
    float dt = (float)SW_DT_MS * 0.001f;
    for (int i = 0; i < w->n; i++) {
        if (!w->alive[i]) {
            continue;
        }
        struct vigil_pose pose = {w->x[i], 0.0f, 5.0f};
        struct vigil_cmd cmd;
        assert_int_equal(vigil_agent_step(&w->ag[i], w->now, &pose, &cmd), 0);
        float d = cmd.x - w->x[i], stepmax = cmd.speed * dt;
        w->x[i] += fmaxf(-stepmax, fminf(stepmax, d));
        int bin = (int)(w->x[i] / w->L * SW_BINS);
        bin = bin < 0 ? 0 : (bin >= SW_BINS ? SW_BINS - 1 : bin);
        float gap = sw_t(w) - w->last[bin];
        if (w->last[bin] >= w->gap_from && gap > w->max_gap) {
            w->max_gap = gap;
        }
        w->last[bin] = sw_t(w);
        int len;
        while (w->nq < SW_QUEUE &&
               (len = vigil_agent_tx(&w->ag[i], w->q[w->nq].bytes, VIGIL_FRAME_MAX, w->now)) > 0) {
            w->q[w->nq].from = (uint8_t)i;
            w->q[w->nq].len = (uint8_t)len;
            w->nq++;
        }
        w->full += w->nq == SW_QUEUE;
    }
    w->now += SW_DT_MS;
}

/* Worst idleness since gap_from, open gaps included: a stretch not revisited
 * since then counts for the whole time, not only gaps that were closed. */
static float sw_max_idleness(const struct sw *w)
{
    float m = w->max_gap;
    for (int k = 0; k < SW_BINS; k++) {
        m = fmaxf(m, sw_t(w) - fmaxf(w->last[k], w->gap_from));
    }
    return m;
}

static float sw_speed_sum(const struct sw *w)
{
    float s = 0.0f;
    for (int i = 0; i < w->n; i++) {
        s += w->alive[i] ? w->v[i] : 0.0f;
    }
    return s;
}

static int sw_live(const struct sw *w)
{
    int n = 0;
    for (int i = 0; i < w->n; i++) {
        n += w->alive[i];
    }
    return n;
}

/* max_i |L_i - L v_i / sum v| / L, and the worst gap/overlap of the
 * partition of [0, L] */
static float sw_error(const struct sw *w)
{
    float sum = sw_speed_sum(w), err = 0.0f;
    float a[SW_MAX] = {0}, b[SW_MAX] = {0};
    int m = 0;
    for (int i = 0; i < w->n; i++) {
        if (!w->alive[i]) {
            continue;
        }
        const struct vigil_patrol_view *v = vigil_agent_view(&w->ag[i]);
        err = fmaxf(err, fabsf((v->b - v->a) - w->L * w->v[i] / sum) / w->L);
        int k = m++;
        while (k > 0 && a[k - 1] > v->a) {
            a[k] = a[k - 1];
            b[k] = b[k - 1];
            k--;
        }
        a[k] = v->a;
        b[k] = v->b;
    }
    if (m == 0) {
        return 1.0f;
    }
    err = fmaxf(err, a[0] / w->L);
    err = fmaxf(err, (w->L - b[m - 1]) / w->L);
    for (int k = 0; k + 1 < m; k++) {
        err = fmaxf(err, fabsf(a[k + 1] - b[k]) / w->L);
    }
    return err;
}

static float sw_converge(struct sw *w, float tol, float hold, float t_max)
{
    float since = -1.0f;
    while (sw_t(w) < t_max) {
        sw_tick(w);
        if (sw_error(w) < tol) {
            if (since < 0.0f) {
                since = sw_t(w);
            }
            if (sw_t(w) - since >= hold) {
                return since;
            }
        } else {
            since = -1.0f;
        }
    }
    return -1.0f;
}

static void sw_team(struct sw *w, uint64_t seed, uint8_t mode, struct vigil_rng *r)
{
    vigil_rng_seed(r, seed, 17u);
    sw_init(w, 300.0f);
    for (int i = 0; i < 5; i++) {
        float v = 0.25f + 0.25f * vigil_rng_unit(r);
        float x = 300.0f * vigil_rng_unit(r);
        int8_t d = vigil_rng_below(r, 2u) ? 1 : -1;
        sw_add(w, mode, v, x, d);
    }
}

static struct sw world; /* large; one per test, reused */

static void paper_mode_team_converges_and_meets_eq15(void **state)
{
    (void)state;
    float worst_t = 0.0f, worst_ratio = 0.0f, lo_ratio = 9.0f;
    for (uint64_t seed = 1; seed <= 20; seed++) {
        struct vigil_rng r;
        sw_team(&world, seed, VIGIL_DIV_PAPER, &r);
        float t = sw_converge(&world, 0.01f, 100.0f, 20000.0f);
        if (t < 0.0f) {
            fail_msg("seed %u: error %.4f after 20000 s", (unsigned)seed,
                     (double)sw_error(&world));
        }
        worst_t = fmaxf(worst_t, t);
        if (sw_converge(&world, 0.002f, 100.0f, 40000.0f) < 0.0f) {
            fail_msg("seed %u: segment error never settled below 0.2 %% of L", (unsigned)seed);
        }
        float bound = 2.0f * world.L / sw_speed_sum(&world);
        world.gap_from = sw_t(&world);
        world.max_gap = 0.0f;
        float t_end = sw_t(&world) + 5.0f * bound;
        while (sw_t(&world) < t_end) {
            sw_tick(&world);
        }
        /* open gaps count too (not only world.max_gap), so a stretch
         * never revisited in the window fails this check */
        float idle = sw_max_idleness(&world);
        float ratio = idle / bound;
        worst_ratio = fmaxf(worst_ratio, ratio);
        lo_ratio = fminf(lo_ratio, ratio);
        if (fabsf(ratio - 1.0f) > 0.04f) {
            fail_msg("seed %u: max idleness %.1f s vs 2L/sum v %.1f s", (unsigned)seed,
                     (double)idle, (double)bound);
        }
        assert_int_equal(world.rejected, 0);
        assert_int_equal(world.full, 0);
    }
    print_message("agents, paper mode: worst convergence %.0f s; idleness / (2L/sum v) in [%.3f, %.3f]\n",
                  (double)worst_t, (double)lo_ratio, (double)worst_ratio);
}

/* convergence time after a disturbance in units of N L / sum v */
static float after(struct sw *w, float t_max)
{
    float t0 = sw_t(w);
    float t = sw_converge(w, 0.01f, 100.0f, t0 + t_max);
    if (t < 0.0f) {
        return -1.0f;
    }
    return (t - t0) / ((float)sw_live(w) * w->L / sw_speed_sum(w));
}

/* Paper mode has no finite bound (one-to-one division converges
 * asymptotically); its limits are the measured worst (join 3.74, failure
 * 3.16 x N L / sum v over these 20 seeds) plus a third, so a regression that
 * slows recovery by a third fails. Fast mode: 2 x N L / sum v. */
#define SW_PAPER_JOIN_MAX 5.0f
#define SW_PAPER_FAIL_MAX 4.2f
#define SW_FAST_MAX 2.0f

static void join_failure_and_event_spread(void **state)
{
    (void)state;
    for (uint8_t mode = 0; mode <= 1; mode++) {
        float wj = 0.0f, wf = 0.0f, wi = 0.0f;
        for (uint64_t seed = 1; seed <= 20; seed++) {
            struct vigil_rng r;
            sw_team(&world, seed, mode, &r);
            float t_max = 20000.0f;
            assert_true(after(&world, t_max) >= 0.0f);
            /* an event seen by one agent reaches every agent (eq. 18) */
            int who = (int)vigil_rng_below(&r, 5u);
            assert_int_equal(vigil_agent_detect(&world.ag[who], 42, world.x[who], 0.0f,
                                                world.now), 1);
            float t0 = sw_t(&world), t_all = -1.0f;
            float share = (float)sw_live(&world) * world.L / sw_speed_sum(&world);
            while (sw_t(&world) < t0 + 3.0f * share) {
                sw_tick(&world);
                int all = 1;
                for (int i = 0; i < world.n; i++) {
                    all &= vigil_info_knows(vigil_agent_info(&world.ag[i]), 42);
                }
                if (all) {
                    t_all = sw_t(&world) - t0;
                    break;
                }
            }
            /* eq. (18) assumes the steady state, where neighbours meet at every
             * common endpoint; right after convergence the meeting phases
             * are still settling, so allow half a bound more */
            if (t_all < 0.0f || t_all > 1.5f * share) {
                fail_msg("mode %u seed %u: event reached all after %.0f s (N L / sum v = %.0f s)",
                         mode, (unsigned)seed, (double)t_all, (double)share);
            }
            wi = fmaxf(wi, t_all / share);
            /* a sixth agent joins */
            float v6 = 0.25f + 0.25f * vigil_rng_unit(&r);
            float x6 = 300.0f * vigil_rng_unit(&r);
            sw_add(&world, mode, v6, x6, 1);
            float q = after(&world, t_max);
            if (q < 0.0f) {
                fail_msg("mode %u seed %u: no convergence after join", mode, (unsigned)seed);
            }
            wj = fmaxf(wj, q);
            /* one fails silently */
            world.alive[vigil_rng_below(&r, 6u)] = 0;
            q = after(&world, t_max);
            if (q < 0.0f) {
                fail_msg("mode %u seed %u: no convergence after failure", mode, (unsigned)seed);
            }
            wf = fmaxf(wf, q);
            float jmax = mode == VIGIL_DIV_FAST ? SW_FAST_MAX : SW_PAPER_JOIN_MAX;
            float fmax = mode == VIGIL_DIV_FAST ? SW_FAST_MAX : SW_PAPER_FAIL_MAX;
            if (wj > jmax || wf > fmax) {
                fail_msg("%s mode seed %u: join %.2f (limit %.1f), failure %.2f (limit %.1f)"
                         " x N L / sum v", mode ? "fast" : "paper", (unsigned)seed, (double)wj,
                         (double)jmax, (double)wf, (double)fmax);
            }
            /* every frame sent was accepted: honest agents, no corruption */
            if (world.rejected != 0 || world.full != 0) {
                fail_msg("mode %u seed %u: %u frames rejected, %u ticks with a full queue", mode,
                         (unsigned)seed, (unsigned)world.rejected, (unsigned)world.full);
            }
        }
        print_message("agents, %s mode: worst convergence / (N L / sum v): join %.2f, failure %.2f;"
                      " event to all / (N L / sum v): %.2f\n",
                      mode ? "fast" : "paper", (double)wj, (double)wf, (double)wi);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_mode_team_converges_and_meets_eq15),
        cmocka_unit_test(join_failure_and_event_spread),
    };
    return cmocka_run_group_tests_name("swarm", tests, NULL, NULL);
}
