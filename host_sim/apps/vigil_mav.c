/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/apps/vigil_mav.c - `vigil-mav`, MAVLink for people reading a
 * serial capture: `decode` prints every frame of the bytes on stdin, one
 * line each, and `encode` writes one frame. Both use the core's mavlink
 * module and its one message table (include/vigil/mavlink.h); the output
 * format and the refusal words are in usage() and docs/design/mavlink.md.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "vigil/err.h"
#include "vigil/mavlink.h"
#include "vigil/version.h"

#define STREAMS 256
/* 2015-01-01 00:00:00 UTC, the signing timestamp's epoch, in Unix seconds */
#define SIGN_EPOCH 1420070400

static void usage(FILE *f)
{
    fprintf(f,
        "usage: vigil-mav decode [--key HEX]\n"
        "       vigil-mav encode [--v1] [--sys N --comp N --seq N] [--key HEX --link N --timestamp T]\n"
        "                        NAME [field=value ...]\n"
        "       vigil-mav --help | --version\n"
        "decode reads raw MAVLink 1 and 2 bytes on stdin and prints one line per frame:\n"
        "  <msgid> <NAME> sys=<n> comp=<n> seq=<n> <field>=<value> ...\n"
        "    every field in definition order (extensions included, 0 when not carried);\n"
        "    integers in decimal, floats as %%.9g, numeric arrays comma-separated, char\n"
        "    arrays as a double-quoted string up to the first NUL (\\\" \\\\ \\xHH escapes)\n"
        "  <msgid> UNKNOWN sys=<n> comp=<n> seq=<n> len=<n>   an id not in the table\n"
        "  ! <reason>   a refused frame; reason is one of bad-crc, bad-incompat-flags,\n"
        "    too-short, too-long, unsigned, bad-signature, replay, old-timestamp, no-stream,\n"
        "    incomplete (the input ended inside a frame)\n"
        "  With --key (the 32-byte secret key as 64 hex digits) every frame must be signed\n"
        "  with it; unsigned frames are refused.\n"
        "encode writes one frame of message NAME to stdout: MAVLink 2 (trailing zeros\n"
        "  truncated) unless --v1; fields not given are 0, a numeric array as comma-separated\n"
        "  values, a char array as the plain string. Defaults: --sys 1 --comp 1 --seq 0;\n"
        "  signed with --key, on link --link (0), at --timestamp T in 10 us units since\n"
        "  2015-01-01 UTC (default: now).\n"
        "Messages: ");
    for (size_t i = 0; i < VIGIL_MAV_MSG_COUNT; i++) {
        fprintf(f, "%s%s", i ? " " : "", vigil_mav_msg_name(&vigil_mav_msgs[i]));
    }
    fprintf(f, "\n");
}

__attribute__((format(printf, 1, 2))) static int fail_usage(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "vigil-mav: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    usage(stderr);
    return 2;
}

