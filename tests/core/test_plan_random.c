/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/plan/ on seeded random layouts: both methods plan
 * exactly the layouts whose free space is connected, checked against an
 * independent flood fill, and the merged plan is the better one. */
#include "plan_check.h"
#include "vigil/rng.h"

#define N_RANDOM 200u

#define FLOOD_MAX ((2 * VIGIL_PLAN_MAX_OBST + 1) * (2 * VIGIL_PLAN_MAX_OBST + 1))
static uint8_t flood_grid[FLOOD_MAX];
static uint32_t flood_stack[FLOOD_MAX];

/* Sorted copy of the n values v[] into out[]. */
static void sort_into(float *out, const float *v, unsigned n)
{
    for (unsigned i = 0; i < n; i++) {
        unsigned j = i;
        while (j > 0 && out[j - 1] > v[i]) {
            out[j] = out[j - 1];
            j--;
        }
        out[j] = v[i];
    }
}

/* The documented snapping along one axis: low edge i moves down to the
 * lowest facing edge (another's high edge, the area's low edge) within gap
 * below where it started, its high edge up to the highest facing edge
 * within gap above, all edges at once, until nothing moves. */
static void snap_edges(float *lo, float *hi, unsigned n, float alo, float ahi, float gap)
{
    float nlo[VIGIL_PLAN_MAX_OBST], nhi[VIGIL_PLAN_MAX_OBST];
    float lo0[VIGIL_PLAN_MAX_OBST], hi0[VIGIL_PLAN_MAX_OBST];
    memcpy(lo0, lo, n * sizeof lo[0]);
    memcpy(hi0, hi, n * sizeof hi[0]);
    for (unsigned pass = 0; pass < 2 * n + 2; pass++) {
        bool moved = false;
        for (unsigned i = 0; i < n; i++) {
            nlo[i] = (lo[i] > alo && lo0[i] - alo <= gap) ? alo : lo[i];
            nhi[i] = (hi[i] < ahi && ahi - hi0[i] <= gap) ? ahi : hi[i];
            for (unsigned j = 0; j < n; j++) {
                if (j != i && hi[j] < nlo[i] && lo0[i] - hi[j] <= gap) {
                    nlo[i] = hi[j];
                }
                if (j != i && lo[j] > nhi[i] && lo[j] - hi0[i] <= gap) {
                    nhi[i] = lo[j];
                }
            }
            moved = moved || nlo[i] != lo[i] || nhi[i] != hi[i];
        }
        memcpy(lo, nlo, n * sizeof lo[0]);
        memcpy(hi, nhi, n * sizeof hi[0]);
        if (!moved) {
            break;
        }
    }
}

/* A side of an obstacle no thicker than 2 tol becomes 4 tol thick,
 * centred (vigil/plan.h). */
static void thicken_side(float *lo, float *hi, float tol)
{
    if (*hi - *lo <= 2.0f * tol) {
        float m = 0.5f * (*lo + *hi);
        *lo = m - 2.0f * tol;
        *hi = m + 2.0f * tol;
    }
}

/* Exact connectivity of the free space as the header defines it (gaps
 * narrower than gap closed, corner contacts closed): obstacles snapped as
 * documented, then a flood fill over the grid of all their coordinates,
 * whose cells are each wholly free or wholly blocked; connected when every
 * free cell wider and taller than gap is reached. */
