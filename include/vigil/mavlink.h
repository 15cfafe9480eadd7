/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/mavlink.h - MAVLink 1 and 2: a byte-at-a-time parser, framing,
 * MAVLink 2 signing, and a codec driven by one message table.
 *
 * The message definitions (ids, field names, types, array lengths, the
 * extension marks and their order) are those of common.xml, standard.xml
 * and minimal.xml in the mavlink/mavlink repository
 * (message_definitions/v1.0/); the frame layout, the CRC_EXTRA rule and the
 * signing rules are those of the MAVLink specification (mavlink.io). This
 * is an implementation of those facts written for the core: every state is
 * the caller's, errors are vigil_err codes, nothing is allocated.
 * docs/design/mavlink.md describes the parser's states, the resync rule
 * and the signing rules.
 *
 * Wire: little-endian. A MAVLink 1 frame is
 *   0xFE len seq sys comp msgid payload[len] crc_lo crc_hi
 * and a MAVLink 2 frame is
 *   0xFD len incompat compat seq sys comp id0 id1 id2 payload[len] crc_lo crc_hi
 *   [link_id ts0..ts5 tag0..tag5]   (when incompat has bit 0, "signed")
 * The CRC is CRC-16/MCRF4XX over every byte after the start byte up to the
 * payload's end, then the message's CRC_EXTRA byte.
 *
 * Payload: the fields of a message sorted by the size of their type,
 * largest first (stable; an array sorts by its element), then the
 * extension fields in definition order. MAVLink 2 senders drop trailing
 * zero bytes (never the first byte); a receiver reads missing bytes as
 * zero. The typed structs below hold their fields in definition order.
 */
#ifndef VIGIL_MAVLINK_H
#define VIGIL_MAVLINK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define VIGIL_MAV_STX1 0xFEu          /* MAVLink 1 start byte                  */
#define VIGIL_MAV_STX2 0xFDu          /* MAVLink 2 start byte                  */
#define VIGIL_MAV_HDR1 6u             /* MAVLink 1 header, start byte included */
#define VIGIL_MAV_HDR2 10u            /* MAVLink 2 header, start byte included */
#define VIGIL_MAV_PAYLOAD_MAX 255u
#define VIGIL_MAV_SIG_LEN 13u         /* link id, 6-byte timestamp, 6-byte tag */
#define VIGIL_MAV_FRAME_MAX 280u      /* 10 + 255 + 2 + 13                     */
#define VIGIL_MAV_IFLAG_SIGNED 0x01u  /* the only incompat flag defined        */
#define VIGIL_MAV_KEY_LEN 32u
#define VIGIL_MAV_TS_MAX 0xFFFFFFFFFFFFull /* the timestamp has 48 bits        */
/* A new signed stream whose timestamp is more than one minute (in 10 us
 * units) behind the local clock is refused. */
#define VIGIL_MAV_TS_WINDOW 6000000u

/* ---- the message table ---------------------------------------------------- */

/* Field types, with the names common.xml gives them (vigil_mav_type_name). */
enum vigil_mav_type {
    VIGIL_MAV_UINT8, VIGIL_MAV_INT8, VIGIL_MAV_CHAR, VIGIL_MAV_UINT16,
    VIGIL_MAV_INT16, VIGIL_MAV_UINT32, VIGIL_MAV_INT32, VIGIL_MAV_FLOAT,
    VIGIL_MAV_UINT64, VIGIL_MAV_INT64,
    VIGIL_MAV_TYPE_COUNT
};

/* One field, in definition order. A field is an extension when its wire
 * offset is at or past the message's min_len (vigil_mav_field_is_ext). */
struct vigil_mav_field {
    uint8_t type;   /* enum vigil_mav_type                           */
    uint8_t count;  /* array length; 0 for a scalar                  */
    uint8_t wire;   /* byte offset in the (untruncated) payload      */
    uint8_t offset; /* byte offset in the typed struct (offsetof)    */
};

struct vigil_mav_msg {
    const struct vigil_mav_field *fields; /* nfields, definition order   */
    uint32_t id;
    uint8_t crc_extra;
    uint8_t min_len;  /* the payload without extensions (MAVLink 1's)    */
    uint8_t max_len;  /* with every extension                            */
    uint8_t nfields;
    uint8_t size;     /* sizeof the typed struct                         */
};

/* Index of each message in the table: VIGIL_MAV_MSG_HEARTBEAT, ... and its
 * id: VIGIL_MAV_ID_HEARTBEAT, ... (X(NAME, name, id) lists them). */