static int parse_u64(const char *s, uint64_t max, uint64_t *out)
{
    if (*s == '\0' || *s == '-' || *s == '+' || *s == ' ') {
        return -1;
    }
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 0);
    if (errno != 0 || *end != '\0' || v > max) {
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_i64(const char *s, int64_t min, int64_t max, int64_t *out)
{
    if (*s == '\0' || *s == ' ') {
        return -1;
    }
    char *end;
    errno = 0;
    long long v = strtoll(s, &end, 0);
    if (errno != 0 || *end != '\0' || v < min || v > max) {
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_key(const char *s, uint8_t key[VIGIL_MAV_KEY_LEN])
{
    if (strlen(s) != 2u * VIGIL_MAV_KEY_LEN) {
        return -1;
    }
    for (unsigned i = 0; i < VIGIL_MAV_KEY_LEN; i++) {
        unsigned v = 0;
        for (int k = 0; k < 2; k++) {
            char c = s[2 * i + (unsigned)k];
            unsigned d;
            if (c >= '0' && c <= '9') d = (unsigned)(c - '0');
            else if (c >= 'a' && c <= 'f') d = (unsigned)(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F') d = (unsigned)(c - 'A' + 10);
            else return -1;
            v = v * 16u + d;
        }
        key[i] = (uint8_t)v;
    }
    return 0;
}

/* ---- decode ---------------------------------------------------------------- */

static void print_elem(FILE *o, unsigned type, const uint8_t *p)
{
    switch (type) {
    case VIGIL_MAV_UINT8: fprintf(o, "%u", (unsigned)*p); break;
    case VIGIL_MAV_INT8: { int8_t v; memcpy(&v, p, 1); fprintf(o, "%d", v); } break;
    case VIGIL_MAV_UINT16: { uint16_t v; memcpy(&v, p, 2); fprintf(o, "%u", (unsigned)v); } break;
    case VIGIL_MAV_INT16: { int16_t v; memcpy(&v, p, 2); fprintf(o, "%d", v); } break;
    case VIGIL_MAV_UINT32: { uint32_t v; memcpy(&v, p, 4); fprintf(o, "%" PRIu32, v); } break;
    case VIGIL_MAV_INT32: { int32_t v; memcpy(&v, p, 4); fprintf(o, "%" PRId32, v); } break;
    case VIGIL_MAV_FLOAT: { float v; memcpy(&v, p, 4); fprintf(o, "%.9g", (double)v); } break;
    case VIGIL_MAV_UINT64: { uint64_t v; memcpy(&v, p, 8); fprintf(o, "%" PRIu64, v); } break;
    default: { int64_t v; memcpy(&v, p, 8); fprintf(o, "%" PRId64, v); } break;
    }
}

static void print_frame(FILE *o, const struct vigil_mav_frame *f)
{
    if (f->msg == NULL) {
        fprintf(o, "%" PRIu32 " UNKNOWN sys=%u comp=%u seq=%u len=%u\n", f->msgid, f->sys,
                f->comp, f->seq, f->len);
        return;
    }
    const struct vigil_mav_msg *m = f->msg;
    uint64_t buf[64];
    if (vigil_mav_decode(f, m, buf) != 0) {
        fprintf(o, "! error\n");
        return;
    }
    const uint8_t *s = (const uint8_t *)buf;
    fprintf(o, "%" PRIu32 " %s sys=%u comp=%u seq=%u", f->msgid, vigil_mav_msg_name(m), f->sys,
            f->comp, f->seq);
    for (unsigned i = 0; i < m->nfields; i++) {
        const struct vigil_mav_field *fl = &m->fields[i];
        unsigned size = vigil_mav_type_size(fl->type);
        fprintf(o, " %s=", vigil_mav_field_name(m, i));
        if (fl->type == VIGIL_MAV_CHAR) {
            unsigned n = fl->count ? fl->count : 1u;
            fputc('"', o);
            for (unsigned k = 0; k < n && s[fl->offset + k] != 0; k++) {
                uint8_t c = s[fl->offset + k];
                if (c == '"' || c == '\\') fprintf(o, "\\%c", c);
                else if (c >= 0x20 && c < 0x7F) fputc(c, o);
                else fprintf(o, "\\x%02x", c);
            }
            fputc('"', o);
            continue;
        }
        for (unsigned k = 0; k < (fl->count ? fl->count : 1u); k++) {
            if (k > 0) {
                fputc(',', o);
            }
            print_elem(o, fl->type, s + fl->offset + k * size);
        }
    }
    fputc('\n', o);
}

static int cmd_decode(int argc, char **argv)
{
    const char *key_hex = NULL;
    for (int i = 0; i < argc; i++) {
        if (!strcmp(argv[i], "--key")) {
            if (i + 1 >= argc) return fail_usage("option '%s' needs a value", argv[i]);
            key_hex = argv[++i];
        } else if (argv[i][0] == '-') {
            return fail_usage("unknown option '%s'", argv[i]);
        } else {
            return fail_usage("decode: unexpected argument '%s' (the bytes come on stdin)", argv[i]);
        }
    }
    static struct vigil_mav_stream streams[STREAMS];
    struct vigil_mav_sign sign;
    if (key_hex != NULL) {
        uint8_t key[VIGIL_MAV_KEY_LEN];
        if (parse_key(key_hex, key) != 0) {
            return fail_usage("--key '%s': expected 64 hex digits", key_hex);
        }
        (void)vigil_mav_sign_init(&sign, key, 0, 0, streams, STREAMS);
    }
    static struct vigil_mav_rx rx;
    vigil_mav_rx_init(&rx, key_hex != NULL ? &sign : NULL);
    uint8_t in[4096];
    size_t n;
    while ((n = fread(in, 1, sizeof in, stdin)) > 0) {
        size_t off = 0;
        for (;;) {
            size_t used;
            struct vigil_mav_frame f;
            int rc = vigil_mav_parse(&rx, in + off, n - off, &used, &f);
            off += used;
            if (rc == 0) {
                break;
            }
            if (rc > 0) {
                print_frame(stdout, &f);
            } else {
                printf("! %s\n", vigil_mav_reason(rc));
            }
        }
    }
    if (ferror(stdin)) {
        fprintf(stderr, "vigil-mav: reading stdin: %s\n", strerror(errno));
        return 1;
    }
    /* the end of the input: a frame cut short is named, and what it held
     * rescanned (at most one pass a held byte) */
    for (unsigned k = 0; k <= VIGIL_MAV_FRAME_MAX; k++) {
        struct vigil_mav_frame f;
        int rc = vigil_mav_flush(&rx, &f);
        if (rc == 0) {
            break;
        }
        if (rc > 0) {
            print_frame(stdout, &f);
        } else {
            printf("! %s\n", vigil_mav_reason(rc));
        }
    }
    if (fflush(stdout) != 0) {
        return 1;
    }
    return 0;
}

/* ---- encode ---------------------------------------------------------------- */

/* One element of type from text s into p; 0 or -1. */
static int set_elem(unsigned type, const char *s, uint8_t *p)
{
    uint64_t u;
    int64_t v;
    switch (type) {
    case VIGIL_MAV_UINT8:
    case VIGIL_MAV_CHAR:
        if (parse_u64(s, UINT8_MAX, &u)) return -1;
        *p = (uint8_t)u;
        return 0;
    case VIGIL_MAV_INT8:
        if (parse_i64(s, INT8_MIN, INT8_MAX, &v)) return -1;
        { int8_t x = (int8_t)v; memcpy(p, &x, 1); }
        return 0;
    case VIGIL_MAV_UINT16:
        if (parse_u64(s, UINT16_MAX, &u)) return -1;
        { uint16_t x = (uint16_t)u; memcpy(p, &x, 2); }
        return 0;
    case VIGIL_MAV_INT16:
        if (parse_i64(s, INT16_MIN, INT16_MAX, &v)) return -1;
        { int16_t x = (int16_t)v; memcpy(p, &x, 2); }
        return 0;
    case VIGIL_MAV_UINT32:
        if (parse_u64(s, UINT32_MAX, &u)) return -1;
        { uint32_t x = (uint32_t)u; memcpy(p, &x, 4); }
        return 0;
    case VIGIL_MAV_INT32:
        if (parse_i64(s, INT32_MIN, INT32_MAX, &v)) return -1;
        { int32_t x = (int32_t)v; memcpy(p, &x, 4); }
        return 0;
    case VIGIL_MAV_FLOAT: {
        char *end;
        if (*s == '\0') return -1;
        float x = strtof(s, &end);
        if (*end != '\0') return -1;
        memcpy(p, &x, 4);
        return 0;
    }
    case VIGIL_MAV_UINT64:
        if (parse_u64(s, UINT64_MAX, &u)) return -1;
        memcpy(p, &u, 8);
        return 0;
    default:
        if (parse_i64(s, INT64_MIN, INT64_MAX, &v)) return -1;
        memcpy(p, &v, 8);
        return 0;
    }
}

/* Sets field=value of m in the struct at s; 0, or prints why and -1. */
static int set_field(const struct vigil_mav_msg *m, uint8_t *s, const char *arg, uint8_t *seen)
{
    const char *eq = strchr(arg, '=');
    size_t klen = (size_t)(eq - arg);
    unsigned i = 0;
    while (i < m->nfields && !(strlen(vigil_mav_field_name(m, i)) == klen &&
                               !strncmp(vigil_mav_field_name(m, i), arg, klen))) {
        i++;
    }
    if (i == m->nfields) {
        fprintf(stderr, "vigil-mav: %s has no field '%.*s'\n", vigil_mav_msg_name(m), (int)klen, arg);
        return -1;
    }
    if (seen[i]++) {
        fprintf(stderr, "vigil-mav: field '%.*s' given twice\n", (int)klen, arg);
        return -1;
    }
    const struct vigil_mav_field *f = &m->fields[i];
    const char *val = eq + 1;
    unsigned size = vigil_mav_type_size(f->type), n = f->count ? f->count : 1u;
    if (f->type == VIGIL_MAV_CHAR && f->count > 0u) {
        size_t len = strlen(val);
        if (len > n) {
            fprintf(stderr, "vigil-mav: %s: %zu characters, the field holds %u\n",
                    vigil_mav_field_name(m, i), len, n);
            return -1;
        }
        memcpy(s + f->offset, val, len);
        return 0;
    }
    char tmp[1024];
    if (strlen(val) >= sizeof tmp) {
        fprintf(stderr, "vigil-mav: %s: value too long\n", vigil_mav_field_name(m, i));
        return -1;
    }
    strcpy(tmp, val);
    char *cur = tmp;
    for (unsigned k = 0; k < n; k++) {
        char *comma = strchr(cur, ',');
        if (comma != NULL) {
            *comma = '\0';
        }
        if (set_elem(f->type, cur, s + f->offset + k * size) != 0) {
            fprintf(stderr, "vigil-mav: %s: '%s' is not a %s\n", vigil_mav_field_name(m, i),
                    cur, vigil_mav_type_name(f->type));
            return -1;
        }
        if (comma == NULL) {
            if (f->count > 0u && k + 1u != n) {
                fprintf(stderr, "vigil-mav: %s: %u values given, the array holds %u\n",
                        vigil_mav_field_name(m, i), k + 1u, n);
                return -1;
            }
            return 0;
        }
        cur = comma + 1;
    }
    fprintf(stderr, "vigil-mav: %s: more than %u values\n", vigil_mav_field_name(m, i), n);
    return -1;
}

static int cmd_encode(int argc, char **argv)
{
    uint64_t sys = 1, comp = 1, seq = 0, link = 0, ts = 0;
    int v1 = 0, have_ts = 0, have_link = 0;
    const char *key_hex = NULL, *name = NULL;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--v1")) {
            v1 = 1;
        } else if (!strcmp(a, "--sys") || !strcmp(a, "--comp") || !strcmp(a, "--seq") ||
                   !strcmp(a, "--link") || !strcmp(a, "--timestamp") || !strcmp(a, "--key")) {
            if (i + 1 >= argc) return fail_usage("option '%s' needs a value", a);
            const char *v = argv[++i];
            if (!strcmp(a, "--key")) {
                key_hex = v;
                continue;
            }
            uint64_t *dst = !strcmp(a, "--sys") ? &sys : !strcmp(a, "--comp") ? &comp
                          : !strcmp(a, "--seq") ? &seq : !strcmp(a, "--link") ? &link : &ts;
            uint64_t max = dst == &ts ? VIGIL_MAV_TS_MAX : 255u;
            if (parse_u64(v, max, dst) != 0) {
                return fail_usage("%s '%s': expected an integer in 0 .. %s", a, v,
                                  dst == &ts ? "2^48-1" : "255");
            }
            have_ts |= dst == &ts;
            have_link |= dst == &link;
        } else if (a[0] == '-' && a[1] == '-') {
            return fail_usage("unknown option '%s'", a);
        } else if (name == NULL) {
            name = a;
        } else if (strchr(a, '=') == NULL) {
            return fail_usage("'%s': expected field=value", a);
        }
    }
    if (name == NULL) {
        return fail_usage("encode: no message name given");
    }
    const struct vigil_mav_msg *m = vigil_mav_msg_by_name(name);
    if (m == NULL) {
        return fail_usage("encode: unknown message '%s'", name);
    }
    if (key_hex == NULL && (have_ts || have_link)) {
        return fail_usage("--link and --timestamp sign a frame: they need --key");
    }
    if (key_hex != NULL && v1) {
        return fail_usage("--key: MAVLink 1 frames cannot be signed");
    }
    struct vigil_mav_sign sign;
    if (key_hex != NULL) {
        uint8_t key[VIGIL_MAV_KEY_LEN];
        if (parse_key(key_hex, key) != 0) {
            return fail_usage("--key '%s': expected 64 hex digits", key_hex);
        }
        if (!have_ts) {
            time_t now = time(NULL);
            ts = now > SIGN_EPOCH ? (uint64_t)(now - SIGN_EPOCH) * 100000u : 0u;
        }
        (void)vigil_mav_sign_init(&sign, key, (uint8_t)link, ts, NULL, 0);
    }
    uint64_t buf[64];
    uint8_t seen[256];
    memset(buf, 0, sizeof buf);
    memset(seen, 0, sizeof seen);
    int after_name = 0;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (a[0] == '-' && a[1] == '-') {
            i += strcmp(a, "--v1") != 0; /* skip the option's value */
            continue;
        }
        if (!after_name) {
            after_name = 1;
            continue;
        }
        if (set_field(m, (uint8_t *)buf, a, seen) != 0) {
            return 2;
        }
    }
    struct vigil_mav_tx tx = {key_hex != NULL ? &sign : NULL, (uint8_t)sys, (uint8_t)comp,
                              (uint8_t)seq, (uint8_t)v1};
    uint8_t out[VIGIL_MAV_FRAME_MAX];
    int n = vigil_mav_send(&tx, m, buf, out, sizeof out);
    if (n < 0) {
        fprintf(stderr, "vigil-mav: %s\n", vigil_strerror(n));
        return 1;
    }
    if (fwrite(out, 1, (size_t)n, stdout) != (size_t)n || fflush(stdout) != 0) {
        fprintf(stderr, "vigil-mav: writing stdout: %s\n", strerror(errno));
        return 1;
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    const char *c = argv[1];
    if (!strcmp(c, "--help") || !strcmp(c, "-h")) {
        usage(stdout);
        return 0;
    }
    if (!strcmp(c, "--version")) {
        printf("vigil-mav %s\n", VIGIL_VERSION_STRING);
        return 0;
    }
    if (!strcmp(c, "decode")) {
        return cmd_decode(argc - 2, argv + 2);
    }
    if (!strcmp(c, "encode")) {
        return cmd_encode(argc - 2, argv + 2);
    }
    if (c[0] == '-') {
        return fail_usage("unknown option '%s'", c);
    }
    return fail_usage("unknown command '%s' (decode or encode)", c);
}
