/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Distributed patrolling with one-to-one segment division.
 * The reconstruction of Algorithms 1 and 2 and every choice the paper
 * leaves open are written down in include/vigil/patrol.h.
 */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "vigil/patrol.h"
#include "vigil/err.h"
#include "patrol_meet.h"

static float clampf(float x, float lo, float hi)
{
    return fminf(fmaxf(x, lo), hi);
}

/* Left/right order of a pair, evaluated identically by both sides: segment
 * midpoint, then position, then id. Returns 1 if x is left of y. */
static int is_left(const struct vigil_patrol_view *x, const struct vigil_patrol_view *y)
{
    float mx = x->a + x->b, my = y->a + y->b;
    if (mx != my) {
        return mx < my;
    }
    if (x->s != y->s) {
        return x->s < y->s;
    }
    return x->id < y->id;
}

int vigil_patrol_divide(const struct vigil_patrol_view *self,
                        const struct vigil_patrol_view *peer, float *a, float *b)
{
    VIGIL_ASSERT(self != NULL && peer != NULL && a != NULL && b != NULL);
    int left = is_left(self, peer);
    const struct vigil_patrol_view *l = left ? self : peer;
    const struct vigil_patrol_view *r = left ? peer : self;
    /* Algorithm 2 on the union [A, B], gap included, in canonical order so
     * that both robots compute the same m bit for bit. */
    float lo = fminf(l->a, r->a), hi = fmaxf(l->b, r->b);
    float m = lo + (hi - lo) * (l->vmax / (l->vmax + r->vmax));
    m = clampf(m, lo, hi);
    if (left) {
        *a = lo;
        *b = m;
    } else {
        *a = m;
        *b = hi;
    }
    return left;
}

int vigil_patrol_init(struct vigil_patrol *p, const struct vigil_patrol_cfg *cfg,
                      float s0, int8_t dir0)
{
    if (p == NULL || cfg == NULL) {
        return VIGIL_ERR_INVAL;
    }
    /* x * 0 is 0 for a finite x, NaN otherwise: one test for all five */
    if (!isfinite(cfg->length * 0.0f + cfg->vmax * 0.0f + cfg->contact_span * 0.0f +
                  cfg->end_tol * 0.0f + s0 * 0.0f)) {
        return VIGIL_ERR_NONFINITE;
    }
    if (cfg->id == 0u || cfg->id == 0xFFFFu) {
        return VIGIL_ERR_ID;
    }
    if (!(cfg->length > 0.0f) || !(cfg->vmax > 0.0f) || cfg->vmax > VIGIL_SPEED_MAX ||
        !(cfg->contact_span > 0.0f) || cfg->end_tol < 0.0f ||
        cfg->end_tol > 0.25f * cfg->length ||
        (cfg->mode != VIGIL_DIV_PAPER && cfg->mode != VIGIL_DIV_FAST) ||
        (dir0 != 1 && dir0 != -1)) {
        return VIGIL_ERR_RANGE;
    }
    const struct vigil_patrol_cfg c = *cfg; /* cfg may point into *p */
    memset(p, 0, sizeof *p);
    p->cfg = c;
    float s = clampf(s0, 0.0f, c.length);
    p->me.s = s;
    p->me.a = s;
    p->me.b = s;
    p->me.vmax = c.vmax;
    p->me.id = c.id;
    p->me.dir = dir0;
    p->turn_at = -1.0f;
    return VIGIL_OK;
}

/* Fast mode: segment straight from the coordination variables. */
static void fast_bounds(const struct vigil_patrol *p, float *a, float *b)
{
    float total = p->me.vl + p->me.vmax + p->me.vr;
    float L = p->cfg.length;
    *a = clampf(L * p->me.vl / total, 0.0f, L);
    *b = clampf(L * (p->me.vl + p->me.vmax) / total, *a, L);
}

/* Fast mode with both sides known: the segment follows from the
 * coordination variables alone. */
static int exact(const struct vigil_patrol *p)
{
    const uint8_t both = VIGIL_PATROL_KNOWN_LEFT | VIGIL_PATROL_KNOWN_RIGHT;
    return p->cfg.mode == VIGIL_DIV_FAST && (p->me.flags & both) == both;
}

static void fast_segment(struct vigil_patrol *p)
{
    if (exact(p)) {
        fast_bounds(p, &p->me.a, &p->me.b);
    }
}

