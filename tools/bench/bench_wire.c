/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * bench_wire - instruction counts of the wire and info hot paths.
 *
 * Each operation runs on fixed inputs; its per-call setup (restoring the
 * state it changes) runs outside the measured function. How it is measured
 * on the host and on the target: tools/bench/bench_main.h.
 */
#include "vigil/info.h"
#include "vigil/wire.h"

#define BENCH_NAME "bench_wire"
#include "bench_ops.h"

static const struct vigil_wire_key bkey = {
    {0x00, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
     0x08, 0x09, 0x0a, 0x0b, 0x0c, 0x0d, 0x0e, 0x0f}};
static const struct vigil_beacon bbeacon = {.x = 1.5f, .y = -2.25f, .z = 10.0f,
                                            .s = 12.5f, .a = 10.0f, .b = 20.0f,
                                            .path_len = 300.0f, .vmax = 0.5f,
                                            .vl = 0.75f, .vr = 0.25f, .nl = 2,
                                            .nr = 1, .dir = -1, .flags = 6};

static struct vigil_info info_a, info_b, info_tmp;
static uint8_t pl[VIGIL_FRAME_MAX], frame[VIGIL_FRAME_MAX];
static uint8_t f_beacon[VIGIL_FRAME_MAX], f_beacon_mac[VIGIL_FRAME_MAX];
static uint8_t f_info[VIGIL_FRAME_MAX], f_info_mac[VIGIL_FRAME_MAX];
static size_t n_beacon, n_beacon_mac, n_info, n_info_mac;
static struct vigil_replay replay;
static uint32_t replay_seq;

/* Two full states with interleaved ids (the most work for the merge) and
 * vectors where each side wins half the elements. */
static void bench_setup(void)
{
    vigil_info_init(&info_a);
    vigil_info_init(&info_b);
    for (unsigned i = 0; i < VIGIL_INFO_LEN; i++) {
        info_a.v[i] = (uint8_t)(i & 1u ? 200u : i);
        info_b.v[i] = (uint8_t)(i & 1u ? i : 200u);
    }
    for (unsigned k = 0; k < VIGIL_EVENT_MAX; k++) {
        struct vigil_event ea = {(uint16_t)(2u * k + 1u), 3, 100u * k, 1.0f, 2.0f, 0u};
        struct vigil_event eb = {(uint16_t)(2u * k + 2u), 4, 100u * k, 3.0f, 4.0f, 0u};
        if (vigil_info_note(&info_a, &ea) != 1 || vigil_info_note(&info_b, &eb) != 1) {
            bench_die("setup: note");
        }
    }
    int n = vigil_beacon_encode(&bbeacon, pl, sizeof pl);
    int m = vigil_wire_seal(NULL, VIGIL_FRAME_BEACON, 5, 1, pl, (size_t)n, f_beacon,
                            sizeof f_beacon);
    int k = vigil_wire_seal(&bkey, VIGIL_FRAME_BEACON, 5, 1, pl, (size_t)n,
                            f_beacon_mac, sizeof f_beacon_mac);
    if (n < 0 || m < 0 || k < 0) {
        bench_die("setup: beacon");
    }
    n_beacon = (size_t)m;
    n_beacon_mac = (size_t)k;
    uint16_t cur = 0;
    n = vigil_info_chunk_encode(&info_a, &cur, pl, sizeof pl);
    m = vigil_wire_seal(NULL, VIGIL_FRAME_INFO, 5, 2, pl, (size_t)n, f_info,
                        sizeof f_info);
    k = vigil_wire_seal(&bkey, VIGIL_FRAME_INFO, 5, 2, pl, (size_t)n, f_info_mac,
                        sizeof f_info_mac);
    if (n < 0 || m < 0 || k < 0) {
        bench_die("setup: info");
    }
    n_info = (size_t)m;
    n_info_mac = (size_t)k;
    vigil_replay_init(&replay);
}

static void prep_fuse(void) { info_tmp = info_a; }
static void prep_apply(void) { info_tmp = info_b; }
static void prep_none(void) {}

