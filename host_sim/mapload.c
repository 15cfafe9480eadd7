/* SPDX-License-Identifier: BSD-3-Clause */
/* Moving AI .map parser; see mapload.h. Two passes: validate everything,
 * then write the caller's outputs, so a failure leaves them untouched. */
#include "mapload.h"

#include <stdio.h>
#include <string.h>

#include "vigil/err.h"

struct cursor {
    const char *buf;
    size_t len, pos;
    unsigned line; /* 1-based */
};

/* Next line as [*s, *s + *n) without its line ending; 0 at end of input. */
static int next_line(struct cursor *c, const char **s, size_t *n)
{
    if (c->pos >= c->len) {
        return 0;
    }
    size_t i = c->pos;
    while (i < c->len && c->buf[i] != '\n') {
        i++;
    }
    *s = c->buf + c->pos;
    *n = i - c->pos;
    if (*n > 0 && (*s)[*n - 1] == '\r') {
        (*n)--;
    }
    c->pos = i < c->len ? i + 1 : i;
    c->line++;
    return 1;
}

static int fail(char *msg, size_t cap, int code, unsigned line, unsigned col,
                const char *what)
{
    if (msg != NULL && cap > 0) {
        snprintf(msg, cap, "line %u, column %u: %s", line, col, what);
    }
    return code;
}

/* "<key> <number>"; returns the number or -1 with *col at the fault. */
static long keyed_number(const char *s, size_t n, const char *key, unsigned *col)
{
    size_t k = strlen(key);
    if (n < k + 2 || memcmp(s, key, k) != 0 || s[k] != ' ') {
        *col = 1;
        return -1;
    }
    long v = 0;
    for (size_t i = k + 1; i < n; i++) {
        if (s[i] < '0' || s[i] > '9' || v > 100000) {
            *col = (unsigned)i + 1u;
            return -1;
        }
        v = v * 10 + (s[i] - '0');
    }
    return v;
}

static int cell_kind(char ch)
{
    if (ch == '.' || ch == 'G' || ch == 'S') {
        return 0;
    }
    if (ch == '@' || ch == 'O' || ch == 'T' || ch == 'W') {
        return 1;
    }
    return -1;
}

static int parse(const char *buf, size_t len, uint16_t max_w, uint16_t max_h,
                 uint16_t *w, uint16_t *h, uint8_t *blocked, char *msg, size_t cap)
{
    struct cursor c = {buf, len, 0, 0};
    const char *s;
    size_t n;
    unsigned col = 1;
    char what[96];
    if (!next_line(&c, &s, &n) || n != 11 || memcmp(s, "type octile", 11) != 0) {
        return fail(msg, cap, VIGIL_ERR_RANGE, 1, 1, "expected 'type octile'");
    }
    if (!next_line(&c, &s, &n)) {
        return fail(msg, cap, VIGIL_ERR_RANGE, 2, 1, "expected 'height H'");
    }
    long hh = keyed_number(s, n, "height", &col);
    if (hh < 1) {
        return fail(msg, cap, VIGIL_ERR_RANGE, c.line, col, "expected 'height H', H >= 1");
    }
    if (!next_line(&c, &s, &n)) {
        return fail(msg, cap, VIGIL_ERR_RANGE, 3, 1, "expected 'width W'");
    }
    long ww = keyed_number(s, n, "width", &col);
    if (ww < 1) {
        return fail(msg, cap, VIGIL_ERR_RANGE, c.line, col, "expected 'width W', W >= 1");
    }
    if (hh > max_h) {
        snprintf(what, sizeof what, "height %ld exceeds the limit %u", hh, max_h);
        return fail(msg, cap, VIGIL_ERR_LIMIT, 2, 8, what);
    }
    if (ww > max_w) {
        snprintf(what, sizeof what, "width %ld exceeds the limit %u", ww, max_w);
        return fail(msg, cap, VIGIL_ERR_LIMIT, 3, 7, what);
    }
    if (!next_line(&c, &s, &n) || n != 3 || memcmp(s, "map", 3) != 0) {
        return fail(msg, cap, VIGIL_ERR_RANGE, 4, 1, "expected 'map'");
    }
    for (long y = 0; y < hh; y++) {
        if (!next_line(&c, &s, &n)) {
            snprintf(what, sizeof what, "map ends after %ld of %ld rows", y, hh);
            return fail(msg, cap, VIGIL_ERR_RANGE, c.line + 1u, 1, what);
        }
        for (size_t x = 0; x < n && (long)x < ww; x++) {
            int k = cell_kind(s[x]);
            if (k < 0) {
                unsigned char ch = (unsigned char)s[x];
                if (ch >= 32 && ch < 127) {
                    snprintf(what, sizeof what, "unknown map character '%c'", ch);
                } else {
                    snprintf(what, sizeof what, "unknown map character 0x%02x", ch);
                }
                return fail(msg, cap, VIGIL_ERR_RANGE, c.line, (unsigned)x + 1u, what);
            }
            if (blocked != NULL) {
                blocked[(size_t)y * (size_t)ww + x] = (uint8_t)k;
            }
        }
        if ((long)n != ww) {
            snprintf(what, sizeof what, "row has %ld cells, expected %ld", (long)n, ww);
            return fail(msg, cap, VIGIL_ERR_RANGE, c.line,
                        (unsigned)((long)n < ww ? n + 1 : (size_t)ww + 1), what);
        }
    }
    while (next_line(&c, &s, &n)) {
        if (n != 0) {
            return fail(msg, cap, VIGIL_ERR_RANGE, c.line, 1,
                        "text after the last map row");
        }
    }
    if (w != NULL) {
        *w = (uint16_t)ww;
        *h = (uint16_t)hh;
    }
    if (msg != NULL && cap > 0) {
        msg[0] = '\0';
    }
    return 0;
}

int mapload_parse(const char *buf, size_t len, uint16_t max_w, uint16_t max_h,
                  uint16_t *w, uint16_t *h, uint8_t *blocked, char *msg, size_t msgcap)
{
    if (buf == NULL || w == NULL || h == NULL || blocked == NULL) {
        return fail(msg, msgcap, VIGIL_ERR_INVAL, 0, 0, "no buffer");
    }
    int rc = parse(buf, len, max_w, max_h, NULL, NULL, NULL, msg, msgcap);
    if (rc != 0) {
        return rc;
    }
    return parse(buf, len, max_w, max_h, w, h, blocked, msg, msgcap);
}
