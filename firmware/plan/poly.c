/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/poly.c - coverage planning over polygons: the API, the loop
 * over candidate plans, the free area and coverage repair
 * (docs/design/plan.md holds the method, the formulas and the guarantees;
 * plan_int.h lists the other parts).
 */
#include <math.h>
#include <stddef.h>
#include "vigil/err.h"
#include "plan_int.h"

VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_PTS <= VIGIL_PATH_MAX_PTS, "poly path fits a vigil_path");
VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_LANES < ACROSS, "lane indices fit u16 below ACROSS");
VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_TOTAL >= 3, "room for the area");
VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_CELLS_ <= 255, "cell count fits");

/* ---- coverage repair ------------------------------------------------------- */

/* Insert a coverage spur to g after vertex k of the tour, from q on edge
 * k: q (-> route) -> g1 -> g2 (-> route back) -> q. The tip g1 g2 crosses
 * the spur's last leg f -> g at g, |g1 g2| = 2 w, so that the spur never
 * doubles back on itself: a path whose segment retraces the one before it
 * (a 180-degree fold) stalls a vehicle that tracks its progress by
 * projection onto the path (vigil_path_track) and aims past each vertex
 * it reaches (agent.c). When ge (the end of the uncovered run along g's
 * row) differs from g, the tip is g -> ge first (halved twice while it
 * does not fit or folds); else g1, g2 = g -+ w n (n the leg's normal), or
 * one of them g itself; w = c / 4, else c / 8: the first tip in F.
 * Returns 1 when no such spur fits in F, VIGIL_ERR_INFEASIBLE when no
 * route reaches g (g lies in a part of F cut off from the rest). */
/* Heading change at v on a -> v -> b within 3 degrees of 180 (a fold). */
static bool folds(struct vigil_pt a, struct vigil_pt v, struct vigil_pt b)
{
    float ux = v.x - a.x, uy = v.y - a.y, wx = b.x - v.x, wy = b.y - v.y;
    float cr = ux * wy - uy * wx, dt = ux * wx + uy * wy;
    return dt < 0.0f && fabsf(cr) <= -0.05f * dt;
}

/* Does the closed tour fold anywhere (the closing vertex included)? */
static bool has_fold(const struct vigil_poly_ws *ws)
{
    for (uint16_t i = 0; i + 1u < ws->n_t; i++) {
        if (folds(ws->t[i == 0 ? ws->n_t - 2u : i - 1u], ws->t[i], ws->t[i + 1u])) {
            return true;
        }
    }
    return false;
}

static int spur(struct vigil_poly_ws *ws, uint16_t k, struct vigil_pt q, struct vigil_pt g,
                struct vigil_pt ge)
{
    int nr = 0;
    if (!vigil_pl_open(ws, q, g)) {
        nr = vigil_pl_poly_route(ws, q, g);
        if (nr < 0) {
            /* F is split: g lies in a part the path cannot reach */
            ws->why = "open space split by a passage narrower than 2 clearance";
            return VIGIL_ERR_INFEASIBLE;
        }
    }
    struct vigil_pt f = nr > 0 ? ws->node[ws->prv[ws->n_node + 1u]] : q;
    float ux = g.x - f.x, uy = g.y - f.y, ul = sqrtf(ux * ux + uy * uy);
    if (!(ul > 0.0f)) {
        return 1;
    }
    struct vigil_pt g1 = g, g2 = g;
    bool ok = false;
    /* a long tip along the row: g -> ge (halved while it does not fit) */
    for (uint16_t m = 0; m < 3u && !ok && (ge.x != g.x || ge.y != g.y); m++) {
        g2 = ge;
        ok = vigil_pl_open(ws, f, g) && vigil_pl_open(ws, g, g2) && vigil_pl_open(ws, g2, f) &&
             !folds(f, g, g2) && !folds(g, g2, f);
        ge.x = 0.5f * (g.x + ge.x);
        ge.y = 0.5f * (g.y + ge.y);
    }
    for (uint16_t m = 0; m < 6u && !ok; m++) {
        /* w = c/4 then c/8; tip across g, from g, to g */
        float w = ws->c * (m < 3u ? 0.25f : 0.125f) / ul;
        float s1 = (m % 3u) == 2u ? 0.0f : 1.0f, s2 = (m % 3u) == 1u ? 0.0f : 1.0f;
        g1.x = g.x - s1 * w * uy;
        g1.y = g.y + s1 * w * ux;
        g2.x = g.x + s2 * w * uy;
        g2.y = g.y - s2 * w * ux;
        ok = vigil_pl_open(ws, f, g1) && vigil_pl_open(ws, g1, g2) && vigil_pl_open(ws, g2, f);
    }
    if (!ok) {
        return 1;
    }
    uint32_t add = 4u + 2u * (uint32_t)nr;
    uint16_t at = (uint16_t)(k + 1u);
    if (vigil_pl_make_room(ws, at, add) != 0) {
        return VIGIL_ERR_LIMIT;
    }
    ws->t[at] = q;
    ws->t[at + 1u + (uint16_t)nr] = g1;
    ws->t[at + 2u + (uint16_t)nr] = g2;
    ws->t[at + 3u + 2u * (uint16_t)nr] = q;
    uint16_t j = 0;
    for (uint16_t i = ws->prv[ws->n_node + 1u]; nr > 0 && i != ws->n_node && j < (uint16_t)nr;
         i = ws->prv[i], j++) {
        ws->t[at + (uint16_t)nr - j] = ws->node[i];
        ws->t[at + 3u + (uint16_t)nr + j] = ws->node[i];
    }
    return 0;
}

