/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/lockstep.c - the URL and the file hash both sides of the
 * lockstep protocol derive (lockstep.h). */
#include "lockstep.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sim_up_url(const char *url, char *out, size_t cap)
{
    const char *h = strstr(url, "://");
    if (!h || strncmp(url, "udpm", 4) != 0)
        return -1;
    h += 3;
    const char *q = strchr(h, '?'), *c = strchr(h, ':');
    size_t hl = q ? (size_t)(q - h) : strlen(h);
    long port = 7667;
    const char *hend = h + hl;
    if (c && c < hend) {
        char *e;
        port = strtol(c + 1, &e, 10);
        if (e != hend || port < 1 || port > 65534)
            return -1;
        hend = c;
    }
    int n = snprintf(out, cap, "%.*s%.*s:%ld%s", (int)(h - url), url, (int)(hend - h), h,
                     port + 1, q ? q : "");
    return n > 0 && (size_t)n < cap ? 0 : -1;
}

int64_t sim_file_hash(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    uint64_t hsh = 0xcbf29ce484222325ull;
    int ch;
    while ((ch = getc(f)) != EOF)
        hsh = (hsh ^ (uint64_t)(unsigned char)ch) * 0x100000001b3ull;
    fclose(f);
    return (int64_t)hsh;
}
