/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Tests for the MAVLink table and codec (firmware/mavlink_table.c,
 * mavlink_codec.c, mavlink_names.c, the writer of mavlink.c):
 *   - every CRC_EXTRA, length and wire offset recomputed from the field
 *     list by the specification's rules, and compared with the values
 *     published for those definitions;
 *   - known-answer frames of every message (MAVLink 2, signed, MAVLink 1)
 *     from tools/scripts/mav-vectors.py, a second implementation;
 *   - three frames written out byte by byte from the specification;
 *   - truncation on send and its restoration on receipt, extensions.
 * The parser's refusals, resync and signing rules: test_mavlink_rx.c.
 */
#include <string.h>
#include "vt.h"
#include "mav_vectors.h"
#include "vigil/err.h"
#include "vigil/mavlink.h"

/* The textbook bitwise CRC-16/MCRF4XX (reflected polynomial 0x8408,
 * initial 0xFFFF, no final xor): a second CRC for the table's checks. */
static uint16_t crc_bitwise(uint16_t crc, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        crc ^= p[i];
        for (int b = 0; b < 8; b++) {
            crc = (uint16_t)((crc & 1u) ? (crc >> 1) ^ 0x8408u : crc >> 1);
        }
    }
    return crc;
}

static void crc_check_value(void **state)
{
    (void)state;
    /* the catalogue's check value of CRC-16/MCRF4XX over "123456789" */
    const uint8_t *s = (const uint8_t *)"123456789";
    assert_int_equal(vigil_mav_crc(VIGIL_MAV_CRC_INIT, s, 9), 0x6F91);
    assert_int_equal(crc_bitwise(0xFFFFu, s, 9), 0x6F91);
}

/* The fields of m in wire order by the rule: non-extension fields sorted
 * by element size, largest first, stable; then the extensions in
 * definition order. */
static unsigned wire_order(const struct vigil_mav_msg *m, unsigned order[64])
{
    unsigned n = 0;
    static const unsigned sizes[4] = {8, 4, 2, 1};
    for (int s = 0; s < 4; s++) {
        for (unsigned i = 0; i < m->nfields; i++) {
            if (!vigil_mav_field_is_ext(m, &m->fields[i]) &&
                vigil_mav_type_size(m->fields[i].type) == sizes[s]) {
                order[n++] = i;
            }
        }
    }
    unsigned base = n;
    for (unsigned i = 0; i < m->nfields; i++) {
        if (vigil_mav_field_is_ext(m, &m->fields[i])) {
            order[n++] = i;
        }
    }
    assert_int_equal(n, m->nfields);
    return base;
}

static unsigned field_bytes(const struct vigil_mav_field *f)
{
    return vigil_mav_type_size(f->type) * (f->count > 0u ? f->count : 1u);
}

/* CRC_EXTRA by the rule: the message name and a space, then for each
 * non-extension field in wire order its type, a space, its name, a space,
 * and for an array its length as one byte; extra = low ^ high byte. */
static uint8_t crc_extra_of(const struct vigil_mav_msg *m)
{
    unsigned order[64];
    unsigned base = wire_order(m, order);
    const char *name = vigil_mav_msg_name(m);
    uint16_t c = crc_bitwise(0xFFFFu, (const uint8_t *)name, strlen(name));
    c = crc_bitwise(c, (const uint8_t *)" ", 1);
    for (unsigned k = 0; k < base; k++) {
        const struct vigil_mav_field *f = &m->fields[order[k]];
        const char *t = vigil_mav_type_name(f->type);
        const char *fn = vigil_mav_field_name(m, order[k]);
        c = crc_bitwise(c, (const uint8_t *)t, strlen(t));
        c = crc_bitwise(c, (const uint8_t *)" ", 1);
        c = crc_bitwise(c, (const uint8_t *)fn, strlen(fn));
        c = crc_bitwise(c, (const uint8_t *)" ", 1);
        if (f->count > 0u) {
            c = crc_bitwise(c, &f->count, 1);
        }
    }
    return (uint8_t)((c & 0xFFu) ^ (c >> 8));
}

/* Published for these definitions: MAVLINK_MSG_ID_<NAME>_CRC, _MIN_LEN
 * and _LEN of the C headers that mavgen generates from common.xml
 * (github.com/mavlink/c_library_v2, common/ and minimal/). */
