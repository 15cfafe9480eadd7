/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/grid_trace.c - the moves of seeded grid runs, for comparing
 * the two state layouts (make grid-compact-check builds it once in the
 * full layout and once in the compact one, both with 64 x 64 limits, and
 * compares the lines).
 *
 *   grid_trace MAP_FILE... : for each map, NC, LRTA*, RW and PART, M in
 *   TEAMS, D in DS, seeds 1..SEEDS (environment: space-separated lists,
 *   defaults "1 4 8", "1 2" and 10): M UAVs on the distinct start cells of
 *   the seed (gtab_starts), every INTENT heard by every teammate before the
 *   next decision, UAV 0 first.
 *
 * One line a run: "trace MAP ALG M D SEED max_l hash max_u wire", hash an
 * FNV-1a of every UAV's sequence of cells (search and home), max_u the
 * largest true visit count of a cell at the end of the search, wire an
 * FNV-1a of every payload sent (each INTENT, then every UAV's GRID chunks
 * at the end): equal wire hashes mean byte-identical payloads. Host tool:
 * libc, malloc.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gtab.h"
#include "vigil/grid.h"

#define TEAM_MAX 8

static struct vigil_grid team[TEAM_MAX];
static struct vigil_grid_ws ws;

static uint64_t fnv(uint64_t h, uint32_t v)
{
    for (int i = 0; i < 4; i++) {
        h = (h ^ ((v >> (8 * i)) & 0xFFu)) * 1099511628211ull;
    }
    return h;
}

static uint64_t fnv_bytes(uint64_t h, const uint8_t *b, int n)
{
    for (int i = 0; i < n; i++) {
        h = (h ^ b[i]) * 1099511628211ull;
    }
    return h;
}

/* One run; 0, or -1 if a state refused its config or a decision failed. */
static int run(const struct gtab_map *m, int alg, int nuav, uint16_t d, uint64_t seed,
               long *max_l, uint64_t *hash, long *max_u, uint64_t *wire)
{
    uint16_t start[GTAB_MAX_UAVS];
    gtab_starts(m, seed, nuav, start);
    long *visits = calloc((size_t)m->w * m->h, sizeof(long));
    if (visits == NULL) {
        return -1;
    }
    for (int i = 0; i < nuav; i++) {
        struct vigil_grid_config c = {m->w, m->h, m->blocked, start[i], d, (uint8_t)alg,
                                      (uint8_t)i, seed, NULL};
        if (vigil_grid_init(&team[i], &c, &ws) != 0) {
            free(visits);
            return -1;
        }
        visits[start[i]] = 1;
    }
    uint64_t h = 14695981039346656037ull, wh = h;
    int active = nuav, rc = 0;
    for (long round = 0; active > 0 && rc == 0 && round < 20000000L; round++) {
        active = 0;
        for (int i = 0; i < nuav && rc == 0; i++) {
            int searching = vigil_grid_phase(&team[i]) == VIGIL_GRID_SEARCH &&
                            vigil_grid_under(&team[i]) > 0u;
            uint16_t n;
            int r = vigil_grid_next(&team[i], &ws, &n);
            if (r < 0) {
                rc = -1;
                break;
            }
            if (r == 0) {
                active++;
                h = fnv(h, ((uint32_t)i << 16) | n);
                visits[n] += searching;
            }
            uint8_t buf[VIGIL_GRID_INTENT_LEN];
            int len = vigil_grid_intent_encode(&team[i], buf, sizeof buf);
            wh = fnv_bytes(wh, buf, len);
            for (int j = 0; j < nuav; j++) {
                if (j != i &&
                    (len < 0 || vigil_grid_intent_decode(&team[j], buf, (size_t)len) != 0)) {
                    rc = -1;
                }
            }
        }
    }
    *max_l = 0;
    for (int i = 0; i < nuav; i++) {
        long l = (long)vigil_grid_moves(&team[i]);
        *max_l = l > *max_l ? l : *max_l;
    }
    *max_u = 0;
    for (long c = 0; c < (long)m->w * m->h; c++) {
        *max_u = visits[c] > *max_u ? visits[c] : *max_u;
    }
    for (int i = 0; i < nuav; i++) {
        for (uint16_t k = 0; k < vigil_grid_chunk_count(&team[i]); k++) {
            uint8_t buf[VIGIL_GRID_PAYLOAD_MAX];
            int len = vigil_grid_chunk_encode(&team[i], k, buf, sizeof buf);
            rc = len < 0 ? -1 : rc;
            wh = fnv_bytes(wh, buf, len);
        }
    }
    *hash = h;
    *wire = wh;
    free(visits);
    return rc != 0 || active != 0 ? -1 : 0;
}

