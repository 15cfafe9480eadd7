/* SPDX-License-Identifier: BSD-3-Clause */
/* The files of the grid cover-time table; see gtab_table.h. */
#include "gtab_table.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "vigil/grid.h"

#define TEXT_MAX (1 << 17) /* a 255 x 255 map with CRLF is 66 KB */

int gtab_load_file(const char *path, struct gtab_map *m)
{
    static char text[TEXT_MAX];
    char why[256], name[64];
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        fprintf(stderr, "grid-table: %s: %s\n", path, strerror(errno));
        return -1;
    }
    size_t len = fread(text, 1, sizeof text, f);
    int err = ferror(f), more = len == sizeof text && fgetc(f) != EOF;
    fclose(f);
    if (err || more || len == 0) {
        fprintf(stderr, "grid-table: %s: %s\n", path,
                err ? "read error" : more ? "too large for a map" : "empty");
        return -1;
    }
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    snprintf(name, sizeof name, "%s", base);
    size_t n = strlen(name);
    if (n > 4 && strcmp(name + n - 4, ".map") == 0) {
        name[n - 4] = '\0';
    }
    if (gtab_map_parse(m, name, text, (long)len, why, sizeof why) != 0) {
        fprintf(stderr, "grid-table: %s: %s%s\n", path, why,
                strstr(why, "larger") ? " (make grid-table builds with 255 x 255 limits)" : "");
        return -1;
    }
    return 0;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int gtab_load_dir(const char *dir, struct gtab_map **maps)
{
    DIR *d = opendir(dir);
    if (d == NULL) {
        fprintf(stderr, "grid-table: cannot open maps directory %s: %s\n", dir, strerror(errno));
        return -1;
    }
    char **names = NULL;
    size_t n = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        size_t l = strlen(e->d_name);
        if (l > 4 && strcmp(e->d_name + l - 4, ".map") == 0) {
            if (n == cap) {
                cap = cap ? 2 * cap : 32;
                names = realloc(names, cap * sizeof *names);
                if (names == NULL) {
                    abort();
                }
            }
            names[n++] = strdup(e->d_name);
        }
    }
    closedir(d);
    if (n == 0) {
        fprintf(stderr, "grid-table: no .map file in %s\n", dir);
        free(names);
        return -1;
    }
    qsort(names, n, sizeof *names, cmp_str);
    *maps = calloc(n, sizeof **maps);
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        bad |= gtab_load_file(path, &(*maps)[i]) != 0;
        free(names[i]);
    }
    free(names);
    return bad ? -1 : (int)n;
}

/* Parse a comma-separated list of numbers in [lo, hi] or chooser names. */
static int parse_list(const char *s, int lo, int hi, int names, int *out, int cap)
{
    char buf[256], *save = NULL;
    int n = 0;
    snprintf(buf, sizeof buf, "%s", s);
    for (char *t = strtok_r(buf, ",", &save); t != NULL; t = strtok_r(NULL, ",", &save)) {
        char *end;
        long v = names ? gtab_alg_index(t) : strtol(t, &end, 10);
        if (n == cap || (names ? v < 0 : (*end != '\0' || v < lo || v > hi))) {
            fprintf(stderr, "grid-table: list %s: %s is not %s\n", s, t,
                    names ? "a chooser (grid_table choosers)" : "in range");
            return -1;
        }
        out[n++] = (int)v;
    }
    return n;
}

int gtab_tasks(const struct gtab_map *maps, int nmaps, const char *mlist, const char *dlist,
               const char *alist, int seeds, struct gtab_task **tasks)
{
    int mv[32], dv[32], av[VIGIL_GRID_ALG_COUNT + 8];
    int nm = parse_list(mlist, 1, GTAB_MAX_UAVS, 0, mv, 32);
    int nd = parse_list(dlist, 1, VIGIL_GRID_MAX_D, 0, dv, 32);
    int na = 0;
    if (alist[0] == '\0') {
        for (na = 0; na < VIGIL_GRID_ALG_COUNT; na++) {
            av[na] = na;
        }
    } else {
        na = parse_list(alist, 0, 0, 1, av, VIGIL_GRID_ALG_COUNT + 8);
    }
    if (nm <= 0 || nd <= 0 || na <= 0) {
        return -1;
    }
    struct gtab_task *t = malloc(sizeof *t * (size_t)nmaps * nm * nd * na * seeds);
    int k = 0;
    if (t == NULL) {
        abort();
    }
    for (int i = 0; i < nmaps; i++) {
        for (int a = 0; a < nm; a++) {
            if (mv[a] > maps[i].nfree) {
                continue;
            }
            for (int b = 0; b < nd; b++) {
                for (int c = 0; c < na; c++) {
                    for (int s = 1; s <= seeds; s++) {
                        t[k++] = (struct gtab_task){i, mv[a], dv[b], av[c], s};
                    }
                }
            }
        }
    }
    *tasks = t;
    return k;
}

