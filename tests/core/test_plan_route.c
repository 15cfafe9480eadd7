/* SPDX-License-Identifier: BSD-3-Clause */
/* Tests for firmware/plan/plan_route.c, the planners' one router, on its
 * own: a hand-derived route around a square, an unreachable end, and 400
 * seeded random graphs against Floyd-Warshall (length, a chain of visible
 * edges that adds up to it, the bound on the asks). */
#include "vt.h"
#include "vigil/plan.h"
#include "plan_int.h"

#define MAXN 24

struct graph {
    struct vigil_pt node[MAXN + 2];
    float dist[MAXN + 2], hq[MAXN + 2];
    uint16_t prv[MAXN + 2];
    uint8_t seen[MAXN + 2];
    uint8_t vis[MAXN][(MAXN + 7) / 8];
    uint8_t open[MAXN + 2][MAXN + 2]; /* the answer for every pair */
    struct vigil_route rt;
    uint16_t n;
};

static struct vigil_pt P(float x, float y)
{
    struct vigil_pt p = {x, y};
    return p;
}

static uint16_t index_of(const struct graph *g, struct vigil_pt a)
{
    for (uint16_t i = 0; i < g->n + 2u; i++) {
        if (g->node[i].x == a.x && g->node[i].y == a.y) {
            return i;
        }
    }
    fail_msg("asked about a point that is no node");
    return 0;
}

/* Run one search, answering from g->open; the number of asks into *asks. */
static int run(struct graph *g, struct vigil_pt p, struct vigil_pt q, uint32_t *asks)
{
    for (uint16_t i = 0; i < g->n; i++) {
        memset(g->vis[i], 0, sizeof g->vis[i]);
        for (uint16_t j = 0; j < g->n; j++) {
            if (g->open[i][j]) {
                g->vis[i][j >> 3] |= (uint8_t)(1u << (j & 7u));
            }
        }
    }
    VIGIL_PL_ROUTE_INIT(&g->rt, g, g->n);
    struct vigil_route *r = &g->rt;
    vigil_pl_route_begin(r, p, q);
    *asks = 0;
    while (vigil_pl_route_step(r)) {
        uint16_t a = index_of(g, r->a), b = index_of(g, r->b);
        assert_true(a >= g->n || b >= g->n); /* only edges to the ends are asked */
        r->ok = g->open[a][b];
        (*asks)++;
        assert_true(*asks <= VIGIL_PL_ROUTE_ASKS(g->n));
    }
    return vigil_pl_route_inner(r);
}

/* Walk the chain from q back to p: every edge open, lengths adding up to
 * dist[q]; returns the number of inner nodes. */
static int check_chain(const struct graph *g)
{
    uint16_t n = g->n, at = (uint16_t)(n + 1u);
    float len = 0.0f;
    int k = 0;
    while (at != n) {
        uint16_t b = g->prv[at];
        assert_true(b != NONE && k <= n);
        assert_true(g->open[b][at]);
        len += vigil_geom_dist(g->node[b], g->node[at]);
        k += b != n;
        at = b;
    }
    assert_near(len, g->dist[n + 1u], 1e-4f * (1.0f + len));
    return k;
}

/* Square [-1, 1]^2, corner nodes 0.5 out; open: the segment misses the
 * square's interior (sampled finely enough for these points). */
static bool misses_square(struct vigil_pt a, struct vigil_pt b)
{
    for (int s = 0; s <= 1000; s++) {
        float t = (float)s / 1000.0f;
        float x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y);
        if (fabsf(x) < 0.999f && fabsf(y) < 0.999f) {
            return false;
        }
    }
    return true;
}

static void around_a_square(void **state)
{
    (void)state;
    static struct graph g;
    memset(&g, 0, sizeof g);
    g.n = 4;
    g.node[0] = P(-1.5f, -1.5f);
    g.node[1] = P(1.5f, -1.5f);
    g.node[2] = P(1.5f, 1.5f);
    g.node[3] = P(-1.5f, 1.5f);
    g.node[4] = P(-5.0f, 0.0f);
    g.node[5] = P(5.0f, 0.0f);
    for (int i = 0; i < 6; i++) {
        for (int j = 0; j < 6; j++) {
            g.open[i][j] = i != j && misses_square(g.node[i], g.node[j]);
        }
    }
    assert_false(g.open[4][5]);
    uint32_t asks;
    int k = run(&g, g.node[4], g.node[5], &asks);
    /* over the top or the bottom: two corners, 2 |(-5,0)-(-1.5,1.5)| + 3 */
    assert_int_equal(k, 2);
    assert_int_equal(check_chain(&g), 2);
    float want = 2.0f * sqrtf(3.5f * 3.5f + 1.5f * 1.5f) + 3.0f;
    assert_near(g.dist[5], want, 1e-5f);
    /* straight when open: no inner node */
    k = run(&g, g.node[4], g.node[3], &asks);
    assert_int_equal(k, 0);
    assert_near(g.dist[5], vigil_geom_dist(g.node[4], g.node[3]), 1e-6f);
    /* q walled off: no route (the search wrote the last query's q there) */
    g.node[5] = P(5.0f, 0.0f);
    for (int i = 0; i < 6; i++) {
        g.open[i][5] = g.open[5][i] = 0;
    }
    assert_int_equal(run(&g, g.node[4], P(5.0f, 0.0f), &asks), -1);
}

static float urand(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return (float)(*s >> 8) / 16777216.0f;
}

static void random_graphs(void **state)
{
    (void)state;
    static struct graph g;
    static double fw[MAXN + 2][MAXN + 2];
    uint32_t s = 2024u;
    int reached = 0, unreached = 0;
    for (int trial = 0; trial < 400; trial++) {
        memset(&g, 0, sizeof g);
        g.n = (uint16_t)(1u + (uint32_t)(urand(&s) * (float)MAXN) % MAXN);
        float dens = 0.1f + 0.5f * urand(&s);
        for (uint16_t i = 0; i < g.n + 2u; i++) {
            g.node[i] = P(100.0f * urand(&s), 100.0f * urand(&s));
        }
        for (uint16_t i = 0; i < g.n + 2u; i++) {
            for (uint16_t j = 0; j < i; j++) {
                uint8_t o = urand(&s) < dens ? 1u : 0u;
                g.open[i][j] = g.open[j][i] = o;
            }
        }
        uint16_t m = (uint16_t)(g.n + 2u);
        for (uint16_t i = 0; i < m; i++) {
            for (uint16_t j = 0; j < m; j++) {
                fw[i][j] = i == j ? 0.0 : g.open[i][j] ? (double)vigil_geom_dist(g.node[i], g.node[j])
                                                      : INFINITY;
            }
        }
        for (uint16_t k = 0; k < m; k++) {
            for (uint16_t i = 0; i < m; i++) {
                for (uint16_t j = 0; j < m; j++) {
                    if (fw[i][k] + fw[k][j] < fw[i][j]) {
                        fw[i][j] = fw[i][k] + fw[k][j];
                    }
                }
            }
        }
        uint32_t asks;
        int k = run(&g, g.node[g.n], g.node[g.n + 1u], &asks);
        double want = fw[g.n][g.n + 1u];
        if (want < INFINITY) {
            reached++;
            assert_true(k >= 0);
            assert_int_equal(check_chain(&g), k);
            assert_near(g.dist[g.n + 1u], want, 1e-4 * (1.0 + want));
        } else {
            unreached++;
            assert_int_equal(k, -1);
        }
    }
    /* both outcomes exercised */
    assert_true(reached > 50 && unreached > 50);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(around_a_square),
        cmocka_unit_test(random_graphs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