#define VIGIL_MAV_MESSAGES(X)                                              \
    X(HEARTBEAT, heartbeat, 0)                                             \
    X(SYSTEM_TIME, system_time, 2)                                         \
    X(LOCAL_POSITION_NED, local_position_ned, 32)                          \
    X(GLOBAL_POSITION_INT, global_position_int, 33)                        \
    X(MISSION_ITEM, mission_item, 39)                                      \
    X(MISSION_REQUEST, mission_request, 40)                                \
    X(MISSION_REQUEST_LIST, mission_request_list, 43)                      \
    X(MISSION_COUNT, mission_count, 44)                                    \
    X(MISSION_CLEAR_ALL, mission_clear_all, 45)                            \
    X(MISSION_ACK, mission_ack, 47)                                        \
    X(MISSION_REQUEST_INT, mission_request_int, 51)                        \
    X(MISSION_ITEM_INT, mission_item_int, 73)                              \
    X(COMMAND_LONG, command_long, 76)                                      \
    X(COMMAND_ACK, command_ack, 77)                                        \
    X(SET_POSITION_TARGET_LOCAL_NED, set_position_target_local_ned, 84)    \
    X(POSITION_TARGET_LOCAL_NED, position_target_local_ned, 85)            \
    X(HOME_POSITION, home_position, 242)                                   \
    X(EXTENDED_SYS_STATE, extended_sys_state, 245)                         \
    X(STATUSTEXT, statustext, 253)

enum vigil_mav_msg_index {
#define VIGIL_MAV_X_(N, n, id) VIGIL_MAV_MSG_##N,
    VIGIL_MAV_MESSAGES(VIGIL_MAV_X_)
#undef VIGIL_MAV_X_
    VIGIL_MAV_MSG_COUNT
};
enum vigil_mav_msg_id {
#define VIGIL_MAV_X_(N, n, id) VIGIL_MAV_ID_##N = id,
    VIGIL_MAV_MESSAGES(VIGIL_MAV_X_)
#undef VIGIL_MAV_X_
    VIGIL_MAV_ID_END_
};

/* The table, VIGIL_MAV_MSG_COUNT entries in id order. */
extern const struct vigil_mav_msg vigil_mav_msgs[VIGIL_MAV_MSG_COUNT];
/* The entry of a message id, or NULL when the table does not have it. */
const struct vigil_mav_msg *vigil_mav_msg_by_id(uint32_t id);
/* 1 when field f (of m) is an extension field, else 0. */
int vigil_mav_field_is_ext(const struct vigil_mav_msg *m, const struct vigil_mav_field *f);
/* Bytes of one element of a type (1, 2, 4 or 8); 0 for an unknown type. */
unsigned vigil_mav_type_size(unsigned type);

/* Names (firmware/mavlink_names.c; an image that does not call them links
 * none of the strings). The message's name, a field's name (i in definition
 * order; NULL past the end), the type's name as common.xml writes it
 * ("uint8_t", "float", ...), and the entry of a message name (NULL if
 * none). */
const char *vigil_mav_msg_name(const struct vigil_mav_msg *m);
const char *vigil_mav_field_name(const struct vigil_mav_msg *m, unsigned i);
const char *vigil_mav_type_name(unsigned type);
const struct vigil_mav_msg *vigil_mav_msg_by_name(const char *name);

/* CRC-16/MCRF4XX (the X.25 CRC of the specification): start from
 * VIGIL_MAV_CRC_INIT and feed bytes. */
#define VIGIL_MAV_CRC_INIT 0xFFFFu
uint16_t vigil_mav_crc(uint16_t crc, const uint8_t *p, size_t n);

/* ---- signing ---------------------------------------------------------------- */

/* One signed stream, a (system, component, link) tuple, and the timestamp
 * of its last accepted frame. */
struct vigil_mav_stream {
    uint64_t timestamp;
    uint8_t sys, comp, link;
};

/* The signing state of one key, shared by a parser and a sender. The
 * timestamp counts 10 us since 2015-01-01 00:00 UTC: the sender stamps the
 * next frame with it and then adds one; an accepted frame with a later
 * timestamp raises it. streams is the caller's table of cap entries. */
struct vigil_mav_sign {
    uint8_t key[VIGIL_MAV_KEY_LEN];
    uint64_t timestamp;
    struct vigil_mav_stream *streams;
    uint16_t cap;
    uint16_t used;
    uint8_t link_id;  /* the link id of the frames sent */
};

/* VIGIL_ERR_INVAL for a NULL key or a table of cap > 0 without storage,
 * VIGIL_ERR_RANGE for a timestamp past 48 bits. */