/* ---- row keys: map, M, D, chooser, seed -> task index ---- */

struct keyset {
    int *slot; /* task index + 1, 0 = empty */
    unsigned mask;
};

static unsigned key_hash(const char *map, int m, int d, const char *alg, int seed)
{
    unsigned h = 2166136261u;
    for (const char *p = map; *p; p++) {
        h = (h ^ (unsigned char)*p) * 16777619u;
    }
    for (const char *p = alg; *p; p++) {
        h = (h ^ (unsigned char)*p) * 16777619u;
    }
    h = (h ^ (unsigned)m) * 16777619u;
    h = (h ^ (unsigned)d) * 16777619u;
    return (h ^ (unsigned)seed) * 16777619u;
}

static void keys_build(struct keyset *ks, const struct gtab_map *maps,
                       const struct gtab_task *t, int n)
{
    unsigned size = 16;
    while (size < 2u * (unsigned)n) {
        size *= 2;
    }
    ks->slot = calloc(size, sizeof *ks->slot);
    ks->mask = size - 1;
    for (int i = 0; i < n; i++) {
        unsigned h = key_hash(maps[t[i].map].name, t[i].m, t[i].d, gtab_alg_name(t[i].alg),
                              t[i].seed) & ks->mask;
        while (ks->slot[h] != 0) {
            h = (h + 1) & ks->mask;
        }
        ks->slot[h] = i + 1;
    }
}

static int keys_find(const struct keyset *ks, const struct gtab_map *maps,
                     const struct gtab_task *t, const char *map, int m, int d, const char *alg,
                     int seed)
{
    unsigned h = key_hash(map, m, d, alg, seed) & ks->mask;
    for (; ks->slot[h] != 0; h = (h + 1) & ks->mask) {
        const struct gtab_task *c = &t[ks->slot[h] - 1];
        if (c->m == m && c->d == d && c->seed == seed && strcmp(maps[c->map].name, map) == 0 &&
            strcmp(gtab_alg_name(c->alg), alg) == 0) {
            return ks->slot[h] - 1;
        }
    }
    return -1;
}

struct row {
    char map[64], size[16], alg[16];
    int free, m, d, seed, covered;
    long max_l, sum_l, lb, frames, decisions;
};

/* Split one CSV line (NUL-terminated, no newline) into r; 0 or -1. */
static int parse_row(const char *line, struct row *r)
{
    char buf[GTAB_LINE_MAX];
    char *f[GTAB_FIELDS + 1];
    int n = 0;
    if (strlen(line) >= sizeof buf) {
        return -1;
    }
    strcpy(buf, line);
    f[n++] = buf;
    for (char *p = buf; *p; p++) {
        if (*p == ',') {
            *p = '\0';
            if (n == GTAB_FIELDS) {
                return -1;
            }
            f[n++] = p + 1;
        }
    }
    if (n != GTAB_FIELDS || strlen(f[0]) >= sizeof r->map || strlen(f[1]) >= sizeof r->size ||
        strlen(f[5]) >= sizeof r->alg) {
        return -1;
    }
    long v[GTAB_FIELDS];
    for (int i = 2; i < GTAB_FIELDS; i++) {
        char *end;
        if (i == 5) {
            continue;
        }
        v[i] = strtol(f[i], &end, 10);
        if (*f[i] == '\0' || *end != '\0') {
            return -1;
        }
    }
    strcpy(r->map, f[0]);
    strcpy(r->size, f[1]);
    strcpy(r->alg, f[5]);
    r->free = (int)v[2];
    r->m = (int)v[3];
    r->d = (int)v[4];
    r->seed = (int)v[6];
    r->max_l = v[7];
    r->sum_l = v[8];
    r->lb = v[9];
    r->frames = v[10];
    r->decisions = v[11];
    r->covered = (int)v[12];
    return 0;
}

