/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/pngstat.c - pixels of a rectangle of a PNG screenshot, for
 * tests/sim/test_replay.sh:
 *   pngstat diff A.png B.png X Y W H     pixels (of W x H from X, Y) whose
 *                                        colour differs between A and B
 *   pngstat count A.png X Y W H RRGGBB...  pixels of exactly each colour
 *   pngstat size A.png                   "W H"
 * Reads 8-bit RGB and RGBA PNGs, not interlaced (what Chromium writes):
 * the chunks, the zlib stream of the IDAT chunks (zlib's uncompress) and
 * the five row filters of the PNG specification. Alpha is ignored. Exits
 * 0, 1 with a message when the file is not such a PNG or the rectangle
 * leaves the image, 2 on a wrong command line.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

struct img {
    uint32_t w, h;
    unsigned bpp; /* bytes per pixel: 3 or 4 */
    uint8_t *px;  /* h rows of w * bpp bytes */
};

static uint32_t be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static int bad(const char *file, const char *what)
{
    fprintf(stderr, "pngstat: %s: %s\n", file, what);
    return 1;
}

static int paeth(int a, int b, int c)
{
    int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

static int load(const char *file, struct img *im)
{
    FILE *f = fopen(file, "rb");
    if (!f)
        return bad(file, "cannot open");
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *b = n > 0 ? malloc((size_t)n) : NULL;
    if (!b || fread(b, 1, (size_t)n, f) != (size_t)n) {
        fclose(f);
        free(b);
        return bad(file, "cannot read");
    }
    fclose(f);
    static const uint8_t sig[8] = { 137, 80, 78, 71, 13, 10, 26, 10 };
    if (n < 8 || memcmp(b, sig, 8)) {
        free(b);
        return bad(file, "not a PNG");
    }
    uint8_t *z = malloc((size_t)n);
    size_t zn = 0;
    int ok_hdr = 0;
    for (long at = 8; at + 12 <= n;) {
        uint32_t len = be32(b + at);
        const uint8_t *type = b + at + 4, *data = b + at + 8;
        if ((long)len > n - at - 12) {
            free(b);
            free(z);
            return bad(file, "chunk runs past the end");
        }
        if (!memcmp(type, "IHDR", 4) && len == 13) {
            im->w = be32(data);
            im->h = be32(data + 4);
            if (data[8] != 8 || (data[9] != 2 && data[9] != 6) || data[12] != 0) {
                free(b);
                free(z);
                return bad(file, "not 8-bit RGB or RGBA without interlace");
            }
            im->bpp = data[9] == 6 ? 4 : 3;
            ok_hdr = 1;
        } else if (!memcmp(type, "IDAT", 4)) {
            memcpy(z + zn, data, len);
            zn += len;
        } else if (!memcmp(type, "IEND", 4)) {
            break;
        }
        at += 12 + (long)len;
    }
    free(b);
    if (!ok_hdr || im->w == 0 || im->h == 0 || im->w > 1u << 15 || im->h > 1u << 15) {
        free(z);
        return bad(file, "no usable IHDR");
    }
    size_t stride = (size_t)im->w * im->bpp;
    uLongf raw_n = (uLongf)(im->h * (stride + 1));
    uint8_t *raw = malloc(raw_n);
    im->px = malloc(im->h * stride);
    if (!raw || !im->px || uncompress(raw, &raw_n, z, (uLong)zn) != Z_OK ||
        raw_n != im->h * (stride + 1)) {
        free(z);
        free(raw);
        return bad(file, "the image data does not inflate to its size");
    }
    free(z);
    for (uint32_t y = 0; y < im->h; y++) {
        const uint8_t *in = raw + y * (stride + 1) + 1;
        uint8_t *out = im->px + y * stride, *up = y ? out - stride : NULL;
        int ft = in[-1];
        for (size_t i = 0; i < stride; i++) {
            int a = i >= im->bpp ? out[i - im->bpp] : 0, u = up ? up[i] : 0;
            int c = up && i >= im->bpp ? up[i - im->bpp] : 0, p;
            switch (ft) {
            case 0: p = 0; break;
            case 1: p = a; break;
            case 2: p = u; break;
            case 3: p = (a + u) / 2; break;
            case 4: p = paeth(a, u, c); break;
            default: free(raw); return bad(file, "unknown row filter");
            }
            out[i] = (uint8_t)(in[i] + p);
        }
    }
    free(raw);
    return 0;
}

static int rect(const char *file, const struct img *im, char **v, long r[4])
{
    for (int k = 0; k < 4; k++) {
        char *end;
        r[k] = strtol(v[k], &end, 10);
        if (*end || end == v[k] || r[k] < 0)
            return bad(file, "X Y W H: not numbers");
    }
    if (r[2] < 1 || r[3] < 1 || r[0] + r[2] > (long)im->w || r[1] + r[3] > (long)im->h)
        return bad(file, "the rectangle leaves the image");
    return 0;
}

static const uint8_t *at(const struct img *im, long x, long y)
{
    return im->px + ((size_t)y * im->w + (size_t)x) * im->bpp;
}

int main(int argc, char **argv)
{
    struct img a = { 0 }, b = { 0 };
    long r[4];
    if (argc == 3 && !strcmp(argv[1], "size")) {
        if (load(argv[2], &a))
            return 1;
        printf("%u %u\n", a.w, a.h);
        return 0;
    }
    if (argc == 8 && !strcmp(argv[1], "diff")) {
        if (load(argv[2], &a) || load(argv[3], &b) || rect(argv[2], &a, argv + 4, r) ||
            rect(argv[3], &b, argv + 4, r))
            return 1;
        long n = 0;
        for (long y = r[1]; y < r[1] + r[3]; y++)
            for (long x = r[0]; x < r[0] + r[2]; x++)
                n += memcmp(at(&a, x, y), at(&b, x, y), 3) != 0;
        printf("%ld\n", n);
        return 0;
    }
    if (argc >= 8 && !strcmp(argv[1], "count")) {
        if (load(argv[2], &a) || rect(argv[2], &a, argv + 3, r))
            return 1;
        for (int k = 7; k < argc; k++) {
            const char *h = argv[k][0] == '#' ? argv[k] + 1 : argv[k];
            char *end;
            unsigned long c = strtoul(h, &end, 16);
            if (strlen(h) != 6 || *end)
                return bad(argv[k], "not a colour RRGGBB");
            const uint8_t want[3] = { (uint8_t)(c >> 16), (uint8_t)(c >> 8), (uint8_t)c };
            long n = 0;
            for (long y = r[1]; y < r[1] + r[3]; y++)
                for (long x = r[0]; x < r[0] + r[2]; x++)
                    n += memcmp(at(&a, x, y), want, 3) == 0;
            printf("%s%ld", k > 7 ? " " : "", n);
        }
        printf("\n");
        return 0;
    }
    fprintf(stderr, "usage: pngstat diff A.png B.png X Y W H | count A.png X Y W H RRGGBB... "
            "| size A.png\n");
    return 2;
}