/* A space-separated list of at most 8 numbers in 1..max into v (NULL:
 * keep the default); 0, or -1 if malformed. */
static int list(const char *text, int *v, int *n, unsigned max)
{
    if (text == NULL) {
        return 0;
    }
    int k = 0;
    char *end;
    for (const char *q = text; *q != '\0'; q = end) {
        while (*q == ' ') {
            q++;
        }
        if (*q == '\0') {
            break;
        }
        long x = strtol(q, &end, 10);
        if (end == q || x < 1 || (unsigned long)x > max || k == 8) {
            return -1;
        }
        v[k++] = (int)x;
    }
    *n = k;
    return k > 0 ? 0 : -1;
}

static char *slurp(const char *path, long *len)
{
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        return NULL;
    }
    char *buf = NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (*len = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0 &&
        (buf = malloc((size_t)*len + 1)) != NULL) {
        if (fread(buf, 1, (size_t)*len, f) != (size_t)*len) {
            free(buf);
            buf = NULL;
        } else {
            buf[*len] = '\0';
        }
    }
    fclose(f);
    return buf;
}

int main(int argc, char **argv)
{
    static const int algs[4] = {VIGIL_GRID_NC, VIGIL_GRID_LRTA, VIGIL_GRID_RW, VIGIL_GRID_PART};
    int teams[8] = {1, 4, 8}, nteams = 3, ds[8] = {1, 2}, nds = 2;
    const char *e = getenv("SEEDS");
    int seeds = e != NULL && atoi(e) > 0 ? atoi(e) : 10, failed = 0;
    if (list(getenv("TEAMS"), teams, &nteams, TEAM_MAX) != 0 ||
        list(getenv("DS"), ds, &nds, VIGIL_GRID_U_MAX) != 0) {
        fprintf(stderr, "grid_trace: TEAMS: numbers 1..%d, DS: numbers 1..%u\n", TEAM_MAX,
                VIGIL_GRID_U_MAX);
        return 2;
    }
    for (int a = 1; a < argc; a++) {
        long len = 0;
        char *text = slurp(argv[a], &len), why[128];
        struct gtab_map m;
        const char *base = strrchr(argv[a], '/') != NULL ? strrchr(argv[a], '/') + 1 : argv[a];
        if (text == NULL || gtab_map_parse(&m, base, text, len, why, sizeof why) != 0) {
            fprintf(stderr, "grid_trace: %s: cannot use the map\n", argv[a]);
            free(text);
            failed = 1;
            continue;
        }
        free(text);
        for (int k = 0; k < 4; k++) {
            for (int t = 0; t < nteams; t++) {
                for (int di = 0; di < nds; di++) {
                    uint16_t d = (uint16_t)ds[di];
                    for (int s = 1; s <= seeds; s++) {
                        long max_l = 0, max_u = 0;
                        uint64_t h = 0, wh = 0;
                        int rc = run(&m, algs[k], teams[t], d, (uint64_t)s, &max_l, &h, &max_u,
                                     &wh);
                        printf("trace %s %s %d %u %d %ld %016llx %ld %016llx%s\n", m.name,
                               gtab_alg_name(algs[k]), teams[t], d, s, max_l,
                               (unsigned long long)h, max_u, (unsigned long long)wh,
                               rc == 0 ? "" : " FAILED");
                        failed |= rc != 0;
                    }
                }
            }
        }
        gtab_map_free(&m);
    }
    return failed;
}
