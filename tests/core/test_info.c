/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tests for firmware/info.c: the join laws (idempotent, commutative,
 * associative) over seeded random states, full tables included, against a
 * brute-force reference join; the event winner and full-table policy; and
 * chunked transport under loss, duplication and reordering.
 */
#include "vt.h"
#include "vigil/info.h"
#include "vigil/rng.h"

/* ---- helpers ---------------------------------------------------------------- */

static uint32_t bits(float f)
{
    uint32_t u;
    memcpy(&u, &f, 4);
    return u;
}

/* Brute-force fusion of k states in order, written independently of
 * info.c: v is the element-wise max; events are taken state by state in
 * id order, the first sighting of an id heard wins, and an id that finds
 * the table full is refused; the table is in the order heard. */
static void ref_join(const struct vigil_info *const *in, unsigned k,
                     struct vigil_info *out)
{
    struct vigil_info r;
    memset(&r, 0, sizeof r);
    for (unsigned s = 0; s < k; s++) {
        for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
            if (in[s]->v[i] > r.v[i]) {
                r.v[i] = in[s]->v[i];
            }
        }
        for (unsigned i = 0; i < in[s]->n_ev; i++) {
            const struct vigil_event *e = &in[s]->ev[i];
            unsigned j = 0;
            while (j < r.n_ev && r.ev[j].id != e->id) {
                j++;
            }
            if (j == r.n_ev && r.n_ev < VIGIL_EVENT_MAX) {
                r.ev[r.n_ev++] = *e;
            }
        }
    }
    memcpy(out, &r, sizeof r);
}

/* The representation invariant: ids distinct, tail zeroed. */
static void assert_canonical(const struct vigil_info *a)
{
    assert_true(a->n_ev <= VIGIL_EVENT_MAX);
    for (unsigned i = 0; i < a->n_ev; i++) {
        for (unsigned j = 0; j < i; j++) {
            assert_true(a->ev[j].id != a->ev[i].id);
        }
    }
    static const struct vigil_event zero;
    for (unsigned i = a->n_ev; i < VIGIL_EVENT_MAX; i++) {
        assert_memory_equal(&a->ev[i], &zero, sizeof zero);
    }
}

static void assert_same(const struct vigil_info *a, const struct vigil_info *b)
{
    assert_memory_equal(a->v, b->v, sizeof a->v);
    assert_int_equal(a->n_ev, b->n_ev);
    assert_memory_equal(a->ev, b->ev, sizeof a->ev);
}

/* Same vector and the same set of events, in any order. */
static void assert_same_set(const struct vigil_info *a, const struct vigil_info *b)
{
    assert_memory_equal(a->v, b->v, sizeof a->v);
    assert_int_equal(a->n_ev, b->n_ev);
    for (unsigned i = 0; i < a->n_ev; i++) {
        unsigned j = 0;
        while (j < b->n_ev && memcmp(&a->ev[i], &b->ev[j], sizeof a->ev[i]) != 0) {
            j++;
        }
        assert_true(j < b->n_ev);
    }
}

/* A random event: ids from a small range so that states collide on ids and
 * tables overflow; times, senders and positions from small ranges so that
 * every tie-break level gets exercised. */
static struct vigil_event rand_event(struct vigil_rng *r, unsigned id_range)
{
    struct vigil_event e;
    e.id = (uint16_t)vigil_rng_below(r, id_range);
    e.by = (uint16_t)(1 + vigil_rng_below(r, 3));
    e.t_ms = vigil_rng_below(r, 4);
    e.x = (float)vigil_rng_below(r, 3) - 1.0f;
    e.y = vigil_rng_unit(r) < 0.5f ? 0.0f : -0.0f;
    e.life = 0u;
    if (vigil_rng_below(r, 4) == 0) {
        e.x = 1000.0f * vigil_rng_unit(r);
        e.t_ms = vigil_rng_next(r);
    }
    return e;
}

