/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/poly_sweep.c - the polygon planner's lanes and cells of one sweep
 * direction, the way home and the per-cell sweep direction.
 */
#include <math.h>
#include <stddef.h>
#include "vigil/err.h"
#include "plan_int.h"

VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_TOTAL >= 10, "ws->ys holds the boxes of vigil_pl_relay()");

VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_TOTAL >= 6, "ws->ys holds a cell's box (vigil_pl_relay)");

/* ---- lanes of one sweep -------------------------------------------------- */

/* Open pieces of lane line Y (rotated frame): appended to ws->ln. With
 * d <= 0 nothing is appended and the open length (no clearance) returned. */
int vigil_pl_lane_pieces(struct vigil_poly_ws *ws, float Y, uint16_t lane, float d,
                         bool emit, float *len)
{
    uint16_t na = vigil_geom_crossings(ws->r, ws->first[0], ws->first[1], Y, ws->ix), nb = 0;
    float total = 0.0f;
    if (na < 2) {
        *len = 0.0f;
        return 0;
    }
    for (uint16_t p = 1; p < ws->n_poly; p++) {
        uint16_t nc = vigil_geom_crossings(ws->r, ws->first[p], ws->first[p + 1], Y, ws->ix2);
        for (uint16_t k = 0; k + 1u < nc; k = (uint16_t)(k + 2u)) {
            ws->blk[nb][0] = ws->ix2[k];
            ws->blk[nb++][1] = ws->ix2[k + 1u];
        }
    }
    if (d > 0.0f) {
        for (uint16_t p = 0; p < ws->n_poly; p++) {
            uint16_t lo = ws->first[p], hi = ws->first[p + 1];
            uint16_t j = (uint16_t)(hi - 1u);
            for (uint16_t i = lo; i < hi; j = i++) {
                float l, h;
                if (vigil_geom_capsule(ws->r[j], ws->r[i], Y, d, &l, &h)) {
                    ws->blk[nb][0] = l;
                    ws->blk[nb++][1] = h;
                }
            }
        }
    }
    for (uint16_t i = 1; i < nb; i++) { /* sort by start */
        float t0 = ws->blk[i][0], t1 = ws->blk[i][1];
        uint16_t j = i;
        for (; j > 0 && ws->blk[j - 1u][0] > t0; j--) {
            ws->blk[j][0] = ws->blk[j - 1u][0];
            ws->blk[j][1] = ws->blk[j - 1u][1];
        }
        ws->blk[j][0] = t0;
        ws->blk[j][1] = t1;
    }
    for (uint16_t k = 0; k + 1u < na; k = (uint16_t)(k + 2u)) {
        float cur = ws->ix[k], end = ws->ix[k + 1u];
        for (uint16_t i = 0; i <= nb && cur < end; i++) {
            float b0 = i < nb ? ws->blk[i][0] : end, b1 = i < nb ? ws->blk[i][1] : end;
            if (b1 <= cur) {
                continue;
            }
            b0 = b0 > end ? end : b0;
            if (b0 > cur) {
                total += b0 - cur;
                if (emit && (d <= 0.0f || b0 - cur > ws->tol)) {
                    if (ws->n_ln >= VIGIL_POLY_MAX_LANES) {
                        ws->why = "more lane pieces than VIGIL_POLY_MAX_LANES";
                        return VIGIL_ERR_LIMIT;
                    }
                    struct vigil_poly_lane *q = &ws->ln[ws->n_ln++];
                    q->x0 = cur;
                    q->x1 = b0;
                    q->lane = lane;
                    q->next = q->prev = NONE;
                }
            }
            cur = b1 > cur ? b1 : cur;
        }
    }
    *len = total;
    return 0;
}

void vigil_pl_rotate(struct vigil_poly_ws *ws, float ang)
{
    ws->ca = vigil_cosf(ang);
    ws->sa = vigil_sinf(ang);
    for (uint16_t i = 0; i < ws->first[ws->n_poly]; i++) {
        struct vigil_pt p = ws->v[i];
        ws->r[i].x = p.x * ws->ca + p.y * ws->sa;
        ws->r[i].y = -p.x * ws->sa + p.y * ws->ca;
    }
}

