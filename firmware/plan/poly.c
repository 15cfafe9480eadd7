/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/poly.c - coverage planning over polygons (docs/design/plan.md
 * holds the method, the formulas and the guarantees).
 */
#include <math.h>
#include <stddef.h>
#include "vigil/err.h"
#include "vigil/poly.h"

#define NONE 0xFFFFu
#define TURN_TAN 0.01f /* a turn: heading change over 0.01 rad */
#define ACROSS 0x8000u /* lane piece flag: laid across the sweep direction */

VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_PTS <= VIGIL_PATH_MAX_PTS, "poly path fits a vigil_path");
VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_LANES < ACROSS, "lane indices fit u16 below ACROSS");
VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_TOTAL >= 3, "room for the area");
VIGIL_STATIC_ASSERT(VIGIL_POLY_MAX_CELLS_ <= 255, "cell count fits");

/* ---- small geometry ------------------------------------------------------ */

static float sq(float a) { return a * a; }

static float dist_pt(struct vigil_pt a, struct vigil_pt b)
{
    return sqrtf(sq(a.x - b.x) + sq(a.y - b.y));
}

/* The point of segment a-b nearest to p. */
static struct vigil_pt closest(struct vigil_pt p, struct vigil_pt a, struct vigil_pt b)
{
    float ex = b.x - a.x, ey = b.y - a.y, e2 = ex * ex + ey * ey;
    float t = e2 > 0.0f ? ((p.x - a.x) * ex + (p.y - a.y) * ey) / e2 : 0.0f;
    t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
    struct vigil_pt q = {a.x + t * ex, a.y + t * ey};
    return q;
}

static float pt_seg_d2(struct vigil_pt p, struct vigil_pt a, struct vigil_pt b)
{
    struct vigil_pt q = closest(p, a, b);
    return sq(q.x - p.x) + sq(q.y - p.y);
}

/* Bounding box {min x, min y, max x, max y} of p[0..n), n >= 1. */
static void bbox(const struct vigil_pt *p, uint16_t n, float *b)
{
    b[0] = b[2] = p[0].x;
    b[1] = b[3] = p[0].y;
    for (uint16_t i = 1; i < n; i++) {
        b[0] = p[i].x < b[0] ? p[i].x : b[0];
        b[1] = p[i].y < b[1] ? p[i].y : b[1];
        b[2] = p[i].x > b[2] ? p[i].x : b[2];
        b[3] = p[i].y > b[3] ? p[i].y : b[3];
    }
}