static void rand_state(struct vigil_rng *r, struct vigil_info *a)
{
    vigil_info_init(a);
    unsigned density = vigil_rng_below(r, 4);
    for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
        if (vigil_rng_below(r, 4) < density) {
            a->v[i] = (uint8_t)vigil_rng_below(r, 256);
        }
    }
    unsigned id_range = 1 + vigil_rng_below(r, 3 * VIGIL_EVENT_MAX);
    unsigned n = vigil_rng_below(r, 3 * VIGIL_EVENT_MAX);
    for (unsigned k = 0; k < n; k++) {
        struct vigil_event e = rand_event(r, id_range);
        int rc = vigil_info_note(a, &e);
        assert_true(rc == 0 || rc == 1 || rc == VIGIL_ERR_NOSPC);
    }
    assert_canonical(a);
}

/* The one sighting of each id in a team without conflicting reports. */
static struct vigil_event pool_event(uint16_t id)
{
    struct vigil_event e = {id, (uint16_t)(1 + id % 5), 1000u * id, (float)id, -(float)id, 0u};
    return e;
}

/* A random state drawn from the pool: at most `most` events. */
static void pool_state(struct vigil_rng *r, struct vigil_info *a, unsigned id_range,
                       unsigned most)
{
    vigil_info_init(a);
    for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
        if (vigil_rng_below(r, 3) == 0) {
            a->v[i] = (uint8_t)vigil_rng_below(r, 256);
        }
    }
    unsigned n = vigil_rng_below(r, most + 1);
    for (unsigned k = 0; k < n; k++) {
        struct vigil_event e = pool_event((uint16_t)vigil_rng_below(r, id_range));
        assert_true(vigil_info_note(a, &e) >= 0);
    }
    assert_canonical(a);
}

static struct vigil_info join2(const struct vigil_info *a, const struct vigil_info *b)
{
    struct vigil_info t = *a;
    vigil_info_fuse(&t, b);
    return t;
}

/* ---- laws -------------------------------------------------------------------- */

static void fusion_laws_random(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 20260101u, 1u);
    unsigned full = 0;
    for (int iter = 0; iter < 1500; iter++) {
        struct vigil_info a, b, c, ref;
        rand_state(&r, &a);
        rand_state(&r, &b);
        rand_state(&r, &c);
        full += (a.n_ev == VIGIL_EVENT_MAX) + (b.n_ev == VIGIL_EVENT_MAX);

        /* idempotent: a fused with a is a, also through a distinct copy */
        struct vigil_info aa = join2(&a, &a);
        assert_same(&aa, &a);
        struct vigil_info self = a;
        vigil_info_fuse(&self, &self);
        assert_same(&self, &a);

        /* any states, full and conflicting ones included: fusion is the
         * reference "first heard wins, full refuses", and absorbing */
        struct vigil_info ab = join2(&a, &b), ab_c = join2(&ab, &c);
        const struct vigil_info *p3[3] = {&a, &b, &c};
        ref_join(p3, 3, &ref);
        assert_same(&ab_c, &ref);
        assert_canonical(&ab_c);
        struct vigil_info again = join2(&ab_c, &b);
        assert_same(&again, &ab_c);
        for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
            assert_true(ab_c.v[i] >= a.v[i] && ab_c.v[i] >= b.v[i] &&
                        ab_c.v[i] >= c.v[i]);
        }

        /* states that agree on every sighting and fit one table together:
         * fusion is a join (commutative, associative) up to the order in
         * which the table heard them */
        pool_state(&r, &a, VIGIL_EVENT_MAX, VIGIL_EVENT_MAX / 2);
        pool_state(&r, &b, VIGIL_EVENT_MAX, VIGIL_EVENT_MAX / 2);
        pool_state(&r, &c, VIGIL_EVENT_MAX, VIGIL_EVENT_MAX / 2);
        ab = join2(&a, &b);
        struct vigil_info ba = join2(&b, &a);
        assert_same_set(&ab, &ba);
        ab_c = join2(&ab, &c);
        struct vigil_info bc = join2(&b, &c);
        struct vigil_info a_bc = join2(&a, &bc);
        assert_same_set(&ab_c, &a_bc);
    }
    /* the random states must really exercise full tables */
    assert_true(full > 500);
}

