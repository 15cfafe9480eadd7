/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/patrol.c: Algorithm 2 division, Algorithm 1 motion
 * rules, the fast mode, and whole-team behaviour in the 1-D model. */
#include "vt.h"
#include "swarm1d.h"
#include "vigil/wire.h"

static struct vigil_patrol_view view(uint16_t id, float s, float a, float b,
                                     float v, int8_t dir)
{
    struct vigil_patrol_view x;
    memset(&x, 0, sizeof x);
    x.id = id;
    x.s = s;
    x.a = a;
    x.b = b;
    x.vmax = v;
    x.dir = dir;
    return x;
}

static void mk(struct vigil_patrol *p, uint16_t id, float L, float v, float s,
               int8_t dir, float a, float b, uint8_t mode)
{
    struct vigil_patrol_cfg cfg = {
        .length = L, .vmax = v, .contact_span = 4.0f, .end_tol = 0.0f,
        .id = id, .mode = mode,
    };
    assert_int_equal(vigil_patrol_init(p, &cfg, s, dir), 0);
    p->me.a = a;
    p->me.b = b;
}

/* ---- Algorithm 2 ----------------------------------------------------------- */

static void division_fixed_point_is_proportional(void **state)
{
    (void)state;
    struct vigil_patrol_view i = view(1, 40.0f, 0.0f, 50.0f, 0.3f, 1);
    struct vigil_patrol_view j = view(2, 41.0f, 50.0f, 300.0f, 0.5f, -1);
    float ai, bi, aj, bj;
    assert_int_equal(vigil_patrol_divide(&i, &j, &ai, &bi), 1);
    assert_int_equal(vigil_patrol_divide(&j, &i, &aj, &bj), 0);
    /* L_i = L v_i / (v_i + v_j) on the union [0, 300] */
    assert_near(bi - ai, 300.0f * 0.3f / 0.8f, 1e-3f);
    assert_near(bj - aj, 300.0f * 0.5f / 0.8f, 1e-3f);
    /* both sides agree bit for bit on the common endpoint */
    assert_true(bi == aj);
    assert_true(ai == 0.0f && bj == 300.0f);
    /* applying it again to its own output changes nothing */
    i.a = ai; i.b = bi; j.a = aj; j.b = bj;
    float ai2, bi2, aj2, bj2;
    vigil_patrol_divide(&i, &j, &ai2, &bi2);
    vigil_patrol_divide(&j, &i, &aj2, &bj2);
    assert_true(ai2 == ai && bi2 == bi && aj2 == aj && bj2 == bj);
}

static void both_sides_agree_on_random_pairs(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 7u, 1u);
    for (int k = 0; k < 2000; k++) {
        float L = 50.0f + 500.0f * vigil_rng_unit(&r);
        float p1 = L * vigil_rng_unit(&r), p2 = L * vigil_rng_unit(&r);
        float p3 = L * vigil_rng_unit(&r), p4 = L * vigil_rng_unit(&r);
        /* one draw per statement: argument evaluation order is unspecified */
        float sx = L * vigil_rng_unit(&r), vx = 0.25f + 0.25f * vigil_rng_unit(&r);
        float sy = L * vigil_rng_unit(&r), vy = 0.25f + 0.25f * vigil_rng_unit(&r);
        struct vigil_patrol_view x = view(3, sx, fminf(p1, p2), fmaxf(p1, p2), vx, 1);
        struct vigil_patrol_view y = view(9, sy, fminf(p3, p4), fmaxf(p3, p4), vy, -1);
        float xa, xb, ya, yb;
        int xl = vigil_patrol_divide(&x, &y, &xa, &xb);
        int yl = vigil_patrol_divide(&y, &x, &ya, &yb);
        assert_int_equal(xl, !yl);
        /* one left, one right, touching at one shared point, covering the union */
        if (xl) {
            assert_true(xb == ya);
            assert_true(xa == fminf(x.a, y.a) && yb == fmaxf(x.b, y.b));
        } else {
            assert_true(yb == xa);
            assert_true(ya == fminf(x.a, y.a) && xb == fmaxf(x.b, y.b));
        }
        assert_true(xa <= xb && ya <= yb);
    }
}