struct vigil_pt vigil_pl_unrot(const struct vigil_poly_ws *ws, float x, float y)
{
    struct vigil_pt p = {x * ws->ca - y * ws->sa, x * ws->sa + y * ws->ca};
    return p;
}

static bool overlaps(const struct vigil_poly_lane *a, const struct vigil_poly_lane *b)
{
    return a->x0 < b->x1 && b->x0 < a->x1;
}

/* How far the end xe of a lane piece on line Y (rotated frame; sg = +1 for
 * its high end x1, -1 for x0) may stay inside F (step 1b in docs/design/plan.md). The
 * lane covers the band of F from Y - hd to Y + hu beside it up to its end
 * E = (xe - sg i, Y); the part of the band past E must lie within
 * c' = 0.999 c of E. Where exactly one edge comes within 2c + d of the end
 * (F there is a half-plane) or two edges meeting at a corner convex for F
 * (a wedge), that part is convex, and its farthest point from E a vertex:
 * the far end of F on a band line, or the wedge's corner. In x' = sg (x -
 * xe), y' = y - Y each half-plane is A x' + B y' >= C. */
static float end_inset(const struct vigil_poly_ws *ws, float xe, float Y, float sg, float hd,
                       float hu)
{
    float c = ws->c, cc = 0.999f * c, r = 2.0f * c + ws->d;
    if (!(hd < cc && hu < cc)) {
        return 0.0f;
    }
    struct vigil_pt e0 = {xe, Y}, g = vigil_pl_unrot(ws, xe, Y);
    float A[2] = {0.0f, 0.0f}, B[2] = {0.0f, 0.0f}, C[2] = {0.0f, 0.0f};
    uint16_t nh = 0, at[2] = {0, 0};
    for (uint16_t p = 0; p < ws->n_poly; p++) {
        const float *b = ws->bb[p];
        if (g.x < b[0] - r || g.x > b[2] + r || g.y < b[1] - r || g.y > b[3] + r) {
            continue;
        }
        uint16_t lo = ws->first[p], hi = ws->first[p + 1];
        uint16_t j = (uint16_t)(hi - 1u);
        for (uint16_t i = lo; i < hi; j = i++) {
            struct vigil_pt a = ws->r[j], q = ws->r[i];
            if (!(vigil_geom_pt_seg_d2(e0, a, q) < r * r)) {
                continue;
            }
            if (nh == 2u) {
                return 0.0f;
            }
            /* the side of F: left of the area's edges (CCW), right of an
             * obstacle's; n . (x - a) >= d with n the unit normal */
            float f = (p == 0u ? 1.0f : -1.0f) / vigil_geom_dist(a, q);
            float nx = (a.y - q.y) * f, ny = (q.x - a.x) * f;
            A[nh] = nx * sg;
            B[nh] = ny;
            C[nh] = nx * (a.x - xe) + ny * (a.y - Y) + ws->d;
            at[nh++] = i;
        }
        /* two edges: consecutive (edge f ends where edge 1 - f starts) and
         * the corner convex for F: cross(n_f, n_(1-f)) > 0 on the area,
         * < 0 on an obstacle (F lies on its outside) */
        if (nh == 2u) {
            int f = at[1] == (at[0] + 1u == hi ? lo : at[0] + 1u)   ? 0
                    : at[0] == (at[1] + 1u == hi ? lo : at[1] + 1u) ? 1
                                                                    : -1;
            float cr = (A[0] * B[1] - B[0] * A[1]) * sg * (f == 0 ? 1.0f : -1.0f);
            if (f < 0 || !(p == 0u ? cr > 0.0f : cr < 0.0f)) {
                return 0.0f;
            }
        }
    }
    float u = -cc; /* the end point itself: sg (E.x - xe) >= -c' */
    for (uint16_t k = 0; k < 2u && nh > 0u; k++) {
        float yb = k ? hu : -hd, lo = -INFINITY, hi = INFINITY;
        for (uint16_t m = 0; m < nh; m++) {
            float rhs = C[m] - B[m] * yb;
            if (A[m] < 0.0f) {
                hi = fminf(hi, rhs / A[m]);
            } else if (A[m] > 0.0f) {
                lo = fmaxf(lo, rhs / A[m]);
            } else if (rhs > 0.0f) {
                hi = -INFINITY; /* the band line misses F */
            }
        }
        if (!(hi < INFINITY)) {
            return 0.0f; /* F runs on along the band line */
        }
        if (lo <= hi) {
            u = fmaxf(u, hi - sqrtf(cc * cc - yb * yb));
        }
    }
    if (nh == 2u) { /* the wedge's corner, when inside the band */
        float det = A[0] * B[1] - A[1] * B[0];
        float x = (C[0] * B[1] - C[1] * B[0]) / det, y = (A[0] * C[1] - A[1] * C[0]) / det;
        if (y >= -hd && y <= hu) {
            u = fmaxf(u, x - sqrtf(cc * cc - y * y));
        }
    }
    return nh > 0u && u < 0.0f ? -u : 0.0f;
}