static const struct {
    const char *name;
    uint32_t id;
    uint8_t crc_extra, min_len, max_len;
} published[] = {
    {"HEARTBEAT", 0, 50, 9, 9},
    {"SYSTEM_TIME", 2, 137, 12, 12},
    {"LOCAL_POSITION_NED", 32, 185, 28, 28},
    {"GLOBAL_POSITION_INT", 33, 104, 28, 28},
    {"MISSION_ITEM", 39, 254, 37, 38},
    {"MISSION_REQUEST", 40, 230, 4, 5},
    {"MISSION_REQUEST_LIST", 43, 132, 2, 3},
    {"MISSION_COUNT", 44, 221, 4, 9},
    {"MISSION_CLEAR_ALL", 45, 232, 2, 3},
    {"MISSION_ACK", 47, 153, 3, 8},
    {"MISSION_REQUEST_INT", 51, 196, 4, 5},
    {"MISSION_ITEM_INT", 73, 38, 37, 38},
    {"COMMAND_LONG", 76, 152, 33, 33},
    {"COMMAND_ACK", 77, 143, 3, 10},
    {"SET_POSITION_TARGET_LOCAL_NED", 84, 143, 53, 53},
    {"POSITION_TARGET_LOCAL_NED", 85, 140, 51, 51},
    {"HOME_POSITION", 242, 104, 52, 60},
    {"EXTENDED_SYS_STATE", 245, 130, 2, 2},
    {"STATUSTEXT", 253, 83, 51, 54},
};

static void table_matches_rules_and_published_values(void **state)
{
    (void)state;
    assert_int_equal(sizeof published / sizeof published[0], VIGIL_MAV_MSG_COUNT);
    for (size_t i = 0; i < VIGIL_MAV_MSG_COUNT; i++) {
        const struct vigil_mav_msg *m = &vigil_mav_msgs[i];
        assert_string_equal(vigil_mav_msg_name(m), published[i].name);
        assert_int_equal(m->id, published[i].id);
        assert_ptr_equal(vigil_mav_msg_by_id(m->id), m);
        assert_ptr_equal(vigil_mav_msg_by_name(published[i].name), m);
        if (i > 0) {
            assert_true(vigil_mav_msgs[i - 1].id < m->id);
        }
        /* the rule gives the table's CRC_EXTRA, and both the published one */
        assert_int_equal(crc_extra_of(m), m->crc_extra);
        assert_int_equal(m->crc_extra, published[i].crc_extra);
        /* wire offsets follow the order rule, without gaps */
        unsigned order[64];
        unsigned base = wire_order(m, order);
        unsigned at = 0;
        for (unsigned k = 0; k < m->nfields; k++) {
            const struct vigil_mav_field *f = &m->fields[order[k]];
            assert_int_equal(f->wire, at);
            at += field_bytes(f);
            if (k + 1u == base) {
                assert_int_equal(at, m->min_len);
            }
        }
        assert_int_equal(at, m->max_len);
        assert_int_equal(m->min_len, published[i].min_len);
        assert_int_equal(m->max_len, published[i].max_len);
        /* names: one per field, NULL past the end */
        assert_non_null(vigil_mav_field_name(m, m->nfields - 1u));
        assert_null(vigil_mav_field_name(m, m->nfields));
        /* struct offsets stay inside the struct */
        for (unsigned k = 0; k < m->nfields; k++) {
            assert_true(m->fields[k].offset + field_bytes(&m->fields[k]) <= m->size);
        }
    }
    assert_null(vigil_mav_msg_by_id(1));
    assert_null(vigil_mav_msg_by_id(254));
    assert_null(vigil_mav_msg_by_id(0x1000000u));
    assert_null(vigil_mav_msg_by_name("ATTITUDE"));
    assert_null(vigil_mav_type_name(VIGIL_MAV_TYPE_COUNT));
}

/* The values of tools/scripts/mav-vectors.py's value(): element k of
 * field i of message id. */