static void gap_of_a_failed_robot_is_absorbed(void **state)
{
    (void)state;
    /* [100, 200] belonged to a robot that failed silently */
    struct vigil_patrol p;
    mk(&p, 1, 300.0f, 0.4f, 150.0f, 1, 0.0f, 100.0f, VIGIL_DIV_PAPER);
    struct vigil_patrol_view j = view(3, 151.0f, 200.0f, 300.0f, 0.4f, -1);
    assert_int_equal(vigil_patrol_contact(&p, &j), 1);
    assert_near(p.me.a, 0.0f, 0.0f);
    assert_near(p.me.b, 150.0f, 1e-4f);
}

static void same_direction_contact_never_turns_the_robot_ahead(void **state)
{
    (void)state;
    /* Fast robot F (behind) catches slow end robot S, both towards L. */
    struct vigil_patrol f, s;
    mk(&f, 1, 300.0f, 0.5f, 249.0f, 1, 0.0f, 200.0f, VIGIL_DIV_PAPER);
    mk(&s, 2, 300.0f, 0.25f, 250.0f, 1, 200.0f, 260.0f, VIGIL_DIV_PAPER);
    struct vigil_patrol_view vf, vs;
    vigil_patrol_view(&f, &vf);
    vigil_patrol_view(&s, &vs);
    assert_int_equal(vigil_patrol_contact(&f, &vs), 1);
    assert_int_equal(vigil_patrol_contact(&s, &vf), 1);
    /* m = 0 + 260 * 0.5 / 0.75 = 173.3: F is past m and turns at once,
     * S keeps heading for the path end */
    assert_true(f.me.b == s.me.a);
    assert_near(f.me.b, 260.0f * 0.5f / 0.75f, 1e-3f);
    assert_int_equal(vigil_patrol_advance(&f, 249.0f), -1);
    assert_int_equal(vigil_patrol_advance(&s, 250.0f), 1);
    /* a contact before m: F goes on to m and turns there; S continues */
    mk(&f, 1, 300.0f, 0.5f, 99.0f, 1, 0.0f, 150.0f, VIGIL_DIV_PAPER);
    mk(&s, 2, 300.0f, 0.25f, 100.0f, 1, 100.0f, 300.0f, VIGIL_DIV_PAPER);
    vigil_patrol_view(&f, &vf);
    vigil_patrol_view(&s, &vs);
    assert_int_equal(vigil_patrol_contact(&f, &vs), 1);
    assert_int_equal(vigil_patrol_contact(&s, &vf), 1);
    assert_near(f.me.b, 200.0f, 1e-3f);
    assert_int_equal(vigil_patrol_advance(&f, 150.0f), 1);
    assert_int_equal(vigil_patrol_advance(&f, 200.0f), -1);
    assert_int_equal(vigil_patrol_advance(&s, 150.0f), 1);
}

static void slow_end_robot_reaches_the_end_despite_a_fast_follower(void **state)
{
    (void)state;
    /* Livelock trap: F (0.5 m/s) repeatedly catches S (0.25 m/s), the end
     * robot, from behind. S must still reach L and keep visiting the end. */
    struct s1 w;
    s1_init(&w, 300.0f, 2.0f, VIGIL_DIV_PAPER);
    s1_add(&w, 1, 0.5f, 10.0f, 1);
    s1_add(&w, 2, 0.25f, 20.0f, 1);
    int reached = 0;
    while (w.t < 3000.0f) {
        s1_step(&w);
        if (w.p[1].me.s >= 300.0f) {
            reached++;
        }
    }
    assert_true(reached > 0);
    s1_reset_gaps(&w);
    while (w.t < 6000.0f) {
        s1_step(&w);
    }
    /* steady state: nothing on the path waits more than ~2 L / sum v */
    assert_true(s1_max_idleness(&w) < 1.1f * 2.0f * 300.0f / 0.75f);
}