NOINLINE static void op_fuse(void) { vigil_info_fuse(&info_tmp, &info_b); }

static void beacon_tx(const struct vigil_wire_key *key)
{
    int n = vigil_beacon_encode(&bbeacon, pl, sizeof pl);
    bench_sink = vigil_wire_seal(key, VIGIL_FRAME_BEACON, 5, 7, pl, (size_t)n, frame,
                           sizeof frame);
}

static void beacon_rx(const struct vigil_wire_key *key, const uint8_t *f, size_t len)
{
    struct vigil_frame_hdr h;
    const uint8_t *p;
    struct vigil_beacon b;
    int n = vigil_wire_open(key, f, len, &h, &p);
    bench_sink = n >= 0 ? vigil_beacon_decode(p, (size_t)n, &b) : n;
}

NOINLINE static void op_beacon_enc(void) { beacon_tx(NULL); }
NOINLINE static void op_beacon_enc_mac(void) { beacon_tx(&bkey); }
NOINLINE static void op_beacon_dec(void) { beacon_rx(NULL, f_beacon, n_beacon); }
NOINLINE static void op_beacon_dec_mac(void) { beacon_rx(&bkey, f_beacon_mac, n_beacon_mac); }

static void info_tx(const struct vigil_wire_key *key)
{
    uint16_t cur = 0;
    int n = vigil_info_chunk_encode(&info_a, &cur, pl, sizeof pl);
    bench_sink = vigil_wire_seal(key, VIGIL_FRAME_INFO, 5, 7, pl, (size_t)n, frame,
                           sizeof frame);
}

static void info_rx(const struct vigil_wire_key *key, const uint8_t *f, size_t len)
{
    struct vigil_frame_hdr h;
    const uint8_t *p;
    int n = vigil_wire_open(key, f, len, &h, &p);
    bench_sink = n >= 0 ? vigil_info_chunk_apply(&info_tmp, p, (size_t)n) : n;
}

NOINLINE static void op_info_enc(void) { info_tx(NULL); }
NOINLINE static void op_info_enc_mac(void) { info_tx(&bkey); }
NOINLINE static void op_info_dec(void) { info_rx(NULL, f_info, n_info); }
NOINLINE static void op_info_dec_mac(void) { info_rx(&bkey, f_info_mac, n_info_mac); }

NOINLINE static void op_replay(void)
{
    uint16_t sender = (uint16_t)(1u + (replay_seq % VIGIL_REPLAY_PEERS));
    if (vigil_replay_check(&replay, sender, replay_seq) == 0) {
        bench_sink = vigil_replay_commit(&replay, sender, replay_seq);
    }
    replay_seq++;
}

static const struct bench_op ops[] = {
    {"fuse", "info_fuse, two full states (v + event tables)", prep_fuse, op_fuse},
    {"beacon_enc", "BEACON frame encode (beacon_encode + seal)", prep_none, op_beacon_enc},
    {"beacon_enc_mac", "BEACON frame encode with MAC", prep_none, op_beacon_enc_mac},
    {"beacon_dec", "BEACON frame decode (open + beacon_decode)", prep_none, op_beacon_dec},
    {"beacon_dec_mac", "BEACON frame decode with MAC", prep_none, op_beacon_dec_mac},
    {"info_enc", "INFO frame encode (chunk_encode + seal)", prep_none, op_info_enc},
    {"info_enc_mac", "INFO frame encode with MAC", prep_none, op_info_enc_mac},
    {"info_dec", "INFO frame decode (open + chunk_apply)", prep_apply, op_info_dec},
    {"info_dec_mac", "INFO frame decode with MAC", prep_apply, op_info_dec_mac},
    {"replay", "replay check + commit", prep_none, op_replay},
};
#define N_OPS (sizeof ops / sizeof ops[0])

static void sizes(void)
{
    printf("frames: BEACON %u / %u bytes (no MAC / MAC), INFO %u / %u bytes\n",
           (unsigned)n_beacon, (unsigned)n_beacon_mac, (unsigned)n_info,
           (unsigned)n_info_mac);
}
#define BENCH_BANNER sizes

#include "bench_main.h"
