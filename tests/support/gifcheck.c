/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/gifcheck.c - `gifcheck FILE`: is FILE a well-formed GIF, and how
 * many frames does it hold? Walks the whole block structure (GIF89a
 * specification: header, logical screen, colour tables, extensions, image
 * descriptors, trailer) and decodes every frame's LZW data, checking that
 * each frame lies inside the logical screen, has a colour table, decodes to
 * exactly width x height pixels and uses only colour indices its table
 * has. Prints "GIF WxH, N frames" and exits 0; otherwise names the problem
 * (frame, byte offset) and exits 1. Used by tests/sim/test_gif.sh on
 * swarm.gif: a picture viewers show, not just a file that starts with
 * "GIF89a".
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct rd {
    const uint8_t *b;
    size_t n, at;
    const char *file;
};

static int fail(const struct rd *r, int frame, const char *what)
{
    fprintf(stderr, "gifcheck: %s: frame %d, byte %zu: %s\n", r->file, frame, r->at, what);
    return 1;
}

static int need(const struct rd *r, size_t k)
{
    return r->at + k <= r->n;
}

static unsigned u16(const struct rd *r, size_t at)
{
    return (unsigned)r->b[at] | (unsigned)r->b[at + 1] << 8;
}

/* Sub-blocks from r->at to the 0 terminator; with out != NULL their bytes
 * are gathered there (cap bytes at most). Returns bytes of data, or -1 if
 * the file ends first. */
static long sub_blocks(struct rd *r, uint8_t *out, size_t cap)
{
    size_t got = 0;
    for (;;) {
        if (!need(r, 1))
            return -1;
        size_t k = r->b[r->at++];
        if (k == 0)
            return (long)got;
        if (!need(r, k))
            return -1;
        if (out && got + k <= cap)
            memcpy(out + got, r->b + r->at, k);
        got += k;
        r->at += k;
    }
}

/* Decode the LZW stream d[0..n) (code size min) into w * h pixels, each
 * below ncol. Returns NULL or what is wrong. */