/* The least squared distance from g to tour edges idx[0 .. n) (idx NULL:
 * every edge), from best on, stopping once it is <= stop; *hit gets the
 * edge that gave it (vigil_geom_nearest on the tour). */
static float near_tour(const struct vigil_poly_ws *ws, struct vigil_pt g, const uint16_t *idx,
                       uint16_t n, float stop, float best, uint16_t *hit)
{
    n = idx != NULL ? n : (ws->n_t > 0u ? (uint16_t)(ws->n_t - 1u) : 0u);
    return vigil_geom_nearest(ws->t, idx, n, g, stop, best, hit);
}

/* Is x within c of the tour? */
static bool covered(const struct vigil_poly_ws *ws, struct vigil_pt x)
{
    uint16_t k;
    float c2 = ws->c * ws->c;
    return near_tour(ws, x, NULL, 0, c2, INFINITY, &k) <= c2;
}

static float y_of(const struct vigil_poly_ws *ws, struct vigil_pt p)
{
    return -p.x * ws->sa + p.y * ws->ca; /* sweep frame */
}

/* A lane-end bend (step 4 in docs/design/plan.md) for the uncovered sample g, at an end
 * v = t[i] of tour edge hit or at the tour vertex nearest to g: with a -> v -> b around it, one of v's edges
 * (from -> v, from = a, or mirrored from = b) is extended past v to
 * p = v + lambda u (u = (v - from) / |v - from|), and the path rejoins the
 * other edge (v -> to) at w = v + e o (o = (to - v) / |to - v|):
 *   a -> p -> w -> b   (from = a)    or    a -> w -> p -> b   (from = b).
 * lambda = (g - v) . u + j h, j the last of 0 .. VIGIL_POLY_BEND_STEPS with
 * g + j h u in F and farther than c from the tour (the sliver's run along
 * u); |g - (v + ((g - v) . u) u)| <= c, so g is covered; e = c, 2 c, c / 2
 * (the first with p -> w in F, no fold, e < |to - v|). Added time
 *   dT = (lambda + |p w| - e) / v + k (turn(from, p, w) + turn(p, w, to)
 *        - turn(from, v, to)),
 * where the connector arriving at a lane end runs along the boundary, so
 * from -> p stays straight: usually one turn more, against four for a spur.
 * A corner bend keeps v and aims u at g (u = (g - v) / |g - v|):
 *   a -> v -> p -> w -> b    or    a -> w -> p -> v -> b,
 * usually two turns more. The cheapest option below *cost is applied
 * (bend()); v -> w (length e) leaves the path, so the caller rescans the
 * rows within c of it (*y_lo: the lowest sweep-frame y of v and w, at
 * least y_min). bend() returns 1 when applied, 0 when none fits.
 *
 * One bend option at v = t[i] (mode bit 0: from = t[i + 1], else t[i - 1];
 * bit 1: a corner, v kept); its added time, or INFINITY when none fits
 * (*p, *w: the new vertices). */