static float orient(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

/* Squared distance between segments a-b and c-d (0 when they cross). */
static float seg_d2(struct vigil_pt a, struct vigil_pt b, struct vigil_pt c,
                    struct vigil_pt d)
{
    float o1 = orient(a, b, c), o2 = orient(a, b, d);
    float o3 = orient(c, d, a), o4 = orient(c, d, b);
    if (((o1 > 0.0f && o2 < 0.0f) || (o1 < 0.0f && o2 > 0.0f)) &&
        ((o3 > 0.0f && o4 < 0.0f) || (o3 < 0.0f && o4 > 0.0f))) {
        return 0.0f;
    }
    float m = pt_seg_d2(a, c, d), t = pt_seg_d2(b, c, d);
    m = t < m ? t : m;
    t = pt_seg_d2(c, a, b);
    m = t < m ? t : m;
    t = pt_seg_d2(d, a, b);
    return t < m ? t : m;
}

/* Crossing-number test: is p inside polygon k (its vertices v[lo..hi))? */
static bool inside(const struct vigil_pt *v, uint16_t lo, uint16_t hi,
                   struct vigil_pt p)
{
    bool in = false;
    uint16_t j = (uint16_t)(hi - 1u);
    for (uint16_t i = lo; i < hi; j = i++) {
        struct vigil_pt a = v[j], b = v[i];
        if ((a.y <= p.y) != (b.y <= p.y)) {
            float x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
            if (x > p.x) {
                in = !in;
            }
        }
    }
    return in;
}

/* ---- the open-space predicate -------------------------------------------- */

/* Is the closed segment a-b in F (shrunk by m/2): at least dpred from every
 * edge, inside the area, outside every obstacle? a == b tests a point. */
static bool seg_free_r(const struct vigil_poly_ws *ws, struct vigil_pt a,
                       struct vigil_pt b, float r)
{
    float r2 = r * r;
    float lx = a.x < b.x ? a.x : b.x, hx = a.x < b.x ? b.x : a.x;
    float ly = a.y < b.y ? a.y : b.y, hy = a.y < b.y ? b.y : a.y;
    for (uint16_t p = 0; r > 0.0f && p < ws->n_poly; p++) {
        const float *bb = ws->bb[p];
        if (p > 0 && (hx < bb[0] || lx > bb[2] || hy < bb[1] || ly > bb[3])) {
            continue; /* out of reach of this obstacle */
        }
        uint16_t lo = ws->first[p], hi = ws->first[p + 1];
        uint16_t j = (uint16_t)(hi - 1u);
        for (uint16_t i = lo; i < hi; j = i++) {
            struct vigil_pt e0 = ws->v[j], e1 = ws->v[i];
            if ((e0.x < e1.x ? e0.x : e1.x) - r > hx || (e0.x > e1.x ? e0.x : e1.x) + r < lx ||
                (e0.y < e1.y ? e0.y : e1.y) - r > hy || (e0.y > e1.y ? e0.y : e1.y) + r < ly) {
                continue; /* boxes r apart: farther than r */
            }
            if (seg_d2(a, b, e0, e1) < r2) {
                return false;
            }
        }
    }
    /* no edge within r: the segment lies wholly on one side of each */
    struct vigil_pt m = {0.5f * (a.x + b.x), 0.5f * (a.y + b.y)};
    if (!inside(ws->v, ws->first[0], ws->first[1], m)) {
        return false;
    }
    for (uint16_t p = 1; p < ws->n_poly; p++) {
        const float *bb = ws->bb[p];
        if (m.x < bb[0] || m.x > bb[2] || m.y < bb[1] || m.y > bb[3]) {
            continue;
        }
        if (inside(ws->v, ws->first[p], ws->first[p + 1], m)) {
            return false;
        }
    }
    return true;
}

static bool seg_free(const struct vigil_poly_ws *ws, struct vigil_pt a,
                     struct vigil_pt b)
{
    return seg_free_r(ws, a, b, ws->dpred);
}

/* ---- validation ---------------------------------------------------------- */

static bool finite_pts(const struct vigil_pt *p, uint16_t n)
{
    for (uint16_t i = 0; i < n; i++) {
        if (!isfinite(p[i].x) || !isfinite(p[i].y)) {
            return false;
        }
    }
    return true;
}

static struct vigil_pt rel(const struct vigil_pt *q, uint16_t i, struct vigil_pt o)
{
    struct vigil_pt p = {q[i].x - o.x, q[i].y - o.y};
    return p;
}

/* Check polygon q[0..n) relative to o (a local frame) with tolerance tol;
 * 0 or a code. */
static int check_poly(const struct vigil_pt *q, uint16_t n, struct vigil_pt o,
                      float tol, float *area2, const char **why)
{
    if (n < 3) {
        *why = "fewer than 3 vertices";
        return VIGIL_ERR_POLY_FEW;
    }
    if (n > VIGIL_POLY_MAX_VERTS) {
        *why = "more vertices than VIGIL_POLY_MAX_VERTS";
        return VIGIL_ERR_LIMIT;
    }
    float t2 = tol * tol, a2 = 0.0f, per = 0.0f;
    for (uint16_t i = 0; i < n; i++) {
        for (uint16_t j = (uint16_t)(i + 1u); j < n; j++) {
            struct vigil_pt a = rel(q, i, o), b = rel(q, j, o);
            if (sq(a.x - b.x) + sq(a.y - b.y) <= t2) {
                *why = "two vertices coincide";
                return VIGIL_ERR_POLY_DUP;
            }
        }
    }
    for (uint16_t i = 0; i < n; i++) {
        struct vigil_pt a = rel(q, i, o), b = rel(q, (uint16_t)((i + 1u) % n), o);
        a2 += a.x * b.y - b.x * a.y;
        per += sqrtf(sq(b.x - a.x) + sq(b.y - a.y));
    }
    if (fabsf(0.5f * a2) <= tol * 0.5f * per) {
        *why = "area below tolerance x half the perimeter";
        return VIGIL_ERR_POLY_AREA;
    }
    for (uint16_t i = 0; i < n; i++) {
        uint16_t i1 = (uint16_t)((i + 1u) % n), i2 = (uint16_t)((i + 2u) % n);
        struct vigil_pt a = rel(q, i, o), b = rel(q, i1, o), c = rel(q, i2, o);
        /* adjacent edges a-b, b-c folding back onto each other */
        float ex = b.x - a.x, ey = b.y - a.y, fx = c.x - b.x, fy = c.y - b.y;
        float cr = ex * fy - ey * fx, dt = ex * fx + ey * fy;
        if (dt < 0.0f && fabsf(cr) <= tol * sqrtf(ex * ex + ey * ey + fx * fx + fy * fy)) {
            *why = "two adjacent edges fold back onto each other";
            return VIGIL_ERR_POLY_SELF;
        }
        for (uint16_t j = (uint16_t)(i + 2u); j < n; j++) {
            uint16_t j1 = (uint16_t)((j + 1u) % n);
            if (j1 == i) {
                continue; /* adjacent through the wrap */
            }
            if (seg_d2(a, b, rel(q, j, o), rel(q, j1, o)) <= t2) {
                *why = "two edges cross or touch";
                return VIGIL_ERR_POLY_SELF;
            }
        }
    }
    *area2 = a2;
    return 0;
}

int vigil_poly_check(const struct vigil_pt *p, uint16_t n, const char **why)
{
    const char *w = "ok";
    float a2 = 0.0f;
    int rc = 0;
    if (p == NULL) {
        w = "NULL polygon";
        rc = VIGIL_ERR_INVAL;
    } else if (!finite_pts(p, n)) {
        w = "non-finite vertex";
        rc = VIGIL_ERR_NONFINITE;
    } else if (n > VIGIL_POLY_MAX_VERTS) {
        w = "more vertices than VIGIL_POLY_MAX_VERTS";
        rc = VIGIL_ERR_LIMIT;
    } else {
        float b[4];
        bbox(p, n > 0 ? n : 1u, b); /* n = 0: check_poly refuses it */
        float ext = b[2] - b[0] > b[3] - b[1] ? b[2] - b[0] : b[3] - b[1];
        float tol = 1e-5f * ext > 1e-5f ? 1e-5f * ext : 1e-5f;
        if (!isfinite(ext)) {
            w = "coordinates too large";
            rc = VIGIL_ERR_RANGE;
        } else {
            rc = check_poly(p, n, p[0], tol, &a2, &w);
        }
    }
    if (why != NULL) {
        *why = w;
    }
    return rc;
}

/* ---- input preparation --------------------------------------------------- */

/* Append text t to ws->msg at m (always terminated, cut at its size);
 * returns the new length. */
static uint16_t put(struct vigil_poly_ws *ws, uint16_t m, const char *t)
{
    for (; *t != '\0' && m + 1u < sizeof ws->msg; t++) {
        ws->msg[m++] = *t;
    }
    ws->msg[m] = '\0';
    return m;
}

/* Copy polygon p (n vertices, 3 .. VIGIL_POLY_MAX_VERTS, finite, room in
 * ws->v: prepare() checked) into ws->v in the local frame, CCW; obst: 0
 * for the area, 1 for an obstacle. */
static int add_poly(struct vigil_poly_ws *ws, const struct vigil_pt *p,
                    uint16_t n, struct vigil_pt o, int obst)
{
    uint16_t at = ws->first[ws->n_poly];
    struct vigil_pt *q = &ws->v[at];
    for (uint16_t i = 0; i < n; i++) {
        q[i].x = p[i].x - o.x;
        q[i].y = p[i].y - o.y;
        /* finite - finite may overflow to inf, which fails too */
        if (!(fabsf(q[i].x) <= 10.0f * VIGIL_POLY_MAX_EXTENT &&
              fabsf(q[i].y) <= 10.0f * VIGIL_POLY_MAX_EXTENT)) {
            ws->why = "obstacle vertex more than 10 VIGIL_POLY_MAX_EXTENT from the origin";
            return VIGIL_ERR_RANGE;
        }
    }
    const char *w = "ok";
    float a2 = 0.0f;
    struct vigil_pt zero = {0.0f, 0.0f};
    int rc = check_poly(q, n, zero, ws->tol, &a2, &w);
    if (rc != 0) { /* "area: why" or "obstacle i: why", i as in cfg.obst_n */
        uint16_t k = (uint16_t)(ws->n_poly - 1u);
        char num[5] = {(char)('0' + k / 100u), (char)('0' + k / 10u % 10u),
                       (char)('0' + k % 10u), ':', '\0'};
        uint16_t m = put(ws, 0, obst ? "obstacle " : "area: ");
        m = obst ? put(ws, m, num + (k >= 100u ? 0 : (k >= 10u ? 1 : 2))) : m;
        (void)put(ws, obst ? put(ws, m, " ") : m, w);
        ws->why = ws->msg;
        return rc;
    }
    if (a2 < 0.0f) { /* make it counter-clockwise */
        for (uint16_t i = 0, j = (uint16_t)(n - 1u); i < j; i++, j--) {
            struct vigil_pt t = q[i];
            q[i] = q[j];
            q[j] = t;
        }
    }
    bbox(q, n, ws->bb[ws->n_poly]);
    ws->n_poly++;
    ws->first[ws->n_poly] = (uint16_t)(at + n);
    return 0;
}

/* Corner nodes of the routing graph and their visibility. */
static int build_graph(struct vigil_poly_ws *ws)
{
    float dn = ws->d + 0.5f * (ws->d - ws->dpred) * 2.0f; /* d + m */
    ws->n_node = 0;
    for (uint16_t p = 0; p < ws->n_poly; p++) {
        uint16_t lo = ws->first[p], hi = ws->first[p + 1], n = (uint16_t)(hi - lo);
        for (uint16_t i = 0; i < n; i++) {
            struct vigil_pt a = ws->v[lo + (i + n - 1u) % n], v = ws->v[lo + i];
            struct vigil_pt b = ws->v[lo + (i + 1u) % n];
            float cr = orient(a, v, b);
            if (p == 0 ? cr >= 0.0f : cr <= 0.0f) {
                continue; /* F does not bulge around this corner */
            }
            float ex = v.x - a.x, ey = v.y - a.y, fx = b.x - v.x, fy = b.y - v.y;
            float le = sqrtf(ex * ex + ey * ey), lf = sqrtf(fx * fx + fy * fy);
            float sg = p == 0 ? -1.0f : 1.0f; /* open side: out of obstacles */
            float n1x = sg * ey / le, n1y = -sg * ex / le;
            float n2x = sg * fy / lf, n2y = -sg * fx / lf;
            float k = 1.0f + n1x * n2x + n1y * n2y; /* 1 + cos(turn) */
            k = k < 0.125f ? 0.125f : k;            /* miter capped at 8 d */
            struct vigil_pt nd = {v.x + dn * (n1x + n2x) / k, v.y + dn * (n1y + n2y) / k};
            if (!seg_free(ws, nd, nd)) {
                continue; /* inside another obstacle or too close */
            }
            if (ws->n_node >= VIGIL_POLY_MAX_NODES) {
                ws->why = "more routing corners than VIGIL_POLY_MAX_NODES";
                return VIGIL_ERR_LIMIT;
            }
            ws->node[ws->n_node++] = nd;
        }
    }
    for (uint16_t i = 0; i < ws->n_node; i++) {
        for (uint16_t j = 0; j <= i; j++) {
            bool f = j < i && seg_free(ws, ws->node[i], ws->node[j]);
            uint8_t bi = (uint8_t)(1u << (j & 7u)), bj = (uint8_t)(1u << (i & 7u));
            if (f) {
                ws->vis[i][j >> 3] |= bi;
                ws->vis[j][i >> 3] |= bj;
            } else {
                ws->vis[i][j >> 3] &= (uint8_t)~bi;
                ws->vis[j][i >> 3] &= (uint8_t)~bj;
            }
        }
    }
    return 0;
}

/* ---- lanes of one sweep -------------------------------------------------- */

static void sort_f(float *x, uint16_t n)
{
    for (uint16_t i = 1; i < n; i++) {
        float t = x[i];
        uint16_t j = i;
        for (; j > 0 && x[j - 1u] > t; j--) {
            x[j] = x[j - 1u];
        }
        x[j] = t;
    }
}

/* Crossings of line y = Y with polygon p (rotated copy), sorted into ix. */
static uint16_t crossings(const struct vigil_poly_ws *ws, uint16_t p, float Y, float *ix)
{
    uint16_t lo = ws->first[p], hi = ws->first[p + 1], n = 0;
    uint16_t j = (uint16_t)(hi - 1u);
    for (uint16_t i = lo; i < hi; j = i++) {
        struct vigil_pt a = ws->r[j], b = ws->r[i];
        if ((a.y <= Y) != (b.y <= Y)) {
            ix[n++] = a.x + (Y - a.y) * (b.x - a.x) / (b.y - a.y);
        }
    }
    sort_f(ix, n);
    return n;
}

/* The interval where line y = Y meets the capsule of radius d around a-b
 * (a convex set: the hull of its disc and band parts). */
static bool capsule(struct vigil_pt a, struct vigil_pt b, float Y, float d,
                    float *lo, float *hi)
{
    float l = INFINITY, h = -INFINITY, d2 = d * d;
    for (int e = 0; e < 2; e++) {
        struct vigil_pt c = e == 0 ? a : b;
        float dy = Y - c.y;
        if (dy * dy < d2) {
            float w = sqrtf(d2 - dy * dy);
            l = c.x - w < l ? c.x - w : l;
            h = c.x + w > h ? c.x + w : h;
        }
    }
    float ex = b.x - a.x, ey = b.y - a.y, le = sqrtf(ex * ex + ey * ey), ay = Y - a.y;
    float bl, bh; /* the band |cross| <= d le, then 0 <= t <= 1 */
    if (ey == 0.0f) {
        if (fabsf(ay) > d) {
            goto done;
        }
        bl = a.x < b.x ? a.x : b.x;
        bh = a.x < b.x ? b.x : a.x;
    } else {
        float u = a.x + (ex * ay - d * le) / ey, w = a.x + (ex * ay + d * le) / ey;
        bl = u < w ? u : w;
        bh = u < w ? w : u;
        if (ex == 0.0f) {
            float t = ay * ey / (le * le);
            if (t < 0.0f || t > 1.0f) {
                goto done;
            }
        } else {
            float u2 = a.x + (-ay * ey) / ex, w2 = a.x + (le * le - ay * ey) / ex;
            float tl = u2 < w2 ? u2 : w2, th = u2 < w2 ? w2 : u2;
            bl = tl > bl ? tl : bl;
            bh = th < bh ? th : bh;
        }
    }
    if (bl < bh) {
        l = bl < l ? bl : l;
        h = bh > h ? bh : h;
    }
done:
    *lo = l;
    *hi = h;
    return l < h;
}

/* Open pieces of lane line Y (rotated frame): appended to ws->ln. With
 * d <= 0 nothing is appended and the open length (no clearance) returned. */
static int lane_pieces(struct vigil_poly_ws *ws, float Y, uint16_t lane, float d,
                       bool emit, float *len)
{
    uint16_t na = crossings(ws, 0, Y, ws->ix), nb = 0;
    float total = 0.0f;
    if (na < 2) {
        *len = 0.0f;
        return 0;
    }
    for (uint16_t p = 1; p < ws->n_poly; p++) {
        uint16_t nc = crossings(ws, p, Y, ws->ix2);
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
                if (capsule(ws->r[j], ws->r[i], Y, d, &l, &h)) {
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

static void rotate(struct vigil_poly_ws *ws, float ang)
{
    ws->ca = cosf(ang);
    ws->sa = sinf(ang);
    for (uint16_t i = 0; i < ws->first[ws->n_poly]; i++) {
        struct vigil_pt p = ws->v[i];
        ws->r[i].x = p.x * ws->ca + p.y * ws->sa;
        ws->r[i].y = -p.x * ws->sa + p.y * ws->ca;
    }
}

static struct vigil_pt unrot(const struct vigil_poly_ws *ws, float x, float y)
{
    struct vigil_pt p = {x * ws->ca - y * ws->sa, x * ws->sa + y * ws->ca};
    return p;
}

static bool overlaps(const struct vigil_poly_lane *a, const struct vigil_poly_lane *b)
{
    return a->x0 < b->x1 && b->x0 < a->x1;
}

/* How far the end xe of a lane piece on line Y (rotated frame; sg = +1 for
 * its high end x1, -1 for x0) may stay inside F (step 1b of poly.h). The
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
    struct vigil_pt e0 = {xe, Y}, g = unrot(ws, xe, Y);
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
            if (!(pt_seg_d2(e0, a, q) < r * r)) {
                continue;
            }
            if (nh == 2u) {
                return 0.0f;
            }
            /* the side of F: left of the area's edges (CCW), right of an
             * obstacle's; n . (x - a) >= d with n the unit normal */
            float f = (p == 0u ? 1.0f : -1.0f) / dist_pt(a, q);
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

static void relay(struct vigil_poly_ws *ws, float ang, uint16_t nl, float ylo, float yhi);
static uint8_t home(struct vigil_poly_ws *ws, uint16_t f, uint16_t l);

/* Lanes and boustrophedon cells of sweep direction ang; with per_cell, a
 * cell also ends where a piece's end moves more than s / 2 from the one
 * before, and each cell then chooses its own lanes (relay()). */
static int sweep(struct vigil_poly_ws *ws, float ang, bool per_cell)
{
    rotate(ws, ang);
    float bx[4];
    bbox(ws->r, ws->first[1], bx); /* the area is polygon 0 */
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
        int rc = lane_pieces(ws, Y, (uint16_t)k, ws->d, true, &len);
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
    if (VIGIL_POLY_PER_CELL && per_cell) {
        relay(ws, ang, (uint16_t)n, ylo, yhi);
    } else if (ws->n_cell == 1u) {
        (void)home(ws, ws->cell_first[0], ws->cell_last[0]);
    }
    return 0;
}

/* ---- routing and tours ----------------------------------------------------- */

/* Room for add more vertices in the tour? 0, or VIGIL_ERR_LIMIT. */
static int room(struct vigil_poly_ws *ws, uint32_t add)
{
    if ((uint32_t)ws->n_t + add > VIGIL_POLY_MAX_PTS) {
        ws->why = "path longer than VIGIL_POLY_MAX_PTS vertices";
        return VIGIL_ERR_LIMIT;
    }
    return 0;
}

static int push(struct vigil_poly_ws *ws, struct vigil_pt p)
{
    if (ws->n_t > 0 && ws->t[ws->n_t - 1u].x == p.x && ws->t[ws->n_t - 1u].y == p.y) {
        return 0;
    }
    int rc = room(ws, 1u);
    if (rc == 0) {
        ws->t[ws->n_t++] = p;
    }
    return rc;
}

/* Shortest route p -> q through the corner nodes; the inner nodes are left
 * in ws->prv chain from q (index N + 1) back to p (index N). Returns the
 * number of inner nodes, or -1 when q cannot be reached. A* (the straight
 * distance to q as the estimate, which never overestimates and obeys the
 * triangle inequality, so the first time q is taken its route is
 * shortest), with the edges from p checked only when their far node is
 * taken (seen = 2 until then): one that is blocked gives that node the
 * best distance over the nodes already taken instead, as Dijkstra would
 * have. */
static int route(struct vigil_poly_ws *ws, struct vigil_pt p, struct vigil_pt q)
{
    uint16_t nn = ws->n_node, src = nn, dst = (uint16_t)(nn + 1u);
    ws->node[src] = p;
    ws->node[dst] = q;
    for (uint16_t i = 0; i < nn + 2u; i++) {
        ws->dist[i] = INFINITY;
        ws->prv[i] = NONE;
        ws->seen[i] = 0;
        ws->hq[i] = dist_pt(ws->node[i], q);
    }
    ws->dist[src] = 0.0f;
    for (uint16_t it = 0; it < 2u * (nn + 2u); it++) {
        uint16_t u = NONE;
        float best = INFINITY;
        for (uint16_t i = 0; i < nn + 2u; i++) {
            float f = ws->dist[i] + ws->hq[i];
            if (ws->seen[i] != 1u && f < best) {
                best = f;
                u = i;
            }
        }
        if (u == NONE) {
            break;
        }
        if (ws->seen[u] == 2u) { /* its edge from p, unchecked so far */
            ws->seen[u] = 0;
            if (!seg_free(ws, p, ws->node[u])) {
                ws->dist[u] = INFINITY;
                ws->prv[u] = NONE;
                for (uint16_t v = 0; v < nn; v++) {
                    float dv = ws->dist[v] + dist_pt(ws->node[v], ws->node[u]);
                    if (ws->seen[v] == 1u && dv < ws->dist[u] &&
                        (((unsigned)ws->vis[v][u >> 3] >> (u & 7u)) & 1u)) {
                        ws->dist[u] = dv;
                        ws->prv[u] = v;
                    }
                }
                continue;
            }
        }
        if (u == dst) {
            break;
        }
        ws->seen[u] = 1;
        for (uint16_t w = 0; w < nn + 2u; w++) {
            if (ws->seen[w] == 1u || w == u) {
                continue;
            }
            float dw = ws->dist[u] + dist_pt(ws->node[w], ws->node[u]);
            if (!(dw < ws->dist[w]) || !(dw + ws->hq[w] < ws->dist[dst])) {
                continue; /* no shorter, or cannot beat the best route to q */
            }
            bool vis;
            uint8_t tent = 0;
            if (u < nn && w < nn) {
                vis = ((unsigned)ws->vis[u][w >> 3] >> (w & 7u)) & 1u;
            } else if (u == src && w < nn) {
                vis = true; /* checked when w is taken */
                tent = 2u;
            } else {
                vis = seg_free(ws, ws->node[u], ws->node[w]);
            }
            if (vis) {
                ws->dist[w] = dw;
                ws->prv[w] = u;
                ws->seen[w] = tent;
            }
        }
    }
    if (!(ws->dist[dst] < INFINITY) || ws->seen[dst] == 2u) {
        return -1;
    }
    int k = 0;
    for (uint16_t i = ws->prv[dst]; i != src && i != NONE && k <= (int)nn; i = ws->prv[i]) {
        k++;
    }
    return k;
}

/* Fly from the tour's last point to q: straight when clear, else routed. */
static int join(struct vigil_poly_ws *ws, struct vigil_pt q)
{
    struct vigil_pt p = ws->t[ws->n_t - 1u];
    if (seg_free(ws, p, q)) {
        return push(ws, q);
    }
    int k = route(ws, p, q);
    if (k < 0) {
        ws->why = "open space split by a passage narrower than 2 clearance";
        return VIGIL_ERR_INFEASIBLE;
    }
    if (room(ws, (uint32_t)k + 1u) != 0) {
        return VIGIL_ERR_LIMIT;
    }
    uint16_t at = (uint16_t)(ws->n_t + (uint16_t)k);
    for (uint16_t i = ws->prv[ws->n_node + 1u]; i != ws->n_node && at > ws->n_t; i = ws->prv[i]) {
        ws->t[--at] = ws->node[i];
    }
    ws->n_t = (uint16_t)(ws->n_t + (uint16_t)k);
    return push(ws, q);
}

/* End side (0: x0, 1: x1) of lane piece i. A piece laid across the sweep
 * (lane bit ACROSS) lies on the line x = -ln_y of the sweep frame, from
 * y = x0 to x1 (the frame turned by +90 degrees: x' = y, y' = -x). */
static struct vigil_pt lane_end(const struct vigil_poly_ws *ws, uint16_t i, int side)
{
    const struct vigil_poly_lane *l = &ws->ln[i];
    float u = side ? l->x1 : l->x0, v = ws->ln_y[l->lane & ~ACROSS];
    return (l->lane & ACROSS) ? unrot(ws, -v, u) : unrot(ws, u, v);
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
    if (n < 4u || (n & 1u) != 0u || !seg_free(ws, unrot(ws, r0.x, r0.y), unrot(ws, r1.x, r1.y))) {
        return 0;
    }
    float cc = 0.999f * ws->c;
    for (uint16_t i = ws->ln[f].next, g = 0; i != l && g < n; i = ws->ln[i].next, g++) {
        struct vigil_poly_lane *q = &ws->ln[i];
        struct vigil_pt x = {q->x0, ws->ln_y[q->lane & ~ACROSS]};
        float hb = 0.5f * fabsf(x.y - ws->ln_y[ws->ln[q->prev].lane & ~ACROSS]);
        float de = cc - sqrtf(pt_seg_d2(x, r0, r1));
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
    if ((extra > 0u && fmodf(n, 2.0f) != 0.0f) ||
        !(n + (float)k < (float)VIGIL_POLY_MAX_LANES)) {
        return INFINITY;
    }
    uint16_t nn = (uint16_t)n;
    for (uint16_t j = 0; j < nn; j++) {
        float Y = b[2] + ((float)j + 0.5f) * sp;
        uint16_t m = ws->n_ln, hit = NONE, cnt = 0;
        if (lane_pieces(ws, Y, (uint16_t)(k | ACROSS), ws->d, true, &len) != 0) {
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
        len += dist_pt(p, s0) + fabsf(xb - xa);
        p.x = xb;
        p.y = Y;
    }
    *nl = k;
    return (len + dist_pt(p, r0)) / ws->spd + ws->tk * (float)(2u * nn);
}

/* Per-cell sweep direction: each cell of the sweep at ang is laid anew
 * across it (lay() at ang + 90 degrees over the cell's band of lines, out
 * to the neighbouring lines where F goes on, cut back to half way there),
 * with ceil(w / s) lines or one or two more where that makes an even
 * number (a closed loop with a way home): the least cost wins; a cell
 * none fits keeps its pieces. Lines from nl on are free; ylo, yhi bound
 * the area across the sweep. */
static void relay(struct vigil_poly_ws *ws, float ang, uint16_t nl, float ylo, float yhi)
{
    uint16_t n0 = nl;
    for (uint16_t c = 0; c < ws->n_cell; c++) {
        uint16_t m = ws->n_ln, k0 = ws->ln[ws->cell_first[c]].lane;
        uint16_t k1 = ws->ln[ws->cell_last[c]].lane;
        float lo = k0 > 0u ? ws->ln_y[k0 - 1u] : ylo;
        float hi = k1 + 1u < n0 ? ws->ln_y[k1 + 1u] : yhi, best = INFINITY;
        float bb[6] = {lo, hi, -ws->cell_x[c][1], -ws->cell_x[c][0],
                       k0 > 0u ? 0.5f * (lo + ws->ln_y[k0]) : lo,
                       k1 + 1u < n0 ? 0.5f * (ws->ln_y[k1] + hi) : hi};
        unsigned bo = 3u;
        rotate(ws, ang + 1.5707964f); /* x' = y, y' = -x */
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
        rotate(ws, ang);
    }
}

/* Take the folds out of tour ws->t (closed): where the path turns back
 * onto the line it came along (heading change within 3 degrees of 180:
 * |u x w| <= 0.05 (-u . w)), a UAV that aims past the vertex it reaches
 * would aim behind itself and stall (see spur()). After such a vertex v,
 * a point v' = v + w n is inserted, n normal to the incoming edge, on the
 * side the outgoing edge leans to, w = c / 4, c / 8, c / 16, c / 32, then
 * the same on the other side: the first with both new legs in F (narrow
 * dead ends need the small ones): two turns of about 90 degrees
 * instead. What the moved leg no longer covers, repair (step 4) adds. */
static int unfold(struct vigil_poly_ws *ws)
{
    for (uint16_t i = 0; i + 1u < ws->n_t; i++) {
        struct vigil_pt a = ws->t[i == 0 ? ws->n_t - 2u : i - 1u], v = ws->t[i], b = ws->t[i + 1u];
        float ux = v.x - a.x, uy = v.y - a.y, wx = b.x - v.x, wy = b.y - v.y;
        float cr = ux * wy - uy * wx, dt = ux * wx + uy * wy, ul = sqrtf(ux * ux + uy * uy);
        if (!(dt < 0.0f && fabsf(cr) <= -0.05f * dt) || !(ul > 0.0f)) {
            continue;
        }
        struct vigil_pt q = v;
        bool ok = false;
        for (uint16_t m = 0; m < 8u && !ok; m++) {
            float k = ws->c * 0.25f / (float)(1u << (m & 3u)) / ul;
            k = ((cr < 0.0f) != (m >= 4u)) ? -k : k; /* n = (-uy, ux) / ul */
            q.x = v.x - k * uy;
            q.y = v.y + k * ux;
            ok = seg_free(ws, v, q) && seg_free(ws, q, b);
        }
        if (!ok) {
            continue; /* left as it is: test_poly's contract check finds it */
        }
        if (room(ws, 1u) != 0) {
            return VIGIL_ERR_LIMIT;
        }
        for (uint16_t j = ws->n_t; j > i + 1u; j--) {
            ws->t[j] = ws->t[j - 1u];
        }
        ws->t[i + 1u] = q;
        ws->n_t++;
    }
    return 0;
}

/* Fly closed-loop cell c (cell_loop) around from lane end q0 (q0 = 2 j +
 * (side ^ (j & 1)), lane j of its chain) back to it: lanes, links and the
 * way home. Returns 0, 1 when its first point cannot be reached, or a
 * code. */
static int loop(struct vigil_poly_ws *ws, uint16_t c, uint16_t q0)
{
    uint16_t n2 = 0, f = ws->cell_first[c], i = f;
    for (uint16_t g = 0; g < VIGIL_POLY_MAX_LANES && i != NONE; g++) {
        n2 = (uint16_t)(n2 + 2u);
        i = ws->ln[i].next;
    }
    i = f;
    for (uint16_t g = 0; g < q0 / 2u && ws->ln[i].next != NONE; g++) {
        i = ws->ln[i].next;
    }
    for (uint16_t k = 0; k <= n2; k++) {
        uint16_t q = (uint16_t)((q0 + k) % n2);
        if (k > 0u && (q & 1u) == 0u) {
            i = q == 0u ? f : ws->ln[i].next;
        }
        struct vigil_pt a = lane_end(ws, i, (int)((q ^ (q >> 1)) & 1u));
        /* a lane (into an odd q) is in F; a link or the way home is joined */
        int rc = ws->n_t == 0u || (k > 0u && (q & 1u)) ? push(ws, a) : join(ws, a);
        if (rc != 0) {
            return rc == VIGIL_ERR_INFEASIBLE && k == 0u ? 1 : rc;
        }
    }
    return 0;
}

/* One candidate tour of the current sweep from start cell s0: each cell
 * flown back and forth from the nearest of its four corner lane ends, or,
 * a closed loop (cell_loop), around from its nearest lane end (loop()). */
static int tour(struct vigil_poly_ws *ws, uint16_t s0)
{
    ws->n_t = 0;
    for (uint16_t c = 0; c < ws->n_cell; c++) {
        ws->cell_done[c] = 0;
    }
    uint16_t cell = s0, q0 = 0;
    int from_tail = 0, side = 0;
    for (uint16_t step = 0; step < ws->n_cell; step++) {
        if (step > 0) { /* the nearest open cell, at its nearest corner */
            struct vigil_pt p = ws->t[ws->n_t - 1u];
            float best = INFINITY;
            cell = NONE;
            for (uint16_t c = 0; c < ws->n_cell; c++) {
                if (ws->cell_done[c]) {
                    continue;
                }
                /* a loop: every lane end, e = 2 j + (side ^ (j & 1)) */
                bool lp = VIGIL_POLY_PER_CELL && ws->cell_loop[c];
                uint16_t i = ws->cell_first[c];
                for (uint16_t e = 0; e < (lp ? 2u * VIGIL_POLY_MAX_LANES : 4u); e++) {
                    int sd = lp ? (int)((e ^ (e >> 1)) & 1u) : (int)(e & 1u);
                    if (!lp) {
                        i = (e >> 1) ? ws->cell_last[c] : ws->cell_first[c];
                    } else if (e > 0u && (e & 1u) == 0u && (i = ws->ln[i].next) == NONE) {
                        break;
                    }
                    struct vigil_pt q = lane_end(ws, i, sd);
                    float d2 = sq(q.x - p.x) + sq(q.y - p.y);
                    if (d2 < best) {
                        best = d2;
                        cell = c;
                        from_tail = e >> 1;
                        side = sd;
                        q0 = e;
                    }
                }
            }
            if (cell == NONE) {
                break;
            }
        }
        ws->cell_done[cell] = 1;
        if (VIGIL_POLY_PER_CELL && ws->cell_loop[cell]) {
            int rc = loop(ws, cell, q0);
            if (rc == 1) {
                ws->cell_done[cell] = 2; /* not reachable from here */
            } else if (rc != 0) {
                return rc;
            }
            continue;
        }
        uint16_t i = from_tail ? ws->cell_last[cell] : ws->cell_first[cell];
        for (uint16_t g = 0; g < VIGIL_POLY_MAX_LANES && i != NONE; g++) {
            struct vigil_pt a = lane_end(ws, i, side), b = lane_end(ws, i, !side);
            int rc = ws->n_t == 0 ? push(ws, a) : join(ws, a);
            if (rc == VIGIL_ERR_INFEASIBLE && g == 0) {
                ws->cell_done[cell] = 2; /* not reachable from here */
                break;
            }
            if (rc != 0) {
                return rc;
            }
            rc = push(ws, b);
            if (rc != 0) {
                return rc;
            }
            side = !side;
            i = from_tail ? ws->ln[i].prev : ws->ln[i].next;
        }
    }
    for (uint16_t c = 0; c < ws->n_cell; c++) {
        if (ws->cell_done[c] != 1) {
            ws->why = "open space split by a passage narrower than 2 clearance";
            return VIGIL_ERR_INFEASIBLE;
        }
    }
    if (ws->n_t < 2u) {
        ws->why = "no lane: no point of the area is clearance from every edge";
        return VIGIL_ERR_INFEASIBLE;
    }
    int rc = join(ws, ws->t[0]);
    if (rc == 0 && ws->n_t < 3u) { /* one lane: out and back (unfolded) */
        rc = push(ws, ws->t[0]);
    }
    return rc != 0 ? rc : unfold(ws);
}

/* Is v a turn of a -> v -> b (heading change over 0.01 rad)? 1 or 0. */
static uint16_t turn_at(struct vigil_pt a, struct vigil_pt v, struct vigil_pt b)
{
    float ex = v.x - a.x, ey = v.y - a.y, fx = b.x - v.x, fy = b.y - v.y;
    float cr = ex * fy - ey * fx, dt = ex * fx + ey * fy;
    return (dt <= 0.0f || fabsf(cr) > TURN_TAN * dt) ? 1u : 0u;
}

static float measure(const struct vigil_poly_ws *ws, const struct vigil_pt *t, uint16_t n,
                     float *len, uint16_t *turns)
{
    float l = 0.0f;
    uint16_t k = 0;
    for (uint16_t i = 0; i + 1u < n; i++) {
        l += sqrtf(sq(t[i + 1u].x - t[i].x) + sq(t[i + 1u].y - t[i].y));
        k = (uint16_t)(k + turn_at(t[i == 0 ? n - 2u : i - 1u], t[i], t[i + 1u]));
    }
    *len = l;
    *turns = k;
    return l / ws->spd + ws->tk * (float)k; /* T = L / v + k x turns */
}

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
    if (!seg_free(ws, q, g)) {
        nr = route(ws, q, g);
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
        ok = seg_free(ws, f, g) && seg_free(ws, g, g2) && seg_free(ws, g2, f) &&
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
        ok = seg_free(ws, f, g1) && seg_free(ws, g1, g2) && seg_free(ws, g2, f);
    }
    if (!ok) {
        return 1;
    }
    uint32_t add = 4u + 2u * (uint32_t)nr;
    if (room(ws, add) != 0) {
        return VIGIL_ERR_LIMIT;
    }
    for (uint16_t i = (uint16_t)(ws->n_t - 1u); i > k; i--) {
        ws->t[i + add] = ws->t[i];
    }
    uint16_t at = (uint16_t)(k + 1u);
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
    ws->n_t = (uint16_t)(ws->n_t + add);
    return 0;
}

/* The least squared distance from g to tour edges idx[0 .. n) (idx NULL:
 * every edge), from best on, stopping once it is <= stop; *hit gets the
 * edge that gave it. */
static float near_d2(const struct vigil_poly_ws *ws, struct vigil_pt g, const uint16_t *idx,
                     uint16_t n, float stop, float best, uint16_t *hit)
{
    n = idx != NULL ? n : (ws->n_t > 0u ? (uint16_t)(ws->n_t - 1u) : 0u);
    for (uint16_t k = 0; k < n && best > stop; k++) {
        uint16_t i = idx != NULL ? idx[k] : k;
        float d2 = pt_seg_d2(g, ws->t[i], ws->t[i + 1u]);
        if (d2 < best) {
            best = d2;
            *hit = i;
        }
    }
    return best;
}

/* Is x within c of the tour? */
static bool covered(const struct vigil_poly_ws *ws, struct vigil_pt x)
{
    uint16_t k;
    float c2 = ws->c * ws->c;
    return near_d2(ws, x, NULL, 0, c2, INFINITY, &k) <= c2;
}

static float y_of(const struct vigil_poly_ws *ws, struct vigil_pt p)
{
    return -p.x * ws->sa + p.y * ws->ca; /* sweep frame */
}

/* A lane-end bend (step 4 of poly.h) for the uncovered sample g, at an end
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
        if (!seg_free_r(ws, gj, gj, ws->d) || covered(ws, gj)) {
            break;
        }
        jn = j;
    }
    bool ok = false;
    for (int j = jn; j >= 0 && !ok; j -= 2) { /* shorter while it does not fit */
        p->x = v.x + (l0 + (float)j * h) * ux;
        p->y = v.y + (l0 + (float)j * h) * uy;
        ok = seg_free(ws, o0, *p) && !folds(from, v, *p);
    }
    if (!ok) {
        return INFINITY;
    }
    float lam = (p->x - v.x) * ux + (p->y - v.y) * uy;
    uint16_t tv = turn_at(from, v, to);
    for (uint16_t m = 0; m < 3u; m++) {
        float ew = ws->c * (m == 0u ? 1.0f : (m == 1u ? 2.0f : 0.5f)); /* c, 2c, c/2 */
        if (!(ew < ol)) {
            break;
        }
        w->x = v.x + ew * ox;
        w->y = v.y + ew * oy;
        float yv = y_of(ws, v), yw = y_of(ws, *w);
        if ((yv < yw ? yv : yw) < y_min || folds(o0, *p, *w) || folds(*p, *w, to) ||
            !seg_free(ws, *p, *w)) {
            continue;
        }
        uint16_t tn = (uint16_t)(turn_at(from, keep ? v : *p, keep ? *p : *w) +
                                 turn_at(*p, *w, to) + (keep ? turn_at(v, *p, *w) : 0u));
        if (tn < tv) {
            return INFINITY; /* keeps the repair's lower bound (repair()) */
        }
        return (lam + sqrtf(sq(w->x - p->x) + sq(w->y - p->y)) - ew) / ws->spd +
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
    return pt_seg_d2(x, v, p) <= c2 || pt_seg_d2(x, p, w) <= c2;
}

static int bend(struct vigil_poly_ws *ws, uint16_t hit, struct vigil_pt g, struct vigil_pt ge,
                float h, float y_min, float *cost, float *y_lo)
{
    /* a run longer than c along the row: the spur's tip covers all of it,
     * so a bend must reach its end ge too */
    bool run = sq(ge.x - g.x) + sq(ge.y - g.y) > ws->c * ws->c;
    float bc = *cost;
    uint16_t bi = NONE;
    struct vigil_pt bp = g, bw = g, p, w;
    unsigned bs = 0;
    uint16_t nv = 0;
    float bd = INFINITY;
    for (uint16_t k = 1; k + 1u < ws->n_t; k++) {
        float d2 = sq(ws->t[k].x - g.x) + sq(ws->t[k].y - g.y);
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
    if (room(ws, add) != 0) {
        return VIGIL_ERR_LIMIT;
    }
    struct vigil_pt v = ws->t[bi];
    float yv = y_of(ws, v), yw = y_of(ws, bw);
    for (uint16_t j = (uint16_t)(ws->n_t + add - 1u); j > bi + add; j--) {
        ws->t[j] = ws->t[j - add];
    }
    /* path order: a -> p -> w -> b, a -> w -> p -> b, a -> v -> p -> w -> b
     * or a -> w -> p -> v -> b */
    uint16_t at = (uint16_t)(bi + ((bs == 2u) ? 1u : 0u));
    ws->t[at] = bs & 1u ? bw : bp;
    ws->t[at + 1u] = bs & 1u ? bp : bw;
    if (bs == 3u) {
        ws->t[bi + 2u] = v;
    }
    ws->n_t = (uint16_t)(ws->n_t + add);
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
    (void)measure(ws, ws->t, ws->n_t, &l, &k);
    return l;
}

/* Step 4 of poly.h on ws->t, with the grid in the sweep frame of the last
 * sweep() (rows along the lanes, so a row meets few segments).
 * Returns 0, a code, or 1 when the repaired tour cannot cost less than
 * limit: L / v + k x the tour's turns before repair is a lower bound of
 * its time cost (spurs and bends only lengthen it and add turns). */
static int repair(struct vigil_poly_ws *ws, float limit, uint16_t *spurs, uint16_t *bends,
                  uint16_t *rescans, float *a_uncov, float *hs)
{
    float len0;
    uint16_t turns0;
    (void)measure(ws, ws->t, ws->n_t, &len0, &turns0);
    float tk0 = ws->tk * (float)turns0;
    float bx[4];
    bbox(ws->r, ws->first[1], bx);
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
        int rc = lane_pieces(ws, Y, 0, 0.0f, true, &len);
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
            struct vigil_pt g = unrot(ws, X, Y);
            if (hit + 1u < ws->n_t && pt_seg_d2(g, ws->t[hit], ws->t[hit + 1u]) <= c2) {
                continue;
            }
            float best = near_d2(ws, g, ws->row, nr, c2, INFINITY, &hit);
            if (best <= c2) {
                continue;
            }
            if (ws->no_repair || !seg_free_r(ws, g, g, ws->d)) {
                unc++; /* not repaired, or clearance forbids reaching it */
                ring[iy & 15u]++;
                continue;
            }
            /* the nearest point q of the whole path */
            (void)near_d2(ws, g, NULL, 0, -1.0f, best, &hit);
            struct vigil_pt a = ws->t[hit], b = ws->t[hit + 1u];
            struct vigil_pt q = closest(g, a, b);
            /* a spur from q costs about 2 |qg| and four turns; from an end
             * of the edge (already a turn) 2 |vg| and three: the cheaper */
            float tq = 2.0f * sqrtf(sq(g.x - q.x) + sq(g.y - q.y)) / ws->spd + 4.0f * ws->tk;
            for (uint16_t e = 0; e < 2u; e++) {
                struct vigil_pt vv = e ? b : a;
                float tv = 2.0f * sqrtf(sq(g.x - vv.x) + sq(g.y - vv.y)) / ws->spd + 3.0f * ws->tk;
                if (tv < tq && seg_free(ws, vv, g)) {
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
                struct vigil_pt g2 = unrot(ws, X2, Y);
                uint16_t k2;
                if (near_d2(ws, g2, ws->row, nr, c2, INFINITY, &k2) <= c2) {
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
    int rc = unfold(ws);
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
    rotate(ws, 0.0f);
    uint16_t n = ws->first[ws->n_poly];
    for (uint16_t i = 0; i < n; i++) {
        ws->ys[i] = ws->v[i].y;
    }
    sort_f(ws->ys, n);
    float a = 0.0f;
    const float g = 0.2113248654f; /* (1 - 1/sqrt 3) / 2 */
    for (uint16_t i = 0; i + 1u < n; i++) {
        float y0 = ws->ys[i], y1 = ws->ys[i + 1u], l0, l1;
        if (!(y1 > y0) || y1 < ws->bb[0][1] || y0 > ws->bb[0][3]) {
            continue;
        }
        (void)lane_pieces(ws, y0 + g * (y1 - y0), 0, 0.0f, false, &l0);
        (void)lane_pieces(ws, y1 - g * (y1 - y0), 0, 0.0f, false, &l1);
        a += 0.5f * (l0 + l1) * (y1 - y0);
    }
    return a;
}

static int prepare(const struct vigil_poly_cfg *cfg, struct vigil_poly_ws *ws)
{
    if (cfg->area == NULL || (cfg->n_obst > 0 && (cfg->obst == NULL || cfg->obst_n == NULL))) {
        ws->why = "NULL area or obstacle array";
        return VIGIL_ERR_INVAL;
    }
    float nums[7] = {cfg->z, cfg->theta, cfg->a_max, cfg->overlap, cfg->clearance,
                     cfg->speed, cfg->turn_s};
    for (int i = 0; i < 7; i++) {
        if (!isfinite(nums[i])) {
            ws->why = "non-finite z, theta, a_max, overlap, clearance, speed or turn_s";
            return VIGIL_ERR_NONFINITE;
        }
    }
    if (cfg->n_obst > VIGIL_POLY_MAX_OBST) {
        ws->why = "more obstacles than VIGIL_POLY_MAX_OBST";
        return VIGIL_ERR_LIMIT;
    }
    if (cfg->n_area > VIGIL_POLY_MAX_VERTS) {
        ws->why = "area: more vertices than VIGIL_POLY_MAX_VERTS";
        return VIGIL_ERR_LIMIT;
    }
    if (!finite_pts(cfg->area, cfg->n_area)) {
        ws->why = "area: non-finite vertex";
        return VIGIL_ERR_NONFINITE;
    }
    uint32_t tot = cfg->n_area;
    for (uint16_t i = 0; i < cfg->n_obst; i++) {
        if (cfg->obst_n[i] > VIGIL_POLY_MAX_VERTS) {
            ws->why = "obstacle: more vertices than VIGIL_POLY_MAX_VERTS";
            return VIGIL_ERR_LIMIT;
        }
        tot += cfg->obst_n[i];
    }
    if (tot > VIGIL_POLY_MAX_TOTAL) {
        ws->why = "more vertices in all than VIGIL_POLY_MAX_TOTAL";
        return VIGIL_ERR_LIMIT;
    }
    if (!finite_pts(cfg->obst, (uint16_t)(tot - cfg->n_area))) {
        ws->why = "obstacle: non-finite vertex";
        return VIGIL_ERR_NONFINITE;
    }
    if (!(cfg->theta > 0.0f && cfg->theta < 1.5707963f) || cfg->a_max < 0.0f) {
        ws->why = "theta outside (0, pi/2) or a_max < 0";
        return VIGIL_ERR_RANGE;
    }
    if (!(cfg->overlap >= 0.0f && cfg->overlap <= 0.9f)) {
        ws->why = "overlap outside [0, 0.9]";
        return VIGIL_ERR_RANGE;
    }
    if (cfg->clearance < 0.0f || !(cfg->speed > 0.0f) || cfg->turn_s < 0.0f) {
        ws->why = "clearance < 0, speed <= 0 or turn_s < 0";
        return VIGIL_ERR_RANGE;
    }
    /* extent and tolerance, from the area in the local frame */
    struct vigil_pt o = cfg->area[0];
    float ext = 0.0f;
    for (uint16_t i = 0; i < cfg->n_area; i++) {
        float dx = fabsf(cfg->area[i].x - o.x), dy = fabsf(cfg->area[i].y - o.y);
        ext = dx > ext ? dx : ext;
        ext = dy > ext ? dy : ext;
    }
    if (!(ext <= VIGIL_POLY_MAX_EXTENT)) {
        ws->why = "area wider than VIGIL_POLY_MAX_EXTENT";
        return VIGIL_ERR_RANGE;
    }
    ws->ext = ext;
    ws->tol = 1e-5f * ext > 1e-5f ? 1e-5f * ext : 1e-5f;
    float m = 8.0f * ws->tol;
    ws->d = cfg->clearance + m;
    ws->dpred = cfg->clearance + 0.5f * m;
    ws->n_poly = 0;
    ws->first[0] = 0;
    int rc = add_poly(ws, cfg->area, cfg->n_area, o, 0);
    uint16_t at = 0;
    for (uint16_t i = 0; rc == 0 && i < cfg->n_obst; i++) {
        rc = add_poly(ws, cfg->obst + at, cfg->obst_n[i], o, 1);
        at = (uint16_t)(at + cfg->obst_n[i]);
    }
    if (rc != 0) {
        return rc;
    }
    for (uint16_t p = 1; p < ws->n_poly; p++) { /* reach of each obstacle */
        ws->bb[p][0] -= ws->d;
        ws->bb[p][1] -= ws->d;
        ws->bb[p][2] += ws->d;
        ws->bb[p][3] += ws->d;
    }
    /* c(z) = z tan(theta) on 0 < z <= a_max (eq. 3) */
    float c = cfg->z > 0.0f && cfg->z <= cfg->a_max ? cfg->z * tanf(cfg->theta) : 0.0f;
    if (!(c > 0.0f)) {
        ws->why = "c(z) = 0: z <= 0 or z > a_max";
        return VIGIL_ERR_INFEASIBLE;
    }
    if (!(c <= VIGIL_POLY_MAX_EXTENT)) {
        ws->why = "c(z) larger than VIGIL_POLY_MAX_EXTENT (z tan theta overflows)";
        return VIGIL_ERR_RANGE;
    }
    ws->c = c;
    ws->s = 2.0f * c * (1.0f - cfg->overlap); /* lanes 2c(1 - overlap) apart */
    ws->spd = cfg->speed;
    ws->tk = cfg->turn_s;
    ws->no_repair = cfg->no_repair != 0u;
    return build_graph(ws);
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

int vigil_poly_plan(const struct vigil_poly_cfg *cfg, struct vigil_poly_ws *ws,
                    struct vigil_path *out, struct vigil_poly_stats *stats)
{
    if (ws == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (cfg == NULL || out == NULL) {
        ws->why = "NULL cfg or out";
        return VIGIL_ERR_INVAL;
    }
    ws->why = "ok";
    int rc = prepare(cfg, ws);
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
            add_angle(ws, atan2f(ws->v[j].y - ws->v[i].y, ws->v[j].x - ws->v[i].x), &na,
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
        rc = sweep(ws, ws->ang[a], false);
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
            int r2 = tour(ws, starts[s]);
            if (r2 == 0) {
                float len;
                uint16_t turns;
                float tc = measure(ws, ws->t, ws->n_t, &len, &turns);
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
        /* the same direction with a sweep direction per cell, from the
         * first, middle and last cell */
        if (VIGIL_POLY_PER_CELL && rc == 0 && pass < na && sweep(ws, ws->ang[a], true) == 0) {
            for (uint16_t s = 0; s < VIGIL_POLY_STARTS; s++) {
                uint16_t s2 =
                    (uint16_t)((uint32_t)(ws->n_cell - 1u) * s / (VIGIL_POLY_STARTS - 1u));
                if (tour(ws, s2) == 0) {
                    float len;
                    uint16_t turns;
                    keep_candidate(ws, measure(ws, ws->t, ws->n_t, &len, &turns),
                                   (uint16_t)(a | ACROSS), s2);
                }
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
        rc = sweep(ws, ws->ang[ws->cand_a[k] & ~ACROSS], (ws->cand_a[k] & ACROSS) != 0u);
        rc = rc != 0 ? rc : tour(ws, ws->cand_s[k]);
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
        float tc = measure(ws, ws->t, ws->n_t, &len, &turns);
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
        float tc = measure(ws, out->pt, out->n, &len, &turns);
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

const char *vigil_poly_why(const struct vigil_poly_ws *ws)
{
    return ws == NULL || ws->why == NULL ? "NULL workspace" : ws->why;
}