static const char *lzw_check(const uint8_t *d, size_t n, int min, size_t pixels, int ncol)
{
    static uint16_t prefix[4096];
    static uint8_t suffix[4096], first[4096];
    static uint8_t stack[4096];
    int clear = 1 << min, eoi = clear + 1, next = eoi + 1, size = min + 1, prev = -1;
    size_t bitpos = 0, out = 0;
    for (int i = 0; i < clear; i++) {
        suffix[i] = (uint8_t)i;
        first[i] = (uint8_t)i;
        prefix[i] = 0xffff;
    }
    for (;;) {
        if ((bitpos + (size_t)size + 7) / 8 > n)
            return "LZW data ends before the end-of-information code";
        int code = 0;
        for (int k = 0; k < size; k++, bitpos++)
            code |= ((d[bitpos / 8] >> (bitpos % 8)) & 1) << k;
        if (code == clear) {
            next = eoi + 1;
            size = min + 1;
            prev = -1;
            continue;
        }
        if (code == eoi)
            break;
        int c = code;
        int sp = 0;
        if (prev < 0) {
            if (code >= clear)
                return "LZW stream starts with a code that is not a colour";
        } else if (code > next || (code == next && next >= 4096)) {
            return "LZW code not in the table";
        }
        if (code == next) { /* the string of prev plus its own first byte */
            stack[sp++] = first[prev];
            c = prev;
        }
        while (c >= 0 && c != 0xffff) {
            if (sp >= 4096)
                return "LZW string longer than the table";
            stack[sp++] = suffix[c];
            c = c < clear ? 0xffff : prefix[c];
        }
        if (out + (size_t)sp > pixels)
            return "more pixels than the frame has";
        while (sp > 0) {
            if (stack[--sp] >= ncol)
                return "colour index beyond the colour table";
            out++;
        }
        if (prev >= 0 && next < 4096) {
            prefix[next] = (uint16_t)prev;
            suffix[next] = first[code == next ? prev : code];
            first[next] = first[prev];
            next++;
            if (next == (1 << size) && size < 12)
                size++;
        }
        prev = code;
    }
    if (out != pixels)
        return "fewer pixels than the frame has";
    return NULL;
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: gifcheck FILE.gif\n");
        return 2;
    }
    FILE *f = fopen(argv[1], "rb");
    if (!f) {
        perror(argv[1]);
        return 1;
    }
    size_t cap = 1 << 20, n = 0;
    uint8_t *b = malloc(cap);
    size_t k;
    while (b && (k = fread(b + n, 1, cap - n, f)) > 0) {
        n += k;
        if (n == cap) {
            uint8_t *nb = realloc(b, cap *= 2);
            if (!nb) {
                free(b);
                b = NULL;
            }
            b = nb;
        }
    }
    int rd_err = ferror(f); /* a failed read is not a short GIF */
    fclose(f);
    if (b && rd_err) {
        fprintf(stderr, "gifcheck: reading %s failed\n", argv[1]);
        free(b);
        return 1;
    }
    if (!b) {
        fprintf(stderr, "gifcheck: %s: out of memory\n", argv[1]);
        return 1;
    }
    struct rd r = { b, n, 0, argv[1] };
    int rc = 0, frames = 0;
    uint8_t *data = NULL;
    if (!need(&r, 13) || (memcmp(b, "GIF89a", 6) && memcmp(b, "GIF87a", 6))) {
        rc = fail(&r, 0, "no GIF87a / GIF89a header");
        goto out;
    }
    unsigned sw = u16(&r, 6), sh = u16(&r, 8);
    int gct = b[10] & 0x80 ? 2 << (b[10] & 7) : 0;
    r.at = 13 + 3 * (size_t)gct;
    if (!need(&r, 0)) {
        rc = fail(&r, 0, "file ends in the global colour table");
        goto out;
    }
    data = malloc(n);
    if (!data) {
        rc = fail(&r, 0, "out of memory");
        goto out;
    }
    for (;;) {
        if (!need(&r, 1)) {
            rc = fail(&r, frames, "file ends without the trailer (0x3b)");
            goto out;
        }
        uint8_t t = b[r.at++];
        if (t == 0x3b)
            break;
        if (t == 0x21) {
            if (!need(&r, 1) || (r.at++, sub_blocks(&r, NULL, 0) < 0)) {
                rc = fail(&r, frames, "file ends inside an extension");
                goto out;
            }
            continue;
        }
        if (t != 0x2c) {
            r.at--;
            rc = fail(&r, frames, "neither an extension, an image nor the trailer");
            goto out;
        }
        frames++;
        if (!need(&r, 9)) {
            rc = fail(&r, frames, "file ends in an image descriptor");
            goto out;
        }
        unsigned x = u16(&r, r.at), y = u16(&r, r.at + 2);
        unsigned w = u16(&r, r.at + 4), h = u16(&r, r.at + 6);
        uint8_t pk = b[r.at + 8];
        r.at += 9;
        if (w == 0 || h == 0 || x + w > sw || y + h > sh) {
            rc = fail(&r, frames, "frame outside the logical screen");
            goto out;
        }
        int ncol = gct;
        if (pk & 0x80) {
            ncol = 2 << (pk & 7);
            r.at += 3 * (size_t)ncol;
        }
        if (ncol == 0) {
            rc = fail(&r, frames, "no colour table for this frame");
            goto out;
        }
        if (!need(&r, 1)) {
            rc = fail(&r, frames, "file ends before the LZW data");
            goto out;
        }
        int min = b[r.at++];
        if (min < 2 || min > 8) {
            rc = fail(&r, frames, "LZW minimum code size not in 2..8");
            goto out;
        }
        long dn = sub_blocks(&r, data, n);
        if (dn < 0) {
            rc = fail(&r, frames, "file ends inside the LZW data");
            goto out;
        }
        const char *why = lzw_check(data, (size_t)dn, min, (size_t)w * h, ncol);
        if (why) {
            rc = fail(&r, frames, why);
            goto out;
        }
    }
    if (frames == 0) {
        rc = fail(&r, 0, "no image in the file");
        goto out;
    }
    printf("GIF %ux%u, %d frames\n", sw, sh, frames);
out:
    free(data);
    free(b);
    return rc;
}