static float bend_at(const struct vigil_poly_ws *ws, uint16_t i, unsigned mode, struct vigil_pt g,
                     float h, float y_min, struct vigil_pt *p, struct vigil_pt *w)
{
    unsigned side = mode & 1u, keep = mode >> 1;
    struct vigil_pt v = ws->t[i], from = ws->t[side ? i + 1u : i - 1u];
    struct vigil_pt to = ws->t[side ? i - 1u : i + 1u];
    struct vigil_pt o0 = keep ? v : from; /* the start of the leg to p */
    float ux = keep ? g.x - v.x : v.x - from.x, uy = keep ? g.y - v.y : v.y - from.y;
    float ul = sqrtf(ux * ux + uy * uy);
    float ox = to.x - v.x, oy = to.y - v.y, ol = sqrtf(ox * ox + oy * oy);
    if (!(ul > 0.0f) || !(ol > 0.0f)) {
        return INFINITY;
    }
    ux /= ul;
    uy /= ul;
    ox /= ol;
    oy /= ol;
    float l0 = (g.x - v.x) * ux + (g.y - v.y) * uy;
    float px = g.x - (v.x + l0 * ux), py = g.y - (v.y + l0 * uy);
    if (!(l0 > 0.0f) || px * px + py * py > ws->c * ws->c) {
        return INFINITY; /* g not beside the extension */
    }
    int jn = 0;
    for (int j = 1; j <= VIGIL_POLY_BEND_STEPS; j++) {
        struct vigil_pt gj = {g.x + (float)j * h * ux, g.y + (float)j * h * uy};
        if (!vigil_pl_open_r(ws, gj, gj, ws->d) || covered(ws, gj)) {
            break;
        }
        jn = j;
    }
    bool ok = false;
    for (int j = jn; j >= 0 && !ok; j -= 2) { /* shorter while it does not fit */
        p->x = v.x + (l0 + (float)j * h) * ux;
        p->y = v.y + (l0 + (float)j * h) * uy;
        ok = vigil_pl_open(ws, o0, *p) && !folds(from, v, *p);
    }
    if (!ok) {
        return INFINITY;
    }
    float lam = (p->x - v.x) * ux + (p->y - v.y) * uy;
    uint16_t tv = vigil_pl_turn_at(from, v, to);
    for (uint16_t m = 0; m < 3u; m++) {
        float ew = ws->c * (m == 0u ? 1.0f : (m == 1u ? 2.0f : 0.5f)); /* c, 2c, c/2 */
        if (!(ew < ol)) {
            break;
        }
        w->x = v.x + ew * ox;
        w->y = v.y + ew * oy;
        float yv = y_of(ws, v), yw = y_of(ws, *w);
        if ((yv < yw ? yv : yw) < y_min || folds(o0, *p, *w) || folds(*p, *w, to) ||
            !vigil_pl_open(ws, *p, *w)) {
            continue;
        }
        uint16_t tn = (uint16_t)(vigil_pl_turn_at(from, keep ? v : *p, keep ? *p : *w) +
                                 vigil_pl_turn_at(*p, *w, to) +
                                 (keep ? vigil_pl_turn_at(v, *p, *w) : 0u));
        if (tn < tv) {
            return INFINITY; /* keeps the repair's lower bound (repair()) */
        }
        return (lam + vigil_geom_dist(*w, *p) - ew) / ws->spd +
               ws->tk * (float)(tn - tv);
    }
    return INFINITY;
}

/* Is x within c of a bend's new legs (v -> p lies on the leg to p in every
 * mode, then p -> w)? */
static bool reaches(const struct vigil_poly_ws *ws, struct vigil_pt v, struct vigil_pt p,
                    struct vigil_pt w, struct vigil_pt x)
{
    float c2 = ws->c * ws->c;
    return vigil_geom_pt_seg_d2(x, v, p) <= c2 || vigil_geom_pt_seg_d2(x, p, w) <= c2;
}

