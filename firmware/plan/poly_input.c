/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/plan/poly_input.c - the polygon planner's input: validation, preparation,
 * the open-space predicate and the routing graph.
 */
#include <math.h>
#include <stddef.h>
#include "vigil/err.h"
#include "plan_int.h"

/* ---- the open-space predicate -------------------------------------------- */

/* Is the closed segment a-b in F (shrunk by m/2): at least dpred from every
 * edge, inside the area, outside every obstacle? a == b tests a point. */
bool vigil_pl_open_r(const struct vigil_poly_ws *ws, struct vigil_pt a,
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
            if (vigil_geom_seg_d2(a, b, e0, e1) < r2) {
                return false;
            }
        }
    }
    /* no edge within r: the segment lies wholly on one side of each */
    struct vigil_pt m = {0.5f * (a.x + b.x), 0.5f * (a.y + b.y)};
    if (!vigil_geom_inside(ws->v, ws->first[0], ws->first[1], m)) {
        return false;
    }
    for (uint16_t p = 1; p < ws->n_poly; p++) {
        const float *bb = ws->bb[p];
        if (m.x < bb[0] || m.x > bb[2] || m.y < bb[1] || m.y > bb[3]) {
            continue;
        }
        if (vigil_geom_inside(ws->v, ws->first[p], ws->first[p + 1], m)) {
            return false;
        }
    }
    return true;
}

bool vigil_pl_open(const struct vigil_poly_ws *ws, struct vigil_pt a,
                   struct vigil_pt b)
{
    return vigil_pl_open_r(ws, a, b, ws->dpred);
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
            if (vigil_geom_dist2(a, b) <= t2) {
                *why = "two vertices coincide";
                return VIGIL_ERR_POLY_DUP;
            }
        }
    }
    a2 = vigil_geom_area2(q, n, o, &per);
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
            if (vigil_geom_seg_d2(a, b, rel(q, j, o), rel(q, j1, o)) <= t2) {
                *why = "two edges cross or touch";
                return VIGIL_ERR_POLY_SELF;
            }
        }
    }
    *area2 = a2;
    return 0;
}

int vigil_plan_check_poly(const struct vigil_pt *p, uint16_t n, const char **why)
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
        vigil_geom_bbox(p, n > 0 ? n : 1u, b); /* n = 0: check_poly refuses it */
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
    vigil_geom_bbox(q, n, ws->bb[ws->n_poly]);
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
            float cr = vigil_geom_orient(a, v, b);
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
            if (!vigil_pl_open(ws, nd, nd)) {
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
            bool f = j < i && vigil_pl_open(ws, ws->node[i], ws->node[j]);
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
    VIGIL_PL_ROUTE_INIT(&ws->rt, ws, ws->n_node);
    return 0;
}

int vigil_pl_poly_prepare(const struct vigil_plan_cfg *cfg, struct vigil_poly_ws *ws)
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
    float c = cfg->z > 0.0f && cfg->z <= cfg->a_max ? cfg->z * vigil_tanf(cfg->theta) : 0.0f;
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