/* Coordination variables of one side after hearing the neighbour on that
 * side. A neighbour that knows its far side gives the exact chain. One that
 * does not (it has just joined, and has not yet met anyone beyond) is
 * assumed to sit between us and the chain we already knew, unless it is the
 * very neighbour we knew, whose speed our estimate already holds. */
static void learn_side(float *v, uint16_t *n, uint16_t *nb_id, uint8_t bit,
                       uint8_t *flags, const struct vigil_patrol_view *peer,
                       float peer_v, uint16_t peer_n)
{
    float base_v = peer_v;
    unsigned base_n = peer_n;
    if ((peer->flags & bit) != 0u) {
        *flags |= bit;
    } else if (*nb_id != peer->id) {
        base_v = *v;
        base_n = *n;
    } else {
        *nb_id = peer->id;
        return;
    }
    *n = (uint16_t)(base_n + 1u); /* at most VIGIL_TEAM_MAX: cap_side follows */
    *v = peer->vmax + base_v;
    *nb_id = peer->id;
}

/* Keep the side just learned within what our own beacon may carry
 * (nl + nr < VIGIL_TEAM_MAX, v <= n x VIGIL_SPEED_MAX) whatever the other
 * side holds, so that no beacon we accept can make ours unencodable. */
static void cap_side(float *v, uint16_t *n, uint16_t other)
{
    unsigned room = VIGIL_TEAM_MAX - 1u - other; /* other < VIGIL_TEAM_MAX */
    if (*n > room) {
        *n = (uint16_t)room;
    }
    *v = fminf(*v, (float)*n * VIGIL_SPEED_MAX);
}

int8_t vigil_patrol_advance(struct vigil_patrol *p, float s)
{
    VIGIL_ASSERT(p != NULL);
    if (!isfinite(s)) {
        return p->me.dir;
    }
    struct vigil_patrol_view *me = &p->me;
    const float L = p->cfg.length;
    s = clampf(s, 0.0f, L);
    me->s = s;
    /* Everything below concerns the side the robot is heading to: its
     * segment end, its coordination variables, its neighbour. */
    int right = me->dir > 0;
    float d = (float)me->dir;
    float *end = right ? &me->b : &me->a;
    float *v = right ? &me->vr : &me->vl;
    uint16_t *n = right ? &me->nr : &me->nl;
    uint8_t bit = right ? VIGIL_PATROL_KNOWN_RIGHT : VIGIL_PATROL_KNOWN_LEFT;
    float past = (s - *end) * d; /* > 0: beyond that end of the segment */
    if (!exact(p)) {
        /* Ground covered past one's own segment end is claimed as it is
         * flown (the path-end rule a = 0 / b = L, applied everywhere):
         * without it a robot exploring towards a path end is "outside its
         * segment" at the next contact and gets turned back before it
         * gets there. */
        if (past > 0.0f) {
            *end = s;
        }
    } else if (p->turn_at < 0.0f && past > 2.0f * (me->b - me->a)) {
        /* Fast mode: a side learned from a neighbour lapses when the
         * robot, with no turn planned, flies on past that end of its
         * segment by more than twice the segment's length (an honest
         * neighbour on a converged team sweeps in the same period and is
         * met well before that; one length was measured to slow honest
         * joins past 2 N L / sum v, three to leave forged counts in
         * place). The side is re-learnt at the next contact with a
         * neighbour that knows it, or at the path end; until then the
         * robot divides one to one and claims the ground it flies.
         * Without this, counts forged into a side and then taught back and
         * forth between neighbours whose order flips (each the other's
         * informant on both sides: counting to infinity) never die out,
         * and the segments they give, squeezed against a path end, keep
         * those robots away from the honest chain. (Only an exact robot
         * can be beyond its end here: any other has just claimed it.) */
        me->flags &= (uint8_t)~bit;
        *v = 0.0f;
        *n = 0u;
        *(right ? &p->right_id : &p->left_id) = 0u;
    }
    if (right ? s >= L - p->cfg.end_tol : s <= p->cfg.end_tol) {
        /* a path end: claim up to it, turn, and know that side exactly */
        *end = right ? L : 0.0f;
        *v = 0.0f;
        *n = 0u;
        me->flags |= bit;
        me->dir = (int8_t)-me->dir;
        p->turn_at = -1.0f;
        fast_segment(p);
    } else if (p->turn_at >= 0.0f && (s - p->turn_at) * d >= 0.0f) {
        me->dir = p->turn_dir;
        p->turn_at = -1.0f;
    }
    return me->dir;
}

/* Motion after a division: into the new segment if outside it; on to the
 * common endpoint m and turn there if heading for it; otherwise unchanged
 * (never turned back). */