static int bend(struct vigil_poly_ws *ws, uint16_t hit, struct vigil_pt g, struct vigil_pt ge,
                float h, float y_min, float *cost, float *y_lo)
{
    /* a run longer than c along the row: the spur's tip covers all of it,
     * so a bend must reach its end ge too */
    bool run = vigil_geom_dist2(ge, g) > ws->c * ws->c;
    float bc = *cost;
    uint16_t bi = NONE;
    struct vigil_pt bp = g, bw = g, p, w;
    unsigned bs = 0;
    uint16_t nv = 0;
    float bd = INFINITY;
    for (uint16_t k = 1; k + 1u < ws->n_t; k++) {
        float d2 = vigil_geom_dist2(ws->t[k], g);
        if (d2 < bd) {
            bd = d2;
            nv = k;
        }
    }
    for (uint16_t e = 0; e < 3u; e++) {
        uint16_t i = (uint16_t)(e < 2u ? hit + e : nv);
        if (i == 0 || i + 1u >= ws->n_t || (e == 2u && (nv == hit || nv == hit + 1u))) {
            continue;
        }
        for (unsigned mode = 0; mode < 4u; mode += 2u) {
            float tc = bend_at(ws, i, mode, g, h, y_min, &p, &w);
            if (tc < bc && (!run || reaches(ws, ws->t[i], p, w, ge))) {
                bc = tc;
                bi = i;
                bp = p;
                bw = w;
                bs = mode;
            }
            tc = bend_at(ws, i, mode + 1u, g, h, y_min, &p, &w);
            if (tc < bc && (!run || reaches(ws, ws->t[i], p, w, ge))) {
                bc = tc;
                bi = i;
                bp = p;
                bw = w;
                bs = mode + 1u;
            }
        }
    }
    if (bi == NONE) {
        return 0;
    }
    uint16_t add = bs >> 1 ? 2u : 1u; /* a corner keeps v */
    struct vigil_pt v = ws->t[bi];
    float yv = y_of(ws, v), yw = y_of(ws, bw);
    if (vigil_pl_make_room(ws, (uint16_t)(bi + 1u), add) != 0) {
        return VIGIL_ERR_LIMIT;
    }
    /* path order: a -> p -> w -> b, a -> w -> p -> b, a -> v -> p -> w -> b
     * or a -> w -> p -> v -> b */
    uint16_t at = (uint16_t)(bi + ((bs == 2u) ? 1u : 0u));
    ws->t[at] = bs & 1u ? bw : bp;
    ws->t[at + 1u] = bs & 1u ? bp : bw;
    if (bs == 3u) {
        ws->t[bi + 2u] = v;
    }
    *cost = bc;
    *y_lo = yv < yw ? yv : yw;
    return 1;
}

/* Path segments whose band (in the sweep frame) reaches row Y +- c. */
static uint16_t row_list(struct vigil_poly_ws *ws, float Y)
{
    uint16_t n = 0;
    for (uint16_t i = 0; i + 1u < ws->n_t; i++) {
        float y0 = -ws->t[i].x * ws->sa + ws->t[i].y * ws->ca;
        float y1 = -ws->t[i + 1u].x * ws->sa + ws->t[i + 1u].y * ws->ca;
        float lo = y0 < y1 ? y0 : y1, hi = y0 < y1 ? y1 : y0;
        if (lo - ws->c <= Y && hi + ws->c >= Y) {
            ws->row[n++] = i;
        }
    }
    return n;
}

/* L of the tour ws->t. */
static float tour_len(const struct vigil_poly_ws *ws)
{
    float l;
    uint16_t k;
    (void)vigil_pl_measure(ws, ws->t, ws->n_t, &l, &k);
    return l;
}

/* Step 4 (docs/design/plan.md) on ws->t, with the grid in the sweep frame of the last
 * sweep() (rows along the lanes, so a row meets few segments).
 * Returns 0, a code, or 1 when the repaired tour cannot cost less than
 * limit: L / v + k x the tour's turns before repair is a lower bound of
 * its time cost (spurs and bends only lengthen it and add turns). */