static void fusion_full_tables_refuse(void **state)
{
    (void)state;
    /* a full table takes no new id by fusion, whatever its sighting */
    struct vigil_rng r;
    vigil_rng_seed(&r, 77u, 3u);
    for (int iter = 0; iter < 1000; iter++) {
        struct vigil_info s[2];
        for (unsigned k = 0; k < 2; k++) {
            vigil_info_init(&s[k]);
            for (unsigned guard = 0; s[k].n_ev < VIGIL_EVENT_MAX && guard < 1000; guard++) {
                struct vigil_event e = rand_event(&r, 4 * VIGIL_EVENT_MAX);
                assert_true(vigil_info_note(&s[k], &e) >= 0);
            }
            assert_int_equal(s[k].n_ev, VIGIL_EVENT_MAX);
        }
        struct vigil_info t = join2(&s[0], &s[1]);
        assert_memory_equal(t.ev, s[0].ev, sizeof t.ev);
    }
}

/* ---- events ------------------------------------------------------------------- */

static void note_and_knows(void **state)
{
    (void)state;
    struct vigil_info a, keep;
    vigil_info_init(&a);
    struct vigil_event e = {42, 3, 1000, 1.0f, 2.0f, 0u};
    assert_int_equal(vigil_info_knows(&a, 42), 0);
    assert_int_equal(vigil_info_note(&a, &e), 1);
    assert_int_equal(vigil_info_knows(&a, 42), 1);
    assert_int_equal(vigil_info_knows(&a, 43), 0);
    assert_int_equal(vigil_info_note(&a, &e), 0);
    keep = a;
    struct vigil_event bad = e;
    bad.by = 0;
    assert_int_equal(vigil_info_note(&a, &bad), VIGIL_ERR_ID);
    bad.by = 0xFFFF;
    assert_int_equal(vigil_info_note(&a, &bad), VIGIL_ERR_ID);
    bad = e;
    bad.id = 7;
    bad.x = NAN;
    assert_int_equal(vigil_info_note(&a, &bad), VIGIL_ERR_NONFINITE);
    bad.x = 0.0f;
    bad.y = -INFINITY;
    assert_int_equal(vigil_info_note(&a, &bad), VIGIL_ERR_NONFINITE);
    assert_int_equal(vigil_info_note(NULL, &e), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_info_note(&a, NULL), VIGIL_ERR_INVAL);
    assert_memory_equal(&a, &keep, sizeof a);
}

static size_t make_chunk(const struct vigil_info *s, unsigned off, unsigned cnt,
                         unsigned e0, unsigned nev, uint8_t *buf);

/* INFO poisoning: a heard sighting with an earlier time must not replace
 * the real one (same id, t = 0, x = -999 would move it), and forged chunks
 * with ids 0xFFF8..0xFFFF must neither evict real events nor make the
 * UAV's own detections fail with NOSPC. */