/* Whole file; NULL with *len = 0 if it does not exist. */
static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    *len = 0;
    if (f == NULL) {
        return NULL;
    }
    size_t cap = 1 << 16;
    char *b = malloc(cap + 1);
    size_t n;
    while (b != NULL && (n = fread(b + *len, 1, cap - *len, f)) > 0) {
        *len += n;
        if (*len == cap) {
            cap *= 2;
            b = realloc(b, cap + 1);
        }
    }
    fclose(f);
    if (b == NULL) {
        abort();
    }
    b[*len] = '\0';
    return b;
}

/* For each line of text: fn(line number, line, ctx); the lines are NUL-
 * terminated in place. Only complete lines (ending in '\n') are seen. */
static int each_line(char *text, size_t len, int (*fn)(int, char *, void *), void *ctx)
{
    int no = 0;
    for (size_t i = 0; i < len;) {
        char *nl = memchr(text + i, '\n', len - i);
        if (nl == NULL) {
            break;
        }
        *nl = '\0';
        if (fn(++no, text + i, ctx) != 0) {
            return -1;
        }
        i = (size_t)(nl + 1 - text);
    }
    return 0;
}

struct scan {
    const char *path;
    const struct gtab_map *maps;
    const struct gtab_task *tasks;
    struct keyset ks;
    unsigned char *done;
    int ndone, other;
    void (*row_fn)(int task, const struct row *r, void *ctx);
    void *ctx;
};

static int scan_line(int no, char *line, void *ctx)
{
    struct scan *s = ctx;
    struct row r;
    if (no == 1) {
        if (strcmp(line, GTAB_HEADER) != 0) {
            fprintf(stderr, "grid-table: %s: line 1 is not the header %s\n", s->path, GTAB_HEADER);
            return -1;
        }
        return 0;
    }
    if (parse_row(line, &r) != 0) {
        fprintf(stderr, "grid-table: %s: line %d is not a row of %d fields: %s\n"
                "(delete or fix that line; the rows after it are kept)\n", s->path, no,
                GTAB_FIELDS, line);
        return -1;
    }
    int t = keys_find(&s->ks, s->maps, s->tasks, r.map, r.m, r.d, r.alg, r.seed);
    if (t < 0 || r.free != s->maps[s->tasks[t].map].nfree) {
        s->other++;
        return 0;
    }
    if (!s->done[t]) {
        s->done[t] = 1;
        s->ndone++;
        if (s->row_fn != NULL) {
            s->row_fn(t, &r, s->ctx);
        }
    }
    return 0;
}

int gtab_csv_open(const char *path, const struct gtab_map *maps,
                  const struct gtab_task *tasks, int ntasks, int *fd, unsigned char **done)
{
    size_t len;
    char *text = slurp(path, &len);
    size_t keep = len;
    while (keep > 0 && text[keep - 1] != '\n') {
        keep--;
    }
    struct scan s = {.path = path, .maps = maps, .tasks = tasks};
    s.done = calloc((size_t)(ntasks ? ntasks : 1), 1);
    keys_build(&s.ks, maps, tasks, ntasks);
    int rc = text != NULL ? each_line(text, keep, scan_line, &s) : 0;
    free(text);
    free(s.ks.slot);
    if (rc != 0) {
        free(s.done);
        return -1;
    }
    if (keep < len) {
        fprintf(stderr, "grid-table: %s: dropped a half-written last line (%zu bytes); its row"
                " runs again\n", path, len - keep);
        if (truncate(path, (off_t)keep) != 0) {
            fprintf(stderr, "grid-table: truncate %s: %s\n", path, strerror(errno));
            free(s.done);
            return -1;
        }
    }
    if (s.other > 0) {
        fprintf(stderr, "grid-table: %s: %d rows of other maps, settings or seeds kept, not"
                " counted\n", path, s.other);
    }
    *fd = open(path, O_WRONLY | O_APPEND | O_CREAT, 0666);
    if (*fd < 0) {
        fprintf(stderr, "grid-table: %s: %s\n", path, strerror(errno));
        free(s.done);
        return -1;
    }
    if (keep == 0) {
        const char *h = GTAB_HEADER "\n";
        if (write(*fd, h, strlen(h)) != (ssize_t)strlen(h)) {
            fprintf(stderr, "grid-table: write %s: %s\n", path, strerror(errno));
            free(s.done);
            return -1;
        }
    }
    *done = s.done;
    return s.ndone;
}