static void folded_lane_contact_only_shares_information(void **state)
{
    (void)state;
    struct vigil_patrol p;
    mk(&p, 1, 300.0f, 0.4f, 10.0f, 1, 0.0f, 60.0f, VIGIL_DIV_PAPER);
    struct vigil_patrol before = p;
    /* physically close on the next lane, 100 m away along the path */
    struct vigil_patrol_view j = view(2, 110.0f, 60.0f, 300.0f, 0.4f, -1);
    assert_int_equal(vigil_patrol_contact(&p, &j), 0);
    assert_memory_equal(&p, &before, sizeof p);
}

static void invalid_views_are_rejected_without_state_change(void **state)
{
    (void)state;
    struct vigil_patrol p;
    mk(&p, 1, 300.0f, 0.4f, 10.0f, 1, 0.0f, 60.0f, VIGIL_DIV_PAPER);
    struct vigil_patrol before = p;
    struct vigil_patrol_view ok = view(2, 11.0f, 60.0f, 300.0f, 0.4f, -1), v;
    v = ok; v.a = NAN;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_NONFINITE);
    v = ok; v.vmax = INFINITY;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_NONFINITE);
    v = ok; v.a = 70.0f; v.b = 65.0f;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_RANGE);
    v = ok; v.b = 301.0f;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_RANGE);
    v = ok; v.vmax = 0.0f;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_RANGE);
    v = ok; v.dir = 0;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_RANGE);
    v = ok; v.vr = 3e38f; v.nr = 1; /* finite, but no single robot is that fast */
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_RANGE);
    v = ok; v.flags = 0x80u;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_RANGE);
    v = ok; v.id = 0u;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_ID);
    v = ok; v.id = 1u;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_ID);
    assert_memory_equal(&p, &before, sizeof p);
    /* and a bad config leaves the state alone too */
    struct vigil_patrol_cfg bad = p.cfg;
    bad.length = -1.0f;
    assert_int_equal(vigil_patrol_init(&p, &bad, 0.0f, 1), VIGIL_ERR_RANGE);
    bad = p.cfg; bad.id = 0u;
    assert_int_equal(vigil_patrol_init(&p, &bad, 0.0f, 1), VIGIL_ERR_ID);
    bad = p.cfg; bad.vmax = NAN;
    assert_int_equal(vigil_patrol_init(&p, &bad, 0.0f, 1), VIGIL_ERR_NONFINITE);
    assert_int_equal(vigil_patrol_init(&p, &p.cfg, 0.0f, 0), VIGIL_ERR_RANGE);
    assert_memory_equal(&p, &before, sizeof p);
}

static void forged_sums_cannot_silence_the_receiver(void **state)
{
    (void)state;
    /* the largest sums a valid beacon may carry, from a neighbour that
     * claims to know both sides: our own beacon must stay encodable */
    struct vigil_patrol p;
    mk(&p, 1, 300.0f, 0.4f, 100.0f, 1, 50.0f, 100.0f, VIGIL_DIV_FAST);
    p.me.flags = VIGIL_PATROL_KNOWN_LEFT | VIGIL_PATROL_KNOWN_RIGHT;
    struct vigil_patrol_view v = view(2, 101.0f, 100.0f, 200.0f, 100.0f, -1);
    v.nl = 0;
    v.nr = (uint16_t)(VIGIL_TEAM_MAX - 2u);
    v.vr = (float)v.nr * VIGIL_SPEED_MAX;
    v.flags = VIGIL_PATROL_KNOWN_LEFT | VIGIL_PATROL_KNOWN_RIGHT;
    assert_int_equal(vigil_patrol_contact(&p, &v), 1);
    assert_true((unsigned)p.me.nl + p.me.nr < VIGIL_TEAM_MAX);
    assert_true(p.me.vr <= (float)p.me.nr * VIGIL_SPEED_MAX);
    struct vigil_beacon b = {.z = 5.0f, .s = p.me.s, .a = p.me.a, .b = p.me.b,
                             .path_len = 300.0f, .vmax = p.me.vmax, .vl = p.me.vl,
                             .vr = p.me.vr, .nl = p.me.nl, .nr = p.me.nr, .dir = p.me.dir,
                             .flags = p.me.flags};
    uint8_t buf[VIGIL_BEACON_LEN];
    assert_int_equal(vigil_beacon_encode(&b, buf, sizeof buf), VIGIL_BEACON_LEN);
    /* and a view claiming a team larger than VIGIL_TEAM_MAX is refused */
    v.nl = 2;
    assert_int_equal(vigil_patrol_contact(&p, &v), VIGIL_ERR_RANGE);
}