static void forged_events_cannot_move_or_evict_real_ones(void **state)
{
    (void)state;
    struct vigil_info a, forged;
    uint8_t buf[VIGIL_INFO_CHUNK_MAX];
    vigil_info_init(&a);
    vigil_info_init(&forged);
    /* a real sighting, heard from teammate 2 */
    struct vigil_info real;
    vigil_info_init(&real);
    const struct vigil_event ev = {5, 2, 70000u, 12.0f, 4.0f, 0u};
    assert_int_equal(vigil_info_note(&real, &ev), 1);
    size_t n = make_chunk(&real, 0, 0, 0, 1, buf);
    assert_int_equal(vigil_info_chunk_apply(&a, buf, n), 0);
    /* a forged, earlier sighting of the same id does not move it */
    const struct vigil_event moved = {5, 9, 0u, -999.0f, -999.0f, 0u};
    assert_int_equal(vigil_info_note(&forged, &moved), 1);
    n = make_chunk(&forged, 0, 0, 0, 1, buf);
    assert_int_equal(vigil_info_chunk_apply(&a, buf, n), 0);
    assert_true(a.ev[0].x == 12.0f);
    assert_int_equal(a.ev[0].t_ms, 70000u);
    /* forged chunks with the largest ids fill the free slots, then are
     * refused (counted), and never evict the real sighting */
    vigil_info_init(&forged);
    for (unsigned i = 0; i < VIGIL_EVENT_MAX; i++) {
        const struct vigil_event f = {(uint16_t)(0xFFFFu - i), 9, 0u, 0.0f, 0.0f, 0u};
        assert_int_equal(vigil_info_note(&forged, &f), 1);
    }
    int refused = 0;
    for (unsigned e0 = 0; e0 < VIGIL_EVENT_MAX; e0 += VIGIL_INFO_CHUNK_EVENTS) {
        unsigned k = VIGIL_EVENT_MAX - e0 < VIGIL_INFO_CHUNK_EVENTS ? VIGIL_EVENT_MAX - e0
                                                                  : VIGIL_INFO_CHUNK_EVENTS;
        n = make_chunk(&forged, 0, 0, e0, k, buf);
        int rc = vigil_info_chunk_apply(&a, buf, n);
        assert_true(rc >= 0);
        refused += rc;
    }
    assert_int_equal(refused, 1); /* VIGIL_EVENT_MAX - 1 fitted */
    assert_int_equal(vigil_info_knows(&a, 5), 1);
    assert_true(a.ev[0].x == 12.0f);
    /* our own detection of a lower id is still recorded: it takes the slot
     * of the entry heard last (a forged one), never of the earliest heard */
    const struct vigil_event own = {3, 1, 90000u, 1.0f, 1.0f, 0u};
    for (unsigned k = 0; k < VIGIL_EVENT_MAX - 1; k++) {
        struct vigil_event o = own;
        o.id = (uint16_t)(10 + k);
        assert_int_equal(vigil_info_note(&a, &o), 1);
        assert_int_equal(vigil_info_knows(&a, o.id), 1);
        assert_int_equal(vigil_info_knows(&a, 5), 1);
    }
    assert_int_equal(a.n_ev, VIGIL_EVENT_MAX);
    assert_canonical(&a);
    /* the real sighting heard first is the last heard entry left */
    assert_true(a.ev[0].x == 12.0f);
    struct vigil_event last = own;
    last.id = 200;
    assert_int_equal(vigil_info_note(&a, &last), 1);
    assert_int_equal(vigil_info_knows(&a, 5), 0);
    /* a table full of our own sightings refuses a further one */
    struct vigil_info mine;
    vigil_info_init(&mine);
    for (unsigned i = 0; i < VIGIL_EVENT_MAX; i++) {
        const struct vigil_event e = {(uint16_t)(100 + i), 1, i, 0.0f, 0.0f, 0u};
        assert_int_equal(vigil_info_note(&mine, &e), 1);
    }
    const struct vigil_event more = {99, 1, 0u, 0.0f, 0.0f, 0u};
    assert_int_equal(vigil_info_note(&mine, &more), VIGIL_ERR_NOSPC);
}

static void own_sighting_replaces_heard_one(void **state)
{
    (void)state;
    struct vigil_info a;
    vigil_info_init(&a);
    const struct vigil_event heard = {5, 9, 2000, 0.0f, 0.0f, 0u};
    const struct vigil_event own = {5, 1, 3000, 3.0f, 3.0f, 0u};
    const struct vigil_event other = {5, 4, 1000, 9.0f, 9.0f, 0u};
    assert_int_equal(vigil_info_note(&a, &heard), 1);
    assert_int_equal(vigil_info_note(&a, &own), 0); /* known, now ours */
    assert_int_equal(a.ev[0].by, 1);
    assert_true(a.ev[0].x == 3.0f);
    struct vigil_info b;
    vigil_info_init(&b);
    assert_int_equal(vigil_info_note(&b, &other), 1);
    vigil_info_fuse(&a, &b); /* heard: never replaces what we hold */
    assert_int_equal(a.ev[0].by, 1);
    assert_int_equal(a.n_ev, 1);
}