static int repair(struct vigil_poly_ws *ws, float limit, uint16_t *spurs, uint16_t *bends,
                  uint16_t *rescans, float *a_uncov, float *hs)
{
    float len0;
    uint16_t turns0;
    (void)vigil_pl_measure(ws, ws->t, ws->n_t, &len0, &turns0);
    float tk0 = ws->tk * (float)turns0;
    float bx[4];
    vigil_geom_bbox(ws->r, ws->first[1], bx);
    float lx = bx[0], ly = bx[1], w = bx[2] - lx, hgt = bx[3] - ly, h = 0.25f * ws->c;
    if (w / h * (hgt / h) > (float)VIGIL_POLY_SAMPLES) {
        h = sqrtf(w * hgt / (float)VIGIL_POLY_SAMPLES) * 1.01f;
    }
    uint32_t nx = (uint32_t)ceilf(w / h), ny = (uint32_t)ceilf(hgt / h);
    float c2 = ws->c * ws->c;
    uint16_t hit = 0, ns = 0, nb = 0, nrs = 0;
    uint32_t unc = 0, *ring = ws->ring;
    uint32_t iy = 0;
    for (uint32_t guard = 0; iy < ny && guard < ny + 16u * VIGIL_POLY_BENDS; guard++) {
        float Y = ly + ((float)iy + 0.5f) * h, len;
        uint16_t nr = row_list(ws, Y), op = ws->n_ln;
        uint32_t next = iy + 1u;
        ring[iy & 15u] = 0;
        /* the row's open pieces (lanes are no longer needed) */
        ws->n_ln = 0;
        int rc = vigil_pl_lane_pieces(ws, Y, 0, 0.0f, true, &len);
        if (rc != 0) {
            return rc;
        }
        op = 0;
        for (uint32_t ix = 0; ix < nx && next > iy; ix++) {
            float X = lx + ((float)ix + 0.5f) * h;
            while (op < ws->n_ln && ws->ln[op].x1 < X) {
                op++;
            }
            if (op >= ws->n_ln || !(ws->ln[op].x0 < X)) {
                continue; /* not open space at all */
            }
            struct vigil_pt g = vigil_pl_unrot(ws, X, Y);
            if (hit + 1u < ws->n_t && vigil_geom_pt_seg_d2(g, ws->t[hit], ws->t[hit + 1u]) <= c2) {
                continue;
            }
            float best = near_tour(ws, g, ws->row, nr, c2, INFINITY, &hit);
            if (best <= c2) {
                continue;
            }
            if (ws->no_repair || !vigil_pl_open_r(ws, g, g, ws->d)) {
                unc++; /* not repaired, or clearance forbids reaching it */
                ring[iy & 15u]++;
                continue;
            }
            /* the nearest point q of the whole path */
            (void)near_tour(ws, g, NULL, 0, -1.0f, best, &hit);
            struct vigil_pt a = ws->t[hit], b = ws->t[hit + 1u];
            struct vigil_pt q = vigil_geom_closest(g, a, b);
            /* a spur from q costs about 2 |qg| and four turns; from an end
             * of the edge (already a turn) 2 |vg| and three: the cheaper */
            float tq = 2.0f * vigil_geom_dist(g, q) / ws->spd + 4.0f * ws->tk;
            for (uint16_t e = 0; e < 2u; e++) {
                struct vigil_pt vv = e ? b : a;
                float tv = 2.0f * vigil_geom_dist(g, vv) / ws->spd + 3.0f * ws->tk;
                if (tv < tq && vigil_pl_open(ws, vv, g)) {
                    tq = tv;
                    q = vv;
                }
            }
            /* the run of uncovered open samples after g on this row: a
             * long tip covers it with one spur */
            struct vigil_pt ge = g;
            for (uint32_t jx = ix + 1u; jx < nx; jx++) {
                float X2 = lx + ((float)jx + 0.5f) * h;
                if (X2 >= ws->ln[op].x1) {
                    break;
                }
                struct vigil_pt g2 = vigil_pl_unrot(ws, X2, Y);
                uint16_t k2;
                if (near_tour(ws, g2, ws->row, nr, c2, INFINITY, &k2) <= c2) {
                    break;
                }
                ge = g2;
            }
            /* a lane-end bend when it costs less than the spur; the rows
             * it may have uncovered (within c of the dropped piece, at
             * most 15 back) are scanned again */
            float yb = 0.0f;
            rc = nb < VIGIL_POLY_BENDS
                     ? bend(ws, hit, g, ge, h, ly + ((float)iy - 14.5f) * h + ws->c, &tq, &yb)
                     : 0;
            if (rc < 0) {
                return rc;
            }
            if (rc > 0) {
                float r = ceilf((yb - ws->c - ly) / h - 0.5f);
                uint32_t r0 = r > 0.0f ? (uint32_t)r : 0u;
                r0 = r0 + 15u < iy ? iy - 15u : (r0 > iy ? iy : r0);
                for (uint32_t k = r0; k <= iy; k++) {
                    unc -= ring[k & 15u];
                }
                nb++;
                nrs = (uint16_t)(nrs + (iy + 1u - r0));
                next = r0;
                if (!(tour_len(ws) / ws->spd + tk0 < limit)) {
                    return 1;
                }
                break;
            }
            rc = spur(ws, hit, q, g, ge);
            if (rc < 0) {
                return rc;
            }
            if (rc > 0) {
                unc++;
                ring[iy & 15u]++;
            } else {
                ns++;
                nr = row_list(ws, Y);
                if (!(tour_len(ws) / ws->spd + tk0 < limit)) {
                    return 1;
                }
            }
        }
        iy = next;
    }
    if (iy < ny) { /* unreachable: each bend rescans at most 16 rows */
        ws->why = "coverage repair: row scan bound hit";
        return VIGIL_ERR_LIMIT;
    }
    /* a spur from an edge's end repeats that vertex: drop the copy, which
     * would count as two turns */
    uint16_t n = 1;
    for (uint16_t i = 1; i < ws->n_t; i++) {
        if (ws->t[i].x != ws->t[n - 1u].x || ws->t[i].y != ws->t[n - 1u].y) {
            ws->t[n++] = ws->t[i];
        }
    }
    ws->n_t = n;
    /* a routed spur from an edge's end may leave along that edge and
     * return along it, and so fold there: the same side steps again. On
     * an exact out-and-back the moved leg retraced the incoming one, so
     * no sample loses its cover; on a fold up to 3 degrees off, a sliver
     * beside the moved leg can (not rechecked). */
    int rc = vigil_pl_unfold(ws);
    if (rc != 0) {
        return rc;
    }
    *spurs = ns;
    *bends = nb;
    *rescans = nrs;
    *a_uncov = (float)unc * h * h;
    *hs = h;
    return 0;
}