/* Counts are bounded over both sides, not per side: a receiver whose other
 * side already holds 2 or more UAVs, given one in-bounds forged beacon
 * (KNOWN_LEFT, nl = VIGIL_TEAM_MAX - 1) or a LEAVING beacon carrying a
 * large count, must keep nl + nr < VIGIL_TEAM_MAX so that its own beacon
 * still encodes. */
static void forged_counts_cannot_silence_a_receiver_with_neighbours(void **state)
{
    (void)state;
    for (int leaving = 0; leaving < 2; leaving++) {
        for (unsigned mode = VIGIL_DIV_PAPER; mode <= VIGIL_DIV_FAST; mode++) {
            for (uint16_t right = 2; right < 6; right++) {
                struct vigil_patrol p;
                mk(&p, 1, 300.0f, 0.4f, 100.0f, -1, 50.0f, 150.0f, (uint8_t)mode);
                p.me.flags = VIGIL_PATROL_KNOWN_RIGHT;
                p.me.nr = right; /* the other side holds `right` UAVs */
                p.me.vr = (float)right * 0.5f;
                /* a left neighbour claiming the largest valid left count */
                struct vigil_patrol_view v = view(2, 99.0f, 40.0f, 60.0f, 0.5f, 1);
                v.nl = (uint16_t)(VIGIL_TEAM_MAX - 1u);
                v.nr = 0;
                v.vl = (float)v.nl * VIGIL_SPEED_MAX;
                v.flags = VIGIL_PATROL_KNOWN_LEFT |
                          (leaving ? VIGIL_PATROL_LEAVING : 0u);
                assert_int_equal(vigil_patrol_contact(&p, &v), 1);
                assert_true((unsigned)p.me.nl + p.me.nr < VIGIL_TEAM_MAX);
                assert_true(p.me.vl <= (float)p.me.nl * VIGIL_SPEED_MAX);
                struct vigil_beacon b = {.z = 5.0f, .s = p.me.s, .a = p.me.a,
                                         .b = p.me.b, .path_len = 300.0f,
                                         .vmax = p.me.vmax, .vl = p.me.vl, .vr = p.me.vr,
                                         .nl = p.me.nl, .nr = p.me.nr, .dir = p.me.dir,
                                         .flags = p.me.flags};
                uint8_t buf[VIGIL_BEACON_LEN];
                assert_int_equal(vigil_beacon_encode(&b, buf, sizeof buf), VIGIL_BEACON_LEN);
            }
        }
    }
}

static void path_ends_claim_and_reverse(void **state)
{
    (void)state;
    struct vigil_patrol p;
    mk(&p, 1, 100.0f, 0.5f, 50.0f, 1, 50.0f, 50.0f, VIGIL_DIV_PAPER);
    assert_int_equal(vigil_patrol_advance(&p, 80.0f), 1); /* past b: keeps going */
    assert_int_equal(vigil_patrol_advance(&p, 100.0f), -1);
    assert_near(p.me.b, 100.0f, 0.0f);
    assert_int_equal(vigil_patrol_advance(&p, 0.0f), 1);
    assert_near(p.me.a, 0.0f, 0.0f);
    /* a lone robot ends up owning the whole path */
    assert_near(p.me.b - p.me.a, 100.0f, 0.0f);
}