static bool free_space_connected(const struct plan_rcfg *cfg)
{
    enum { M = 2 * VIGIL_PLAN_MAX_OBST + 2 };
    float gap = gap_of(cfg), tol = tol_of(cfg);
    unsigned n = 0;
    struct vigil_rect ob[VIGIL_PLAN_MAX_OBST];
    float lo[2][VIGIL_PLAN_MAX_OBST], hi[2][VIGIL_PLAN_MAX_OBST];
    float xs[M], ys[M];
    const struct vigil_rect *a = &cfg->area;
    for (unsigned i = 0; i < cfg->n_obst; i++) { /* thickened, clipped */
        struct vigil_rect o = cfg->obst[i];
        thicken_side(&o.x0, &o.x1, tol);
        thicken_side(&o.y0, &o.y1, tol);
        float x0 = fmaxf(o.x0, a->x0), x1 = fminf(o.x1, a->x1);
        float y0 = fmaxf(o.y0, a->y0), y1 = fminf(o.y1, a->y1);
        if (!(x1 > x0) || !(y1 > y0)) {
            continue;
        }
        lo[0][n] = x0;
        hi[0][n] = x1;
        lo[1][n] = y0;
        hi[1][n] = y1;
        n++;
    }
    snap_edges(lo[0], hi[0], n, a->x0, a->x1, gap);
    snap_edges(lo[1], hi[1], n, a->y0, a->y1, gap);
    unsigned k = 0, nx = 0, ny = 0;
    xs[nx++] = cfg->area.x0;
    xs[nx++] = cfg->area.x1;
    ys[ny++] = cfg->area.y0;
    ys[ny++] = cfg->area.y1;
    for (unsigned i = 0; i < n; i++) {
        struct vigil_rect r = {fmaxf(lo[0][i], cfg->area.x0), fmaxf(lo[1][i], cfg->area.y0),
                               fminf(hi[0][i], cfg->area.x1), fminf(hi[1][i], cfg->area.y1)};
        if (r.x1 - r.x0 > 2.0f * tol && r.y1 - r.y0 > 2.0f * tol) {
            ob[k++] = r;
            xs[nx++] = r.x0;
            xs[nx++] = r.x1;
            ys[ny++] = r.y0;
            ys[ny++] = r.y1;
        }
    }
    float sx[M], sy[M];
    sort_into(sx, xs, nx);
    sort_into(sy, ys, ny);
    unsigned ux = 1, uy = 1;
    for (unsigned i = 1; i < nx; i++) {
        if (sx[i] != sx[ux - 1]) {
            sx[ux++] = sx[i];
        }
    }
    for (unsigned i = 1; i < ny; i++) {
        if (sy[i] != sy[uy - 1]) {
            sy[uy++] = sy[i];
        }
    }
    const unsigned W = ux - 1, H = uy - 1;
    uint32_t nfree = 0, start = W * H;
    for (unsigned j = 0; j < H; j++) {
        for (unsigned i = 0; i < W; i++) {
            /* in double: neighbouring coordinates may be adjacent floats */
            double cx = 0.5 * ((double)sx[i] + sx[i + 1]), cy = 0.5 * ((double)sy[j] + sy[j + 1]);
            bool f = true;
            for (unsigned o = 0; o < k && f; o++) {
                f = !(cx > ob[o].x0 && cx < ob[o].x1 && cy > ob[o].y0 && cy < ob[o].y1);
            }
            flood_grid[j * W + i] = f ? 1u : 0u;
            /* a free strip thinner than gap is a gap, not a place to reach */
            bool big = sx[i + 1] - sx[i] > gap && sy[j + 1] - sy[j] > gap;
            if (f && big) {
                nfree++;
                start = start == W * H ? j * W + i : start;
            }
        }
    }
    if (nfree == 0u) {
        return false;
    }
    uint32_t top = 0, seen = 0;
    flood_stack[top++] = start;
    flood_grid[start] = 2u;
    while (top > 0u) {
        uint32_t v = flood_stack[--top];
        unsigned i = v % W, j = v / W;
        seen += sx[i + 1] - sx[i] > gap && sy[j + 1] - sy[j] > gap;
        uint32_t nb[4] = {i > 0 ? v - 1 : v, i + 1 < W ? v + 1 : v,
                          j > 0 ? v - W : v, j + 1 < H ? v + W : v};
        for (unsigned q = 0; q < 4; q++) {
            if (flood_grid[nb[q]] == 1u) {
                flood_grid[nb[q]] = 2u;
                flood_stack[top++] = nb[q];
            }
        }
    }
    return seen == nfree;
}

static void random_layouts(void **state)
{
    (void)state;
    static struct vigil_rect obst[VIGIL_PLAN_MAX_OBST];
    unsigned ok = 0, infeasible = 0, better = 0;
    for (uint32_t k = 0; k < N_RANDOM; k++) {
        struct plan_rcfg cfg;
        plan_random_layout(k, &cfg, obst);
        float q[2];
        int rc[2];
        for (uint8_t m = 0; m < 2u; m++) {
            cfg.method = m;
            struct vigil_plan_stats st;
            rc[m] = plan(&cfg, &st);
            if (rc[m] == VIGIL_OK) {
                check_plan(&cfg, &path, &st, 24u);
                q[m] = st.q;
            } else if (rc[m] != VIGIL_ERR_INFEASIBLE) {
                fail_msg("layout %u method %u: %s (%s)", (unsigned)k, (unsigned)m,
                         vigil_strerror(rc[m]), vigil_plan_why(&ws));
            }
        }
        assert_int_equal(rc[0], rc[1]);
        if (rc[0] == VIGIL_OK) {
            assert_true(free_space_connected(&cfg));
            ok++;
            if (!(q[1] >= q[0])) {
                fail_msg("layout %u: Q merged %g < Q paper %g", (unsigned)k,
                         (double)q[1], (double)q[0]);
            }
            better += q[1] > q[0] * 1.001f;
        } else {
            infeasible++;
            assert_false(free_space_connected(&cfg));
        }
    }
    print_message("random layouts: %u planned, %u infeasible, merged better on %u\n", ok,
                  infeasible, better);
    /* As docs/measurements.md says: 177 of the 200 layouts have a connected
     * free space (a property of the generator, checked against the flood fill
     * above), and the merged plan is strictly better on every one of them. */
    assert_int_equal(ok, 177u);
    assert_int_equal(better, ok);
}


int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(random_layouts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
