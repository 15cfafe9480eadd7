/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target for the frame and payload decoders (firmware/wire.c,
 * firmware/info.c). Every input is tried four ways:
 *
 *   1. as a received frame, with and without the team key, as is and with
 *      its CRC made valid (the fuzzer cannot solve a CRC by itself);
 *   2. as a raw BEACON payload and as a raw INFO chunk;
 *   3. as the payload of a frame of each kind we seal ourselves;
 *   4. as a script of (sender, seq) operations on a replay filter.
 *
 * Invariants checked (the decoders' written contracts in wire.h/info.h):
 *   - no read outside [data, data + size): the buffer is exactly sized, so
 *     AddressSanitizer reports any overread;
 *   - on failure, outputs (header, payload pointer, beacon, info state,
 *     replay state) are byte-for-byte unchanged;
 *   - on success, the frame re-seals to exactly the same bytes, the payload
 *     lies inside the frame, and a decoded beacon re-encodes to a payload
 *     that decodes to the same beacon (and to the same bytes unless a
 *     tolerance clamp applied, which touches only s, a and b);
 *   - a valid chunk never lowers an element of v and raises at most
 *     VIGIL_INFO_RAISE_MAX of them, never changes an event already held,
 *     converges when applied again and is then idempotent; the result
 *     re-chunks into a state equal to it;
 *   - whatever seal() accepts, open() accepts and returns unchanged, and
 *     open() rejects the same frame cut short by one byte;
 *   - replay_check is pure; commit succeeds exactly when check says 0, and
 *     a committed pair is then refused.
 *
 * Build with libFuzzer: clang -fsanitize=fuzzer,address,undefined (make
 * fuzz). Build with -DVIGIL_FUZZ_STANDALONE for a main() that runs the
 * files named on the command line, or writes the seed corpus with
 * `--seeds DIR`.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/info.h"
#include "vigil/wire.h"

#define CHECK(c)                                                        \
    do {                                                                \
        if (!(c)) {                                                     \
            fprintf(stderr, "fuzz_wire: invariant failed at line %d: %s\n", \
                    __LINE__, #c);                                      \
            abort();                                                    \
        }                                                               \
    } while (0)

static const struct vigil_wire_key fuzz_key = {
    {0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
     0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e, 0x0f}};

/* A non-trivial receiver state: some of v set, a full event table. */
static void base_info(struct vigil_info *in)
{
    vigil_info_init(in);
    for (unsigned i = 0; i < VIGIL_INFO_LEN; i += 3) {
        in->v[i] = (uint8_t)(40u * i);
    }
    for (unsigned k = 0; k < VIGIL_EVENT_MAX; k++) {
        struct vigil_event e = {(uint16_t)(1000u + 7u * k), (uint16_t)(k + 1u),
                                500u * k, (float)k, -(float)k};
        CHECK(vigil_info_note(in, &e) == 1);
    }
}

static void check_beacon_payload(const uint8_t *p, size_t n)
{
    struct vigil_beacon out, keep;
    memset(&out, 0xA7, sizeof out);
    keep = out;
    int rc = vigil_beacon_decode(p, n, &out);
    if (rc != 0) {
        CHECK(rc < 0);
        CHECK(memcmp(&out, &keep, sizeof out) == 0);
        return;
    }
    CHECK(n == VIGIL_BEACON_LEN);
    uint8_t re[VIGIL_BEACON_LEN];
    CHECK(vigil_beacon_encode(&out, re, sizeof re) == (int)VIGIL_BEACON_LEN);
    struct vigil_beacon again;
    CHECK(vigil_beacon_decode(re, sizeof re, &again) == 0);
    CHECK(memcmp(&again.x, &out.x, 10 * sizeof(float)) == 0);
    CHECK(again.nl == out.nl && again.nr == out.nr && again.dir == out.dir &&
          again.flags == out.flags);
    CHECK(out.path_len > 0.0f && out.a >= 0.0f && out.a <= out.b &&
          out.b <= out.path_len && out.s >= 0.0f && out.s <= out.path_len);
    /* bytes differ only where a clamp may apply: s, a, b (bytes 16..27) */
    CHECK(memcmp(re, p, 16) == 0);
    CHECK(memcmp(re + 28, p + 28, VIGIL_BEACON_LEN - 28) == 0);
}

static void check_info_payload(const uint8_t *p, size_t n)
{
    struct vigil_info in, keep;
    base_info(&in);
    keep = in;
    int rc = vigil_info_chunk_apply(&in, p, n);
    if (rc < 0) {
        CHECK(memcmp(&in, &keep, sizeof in) == 0);
        return;
    }
    /* a valid chunk: v only rises, by at most VIGIL_INFO_RAISE_MAX
     * elements; events already held are untouched (first heard wins, a
     * full table refuses), ids stay distinct; rc counts what was refused */
    unsigned raised = 0;
    for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
        CHECK(in.v[i] >= keep.v[i]);
        raised += in.v[i] != keep.v[i];
    }
    CHECK(raised <= VIGIL_INFO_RAISE_MAX);
    CHECK(in.n_ev <= VIGIL_EVENT_MAX && in.n_ev >= keep.n_ev);
    CHECK(memcmp(in.ev, keep.ev, keep.n_ev * sizeof in.ev[0]) == 0);
    for (unsigned i = 0; i < in.n_ev; i++) {
        for (unsigned j = 0; j < i; j++) {
            CHECK(in.ev[i].id != in.ev[j].id);
        }
    }
    /* applied again and again it converges to the join of v, and then is
     * idempotent */
    for (unsigned k = 0; k < VIGIL_INFO_LEN; k++) {
        CHECK(vigil_info_chunk_apply(&in, p, n) >= 0);
    }
    struct vigil_info once = in;
    CHECK(vigil_info_chunk_apply(&in, p, n) >= 0);
    CHECK(memcmp(&in, &once, sizeof in) == 0);
    /* and the result re-encodes into chunks that rebuild it (empty table:
     * everything fits) */
    struct vigil_info rebuilt;
    vigil_info_init(&rebuilt);
    uint16_t cur = 0;
    uint8_t buf[VIGIL_INFO_CHUNK_MAX];
    for (unsigned k = 0; k < 4 * (VIGIL_EVENT_MAX + VIGIL_INFO_LEN + 1); k++) {
        int m = vigil_info_chunk_encode(&in, &cur, buf, sizeof buf);
        CHECK(m >= 3 && m <= (int)VIGIL_INFO_CHUNK_MAX);
        CHECK(vigil_info_chunk_apply(&rebuilt, buf, (size_t)m) >= 0);
    }
    CHECK(memcmp(rebuilt.v, in.v, sizeof in.v) == 0);
    CHECK(rebuilt.n_ev == in.n_ev);
    for (unsigned i = 0; i < in.n_ev; i++) {
        CHECK(vigil_info_knows(&rebuilt, in.ev[i].id));
    }
}

static void check_frame(const struct vigil_wire_key *key, const uint8_t *f,
                        size_t len)
{
    struct vigil_frame_hdr h, hkeep;
    const uint8_t *p = (const uint8_t *)&hkeep, *pkeep = p;
    memset(&h, 0x5C, sizeof h);
    hkeep = h;
    int n = vigil_wire_open(key, f, len, &h, &p);
    if (n < 0) {
        CHECK(memcmp(&h, &hkeep, sizeof h) == 0 && p == pkeep);
        return;
    }
    size_t tag = key != NULL ? VIGIL_WIRE_TAG : 0u;
    CHECK(len == VIGIL_WIRE_HDR + (size_t)n + tag + VIGIL_WIRE_CRC);
    CHECK(len <= VIGIL_FRAME_MAX);
    CHECK(p == f + VIGIL_WIRE_HDR && h.len == n);
    CHECK(h.sender != 0 && h.sender != 0xFFFF);
    CHECK(h.kind >= VIGIL_FRAME_BEACON && h.kind <= VIGIL_FRAME_INTENT);
    uint8_t re[VIGIL_FRAME_MAX];
    CHECK(vigil_wire_seal(key, h.kind, h.sender, h.seq, p, (size_t)n, re,
                          sizeof re) == (int)len);
    CHECK(memcmp(re, f, len) == 0);
    if (h.kind == VIGIL_FRAME_BEACON) {
        check_beacon_payload(p, (size_t)n);
    } else if (h.kind == VIGIL_FRAME_INFO) {
        check_info_payload(p, (size_t)n);
    }
}

/* The same bytes with their CRC made valid, so mutations reach the checks
 * behind it (kind, sender, tag, payload length, payload parsers); on an
 * exactly sized heap copy so overreads still hit a redzone. */
static void check_fixed_crc(const uint8_t *d, size_t size)
{
    if (size < VIGIL_WIRE_HDR + VIGIL_WIRE_CRC || size > VIGIL_FRAME_MAX) {
        return;
    }
    uint8_t *f = malloc(size);
    CHECK(f != NULL);
    memcpy(f, d, size);
    uint32_t c = vigil_crc32c(f, size - VIGIL_WIRE_CRC);
    for (unsigned i = 0; i < 4; i++) {
        f[size - 4 + i] = (uint8_t)(c >> (8 * i));
    }
    check_frame(NULL, f, size);
    check_frame(&fuzz_key, f, size);
    free(f);
}

static void check_seal(const struct vigil_wire_key *key, uint8_t kind,
                       const uint8_t *d, size_t size)
{
    uint8_t f[VIGIL_FRAME_MAX];
    uint16_t sender = size >= 2 ? (uint16_t)(d[0] | (d[1] << 8)) : 1u;
    int m = vigil_wire_seal(key, kind, sender, (uint32_t)size, d, size, f, sizeof f);
    if (m < 0) {
        return;
    }
    struct vigil_frame_hdr h;
    const uint8_t *p;
    CHECK(vigil_wire_open(key, f, (size_t)m, &h, &p) == (int)size);
    CHECK(h.kind == kind && h.sender == sender && h.seq == (uint32_t)size);
    CHECK(size == 0 || memcmp(p, d, size) == 0);
    CHECK(vigil_wire_open(key, f, (size_t)m - 1, &h, &p) < 0);
    CHECK(vigil_wire_open(key == NULL ? &fuzz_key : NULL, f, (size_t)m, &h, &p) ==
          VIGIL_ERR_AUTH);
}

static void check_replay(const uint8_t *d, size_t size)
{
    static struct vigil_replay r; /* the harness's own; the core has none */
    struct vigil_replay snap;
    vigil_replay_init(&r);
    for (size_t i = 0; i + 3 <= size; i += 3) {
        /* few senders (to force eviction) and seqs near each other */
        uint16_t sender = (uint16_t)(d[i] % (VIGIL_REPLAY_PEERS + 3u));
        uint32_t seq = (uint32_t)(d[i + 1] | (d[i + 2] << 8)) * 0x10001u;
        seq = (d[i] & 0x80u) ? seq : (uint32_t)d[i + 1] - 8u;
        memcpy(&snap, &r, sizeof r);
        int c = vigil_replay_check(&r, sender, seq);
        CHECK(memcmp(&snap, &r, sizeof r) == 0);
        int m = vigil_replay_commit(&r, sender, seq);
        CHECK(m == c);
        if (m != 0) {
            CHECK(memcmp(&snap, &r, sizeof r) == 0);
        } else {
            CHECK(vigil_replay_check(&r, sender, seq) == VIGIL_ERR_REPLAY);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    check_frame(NULL, data, size);
    check_frame(&fuzz_key, data, size);
    check_fixed_crc(data, size);
    check_beacon_payload(data, size);
    check_info_payload(data, size);
    for (uint8_t kind = 0; kind <= 5; kind++) {
        check_seal(NULL, kind, data, size);
        check_seal(&fuzz_key, kind, data, size);
    }
    check_replay(data, size);
    return 0;
}

#ifdef VIGIL_FUZZ_STANDALONE
/* ---- standalone driver: run files, or write the seed corpus ------------- */

static int run_file(const char *path)
{
    FILE *fp = fopen(path, "rb");
    if (fp == NULL) {
        perror(path);
        return 1;
    }
    uint8_t tmp[4096];
    size_t n = fread(tmp, 1, sizeof tmp, fp);
    fclose(fp);
    /* exactly sized copy, so an overread hits a redzone */
    uint8_t *buf = malloc(n > 0 ? n : 1);
    CHECK(buf != NULL);
    memcpy(buf, tmp, n);
    LLVMFuzzerTestOneInput(buf, n);
    free(buf);
    return 0;
}

static void put_seed(const char *dir, const char *name, const uint8_t *b, size_t n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    CHECK(fwrite(b, 1, n, fp) == n);
    fclose(fp);
}

/* The golden frames of tests/core/test_wire.c, rebuilt with the encoders (the
 * test checks that these encoders reproduce the golden bytes). */
static void write_seeds(const char *dir)
{
    uint8_t pl[VIGIL_FRAME_MAX], f[VIGIL_FRAME_MAX];
    const struct vigil_beacon b = {.x = 1.5f, .y = -2.25f, .z = 10.0f, .s = 12.5f,
                                   .a = 10.0f, .b = 20.0f, .path_len = 300.0f,
                                   .vmax = 0.5f, .vl = 0.75f, .vr = 0.25f, .nl = 2,
                                   .nr = 1, .dir = -1, .flags = 6};
    CHECK(vigil_beacon_encode(&b, pl, sizeof pl) == (int)VIGIL_BEACON_LEN);
    put_seed(dir, "beacon-payload", pl, VIGIL_BEACON_LEN);
    int n = vigil_wire_seal(NULL, VIGIL_FRAME_BEACON, 0x0102, 0x01020304u, pl,
                            VIGIL_BEACON_LEN, f, sizeof f);
    put_seed(dir, "beacon", f, (size_t)n);
    n = vigil_wire_seal(&fuzz_key, VIGIL_FRAME_BEACON, 0x0102, 0x01020305u, pl,
                        VIGIL_BEACON_LEN, f, sizeof f);
    put_seed(dir, "beacon-mac", f, (size_t)n);

    struct vigil_info in;
    vigil_info_init(&in);
    in.v[0] = 1;
    in.v[5] = 7;
    in.v[VIGIL_INFO_LEN - 1] = 255;
    const struct vigil_event e1 = {3, 0x0102, 2000, 4.5f, -1.0f};
    const struct vigil_event e2 = {9, 7, 123456, 100.25f, 50.0f};
    CHECK(vigil_info_note(&in, &e1) == 1 && vigil_info_note(&in, &e2) == 1);
    uint16_t cur = 0;
    int m = vigil_info_chunk_encode(&in, &cur, pl, sizeof pl);
    CHECK(m > 0);
    put_seed(dir, "info-payload", pl, (size_t)m);
    n = vigil_wire_seal(NULL, VIGIL_FRAME_INFO, 7, 42, pl, (size_t)m, f, sizeof f);
    put_seed(dir, "info", f, (size_t)n);
    n = vigil_wire_seal(&fuzz_key, VIGIL_FRAME_INFO, 7, 43, pl, (size_t)m, f, sizeof f);
    put_seed(dir, "info-mac", f, (size_t)n);

    const uint8_t grid[4] = {0xde, 0xad, 0xbe, 0xef};
    n = vigil_wire_seal(&fuzz_key, VIGIL_FRAME_GRID, 0xFFFE, 0xFFFFFFFFu, grid, 4,
                        f, sizeof f);
    put_seed(dir, "grid-mac", f, (size_t)n);
    const uint8_t intent[3] = {0x11, 0x22, 0x33};
    n = vigil_wire_seal(NULL, VIGIL_FRAME_INTENT, 1, 0, intent, 3, f, sizeof f);
    put_seed(dir, "intent", f, (size_t)n);
    n = vigil_wire_seal(NULL, VIGIL_FRAME_GRID, 1, 7, NULL, 0, f, sizeof f);
    put_seed(dir, "grid-empty", f, (size_t)n);
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--seeds") == 0) {
        write_seeds(argv[2]);
        return 0;
    }
    int bad = 0;
    for (int i = 1; i < argc; i++) {
        bad |= run_file(argv[i]);
    }
    printf("fuzz_wire: %d input(s) checked\n", argc - 1);
    return bad;
}
#endif