static void initial_segment_is_the_start_point(void **state)
{
    (void)state;
    struct vigil_patrol p;
    struct vigil_patrol_cfg cfg = { .length = 300.0f, .vmax = 0.3f,
        .contact_span = 4.0f, .end_tol = 0.0f, .id = 4, .mode = VIGIL_DIV_PAPER };
    assert_int_equal(vigil_patrol_init(&p, &cfg, 120.0f, -1), 0);
    assert_true(p.me.a == 120.0f && p.me.b == 120.0f);
}

/* ---- whole team, 1-D model ----------------------------------------------- */

static void random_team(struct s1 *w, struct vigil_rng *r, int n, uint8_t mode)
{
    s1_init(w, 300.0f, 2.0f, mode);
    for (int i = 0; i < n; i++) {
        float v = 0.25f + 0.25f * vigil_rng_unit(r);
        int8_t d = vigil_rng_below(r, 2u) ? 1 : -1;
        assert_int_equal(s1_add(w, (uint16_t)(i + 1), v, 300.0f * vigil_rng_unit(r), d), 0);
    }
}

static void bunched_start_spreads_out_and_visits_everything(void **state)
{
    (void)state;
    /* Convoy trap: robots that start together (or, in another reading of
     * the paper, all with the whole path [0, L]) can keep moving as a pack
     * and leave stretches unvisited. Start five robots within 2 m of each
     * other, all heading the same way: every metre of the path must be
     * revisited within a bounded time once the team has spread. */
    for (uint64_t seed = 1; seed <= 10; seed++) {
        struct vigil_rng r;
        vigil_rng_seed(&r, seed, 5u);
        struct s1 w;
        s1_init(&w, 300.0f, 2.0f, VIGIL_DIV_PAPER);
        float s0 = 298.0f * vigil_rng_unit(&r);
        for (int i = 0; i < 5; i++) {
            float v = 0.25f + 0.25f * vigil_rng_unit(&r);
            float s = s0 + 2.0f * vigil_rng_unit(&r);
            assert_int_equal(s1_add(&w, (uint16_t)(i + 1), v, s, 1), 0);
        }
        float t = s1_converge(&w, 0.01f, 200.0f, 20000.0f);
        if (t < 0.0f) {
            fail_msg("seed %u: bunched start never spread (error %.3f)", (unsigned)seed,
                     (double)s1_seg_error(&w));
        }
        s1_reset_gaps(&w);
        float bound = 2.0f * w.L / s1_speed_sum(&w);
        while (w.t < t + 5.0f * bound) {
            s1_step(&w);
        }
        assert_true(s1_max_idleness(&w) < 1.2f * bound);
    }
}

static void paper_mode_converges_and_meets_eq15(void **state)
{
    (void)state;
    float worst_t = 0.0f, worst_ratio = 0.0f;
    for (uint64_t seed = 1; seed <= 20; seed++) {
        struct vigil_rng r;
        vigil_rng_seed(&r, seed, 3u);
        struct s1 w;
        random_team(&w, &r, 5, VIGIL_DIV_PAPER);
        float t = s1_converge(&w, 0.01f, 200.0f, 20000.0f);
        if (t < 0.0f) {
            fail_msg("seed %u: segment error %.4f after 20000 s", (unsigned)seed,
                     (double)s1_seg_error(&w));
        }
        worst_t = fmaxf(worst_t, t);
        /* steady state: let the geometric convergence of the one-to-one
         * division settle further before measuring idleness */
        if (s1_converge(&w, 0.002f, 100.0f, 40000.0f) < 0.0f) {
            fail_msg("seed %u: segment error never settled below 0.2 %% of L", (unsigned)seed);
        }
        /* steady state: max idleness along the path vs eq. (15) */
        float bound = 2.0f * w.L / s1_speed_sum(&w);
        float t_end = w.t + 6.0f * bound;
        s1_reset_gaps(&w);
        while (w.t < t_end) {
            s1_step(&w);
        }
        float ratio = s1_max_idleness(&w) / bound;
        worst_ratio = fmaxf(worst_ratio, ratio);
        if (fabsf(ratio - 1.0f) > 0.04f) {
            fail_msg("seed %u: max idleness %.1f s vs 2L/sum v = %.1f s",
                     (unsigned)seed, (double)s1_max_idleness(&w), (double)bound);
        }
    }
    print_message("paper mode: worst convergence %.0f s, worst idleness ratio %.3f\n",
                  (double)worst_t, (double)worst_ratio);
}