/* ---- the API --------------------------------------------------------------- */

/* A_free: scanline integral of the open length (2-point Gauss between
 * consecutive vertex levels; exact where the length is linear). */
static float free_area(struct vigil_poly_ws *ws)
{
    vigil_pl_rotate(ws, 0.0f);
    uint16_t n = ws->first[ws->n_poly];
    for (uint16_t i = 0; i < n; i++) {
        ws->ys[i] = ws->v[i].y;
    }
    vigil_geom_sort(ws->ys, n);
    float a = 0.0f;
    const float g = 0.2113248654f; /* (1 - 1/sqrt 3) / 2 */
    for (uint16_t i = 0; i + 1u < n; i++) {
        float y0 = ws->ys[i], y1 = ws->ys[i + 1u], l0, l1;
        if (!(y1 > y0) || y1 < ws->bb[0][1] || y0 > ws->bb[0][3]) {
            continue;
        }
        (void)vigil_pl_lane_pieces(ws, y0 + g * (y1 - y0), 0, 0.0f, false, &l0);
        (void)vigil_pl_lane_pieces(ws, y1 - g * (y1 - y0), 0, 0.0f, false, &l1);
        a += 0.5f * (l0 + l1) * (y1 - y0);
    }
    return a;
}
static void add_angle(struct vigil_poly_ws *ws, float a, uint16_t *n, uint16_t *dropped)
{
    const float pi = 3.14159265f;
    for (int g = 0; g < 2 && a < 0.0f; g++) {
        a += pi;
    }
    a = a >= pi ? a - pi : a;
    for (uint16_t i = 0; i < *n; i++) {
        float d = fabsf(ws->ang[i] - a);
        if (d < 1e-3f || pi - d < 1e-3f) {
            return;
        }
    }
    if (*n >= VIGIL_POLY_MAX_ANGLES) {
        (*dropped)++;
        return;
    }
    ws->ang[(*n)++] = a;
}

/* Keep (direction a, start cell) among the VIGIL_POLY_REPAIRS least time
 * costs before repair, one entry per direction. */
static void keep_candidate(struct vigil_poly_ws *ws, float tc, uint16_t a, uint16_t start)
{
    uint16_t at = ws->n_cand;
    for (uint16_t k = 0; k < ws->n_cand; k++) {
        if (ws->cand_a[k] == a) {
            if (!(tc < ws->cand_t[k])) {
                return;
            }
            at = k;
            break;
        }
    }
    if (at == ws->n_cand) {
        if (ws->n_cand < VIGIL_POLY_REPAIRS) {
            ws->n_cand++;
        } else if (tc < ws->cand_t[VIGIL_POLY_REPAIRS - 1u]) {
            at = VIGIL_POLY_REPAIRS - 1u;
        } else {
            return;
        }
    }
    /* move it up to its place, keeping the list sorted by cost */
    for (; at > 0 && ws->cand_t[at - 1u] > tc; at--) {
        ws->cand_t[at] = ws->cand_t[at - 1u];
        ws->cand_a[at] = ws->cand_a[at - 1u];
        ws->cand_s[at] = ws->cand_s[at - 1u];
    }
    ws->cand_t[at] = tc;
    ws->cand_a[at] = a;
    ws->cand_s[at] = start;
}