static void fill_pattern(const struct vigil_mav_msg *m, void *msg, int with_ext)
{
    uint8_t *s = msg;
    memset(s, 0, m->size);
    for (unsigned i = 0; i < m->nfields; i++) {
        const struct vigil_mav_field *f = &m->fields[i];
        if (!with_ext && vigil_mav_field_is_ext(m, f)) {
            continue;
        }
        unsigned size = vigil_mav_type_size(f->type);
        for (unsigned k = 0; k < (f->count ? f->count : 1u); k++) {
            uint8_t *p = s + f->offset + k * size;
            uint64_t u = ((uint64_t)m->id * 31u + i * 7u + k * 3u + 1u) * 0x01010101u;
            int neg = (i % 2u) == 1u;
            switch (f->type) {
            case VIGIL_MAV_FLOAT: {
                float v = (float)(m->id + i) + 0.5f * (float)(k + 1u);
                v = neg ? -v : v;
                memcpy(p, &v, 4);
            } break;
            case VIGIL_MAV_CHAR: *p = (uint8_t)('a' + (i + k) % 26u); break;
            case VIGIL_MAV_UINT8: *p = (uint8_t)u; break;
            case VIGIL_MAV_INT8: { int8_t v = (int8_t)(u & 0x7Fu); v = (int8_t)(neg ? -v : v); memcpy(p, &v, 1); } break;
            case VIGIL_MAV_UINT16: { uint16_t v = (uint16_t)u; memcpy(p, &v, 2); } break;
            case VIGIL_MAV_INT16: { int16_t v = (int16_t)(u & 0x7FFFu); v = (int16_t)(neg ? -v : v); memcpy(p, &v, 2); } break;
            case VIGIL_MAV_UINT32: { uint32_t v = (uint32_t)u; memcpy(p, &v, 4); } break;
            case VIGIL_MAV_INT32: { int32_t v = (int32_t)(u & 0x7FFFFFFFu); v = neg ? -v : v; memcpy(p, &v, 4); } break;
            case VIGIL_MAV_UINT64: memcpy(p, &u, 8); break;
            default: { int64_t v = (int64_t)u; v = neg ? -v : v; memcpy(p, &v, 8); } break;
            }
        }
    }
}

/* Feeds a whole frame to a fresh parser; expects exactly one event. */
static int parse_one(struct vigil_mav_rx *rx, const uint8_t *f, size_t n, struct vigil_mav_frame *out)
{
    size_t used = 0;
    int rc = vigil_mav_parse(rx, f, n, &used, out);
    if (rc > 0) {
        assert_int_equal(used, n);
        struct vigil_mav_frame again;
        size_t u2 = 1;
        assert_int_equal(vigil_mav_parse(rx, NULL, 0, &u2, &again), 0);
        assert_int_equal(u2, 0);
    }
    return rc;
}