/* One chunk claiming 255 for the whole information vector raises at most
 * VIGIL_INFO_RAISE_MAX elements; the rest is deferred (counted) and
 * arrives with the next passes. */
static void one_chunk_raises_a_bounded_part_of_the_vector(void **state)
{
    (void)state;
    struct vigil_info a, all;
    uint8_t buf[VIGIL_INFO_CHUNK_MAX];
    vigil_info_init(&a);
    vigil_info_init(&all);
    memset(all.v, 255, sizeof all.v);
    size_t n = make_chunk(&all, 0, VIGIL_INFO_CHUNK_V, 0, 0, buf);
    int rc = vigil_info_chunk_apply(&a, buf, n);
    assert_int_equal(rc, (int)VIGIL_INFO_CHUNK_V - VIGIL_INFO_RAISE_MAX);
    unsigned raised = 0;
    for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
        raised += a.v[i] != 0;
    }
    assert_int_equal(raised, VIGIL_INFO_RAISE_MAX);
    for (unsigned pass = 0; pass < VIGIL_INFO_LEN; pass++) {
        assert_true(vigil_info_chunk_apply(&a, buf, n) >= 0);
    }
    assert_memory_equal(a.v, all.v, VIGIL_INFO_CHUNK_V);
}

/* ---- chunks -------------------------------------------------------------------- */

/* Hand-built chunk: v[off, off + cnt) of s and events ev[e0, e0 + nev). */
static size_t make_chunk(const struct vigil_info *s, unsigned off, unsigned cnt,
                         unsigned e0, unsigned nev, uint8_t *buf)
{
    size_t n = 0;
    buf[n++] = (uint8_t)off;
    buf[n++] = (uint8_t)cnt;
    memcpy(buf + n, s->v + off, cnt);
    n += cnt;
    buf[n++] = (uint8_t)nev;
    for (unsigned k = 0; k < nev; k++) {
        const struct vigil_event *e = &s->ev[e0 + k];
        uint32_t w[5] = {(uint32_t)e->id | ((uint32_t)e->by << 16), e->t_ms,
                         bits(e->x), bits(e->y), e->life};
        for (unsigned i = 0; i < 20; i++) {
            buf[n++] = (uint8_t)(w[i / 4] >> (8 * (i % 4)));
        }
    }
    return n;
}

static void chunk_round_robin_covers_state(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 9u, 9u);
    uint8_t buf[VIGIL_INFO_CHUNK_MAX];
    for (int iter = 0; iter < 200; iter++) {
        struct vigil_info s, d;
        rand_state(&r, &s);
        vigil_info_init(&d);
        uint16_t cur = (uint16_t)vigil_rng_next(&r); /* any cursor is safe */
        unsigned per = VIGIL_INFO_CHUNK_EVENTS;
        unsigned rounds = (s.n_ev + per - 1) / per;
        unsigned vr = (VIGIL_INFO_LEN + VIGIL_INFO_CHUNK_V - 1) / VIGIL_INFO_CHUNK_V;
        rounds = (rounds > vr ? rounds : vr) + 1; /* +1: a wild first cursor */
        /* one frame raises at most VIGIL_INFO_RAISE_MAX elements */
        rounds *= (VIGIL_INFO_CHUNK_V + VIGIL_INFO_RAISE_MAX - 1) / VIGIL_INFO_RAISE_MAX;
        for (unsigned k = 0; k < rounds; k++) {
            int n = vigil_info_chunk_encode(&s, &cur, buf, sizeof buf);
            assert_true(n >= 3 && n <= (int)VIGIL_INFO_CHUNK_MAX);
            assert_true(vigil_info_chunk_apply(&d, buf, (size_t)n) >= 0);
        }
        assert_same_set(&d, &s);
    }
    uint16_t cur = 0;
    struct vigil_info s;
    vigil_info_init(&s);
    assert_int_equal(vigil_info_chunk_encode(&s, &cur, buf, VIGIL_INFO_CHUNK_MAX - 1),
                     VIGIL_ERR_NOSPC);
    assert_int_equal(vigil_info_chunk_encode(NULL, &cur, buf, sizeof buf),
                     VIGIL_ERR_INVAL);
}