int vigil_mav_sign_init(struct vigil_mav_sign *s, const uint8_t key[VIGIL_MAV_KEY_LEN],
                        uint8_t link_id, uint64_t timestamp,
                        struct vigil_mav_stream *streams, uint16_t cap);
/* Raises the local clock to now (never lowers it). */
void vigil_mav_sign_clock(struct vigil_mav_sign *s, uint64_t now);

/* ---- receiving -------------------------------------------------------------- */

/* One accepted frame. raw and payload point into the parser's buffer and
 * stay valid until the next vigil_mav_parse call. */
struct vigil_mav_frame {
    const uint8_t *raw;             /* the whole frame, raw_len bytes        */
    const uint8_t *payload;         /* len bytes; bytes past len read as 0   */
    const struct vigil_mav_msg *msg;/* the table's entry; NULL when unknown  */
    uint64_t timestamp;             /* signing timestamp (when is_signed)    */
    uint32_t msgid;
    uint16_t raw_len;
    uint8_t version;                /* 1 or 2                                */
    uint8_t len, incompat, compat, seq, sys, comp;
    uint8_t is_signed, link_id;
};

/* What the parser refused, counted by kind. garbage counts bytes skipped
 * while looking for a start byte. */
struct vigil_mav_counts {
    uint32_t frames;        /* accepted, message in the table              */
    uint32_t unknown;       /* accepted, message not in the table          */
    uint32_t garbage;
    uint32_t bad_crc;
    uint32_t bad_flags;     /* unknown incompat flag                       */
    uint32_t too_short;     /* MAVLink 1 shorter than the message, or a    */
                            /* MAVLink 2 payload of 0 bytes                */
    uint32_t too_long;      /* MAVLink 1 longer than the message's base    */
    uint32_t unsigned_frames; /* no signature while a key is configured    */
    uint32_t bad_signature;
    uint32_t replay;        /* timestamp not after the stream's last       */
    uint32_t old_timestamp; /* new stream a minute behind the local clock  */
    uint32_t no_stream;     /* new stream, the stream table full           */
    uint32_t incomplete;    /* held when the input ended (vigil_mav_flush) */
};

struct vigil_mav_rx {
    struct vigil_mav_counts count;
    struct vigil_mav_sign *sign; /* NULL: no signature is required         */
    uint16_t n;                  /* bytes held in buf                      */
    uint16_t drop;               /* the frame last returned, dropped next  */
    uint16_t shadow;             /* buf[0, shadow): inside the unknown-id  */
                                 /* frame last returned (rescanned for     */
                                 /* frames of the table only)              */
    uint8_t buf[VIGIL_MAV_FRAME_MAX];
};

/* sign may be NULL (signed frames are then accepted unchecked). */
void vigil_mav_rx_init(struct vigil_mav_rx *rx, struct vigil_mav_sign *sign);

#define VIGIL_MAV_FRAME 1    /* a frame of a message in the table           */
#define VIGIL_MAV_UNKNOWN 2  /* a frame of an id not in the table (its CRC  */
                             /* cannot be checked; with a key, its signature */
                             /* is)                                          */
/* Feeds up to n bytes of in, one at a time, and stops at the first event:
 * returns VIGIL_MAV_FRAME or VIGIL_MAV_UNKNOWN with *out filled, a negative
 * vigil_err for a refused frame (VIGIL_ERR_CRC, _FLAGS, _TRUNC, _TOOBIG,
 * _UNSIGNED, _AUTH, _REPLAY, _STALE, _NOSPC; *out untouched, nor the
 * signing state), or 0 once every byte is consumed with no event pending.
 * *used is the number of bytes of in consumed; call again with the rest
 * (and with n = 0 after an event: bytes already held may hold another
 * frame). After a refusal the parser rescans the refused bytes from the
 * second one, so a frame that starts inside a bad one is not lost.
 * VIGIL_ERR_INVAL for NULL arguments. */
int vigil_mav_parse(struct vigil_mav_rx *rx, const uint8_t *in, size_t n, size_t *used,
                    struct vigil_mav_frame *out);
/* At the end of the input (a capture read to its end, a link closed):
 * returns the next event the held bytes give, as vigil_mav_parse with no
 * bytes would; when none is complete but bytes are held, gives up the
 * frame they begin (counted in count.incomplete), rescans them from the
 * second byte and returns VIGIL_ERR_EOF; 0 once nothing is held. Call
 * until it returns 0: a frame that starts inside the incomplete one is
 * returned, not lost. VIGIL_ERR_INVAL for NULL arguments. */