static void after_division(struct vigil_patrol *p, int left)
{
    float s = p->me.s;
    if (s < p->me.a) {
        p->me.dir = 1;
        p->turn_at = -1.0f;
    } else if (s > p->me.b) {
        p->me.dir = -1;
        p->turn_at = -1.0f;
    } else if (left && p->me.dir > 0) {
        p->turn_at = p->me.b;
        p->turn_dir = -1;
    } else if (!left && p->me.dir < 0) {
        p->turn_at = p->me.a;
        p->turn_dir = 1;
    } else {
        p->turn_at = -1.0f;
    }
}

int vigil_patrol_contact(struct vigil_patrol *p, const struct vigil_patrol_view *peer)
{
    if (p == NULL || peer == NULL) {
        return VIGIL_ERR_INVAL;
    }
    /* The one validator of a neighbour's view is the beacon's (wire.h):
     * the view goes through it as the beacon it would arrive in, on our
     * path length, and comes back clamped within the tolerance. */
    struct vigil_beacon b;
    memset(&b, 0, sizeof b);
    b.path_len = p->cfg.length;
    memcpy(&b.s, &peer->s, VIGIL_PATROL_VIEW_SPAN);
    b.dir = peer->dir;
    b.flags = peer->flags;
    int rc = vigil_beacon_validate(&b);
    if (rc < 0) {
        return rc;
    }
    if (peer->id == VIGIL_SENDER_NONE || peer->id == VIGIL_SENDER_BROADCAST ||
        peer->id == p->me.id) {
        return VIGIL_ERR_ID;
    }
    struct vigil_patrol_view v = *peer;
    memcpy(&v.s, &b.s, VIGIL_PATROL_VIEW_SPAN);
    return vigil_patrol_meet(p, &v);
}

int vigil_patrol_meet(struct vigil_patrol *p, const struct vigil_patrol_view *peer)
{
    if (fabsf(peer->s - p->me.s) > p->cfg.contact_span ||
        (p->me.flags & VIGIL_PATROL_LEAVING) != 0u) {
        /* folded lane or the two path ends, or we are the one leaving (a
         * leaving robot hands over and takes nothing): information only */
        return 0;
    }
    float a, b;
    int left = vigil_patrol_divide(&p->me, peer, &a, &b);
    int leaving = (peer->flags & VIGIL_PATROL_LEAVING) != 0u;
    if (leaving) {
        /* hand-over: take the leaving robot's segment whole */
        a = fminf(p->me.a, peer->a);
        b = fmaxf(p->me.b, peer->b);
    }
    /* coordination variables of the side the peer is on */
    uint8_t bit = left ? VIGIL_PATROL_KNOWN_RIGHT : VIGIL_PATROL_KNOWN_LEFT;
    float *v = left ? &p->me.vr : &p->me.vl;
    uint16_t *n = left ? &p->me.nr : &p->me.nl;
    uint16_t *nb = left ? &p->right_id : &p->left_id;
    float peer_v = left ? peer->vr : peer->vl;
    uint16_t peer_n = left ? peer->nr : peer->nl;
    if (leaving) {
        /* the leaving robot's far side becomes ours */
        *v = peer_v;
        *n = peer_n;
        p->me.flags = (uint8_t)((p->me.flags & ~bit) | (peer->flags & bit));
        *nb = 0u;
    } else {
        learn_side(v, n, nb, bit, &p->me.flags, peer, peer_v, peer_n);
    }
    cap_side(v, n, left ? p->me.nl : p->me.nr);
    p->me.a = a;
    p->me.b = b;
    fast_segment(p);
    if (!leaving) {
        after_division(p, left);
    }
    return 1;
}

void vigil_patrol_view(const struct vigil_patrol *p, struct vigil_patrol_view *out)
{
    VIGIL_ASSERT(p != NULL && out != NULL);
    *out = p->me;
}

int vigil_patrol_set_speed(struct vigil_patrol *p, float vmax)
{
    VIGIL_ASSERT(p != NULL);
    if (!(vmax > 0.0f && vmax <= VIGIL_SPEED_MAX)) { /* NaN fails both */
        return VIGIL_ERR_RANGE;
    }
    p->cfg.vmax = vmax;
    p->me.vmax = vmax;
    return VIGIL_OK;
}

void vigil_patrol_leave(struct vigil_patrol *p)
{
    VIGIL_ASSERT(p != NULL);
    p->me.flags |= VIGIL_PATROL_LEAVING;
}