static void chunks_lost_duplicated_reordered_converge(void **state)
{
    (void)state;
    struct vigil_rng r;
    vigil_rng_seed(&r, 31337u, 4u);
    enum { MAXC = 64 };
    static uint8_t chunk[MAXC][VIGIL_INFO_CHUNK_MAX];
    static size_t clen[MAXC];
    for (int iter = 0; iter < 300; iter++) {
        struct vigil_info src[2], rx0, want;
        /* conflict-free sightings that fit one table: then the order of
         * delivery cannot matter */
        pool_state(&r, &src[0], VIGIL_EVENT_MAX, VIGIL_EVENT_MAX / 3);
        pool_state(&r, &src[1], VIGIL_EVENT_MAX, VIGIL_EVENT_MAX / 3);
        pool_state(&r, &rx0, VIGIL_EVENT_MAX, VIGIL_EVENT_MAX / 3);
        want = rx0;
        vigil_info_fuse(&want, &src[0]);
        vigil_info_fuse(&want, &src[1]);
        /* the chunks of both senders: partial hand-built ones covering v in
         * random slices, one per event, and encoder output */
        unsigned nc = 0;
        for (unsigned s = 0; s < 2; s++) {
            unsigned off = 0;
            while (off < VIGIL_INFO_LEN) {
                unsigned cnt = 1 + vigil_rng_below(&r, 9);
                if (cnt > VIGIL_INFO_LEN - off) {
                    cnt = VIGIL_INFO_LEN - off;
                }
                clen[nc] = make_chunk(&src[s], off, cnt, 0, 0, chunk[nc]);
                nc++;
                off += cnt;
            }
            for (unsigned e = 0; e < src[s].n_ev; e++) {
                clen[nc] = make_chunk(&src[s], 0, 0, e, 1, chunk[nc]);
                nc++;
            }
            uint16_t cur = 0;
            int n = vigil_info_chunk_encode(&src[s], &cur, chunk[nc], VIGIL_INFO_CHUNK_MAX);
            assert_true(n > 0);
            clen[nc++] = (size_t)n;
        }
        assert_true(nc <= MAXC);
        /* deliver: each round shuffles, drops ~30 %, duplicates ~20 %;
         * repeat until every chunk arrived at least once */
        struct vigil_info d = rx0;
        uint8_t got[MAXC] = {0};
        unsigned missing = nc;
        for (unsigned round = 0; (missing > 0 || memcmp(d.v, want.v, sizeof d.v) != 0) &&
                                 round < 400; round++) {
            unsigned order[MAXC];
            for (unsigned i = 0; i < nc; i++) {
                order[i] = i;
            }
            for (unsigned i = nc; i > 1; i--) {
                unsigned j = vigil_rng_below(&r, i);
                unsigned t = order[i - 1];
                order[i - 1] = order[j];
                order[j] = t;
            }
            for (unsigned i = 0; i < nc; i++) {
                unsigned c = order[i];
                if (vigil_rng_below(&r, 10) < 3) {
                    continue;
                }
                unsigned times = vigil_rng_below(&r, 5) == 0 ? 2 : 1;
                for (unsigned t = 0; t < times; t++) {
                    assert_true(vigil_info_chunk_apply(&d, chunk[c], clen[c]) >= 0);
                    assert_canonical(&d);
                }
                missing -= !got[c];
                got[c] = 1;
            }
        }
        assert_int_equal(missing, 0);
        assert_same_set(&d, &want);
    }
}