int vigil_mav_flush(struct vigil_mav_rx *rx, struct vigil_mav_frame *out);
/* The reason word of a refusal code: "bad-crc", "bad-incompat-flags",
 * "too-short", "too-long", "unsigned", "bad-signature", "replay",
 * "old-timestamp", "no-stream", "incomplete" (VIGIL_ERR_EOF); "error" for
 * any other code. */
const char *vigil_mav_reason(int rc);

/* ---- sending ------------------------------------------------------------------ */

/* The sender's header fields. seq is the next frame's and is incremented
 * by every frame written; v1 = 1 writes MAVLink 1; sign (MAVLink 2 only)
 * adds the signature. */
struct vigil_mav_tx {
    struct vigil_mav_sign *sign;
    uint8_t sys, comp, seq, v1;
};

/* Writes one frame of a payload of len bytes (MAVLink 2: trailing zeros
 * dropped, the first byte kept). Returns its length, or VIGIL_ERR_INVAL
 * (NULL, len 0 on MAVLink 2, signing on MAVLink 1), VIGIL_ERR_RANGE (an id
 * past 8 bits on MAVLink 1, past 24 bits, a timestamp past 48 bits),
 * VIGIL_ERR_NOSPC (cap too small); nothing is written or counted then. */
int vigil_mav_frame_write(struct vigil_mav_tx *tx, uint32_t msgid, uint8_t crc_extra,
                          const uint8_t *payload, size_t len, uint8_t *out, size_t cap);

/* ---- the codec ---------------------------------------------------------------- */

/* Struct (the typed struct of m) to payload: writes max_len bytes and
 * returns max_len. */
int vigil_mav_pack(const struct vigil_mav_msg *m, const void *msg,
                   uint8_t payload[VIGIL_MAV_PAYLOAD_MAX]);
/* Payload of len bytes to struct: bytes past len are zero, bytes past
 * max_len (extensions of a later definition) are ignored. */
int vigil_mav_unpack(const struct vigil_mav_msg *m, const uint8_t *payload, size_t len,
                     void *msg);
/* Packs and writes one frame of m (MAVLink 1: the min_len bytes without
 * extensions). The payload is packed in place, so out must hold the header
 * and max_len bytes even when the frame is shorter (VIGIL_MAV_FRAME_MAX
 * always does): VIGIL_ERR_NOSPC otherwise. Returns the frame's length or
 * a vigil_mav_frame_write error; on an error out may have been written,
 * tx is unchanged. */
int vigil_mav_send(struct vigil_mav_tx *tx, const struct vigil_mav_msg *m, const void *msg,
                   uint8_t *out, size_t cap);
/* Unpacks an accepted frame of m; VIGIL_ERR_KIND when it is of another
 * message. */
int vigil_mav_decode(const struct vigil_mav_frame *f, const struct vigil_mav_msg *m, void *msg);

/* ---- the typed messages (fields in definition order) -------------------------- */