static uint8_t home(struct vigil_poly_ws *ws, uint16_t f, uint16_t l);

/* Lanes and boustrophedon cells of sweep direction ang; with per_cell, a
 * cell also ends where a piece's end moves more than s / 2 from the one
 * before, for vigil_pl_relay() to lay each cell anew. */
int vigil_pl_sweep(struct vigil_poly_ws *ws, float ang, bool per_cell)
{
    vigil_pl_rotate(ws, ang);
    float bx[4];
    vigil_geom_bbox(ws->r, ws->first[1], bx); /* the area is polygon 0 */
    float ylo = bx[1], yhi = bx[3];
    float hgt = yhi - ylo, e = 0.5f * ws->s;
    float dm = ws->d + (ws->d - ws->dpred);
    e = dm > e ? dm : e;
    uint32_t n = 1;
    float step = 0.0f, y0 = 0.5f * (ylo + yhi);
    float nu = ceilf(hgt / ws->s), su = hgt / nu;
    if (nu >= 2.0f && nu < (float)VIGIL_POLY_MAX_LANES && 0.5f * su >= dm) {
        /* n = ceil(H / s) lanes H / n apart, the outer ones half that
         * from the edges, as the merged planner spaces them */
        n = (uint32_t)nu;
        step = su;
        e = 0.5f * su;
        y0 = ylo + e;
    } else if (2.0f * e < hgt) {
        float k = ceilf((hgt - 2.0f * e) / ws->s);
        if (!(k < (float)VIGIL_POLY_MAX_LANES)) {
            ws->why = "more lane lines than VIGIL_POLY_MAX_LANES (c too small for the area)";
            return VIGIL_ERR_LIMIT;
        }
        n = (uint32_t)k + 1u;
        step = (hgt - 2.0f * e) / (float)(n - 1u);
        y0 = ylo + e;
    }
    ws->n_ln = 0;
    ws->n_cell = 0;
    uint16_t p0 = 0, p1 = 0; /* previous lane's pieces */
    for (uint32_t k = 0; k < n; k++) {
        float len;
        float Y = k + 1u == n && n > 1u ? yhi - e : y0 + (float)k * step;
        uint16_t c0 = ws->n_ln;
        ws->ln_y[k] = Y;
        int rc = vigil_pl_lane_pieces(ws, Y, (uint16_t)k, ws->d, true, &len);
        if (rc != 0) {
            return rc;
        }
        for (uint16_t b = c0; b < ws->n_ln; b++) {
            uint16_t cnt = 0, a_at = NONE;
            for (uint16_t a = p0; a < p1; a++) {
                if (overlaps(&ws->ln[a], &ws->ln[b])) {
                    cnt++;
                    a_at = a;
                }
            }
            if (cnt == 1u && ws->ln[a_at].next == NONE &&
                !(VIGIL_POLY_PER_CELL && per_cell &&
                  (fabsf(ws->ln[a_at].x0 - ws->ln[b].x0) > 0.5f * ws->s ||
                   fabsf(ws->ln[a_at].x1 - ws->ln[b].x1) > 0.5f * ws->s))) {
                uint16_t cb = 0;
                for (uint16_t b2 = c0; b2 < ws->n_ln; b2++) {
                    cb = (uint16_t)(cb + (overlaps(&ws->ln[a_at], &ws->ln[b2]) ? 1u : 0u));
                }
                if (cb == 1u) {
                    ws->ln[a_at].next = b;
                    ws->ln[b].prev = a_at;
                    continue;
                }
            }
            if (ws->n_cell >= VIGIL_POLY_MAX_CELLS_) {
                ws->why = "more cells than VIGIL_POLY_MAX_CELLS_ in one sweep";
                return VIGIL_ERR_LIMIT;
            }
            ws->cell_first[ws->n_cell++] = b;
        }
        p0 = c0;
        p1 = ws->n_ln;
    }
    for (uint16_t c = 0; c < ws->n_cell; c++) {
        uint16_t i = ws->cell_first[c];
        ws->cell_x[c][0] = ws->ln[i].x0;
        ws->cell_x[c][1] = ws->ln[i].x1;
        for (uint16_t g = 0; g < VIGIL_POLY_MAX_LANES && ws->ln[i].next != NONE; g++) {
            i = ws->ln[i].next;
            if (VIGIL_POLY_PER_CELL) {
                ws->cell_x[c][0] = fminf(ws->cell_x[c][0], ws->ln[i].x0);
                ws->cell_x[c][1] = fmaxf(ws->cell_x[c][1], ws->ln[i].x1);
            }
        }
        ws->cell_last[c] = i;
    }
    /* inset lane ends (step 1b), each from the piece as clipped */
    for (uint16_t i = 0; i < ws->n_ln; i++) {
        struct vigil_poly_lane *l = &ws->ln[i];
        uint16_t k = l->lane;
        float Y = ws->ln_y[k];
        float hd = k > 0u ? 0.5f * (Y - ws->ln_y[k - 1u]) : Y - ylo;
        float hu = k + 1u < n ? 0.5f * (ws->ln_y[k + 1u] - Y) : yhi - Y;
        float cap = 0.45f * (l->x1 - l->x0);
        float i0 = end_inset(ws, l->x0, Y, -1.0f, hd, hu);
        float i1 = end_inset(ws, l->x1, Y, 1.0f, hd, hu);
        l->x0 += i0 < cap ? i0 : cap;
        l->x1 -= i1 < cap ? i1 : cap;
    }
    for (uint16_t c = 0; VIGIL_POLY_PER_CELL && c < ws->n_cell; c++) {
        ws->cell_loop[c] = 0;
    }
    ws->n_lines = (uint16_t)n;
    if (!(VIGIL_POLY_PER_CELL && per_cell) && ws->n_cell == 1u) {
        (void)home(ws, ws->cell_first[0], ws->cell_last[0]);
    }
    return 0;
}