static void chunk_apply_rejects_bad_chunks(void **state)
{
    (void)state;
    struct vigil_info s, d, keep;
    vigil_info_init(&s);
    for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
        s.v[i] = (uint8_t)(i + 1);
    }
    struct vigil_event e = {7, 2, 5, 1.0f, 1.0f, 0u};
    assert_int_equal(vigil_info_note(&s, &e), 1);
    vigil_info_init(&d);
    d.v[0] = 3;
    keep = d;
    uint8_t buf[VIGIL_INFO_CHUNK_MAX + 32];
    size_t n = make_chunk(&s, 0, 4, 0, 1, buf); /* 3 + 4 + 20 = 27 bytes */
    assert_int_equal(n, 27);
    for (size_t m = 0; m < n; m++) {
        assert_int_equal(vigil_info_chunk_apply(&d, buf, m), VIGIL_ERR_LENGTH);
    }
    buf[n] = 0;
    assert_int_equal(vigil_info_chunk_apply(&d, buf, n + 1), VIGIL_ERR_LENGTH);
    buf[6] = 2; /* claims two events, carries one */
    assert_int_equal(vigil_info_chunk_apply(&d, buf, n), VIGIL_ERR_LENGTH);
    buf[6] = 1;
    buf[0] = (uint8_t)(VIGIL_INFO_LEN - 3); /* off + cnt one past the end */
    assert_int_equal(vigil_info_chunk_apply(&d, buf, n), VIGIL_ERR_RANGE);
    buf[0] = 0;
    buf[9] = 0;
    buf[10] = 0; /* by = 0 */
    assert_int_equal(vigil_info_chunk_apply(&d, buf, n), VIGIL_ERR_ID);
    buf[9] = 0xFF;
    buf[10] = 0xFF; /* by = 0xFFFF */
    assert_int_equal(vigil_info_chunk_apply(&d, buf, n), VIGIL_ERR_ID);
    buf[9] = 2;
    buf[10] = 0;
    buf[18] = 0x7F; /* x = 1.0f = 0x3F800000 becomes +inf, then a NaN */
    buf[17] = 0x80;
    assert_int_equal(vigil_info_chunk_apply(&d, buf, n), VIGIL_ERR_NONFINITE);
    buf[17] = 0xC0;
    assert_int_equal(vigil_info_chunk_apply(&d, buf, n), VIGIL_ERR_NONFINITE);
    assert_int_equal(vigil_info_chunk_apply(NULL, buf, n), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_info_chunk_apply(&d, NULL, n), VIGIL_ERR_INVAL);
    assert_memory_equal(&d, &keep, sizeof d);
    /* repaired, it applies: v max-fused, event added */
    n = make_chunk(&s, 0, 4, 0, 1, buf);
    assert_int_equal(vigil_info_chunk_apply(&d, buf, n), 0);
    assert_int_equal(d.v[0], 3);
    assert_int_equal(d.v[1], 2);
    assert_int_equal(d.v[3], 4);
    assert_int_equal(d.v[4], 0);
    assert_int_equal(vigil_info_knows(&d, 7), 1);
    /* an empty chunk at the very end is valid and changes nothing */
    keep = d;
    const uint8_t empty[3] = {VIGIL_INFO_LEN, 0, 0};
    assert_int_equal(vigil_info_chunk_apply(&d, empty, 3), 0);
    assert_memory_equal(&d, &keep, sizeof d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fusion_laws_random),
        cmocka_unit_test(fusion_full_tables_refuse),
        cmocka_unit_test(note_and_knows),
        cmocka_unit_test(forged_events_cannot_move_or_evict_real_ones),
        cmocka_unit_test(own_sighting_replaces_heard_one),
        cmocka_unit_test(one_chunk_raises_a_bounded_part_of_the_vector),
        cmocka_unit_test(chunk_round_robin_covers_state),
        cmocka_unit_test(chunks_lost_duplicated_reordered_converge),
        cmocka_unit_test(chunk_apply_rejects_bad_chunks),
    };
    return cmocka_run_group_tests_name("info", tests, NULL, NULL);
}