static void vectors_every_message(void **state)
{
    (void)state;
    static const uint8_t key[32] = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10,
                                    11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
                                    22, 23, 24, 25, 26, 27, 28, 29, 30, 31};
    for (size_t i = 0; i < VIGIL_MAV_MSG_COUNT; i++) {
        const struct vigil_mav_msg *m = &vigil_mav_msgs[i];
        const struct mav_vector *v = &mav_vectors[i];
        assert_int_equal(v->id, m->id);
        assert_int_equal(v->crc_extra, m->crc_extra);
        uint64_t want[32], got[32];
        fill_pattern(m, want, 1);
        uint8_t out[VIGIL_MAV_FRAME_MAX];
        /* MAVLink 2 */
        struct vigil_mav_tx tx = {NULL, 1, 1, (uint8_t)i, 0};
        assert_int_equal(vigil_mav_send(&tx, m, want, out, sizeof out), v->n2);
        assert_memory_equal(out, v->v2, v->n2);
        assert_int_equal(tx.seq, i + 1u);
        /* signed */
        struct vigil_mav_sign sg;
        struct vigil_mav_stream streams[2];
        assert_int_equal(vigil_mav_sign_init(&sg, key, 7, 1000000u + m->id, streams, 2), 0);
        tx.seq = (uint8_t)i;
        tx.sign = &sg;
        assert_int_equal(vigil_mav_send(&tx, m, want, out, sizeof out), v->ns);
        assert_memory_equal(out, v->sig, v->ns);
        assert_int_equal(sg.timestamp, 1000001u + m->id);
        /* MAVLink 1: the fields without extensions */
        tx.sign = NULL;
        tx.seq = (uint8_t)i;
        tx.v1 = 1;
        assert_int_equal(vigil_mav_send(&tx, m, want, out, sizeof out), v->n1);
        assert_memory_equal(out, v->v1, v->n1);

        /* and back: each vector parses and decodes to the values */
        struct vigil_mav_rx rx;
        struct vigil_mav_frame f;
        vigil_mav_rx_init(&rx, NULL);
        assert_int_equal(parse_one(&rx, v->v2, v->n2, &f), VIGIL_MAV_FRAME);
        assert_ptr_equal(f.msg, m);
        assert_int_equal(f.version, 2);
        assert_int_equal(f.seq, i);
        assert_int_equal(f.raw_len, v->n2);
        assert_int_equal(vigil_mav_decode(&f, m, got), 0);
        assert_memory_equal(got, want, m->size);
        assert_int_equal(parse_one(&rx, v->sig, v->ns, &f), VIGIL_MAV_FRAME);
        assert_true(f.is_signed);
        assert_int_equal(f.link_id, 7);
        assert_int_equal(f.timestamp, 1000000u + m->id);
        vigil_mav_rx_init(&rx, &sg);
        sg.used = 0;
        sg.timestamp = 0;
        assert_int_equal(parse_one(&rx, v->sig, v->ns, &f), VIGIL_MAV_FRAME);
        assert_int_equal(vigil_mav_decode(&f, m, got), 0);
        assert_memory_equal(got, want, m->size);
        vigil_mav_rx_init(&rx, NULL);
        assert_int_equal(parse_one(&rx, v->v1, v->n1, &f), VIGIL_MAV_FRAME);
        assert_int_equal(f.version, 1);
        assert_int_equal(vigil_mav_decode(&f, m, got), 0);
        fill_pattern(m, want, 0);
        assert_memory_equal(got, want, m->size);
        assert_int_equal(rx.count.frames, 1);
    }
}

/* HEARTBEAT, MAVLink 2, from an onboard controller: sys 1, comp 191. */
static void hand_heartbeat(void **state)
{
    (void)state;
    static const uint8_t frame[] = {
        0xFD,             /* MAVLink 2 start byte                             */
        0x09,             /* payload length: 4 (uint32) + 5 (uint8) = 9       */
        0x00, 0x00,       /* incompat, compat flags: unsigned                 */
        0x00,             /* seq 0                                            */
        0x01, 0xBF,       /* sys 1, comp 191 (MAV_COMP_ID_ONBOARD_COMPUTER)    */
        0x00, 0x00, 0x00, /* msgid 0, 24 bits little-endian                   */
        /* payload, largest type first: custom_mode (uint32) = 0, then the
         * uint8 fields in definition order */
        0x00, 0x00, 0x00, 0x00, /* custom_mode 0                              */
        0x12,             /* type 18, MAV_TYPE_ONBOARD_CONTROLLER             */
        0x08,             /* autopilot 8, MAV_AUTOPILOT_INVALID               */
        0x00,             /* base_mode 0                                      */
        0x04,             /* system_status 4, MAV_STATE_ACTIVE                */
        0x03,             /* mavlink_version 3; the last byte is not zero, so */
                          /* nothing is truncated                             */
        /* CRC-16/MCRF4XX over the 18 bytes after 0xFD, then CRC_EXTRA 50:
         * 0xC6AE, low byte first (crc_bitwise below recomputes it) */
        0xAE, 0xC6};
    uint16_t c = crc_bitwise(0xFFFFu, frame + 1, 18);
    const uint8_t extra = 50;
    c = crc_bitwise(c, &extra, 1);
    assert_int_equal(c, 0xC6AE);

    struct vigil_mav_heartbeat hb = {18, 8, 0, 0, 4, 3};
    struct vigil_mav_tx tx = {NULL, 1, 191, 0, 0};
    uint8_t out[VIGIL_MAV_FRAME_MAX];
    assert_int_equal(vigil_mav_heartbeat_send(&tx, &hb, out, sizeof out), sizeof frame);
    assert_memory_equal(out, frame, sizeof frame);
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    struct vigil_mav_heartbeat back;
    vigil_mav_rx_init(&rx, NULL);
    assert_int_equal(parse_one(&rx, frame, sizeof frame, &f), VIGIL_MAV_FRAME);
    assert_int_equal(vigil_mav_heartbeat_decode(&f, &back), 0);
    assert_int_equal(back.type, 18);
    assert_int_equal(back.system_status, 4);
    assert_int_equal(back.mavlink_version, 3);
    assert_int_equal(f.sys, 1);
    assert_int_equal(f.comp, 191);
    struct vigil_mav_command_ack ack;
    assert_int_equal(vigil_mav_command_ack_decode(&f, &ack), VIGIL_ERR_KIND);
}