int vigil_pl_poly_plan(const struct vigil_plan_cfg *cfg, struct vigil_poly_ws *ws,
                       struct vigil_path *out, struct vigil_plan_stats *stats)
{
    ws->why = "ok";
    int rc = vigil_pl_poly_prepare(cfg, ws);
    if (rc != 0) {
        return rc;
    }
    /* candidate directions: area edges, fixed ones, obstacle edges */
    uint16_t na = 0, dropped = 0;
    for (uint16_t p = 0; p <= ws->n_poly; p++) {
        if (p == 1u) { /* after the area's edges */
            for (uint16_t f = 0; f < VIGIL_POLY_FIXED_ANGLES; f++) {
                add_angle(ws, 3.14159265f * (float)f / (float)VIGIL_POLY_FIXED_ANGLES, &na,
                          &dropped);
            }
        }
        for (uint16_t i = ws->first[p]; p < ws->n_poly && i < ws->first[p + 1u]; i++) {
            uint16_t j = (uint16_t)(i + 1u == ws->first[p + 1u] ? ws->first[p] : i + 1u);
            add_angle(ws, vigil_atan2f(ws->v[j].y - ws->v[i].y, ws->v[j].x - ws->v[i].x), &na,
                      &dropped);
        }
    }
    ws->n_best = 0;
    ws->best_time = INFINITY;
    int err = 0;
    const char *err_why = "ok";
    /* every direction from the first cell; then the other start cells on
     * the VIGIL_POLY_REFINE directions that came out best */
    for (uint16_t a = 0; a < na; a++) {
        ws->ang_t[a] = INFINITY;
    }
    ws->n_cand = 0;
    for (uint32_t pass = 0; pass < (uint32_t)na + VIGIL_POLY_REFINE; pass++) {
        uint16_t a = (uint16_t)pass, s0 = 0, s1 = 1;
        if (pass >= na) { /* refine: the best direction not refined yet */
            float bt = INFINITY;
            a = NONE;
            for (uint16_t k = 0; k < na; k++) {
                if (ws->ang_t[k] < bt) {
                    bt = ws->ang_t[k];
                    a = k;
                }
            }
            if (a == NONE) {
                break;
            }
            ws->ang_t[a] = INFINITY;
            s0 = 1;
            s1 = VIGIL_POLY_STARTS;
        }
        rc = vigil_pl_sweep(ws, ws->ang[a], false);
        if (rc == 0 && ws->n_cell == 0) {
            ws->why = "no lane: no point of the area is clearance from every edge";
            rc = VIGIL_ERR_INFEASIBLE;
        }
        uint16_t starts[VIGIL_POLY_STARTS] = {0, (uint16_t)(ws->n_cell / 2u),
                                              (uint16_t)(ws->n_cell - 1u)};
        for (uint16_t s = s0; rc == 0 && s < s1; s++) {
            if (s > 0 && starts[s] == starts[s - 1u]) {
                continue;
            }
            int r2 = vigil_pl_sweep_tour(ws, starts[s]);
            if (r2 == 0) {
                float len;
                uint16_t turns;
                float tc = vigil_pl_measure(ws, ws->t, ws->n_t, &len, &turns);
                if (pass < na) {
                    ws->ang_t[a] = tc;
                }
                keep_candidate(ws, tc, a, starts[s]);
            } else if (err == 0) {
                err = r2;
                err_why = ws->why;
            }
        }
        if (rc != 0 && err == 0) {
            err = rc;
            err_why = ws->why;
        }
        /* the best direction again with a sweep direction per cell, from
         * its middle cell (a corridor between two bands is entered there);
         * the other directions and starts would cost the M4 budget more
         * than they gain on the rectangle cases */
        if (VIGIL_POLY_PER_CELL && rc == 0 && pass == na &&
            vigil_pl_sweep(ws, ws->ang[a], true) == 0) {
            vigil_pl_relay(ws, ws->ang[a]);
            uint16_t s2 = (uint16_t)((ws->n_cell - 1u) / 2u);
            if (vigil_pl_sweep_tour(ws, s2) == 0) {
                float len;
                uint16_t turns;
                keep_candidate(ws, vigil_pl_measure(ws, ws->t, ws->n_t, &len, &turns),
                               (uint16_t)(a | ACROSS), s2);
            }
        }
    }
    /* the VIGIL_POLY_REPAIRS best tours again, repaired: the least time
     * cost after repair wins (ties: the earlier candidate) */
    uint16_t spurs = 0, bends = 0, rescans = 0;
    bool best_fold = true; /* the best so far folds (or there is none) */
    float a_uncov = 0.0f, hs = 0.0f;
    ws->n_best = 0;
    ws->best_time = INFINITY;
    for (uint16_t k = 0; k < ws->n_cand; k++) {
        /* repair only adds to a tour, so its time cost never falls below
         * the tour's: candidates (sorted by it) from one that already
         * costs the best repaired time on cannot win */
        float lim = best_fold ? INFINITY : ws->best_time;
        if (!(ws->cand_t[k] < lim)) {
            break;
        }
        uint16_t sp = 0, bn = 0, rs = 0;
        float au = 0.0f, hh = 0.0f;
        bool pc = VIGIL_POLY_PER_CELL && (ws->cand_a[k] & ACROSS) != 0u;
        rc = vigil_pl_sweep(ws, ws->ang[ws->cand_a[k] & ~ACROSS], pc);
        if (rc == 0 && pc) {
            vigil_pl_relay(ws, ws->ang[ws->cand_a[k] & ~ACROSS]);
        }
        rc = rc != 0 ? rc : vigil_pl_sweep_tour(ws, ws->cand_s[k]);
        rc = rc != 0 ? rc : repair(ws, lim, &sp, &bn, &rs, &au, &hh);
        if (rc == 1) {
            continue; /* cannot beat the best repaired tour */
        }
        if (rc != 0) {
            if (err == 0) {
                err = rc;
                err_why = ws->why;
            }
            continue;
        }
        float len;
        uint16_t turns;
        float tc = vigil_pl_measure(ws, ws->t, ws->n_t, &len, &turns);
        bool fl = has_fold(ws); /* loses to every plan without a fold */
        if ((best_fold && !fl) || (fl == best_fold && tc < ws->best_time)) {
            best_fold = fl;
            ws->best_time = tc;
            ws->best_angle = ws->ang[ws->cand_a[k] & ~ACROSS];
            ws->best_cells = ws->n_cell;
            ws->n_best = ws->n_t;
            for (uint16_t i = 0; i < ws->n_t; i++) {
                ws->best[i] = ws->t[i];
            }
            spurs = sp;
            bends = bn;
            rescans = rs;
            a_uncov = au;
            hs = hh;
        }
    }
    if (ws->n_best == 0) {
        ws->why = err_why;
        return err != 0 ? err : VIGIL_ERR_INFEASIBLE;
    }
    ws->n_t = ws->n_best;
    for (uint16_t i = 0; i < ws->n_t; i++) {
        ws->t[i] = ws->best[i];
    }
    float a_free = free_area(ws);
    rc = vigil_path_init(out, ws->t, ws->n_t);
    if (rc != 0) {
        ws->why = "path rejected by vigil_path_init";
        return rc;
    }
    if (stats != NULL) {
        float len;
        uint16_t turns;
        float tc = vigil_pl_measure(ws, out->pt, out->n, &len, &turns);
        stats->cells = ws->best_cells;
        stats->turns = turns;
        stats->points = out->n;
        stats->spurs = spurs;
        stats->bends = bends;
        stats->rescans = rescans;
        stats->angles = na;
        stats->angles_dropped = dropped;
        stats->c = ws->c;
        stats->spacing = ws->s;
        stats->angle = ws->best_angle;
        stats->a_free = a_free;
        stats->a_uncov = a_uncov;
        stats->sample = hs;
        stats->length = len;
        stats->l_opt = a_free / (2.0f * ws->c); /* eq. 16 */
        stats->q = len > 0.0f ? stats->l_opt / len : 0.0f; /* eq. 17 */
        stats->time = tc;
        stats->origin_x = cfg->area[0].x;
        stats->origin_y = cfg->area[0].y;
    }
    ws->why = "ok";
    return 0;
}