/* Run a disturbance and return the convergence time after it, in units of
 * N L / sum v (eq. 18 with T = L / sum v). */
static float after(struct s1 *w, float t_max)
{
    float t0 = w->t;
    float t = s1_converge(w, 0.01f, 100.0f, t0 + t_max);
    if (t < 0.0f) {
        return -1.0f;
    }
    int n = 0;
    for (int i = 0; i < w->n; i++) {
        n += w->alive[i];
    }
    return (t - t0) / ((float)n * w->L / s1_speed_sum(w));
}

static void team_recovers_from_join_and_silent_failure(void **state)
{
    (void)state;
    for (uint8_t mode = 0; mode <= 1; mode++) {
        float worst_join = 0.0f, worst_fail = 0.0f, worst_start = 0.0f;
        for (uint64_t seed = 1; seed <= 20; seed++) {
            struct vigil_rng r;
            vigil_rng_seed(&r, seed, 11u);
            struct s1 w;
            random_team(&w, &r, 5, mode);
            float t_max = mode == VIGIL_DIV_FAST ? 6000.0f : 20000.0f;
            float q = after(&w, t_max);
            assert_true(q >= 0.0f);
            worst_start = fmaxf(worst_start, q);
            /* a sixth robot joins */
            float v6 = 0.25f + 0.25f * vigil_rng_unit(&r);
            float s6 = 300.0f * vigil_rng_unit(&r);
            assert_int_equal(s1_add(&w, 6, v6, s6, 1), 0);
            q = after(&w, t_max);
            if (q < 0.0f) {
                fail_msg("mode %u seed %u: no convergence after join", mode, (unsigned)seed);
            }
            worst_join = fmaxf(worst_join, q);
            /* one fails silently */
            w.alive[vigil_rng_below(&r, 6u)] = 0;
            q = after(&w, t_max);
            if (q < 0.0f) {
                fail_msg("mode %u seed %u: no convergence after failure", mode, (unsigned)seed);
            }
            worst_fail = fmaxf(worst_fail, q);
            if (mode == VIGIL_DIV_FAST && (worst_join > 2.0f || worst_fail > 2.0f)) {
                /* finite time: within 2 N L / sum v after each disturbance */
                fail_msg("fast mode seed %u: join %.2f, failure %.2f (N L / sum v)",
                         (unsigned)seed, (double)worst_join, (double)worst_fail);
            }
        }
        print_message("%s mode: worst convergence / (N L / sum v): start %.2f, join %.2f, failure %.2f\n",
                      mode ? "fast" : "paper", (double)worst_start, (double)worst_join,
                      (double)worst_fail);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(division_fixed_point_is_proportional),
        cmocka_unit_test(both_sides_agree_on_random_pairs),
        cmocka_unit_test(gap_of_a_failed_robot_is_absorbed),
        cmocka_unit_test(same_direction_contact_never_turns_the_robot_ahead),
        cmocka_unit_test(slow_end_robot_reaches_the_end_despite_a_fast_follower),
        cmocka_unit_test(folded_lane_contact_only_shares_information),
        cmocka_unit_test(invalid_views_are_rejected_without_state_change),
        cmocka_unit_test(forged_sums_cannot_silence_the_receiver),
        cmocka_unit_test(forged_counts_cannot_silence_a_receiver_with_neighbours),
        cmocka_unit_test(path_ends_claim_and_reverse),
        cmocka_unit_test(initial_segment_is_the_start_point),
        cmocka_unit_test(bunched_start_spreads_out_and_visits_everything),
        cmocka_unit_test(paper_mode_converges_and_meets_eq15),
        cmocka_unit_test(team_recovers_from_join_and_silent_failure),
    };
    return cmocka_run_group_tests_name("patrol", tests, NULL, NULL);
}