/* COMMAND_LONG MAV_CMD_SET_MESSAGE_INTERVAL (511): LOCAL_POSITION_NED (32)
 * every 100000 us, to sys 1 comp 1; MAVLink 2, seq 7, from 1/191. */
static void hand_command_long_truncated(void **state)
{
    (void)state;
    static const uint8_t frame[] = {
        0xFD, 0x20,       /* length 32: 33 bytes, the last (0) dropped        */
        0x00, 0x00, 0x07, 0x01, 0xBF,
        0x4C, 0x00, 0x00, /* msgid 76                                         */
        /* seven floats first (definition order), IEEE 754 little-endian */
        0x00, 0x00, 0x00, 0x42, /* param1 32.0     = 0x42000000               */
        0x00, 0x50, 0xC3, 0x47, /* param2 100000.0 = 0x47C35000               */
        0x00, 0x00, 0x00, 0x00, /* param3 0                                   */
        0x00, 0x00, 0x00, 0x00, /* param4 0                                   */
        0x00, 0x00, 0x00, 0x00, /* param5 0                                   */
        0x00, 0x00, 0x00, 0x00, /* param6 0                                   */
        0x00, 0x00, 0x00, 0x00, /* param7 0                                   */
        0xFF, 0x01,       /* command 511 (uint16)                             */
        0x01, 0x01,       /* target_system 1, target_component 1              */
                          /* confirmation 0: the trailing zero, truncated     */
        /* CRC over the 41 bytes after 0xFD, then CRC_EXTRA 152: 0x80F3 */
        0xF3, 0x80};
    uint16_t c = crc_bitwise(0xFFFFu, frame + 1, 41);
    const uint8_t extra = 152;
    c = crc_bitwise(c, &extra, 1);
    assert_int_equal(c, 0x80F3);

    struct vigil_mav_command_long cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.target_system = 1;
    cmd.target_component = 1;
    cmd.command = 511;
    cmd.param1 = 32.0f;
    cmd.param2 = 100000.0f;
    struct vigil_mav_tx tx = {NULL, 1, 191, 7, 0};
    uint8_t out[VIGIL_MAV_FRAME_MAX];
    assert_int_equal(vigil_mav_command_long_send(&tx, &cmd, out, sizeof out), sizeof frame);
    assert_memory_equal(out, frame, sizeof frame);
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    struct vigil_mav_command_long back;
    memset(&back, 0xA5, sizeof back);
    vigil_mav_rx_init(&rx, NULL);
    assert_int_equal(parse_one(&rx, frame, sizeof frame, &f), VIGIL_MAV_FRAME);
    assert_int_equal(f.len, 32);
    assert_int_equal(vigil_mav_command_long_decode(&f, &back), 0);
    assert_memory_equal(&back, &cmd, sizeof cmd); /* confirmation restored 0 */
}

/* MISSION_REQUEST_LIST, MAVLink 1, seq 5, from 255/190 to 1/1: MAVLink 1
 * carries no extension, so mission_type is not sent. */