/* ---- the way home; per-cell sweep direction -------------------------------- */

/* The way home of a cell flown as a closed loop, the merged planner's
 * generalised: chain f .. l of n lanes on evenly spaced lines of the frame
 * of the last rotate(), n even, n >= 4, and the closing run from the last
 * lane's low end straight back to the first's in F. The run covers a band
 * c deep beside it, so each inner lane's low end moves in by up to
 * c' - e + sqrt(c'^2 - hb^2) (e its distance from the run, hb half the
 * lane spacing, c' = 0.999 c; at most 0.45 of the lane): a point between
 * two lanes beyond the band is then within c' of a lane's end (where the
 * run meets the lanes' ends, e = 0 and the move is the merged planner's
 * c + d). Returns 1 when applied, else 0. */
static uint8_t home(struct vigil_poly_ws *ws, uint16_t f, uint16_t l)
{
    uint16_t n = 1;
    for (uint16_t i = f; i != l && n < VIGIL_POLY_MAX_LANES; i = ws->ln[i].next) {
        n++;
    }
    struct vigil_pt r0 = {ws->ln[f].x0, ws->ln_y[ws->ln[f].lane & ~ACROSS]};
    struct vigil_pt r1 = {ws->ln[l].x0, ws->ln_y[ws->ln[l].lane & ~ACROSS]};
    if (n < 4u || (n & 1u) != 0u ||
        !vigil_pl_open(ws, vigil_pl_unrot(ws, r0.x, r0.y), vigil_pl_unrot(ws, r1.x, r1.y))) {
        return 0;
    }
    float cc = 0.999f * ws->c;
    for (uint16_t i = ws->ln[f].next, g = 0; i != l && g < n; i = ws->ln[i].next, g++) {
        struct vigil_poly_lane *q = &ws->ln[i];
        struct vigil_pt x = {q->x0, ws->ln_y[q->lane & ~ACROSS]};
        float hb = 0.5f * fabsf(x.y - ws->ln_y[ws->ln[q->prev].lane & ~ACROSS]);
        float de = cc - sqrtf(vigil_geom_pt_seg_d2(x, r0, r1));
        if (de > 0.0f && hb < cc) {
            q->x0 += fminf(de + sqrtf(cc * cc - hb * hb), 0.45f * (q->x1 - q->x0));
        }
    }
    return 1;
}