/* ---- summary ---- */

void gtab_mean_ci(int n, double sum, double sumsq, double *mean, double *half)
{
    /* t quantile 0.975 for 1..30 degrees of freedom; beyond, the
     * Cornish-Fisher expansion around z = 1.959964 */
    static const double t975[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                    2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                    2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                    2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
    *mean = n > 0 ? sum / n : NAN;
    *half = NAN;
    if (n >= 2) {
        double var = (sumsq - sum * sum / n) / (n - 1);
        int df = n - 1;
        double z = 1.959964, t = df <= 30 ? t975[df - 1]
                                          : z + (z * z * z + z) / (4.0 * df) +
                                                (5 * pow(z, 5) + 16 * pow(z, 3) + 3 * z) /
                                                    (96.0 * df * df);
        *half = t * sqrt(var > 0 ? var : 0) / sqrt((double)n);
    }
}

struct group {
    int n, covered;
    double lb, max_l, max_l2, ratio, ratio2, sum_l, frames, decisions;
};

struct sumctx {
    struct group *g;
    int seeds_per_group;
};

static void add_row(int task, const struct row *r, void *ctx)
{
    struct sumctx *c = ctx;
    struct group *g = &c->g[task / c->seeds_per_group];
    double ratio = r->lb > 0 ? (double)r->max_l / r->lb : NAN;
    g->n++;
    g->covered += r->covered == 1;
    g->lb += r->lb;
    g->max_l += r->max_l;
    g->max_l2 += (double)r->max_l * r->max_l;
    g->ratio += ratio;
    g->ratio2 += ratio * ratio;
    g->sum_l += r->sum_l;
    g->frames += r->frames;
    g->decisions += r->decisions;
}

static void fmt_ci(char *buf, size_t cap, double mean, double half, int digits)
{
    if (isnan(half)) {
        snprintf(buf, cap, "%.*f", digits, mean);
    } else {
        snprintf(buf, cap, "%.*f ± %.*f", digits, mean, digits, half);
    }
}

int gtab_summary(const char *outdir, const struct gtab_map *maps,
                 const struct gtab_task *tasks, int ntasks)
{
    char path[4096], pcsv[4096], pmd[4096];
    snprintf(path, sizeof path, "%s/grid-table.csv", outdir);
    snprintf(pcsv, sizeof pcsv, "%s/grid-table-summary.csv", outdir);
    snprintf(pmd, sizeof pmd, "%s/grid-table-summary.md", outdir);
    int seeds = 0;
    while (seeds < ntasks && tasks[seeds].m == tasks[0].m && tasks[seeds].d == tasks[0].d &&
           tasks[seeds].alg == tasks[0].alg && tasks[seeds].map == tasks[0].map) {
        seeds++;
    }
    if (seeds == 0) {
        return 0;
    }
    int ngroups = ntasks / seeds;
    struct sumctx c = {calloc((size_t)ngroups, sizeof(struct group)), seeds};
    size_t len;
    char *text = slurp(path, &len);
    struct scan s = {.path = path, .maps = maps, .tasks = tasks, .row_fn = add_row, .ctx = &c};
    s.done = calloc((size_t)ntasks, 1);
    keys_build(&s.ks, maps, tasks, ntasks);
    int rc = text != NULL ? each_line(text, len, scan_line, &s) : 0;
    free(text);
    free(s.ks.slot);
    free(s.done);
    FILE *fc = fopen(pcsv, "w"), *fm = fopen(pmd, "w");
    if (rc != 0 || fc == NULL || fm == NULL) {
        fprintf(stderr, "grid-table: summary not written (%s)\n",
                rc != 0 ? "the CSV has a bad line" : strerror(errno));
        return -1;
    }
    fprintf(fc, "map,size,free,M,D,chooser,n,covered,lb,lb_shared,max_l,max_l_ci95,ratio,"
                "ratio_ci95,sum_l,frames,decisions\n");
    int dlist[32], nd = 0, algs[VIGIL_GRID_ALG_COUNT + 8], na = 0;
    for (int k = 0; k < ngroups; k++) {
        const struct gtab_task *t = &tasks[k * seeds];
        int seen = 0;
        for (int i = 0; i < nd; i++) {
            seen |= dlist[i] == t->d;
        }
        if (!seen && nd < 32) {
            dlist[nd++] = t->d;
        }
        seen = 0;
        for (int i = 0; i < na; i++) {
            seen |= algs[i] == t->alg;
        }
        if (!seen && na < VIGIL_GRID_ALG_COUNT + 8) {
            algs[na++] = t->alg;
        }
        const struct group *g = &c.g[k];
        const struct gtab_map *m = &maps[t->map];
        uint16_t shared[GTAB_MAX_UAVS];
        for (int i = 0; i < t->m; i++) {
            shared[i] = m->free[0];
        }
        double ml, mh, rl, rh;
        gtab_mean_ci(g->n, g->max_l, g->max_l2, &ml, &mh);
        gtab_mean_ci(g->n, g->ratio, g->ratio2, &rl, &rh);
        double n = g->n > 0 ? g->n : NAN;
        fprintf(fc, "%s,%ux%u,%d,%d,%d,%s,%d,%d,%.1f,%ld,%.2f,%.2f,%.4f,%.4f,%.1f,%.1f,%.1f\n",
                m->name, m->w, m->h, m->nfree, t->m, t->d, gtab_alg_name(t->alg), g->n,
                g->covered, g->lb / n, gtab_lb(m, shared, t->m, t->d), ml, mh, rl, rh,
                g->sum_l / n, g->frames / n, g->decisions / n);
    }
    fprintf(fm, "<!-- SPDX-License-Identifier: BSD-3-Clause -->\n"
                "<!-- written by grid_table (make grid-table) -->\n");
    for (int di = 0; di < nd; di++) {
        fprintf(fm, "\nmax l_i / LB, D = %d: mean ± half-width of the 95 %% interval over the"
                    " seeds (n = %d unless given; LB = the mean bound for the drawn starts)\n\n"
                    "| map | M | LB |", dlist[di], seeds);
        for (int a = 0; a < na; a++) {
            fprintf(fm, " %s |", gtab_alg_name(algs[a]));
        }
        fprintf(fm, "\n|---|--:|--:|");
        for (int a = 0; a < na; a++) {
            fprintf(fm, "--:|");
        }
        fprintf(fm, "\n");
        for (int k = 0; k < ngroups; k++) {
            const struct gtab_task *t = &tasks[k * seeds];
            if (t->d != dlist[di] || (k > 0 && tasks[(k - 1) * seeds].m == t->m &&
                                      tasks[(k - 1) * seeds].map == t->map &&
                                      tasks[(k - 1) * seeds].d == t->d)) {
                continue; /* one line per (map, M), starting at its first chooser */
            }
            const struct group *g0 = &c.g[k];
            fprintf(fm, "| %s | %d | %.0f |", maps[t->map].name, t->m,
                    g0->n > 0 ? g0->lb / g0->n : NAN);
            for (int j = k; j < ngroups && j < k + na; j++) {
                const struct group *g = &c.g[j];
                char cell[64];
                double rl, rh;
                gtab_mean_ci(g->n, g->ratio, g->ratio2, &rl, &rh);
                if (g->n == 0) {
                    snprintf(cell, sizeof cell, "-");
                } else if (g->covered < g->n) { /* stopped at the tick limit: a bound */
                    snprintf(cell, sizeof cell, ">= %.2f (%d of %d covered)", rl, g->covered,
                             g->n);
                } else {
                    fmt_ci(cell, sizeof cell, rl, rh, 2);
                }
                fprintf(fm, " %s", cell);
                if (g->n > 0 && g->n < seeds) {
                    fprintf(fm, " (n = %d)", g->n);
                }
                fprintf(fm, " |");
            }
            fprintf(fm, "\n");
        }
    }
    free(c.g);
    int bad = fclose(fc) != 0;
    bad |= fclose(fm) != 0;
    if (bad) {
        fprintf(stderr, "grid-table: writing the summary: %s\n", strerror(errno));
        return -1;
    }
    return 0;
}