static void hand_mission_request_list_v1(void **state)
{
    (void)state;
    static const uint8_t frame[] = {
        0xFE,             /* MAVLink 1 start byte                             */
        0x02,             /* length 2: the base fields only                   */
        0x05,             /* seq 5                                            */
        0xFF, 0xBE,       /* sys 255, comp 190 (a ground station's)           */
        0x2B,             /* msgid 43, one byte                               */
        0x01, 0x01,       /* target_system 1, target_component 1              */
        /* CRC over the 7 bytes after 0xFE, then CRC_EXTRA 132: 0x8B38 */
        0x38, 0x8B};
    uint16_t c = crc_bitwise(0xFFFFu, frame + 1, 7);
    const uint8_t extra = 132;
    c = crc_bitwise(c, &extra, 1);
    assert_int_equal(c, 0x8B38);

    struct vigil_mav_mission_request_list req = {1, 1, 1}; /* mission_type 1 (FENCE) */
    struct vigil_mav_tx tx = {NULL, 255, 190, 5, 1};
    uint8_t out[VIGIL_MAV_FRAME_MAX];
    assert_int_equal(vigil_mav_mission_request_list_send(&tx, &req, out, sizeof out), sizeof frame);
    assert_memory_equal(out, frame, sizeof frame);
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    struct vigil_mav_mission_request_list back;
    vigil_mav_rx_init(&rx, NULL);
    assert_int_equal(parse_one(&rx, frame, sizeof frame, &f), VIGIL_MAV_FRAME);
    assert_int_equal(vigil_mav_mission_request_list_decode(&f, &back), 0);
    assert_int_equal(back.target_system, 1);
    assert_int_equal(back.mission_type, 0); /* not carried by MAVLink 1 */
    /* over MAVLink 2 the extension is sent */
    tx.v1 = 0;
    assert_int_equal(vigil_mav_mission_request_list_send(&tx, &req, out, sizeof out), 10 + 3 + 2);
    assert_int_equal(out[1], 3);
    assert_int_equal(out[12], 1);
}

/* Trailing zeros are dropped on send, down to one byte, and read back as
 * zeros; extension bytes of a later definition are ignored. */
static void truncation_both_ways(void **state)
{
    (void)state;
    uint8_t out[VIGIL_MAV_FRAME_MAX];
    struct vigil_mav_tx tx = {NULL, 1, 1, 0, 0};
    struct vigil_mav_rx rx;
    struct vigil_mav_frame f;
    vigil_mav_rx_init(&rx, NULL);
    /* an all-zero message keeps its first byte */
    struct vigil_mav_extended_sys_state es = {0, 0};
    assert_int_equal(vigil_mav_extended_sys_state_send(&tx, &es, out, sizeof out), 10 + 1 + 2);
    assert_int_equal(out[1], 1);
    assert_int_equal(out[10], 0);
    assert_int_equal(parse_one(&rx, out, 13, &f), VIGIL_MAV_FRAME);
    es.landed_state = 9;
    es.vtol_state = 9;
    assert_int_equal(vigil_mav_extended_sys_state_decode(&f, &es), 0);
    assert_int_equal(es.vtol_state, 0);
    assert_int_equal(es.landed_state, 0);
    /* STATUSTEXT: a short text loses the zeros of its tail and the zero
     * extensions; received, the text is whole and NUL-filled */
    struct vigil_mav_statustext st, back;
    memset(&st, 0, sizeof st);
    st.severity = 6;
    memcpy(st.text, "path 812 m", 10);
    int n = vigil_mav_statustext_send(&tx, &st, out, sizeof out);
    assert_int_equal(n, 10 + 11 + 2);
    assert_int_equal(parse_one(&rx, out, (size_t)n, &f), VIGIL_MAV_FRAME);
    memset(&back, 0x55, sizeof back);
    assert_int_equal(vigil_mav_statustext_decode(&f, &back), 0);
    assert_memory_equal(&back, &st, sizeof st);
    /* an extension set: the payload reaches it */
    st.chunk_seq = 2;
    n = vigil_mav_statustext_send(&tx, &st, out, sizeof out);
    assert_int_equal(out[1], 54);
    assert_int_equal(parse_one(&rx, out, (size_t)n, &f), VIGIL_MAV_FRAME);
    assert_int_equal(vigil_mav_statustext_decode(&f, &back), 0);
    assert_int_equal(back.chunk_seq, 2);
    assert_int_equal(back.id, 0);
    /* unpack ignores bytes past max_len and zero-fills short payloads */
    uint8_t pl[VIGIL_MAV_PAYLOAD_MAX];
    memset(pl, 0x11, sizeof pl);
    const struct vigil_mav_msg *ack = &vigil_mav_msgs[VIGIL_MAV_MSG_COMMAND_ACK];
    struct vigil_mav_command_ack a;
    assert_int_equal(vigil_mav_unpack(ack, pl, 200, &a), 0);
    assert_int_equal(a.command, 0x1111);
    assert_int_equal(a.target_component, 0x11);
    assert_int_equal(vigil_mav_unpack(ack, pl, 3, &a), 0);
    assert_int_equal(a.result, 0x11);
    assert_int_equal(a.progress, 0);
    assert_int_equal(a.result_param2, 0);
    assert_int_equal(vigil_mav_unpack(ack, NULL, 0, &a), 0);
    assert_int_equal(a.command, 0);
}