/* HEARTBEAT (0) */
struct vigil_mav_heartbeat {
    uint8_t type;
    uint8_t autopilot;
    uint8_t base_mode;
    uint32_t custom_mode;
    uint8_t system_status;
    uint8_t mavlink_version;
};
/* SYSTEM_TIME (2) */
struct vigil_mav_system_time {
    uint64_t time_unix_usec;
    uint32_t time_boot_ms;
};
/* LOCAL_POSITION_NED (32) */
struct vigil_mav_local_position_ned {
    uint32_t time_boot_ms;
    float x;
    float y;
    float z;
    float vx;
    float vy;
    float vz;
};
/* GLOBAL_POSITION_INT (33) */
struct vigil_mav_global_position_int {
    uint32_t time_boot_ms;
    int32_t lat;
    int32_t lon;
    int32_t alt;
    int32_t relative_alt;
    int16_t vx;
    int16_t vy;
    int16_t vz;
    uint16_t hdg;
};
/* MISSION_ITEM (39) */
struct vigil_mav_mission_item {
    uint8_t target_system;
    uint8_t target_component;
    uint16_t seq;
    uint8_t frame;
    uint16_t command;
    uint8_t current;
    uint8_t autocontinue;
    float param1;
    float param2;
    float param3;
    float param4;
    float x;
    float y;
    float z;
    uint8_t mission_type;  /* extension */
};
/* MISSION_REQUEST (40) */
struct vigil_mav_mission_request {
    uint8_t target_system;
    uint8_t target_component;
    uint16_t seq;
    uint8_t mission_type;  /* extension */
};
/* MISSION_REQUEST_LIST (43) */
struct vigil_mav_mission_request_list {
    uint8_t target_system;
    uint8_t target_component;
    uint8_t mission_type;  /* extension */
};
/* MISSION_COUNT (44) */
struct vigil_mav_mission_count {
    uint8_t target_system;
    uint8_t target_component;
    uint16_t count;
    uint8_t mission_type;  /* extension */
    uint32_t opaque_id;  /* extension */
};
/* MISSION_CLEAR_ALL (45) */
struct vigil_mav_mission_clear_all {
    uint8_t target_system;
    uint8_t target_component;
    uint8_t mission_type;  /* extension */
};
/* MISSION_ACK (47) */
struct vigil_mav_mission_ack {
    uint8_t target_system;
    uint8_t target_component;
    uint8_t type;
    uint8_t mission_type;  /* extension */
    uint32_t opaque_id;  /* extension */
};
/* MISSION_REQUEST_INT (51) */
struct vigil_mav_mission_request_int {
    uint8_t target_system;
    uint8_t target_component;
    uint16_t seq;
    uint8_t mission_type;  /* extension */
};
/* MISSION_ITEM_INT (73) */
struct vigil_mav_mission_item_int {
    uint8_t target_system;
    uint8_t target_component;
    uint16_t seq;
    uint8_t frame;
    uint16_t command;
    uint8_t current;
    uint8_t autocontinue;
    float param1;
    float param2;
    float param3;
    float param4;
    int32_t x;
    int32_t y;
    float z;
    uint8_t mission_type;  /* extension */
};
/* COMMAND_LONG (76) */
struct vigil_mav_command_long {
    uint8_t target_system;
    uint8_t target_component;
    uint16_t command;
    uint8_t confirmation;
    float param1;
    float param2;
    float param3;
    float param4;
    float param5;
    float param6;
    float param7;
};
/* COMMAND_ACK (77) */
struct vigil_mav_command_ack {
    uint16_t command;
    uint8_t result;
    uint8_t progress;  /* extension */
    int32_t result_param2;  /* extension */
    uint8_t target_system;  /* extension */
    uint8_t target_component;  /* extension */
};
/* SET_POSITION_TARGET_LOCAL_NED (84) */
struct vigil_mav_set_position_target_local_ned {
    uint32_t time_boot_ms;
    uint8_t target_system;
    uint8_t target_component;
    uint8_t coordinate_frame;
    uint16_t type_mask;
    float x;
    float y;
    float z;
    float vx;
    float vy;
    float vz;
    float afx;
    float afy;
    float afz;
    float yaw;
    float yaw_rate;
};
/* POSITION_TARGET_LOCAL_NED (85) */
struct vigil_mav_position_target_local_ned {
    uint32_t time_boot_ms;
    uint8_t coordinate_frame;
    uint16_t type_mask;
    float x;
    float y;
    float z;
    float vx;
    float vy;
    float vz;
    float afx;
    float afy;
    float afz;
    float yaw;
    float yaw_rate;
};
/* HOME_POSITION (242) */
struct vigil_mav_home_position {
    int32_t latitude;
    int32_t longitude;
    int32_t altitude;
    float x;
    float y;
    float z;
    float q[4];
    float approach_x;
    float approach_y;
    float approach_z;
    uint64_t time_usec;  /* extension */
};
/* EXTENDED_SYS_STATE (245) */
struct vigil_mav_extended_sys_state {
    uint8_t vtol_state;
    uint8_t landed_state;
};
/* STATUSTEXT (253) */
struct vigil_mav_statustext {
    uint8_t severity;
    char text[50];
    uint16_t id;  /* extension */
    uint8_t chunk_seq;  /* extension */
};

/* vigil_mav_<name>_send(tx, msg, out, cap) and
 * vigil_mav_<name>_decode(frame, msg) for every message of the table:
 * vigil_mav_send and vigil_mav_decode with the message's entry (inline, so
 * that an image pays for none it does not call). */
#define VIGIL_MAV_X_(N, n, id)                                                  \
    static inline int vigil_mav_##n##_send(struct vigil_mav_tx *tx,             \
                                           const struct vigil_mav_##n *msg,     \
                                           uint8_t *out, size_t cap)            \
    {                                                                           \
        return vigil_mav_send(tx, &vigil_mav_msgs[VIGIL_MAV_MSG_##N], msg, out, cap); \
    }                                                                           \
    static inline int vigil_mav_##n##_decode(const struct vigil_mav_frame *f,   \
                                             struct vigil_mav_##n *msg)         \
    {                                                                           \
        return vigil_mav_decode(f, &vigil_mav_msgs[VIGIL_MAV_MSG_##N], msg);    \
    }
VIGIL_MAV_MESSAGES(VIGIL_MAV_X_)
#undef VIGIL_MAV_X_

#ifdef __cplusplus
}
#endif

#endif