/* Lanes laid anew over a box of the frame of the last rotate(): lines
 * y = b[2] + (j + 1/2) w / n (w = b[3] - b[2], n = ceil(w / s) + extra;
 * extra 1 or 2 only where that makes n even), on each its one piece of F
 * meeting b[0] < x < b[1], an end that runs past b[0] (b[1]) cut back to
 * b[4] (b[5]), an end at F's edge inset (end_inset()). Appended to ws->ln
 * as one chain of ACROSS pieces, its lines to ws->ln_y from *nl on.
 *
 * An even number of lines makes a closed loop when home() applies
 * (*loop = 1).
 *
 * Returns the time cost of flying the lanes back and forth and back to
 * the first (straight links, two turns a lane), or INFINITY when a line
 * has no such piece or several, or there is no room (nothing is kept). */
static float lay(struct vigil_poly_ws *ws, const float *b, unsigned extra, uint16_t *nl,
                 uint8_t *loop)
{
    float w = b[3] - b[2], n = fmaxf(1.0f, ceilf(w / ws->s)) + (float)extra, sp = w / n;
    float hb = 0.5f * sp, len = 0.0f;
    uint16_t m0 = ws->n_ln, k = *nl;
    *loop = 0;
    if (!(n + (float)k < (float)VIGIL_POLY_MAX_LANES)) {
        return INFINITY;
    }
    uint16_t nn = (uint16_t)n; /* n is whole: ceilf plus a count */
    if (extra > 0u && (nn & 1u) != 0u) {
        return INFINITY;
    }
    for (uint16_t j = 0; j < nn; j++) {
        float Y = b[2] + ((float)j + 0.5f) * sp;
        uint16_t m = ws->n_ln, hit = NONE, cnt = 0;
        if (vigil_pl_lane_pieces(ws, Y, (uint16_t)(k | ACROSS), ws->d, true, &len) != 0) {
            ws->n_ln = m0;
            return INFINITY;
        }
        for (uint16_t q = m; q < ws->n_ln; q++) {
            if (ws->ln[q].x1 > b[0] && ws->ln[q].x0 < b[1]) {
                cnt++;
                hit = q;
            }
        }
        struct vigil_poly_lane l = ws->ln[cnt == 1u ? hit : m0];
        bool c0 = l.x0 < b[0] - ws->tol, c1 = l.x1 > b[1] + ws->tol;
        l.x0 = c0 ? b[4] : l.x0;
        l.x1 = c1 ? b[5] : l.x1;
        if (cnt != 1u || !(l.x1 > l.x0)) {
            ws->n_ln = m0;
            return INFINITY;
        }
        float cap = 0.45f * (l.x1 - l.x0);
        float i0 = c0 ? 0.0f : end_inset(ws, l.x0, Y, -1.0f, hb, hb);
        float i1 = c1 ? 0.0f : end_inset(ws, l.x1, Y, 1.0f, hb, hb);
        l.x0 += fminf(i0, cap);
        l.x1 -= fminf(i1, cap);
        l.prev = j > 0u ? (uint16_t)(m - 1u) : NONE;
        l.next = j + 1u < nn ? (uint16_t)(m + 1u) : NONE;
        ws->ln[m] = l;
        ws->n_ln = (uint16_t)(m + 1u);
        ws->ln_y[k++] = Y;
    }
    *loop = home(ws, m0, (uint16_t)(ws->n_ln - 1u));
    /* back and forth: lane j runs from x0 when j is even, else from x1 */
    len = 0.0f;
    struct vigil_pt r0 = {ws->ln[m0].x0, ws->ln_y[*nl]}, p = r0;
    for (uint16_t j = 0; j < nn; j++) {
        const struct vigil_poly_lane *q = &ws->ln[m0 + j];
        float Y = ws->ln_y[*nl + j], xa = (j & 1u) ? q->x1 : q->x0, xb = (j & 1u) ? q->x0 : q->x1;
        struct vigil_pt s0 = {xa, Y};
        len += vigil_geom_dist(p, s0) + fabsf(xb - xa);
        p.x = xb;
        p.y = Y;
    }
    *nl = k;
    return (len + vigil_geom_dist(p, r0)) / ws->spd + ws->tk * (float)(2u * nn);
}