static void writer_refusals_change_nothing(void **state)
{
    (void)state;
    uint8_t out[VIGIL_MAV_FRAME_MAX], keep[VIGIL_MAV_FRAME_MAX];
    memset(out, 0x5A, sizeof out);
    memcpy(keep, out, sizeof out);
    uint8_t pl[4] = {1, 2, 3, 4};
    static const uint8_t key[32] = {1};
    struct vigil_mav_sign sg;
    assert_int_equal(vigil_mav_sign_init(&sg, key, 0, 5, NULL, 0), 0);
    struct vigil_mav_tx tx = {NULL, 1, 1, 9, 1};
    assert_int_equal(vigil_mav_frame_write(&tx, 300, 0, pl, 4, out, sizeof out), VIGIL_ERR_RANGE);
    tx.sign = &sg;
    assert_int_equal(vigil_mav_frame_write(&tx, 3, 0, pl, 4, out, sizeof out), VIGIL_ERR_INVAL);
    tx.v1 = 0;
    assert_int_equal(vigil_mav_frame_write(&tx, 0x1000000u, 0, pl, 4, out, sizeof out), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_mav_frame_write(&tx, 3, 0, pl, 4, out, 10 + 4 + 2 + 12), VIGIL_ERR_NOSPC);
    assert_int_equal(vigil_mav_frame_write(&tx, 3, 0, pl, 0, out, sizeof out), VIGIL_ERR_INVAL);
    sg.timestamp = VIGIL_MAV_TS_MAX + 1u;
    assert_int_equal(vigil_mav_frame_write(&tx, 3, 0, pl, 4, out, sizeof out), VIGIL_ERR_RANGE);
    assert_memory_equal(out, keep, sizeof out);
    assert_int_equal(tx.seq, 9);
    sg.timestamp = 5;
    assert_int_equal(vigil_mav_frame_write(&tx, 3, 0, pl, 4, out, 10 + 4 + 2 + 13), 29);
    assert_int_equal(tx.seq, 10);
    assert_int_equal(sg.timestamp, 6);
    /* seq wraps */
    tx.seq = 255;
    tx.sign = NULL;
    assert_int_equal(vigil_mav_frame_write(&tx, 3, 0, pl, 4, out, sizeof out), 16);
    assert_int_equal(out[4], 255);
    assert_int_equal(tx.seq, 0);
    assert_int_equal(vigil_mav_sign_init(&sg, key, 0, VIGIL_MAV_TS_MAX + 1u, NULL, 0), VIGIL_ERR_RANGE);
    assert_int_equal(vigil_mav_sign_init(&sg, NULL, 0, 0, NULL, 0), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_mav_sign_init(&sg, key, 0, 0, NULL, 3), VIGIL_ERR_INVAL);
    assert_int_equal(vigil_mav_pack(NULL, pl, out), VIGIL_ERR_INVAL);
    /* vigil_mav_send packs in place: out holds the untruncated frame */
    struct vigil_mav_heartbeat hb = {0};
    tx.seq = 4;
    assert_int_equal(vigil_mav_heartbeat_send(&tx, &hb, out, 10 + 9 - 1), VIGIL_ERR_NOSPC);
    assert_int_equal(vigil_mav_heartbeat_send(&tx, &hb, out, 10 + 1 + 2), VIGIL_ERR_NOSPC);
    assert_int_equal(tx.seq, 4);
    assert_int_equal(vigil_mav_heartbeat_send(&tx, &hb, out, 10 + 9), 13); /* truncated to 1 */
    assert_int_equal(tx.seq, 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crc_check_value),
        cmocka_unit_test(table_matches_rules_and_published_values),
        cmocka_unit_test(vectors_every_message),
        cmocka_unit_test(hand_heartbeat),
        cmocka_unit_test(hand_command_long_truncated),
        cmocka_unit_test(hand_mission_request_list_v1),
        cmocka_unit_test(truncation_both_ways),
        cmocka_unit_test(writer_refusals_change_nothing),
    };
    return cmocka_run_group_tests_name("mavlink", tests, NULL, NULL);
}