/* Per-cell sweep direction: each cell of the last vigil_pl_sweep() at ang
 * (per_cell) is laid anew across it (lay() at ang + 90 degrees over the cell's band of lines, out
 * to the neighbouring lines where F goes on, cut back to half way there),
 * with ceil(w / s) lines or one or two more where that makes an even
 * number (a closed loop with a way home): the least cost wins; a cell
 * none fits keeps its pieces. Called apart from vigil_pl_sweep(), so that
 * the two frames never stack (the planner's stack budget). */
void vigil_pl_relay(struct vigil_poly_ws *ws, float ang)
{
    /* a cell's box (bb[0 .. 5]) and the area's (bb[6 .. 9]) in the
     * scratch ws->ys, off the stack: only free_area() uses it otherwise,
     * before any sweep */
    float *bb = ws->ys;
    vigil_geom_bbox(ws->r, ws->first[1], bb + 6); /* the area, as rotated by the sweep */
    uint16_t n0 = ws->n_lines, nl = n0;
    for (uint16_t c = 0; c < ws->n_cell; c++) {
        uint16_t m = ws->n_ln, k0 = ws->ln[ws->cell_first[c]].lane;
        uint16_t k1 = ws->ln[ws->cell_last[c]].lane;
        float lo = k0 > 0u ? ws->ln_y[k0 - 1u] : bb[7];
        float hi = k1 + 1u < n0 ? ws->ln_y[k1 + 1u] : bb[9], best = INFINITY;
        bb[0] = lo;
        bb[1] = hi;
        bb[2] = -ws->cell_x[c][1];
        bb[3] = -ws->cell_x[c][0];
        bb[4] = k0 > 0u ? 0.5f * (lo + ws->ln_y[k0]) : lo;
        bb[5] = k1 + 1u < n0 ? 0.5f * (ws->ln_y[k1] + hi) : hi;
        unsigned bo = 3u;
        vigil_pl_rotate(ws, ang + 1.5707964f); /* x' = y, y' = -x */
        for (unsigned o = 0; o < 4u; o++) { /* 0 .. 2 lines more; 3: the best again */
            unsigned op = o < 3u ? o : bo;
            uint16_t k = nl;
            float t = op < 3u ? lay(ws, bb, op, &k, &ws->cell_loop[c]) : INFINITY;
            if (o == 3u && t < INFINITY) {
                ws->cell_first[c] = m;
                ws->cell_last[c] = (uint16_t)(ws->n_ln - 1u);
                nl = k;
            } else if (t < best) {
                best = t;
                bo = o;
            }
            ws->n_ln = o == 3u ? ws->n_ln : m;
            ws->cell_loop[c] = o == 3u ? ws->cell_loop[c] : 0u;
        }
        vigil_pl_rotate(ws, ang);
    }
}
