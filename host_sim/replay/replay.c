/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/replay/replay.c - replay.html from a run's output folder (see
 * replay.h). The page is written as it is read: the template's head, the
 * JSON object (geometry, heatmap, events first, the decimated tracks
 * last), the template's tail. Coordinates of the tracks are integer
 * centimetres from the area's corner (x0, y0), a and b integer centimetres
 * along the path, to keep the page small.
 */
#define _XOPEN_SOURCE 700
#include "replay.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "close_checked.h"
#include "vigil/version.h"
#include "replay_tpl.h" /* generated: replay_pre[], replay_post[] and their lengths */

#define LINE_MAX_B 4096
#define MAX_ID 65536

struct ev {
    double t;
    char kind[16];
    int uav, intruder;
    double x, y, speed;
};

/* one UAV in one kept sample */
struct cell {
    int32_t x, y, a, b;
    uint32_t known;
    uint8_t st; /* 0 no row (not joined yet), 1 flying, 2 down (failed, left) */
};

struct rp {
    const char *dir, *who;
    FILE *o;
    int bad; /* a read failed: message printed */
    /* swarm.txt */
    double dur, smp, c, rcomm, z, area[4], grid_cell;
    int n_uav, grid, grid_w, grid_h;
    struct ev *ev;
    long n_ev;
    /* tracks */
    int32_t *slot; /* id -> slot, -1 */
    int *ids;
    int n_ids;
    double *ft;       /* kept sample times */
    struct cell *fc;  /* n_uav per kept sample */
    long nf, capf, samples, every;
    int any_known;
};

static FILE *open_r(struct rp *r, const char *name, int required)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", r->dir, name);
    FILE *f = fopen(p, "r");
    if (!f && (required || errno != ENOENT)) {
        fprintf(stderr, "%s: cannot read %s: %s\n", r->who, p, strerror(errno));
        r->bad = 1;
    }
    return f;
}

static void row_bad(struct rp *r, const char *name, long line, const char *what)
{
    if (!r->bad)
        fprintf(stderr, "%s: %s/%s:%ld: %s\n", r->who, r->dir, name, line, what);
    r->bad = 1;
}

/* A read that stopped on an error, not at the end, fails too. */
static void close_r(struct rp *r, FILE *f, const char *name)
{
    if (!f)
        return;
    if (ferror(f) && !r->bad) {
        fprintf(stderr, "%s: reading %s/%s failed\n", r->who, r->dir, name);
        r->bad = 1;
    }
    fclose(f);
}

static bool eol(char c) { return c == '\0' || c == '\n' || c == '\r'; }

/* Split s at ';' (or blanks when sep is ' ') into at most n numbers;
 * returns how many, -1 if a field is not a number. Fields from index
 * empty_from on may be empty (an event that never happened): those are
 * NaN, and the line must then hold exactly n fields. With empty_from = n
 * every field is a number and fields after the n-th are left unread. */
static int nums(char *s, char sep, double *v, int n, int empty_from)
{
    bool exact = empty_from < n;
    char *p = s;
    int k;
    for (k = 0; k < n; k++) {
        if (k >= empty_from && (*p == ';' || eol(*p))) {
            v[k] = NAN;
        } else {
            char *end;
            if (eol(*p))
                return exact ? -1 : k;
            errno = 0;
            v[k] = strtod(p, &end);
            if (end == p || errno == ERANGE || !isfinite(v[k]))
                return -1;
            p = end;
            while (*p == ' ' || *p == '\t')
                p++;
        }
        if (sep != ';')
            continue;
        if (*p == ';' && !(exact && k + 1 == n))
            p++;
        else if (!eol(*p) || (exact && k + 1 < n))
            return -1;
        else
            return k + 1;
    }
    return exact && !eol(*p) ? -1 : k;
}

static int blank(const char *s)
{
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n')
        s++;
    return *s == '\0';
}

/* ---- JSON ------------------------------------------------------------------ */

static void jnum(FILE *o, double x)
{
    if (!isfinite(x))
        fputs("null", o);
    else if (x == floor(x) && fabs(x) < 1e15)
        fprintf(o, "%.0f", x);
    else
        fprintf(o, "%.7g", x);
}

/* A JSON string that is also safe inside <script>: <, > and & escaped. */
static void jstr(FILE *o, const char *s, size_t n)
{
    fputc('"', o);
    for (size_t i = 0; i < n; i++) {
        unsigned char ch = (unsigned char)s[i];
        if (ch == '"' || ch == '\\')
            fprintf(o, "\\%c", ch);
        else if (ch == '\n')
            fputs("\\n", o);
        else if (ch < 0x20 || ch == '<' || ch == '>' || ch == '&' || ch == 0x7f)
            fprintf(o, "\\u%04x", ch);
        else
            fputc(ch, o);
    }
    fputc('"', o);
}

/* ---- swarm.txt, summary.txt ------------------------------------------------- */

static int read_swarm(struct rp *r)
{
    FILE *f = open_r(r, "swarm.txt", 1);
    if (!f)
        return -1;
    char b[LINE_MAX_B];
    int got = 0;
    while (fgets(b, sizeof b, f)) {
        double v[4];
        char *eq = strstr(b, " = ");
        if (!eq)
            continue;
        *eq = '\0';
        char *val = eq + 3;
        int n = nums(val, ' ', v, 4, 4);
        if (n < 1)
            continue;
        if (!strcmp(b, "duration"))
            r->dur = v[0], got |= 1;
        else if (!strcmp(b, "sample"))
            r->smp = v[0], got |= 2;
        else if (!strcmp(b, "n_uav"))
            r->n_uav = (int)v[0], got |= 4;
        else if (!strcmp(b, "area") && n == 4)
            memcpy(r->area, v, sizeof r->area), got |= 8;
        else if (!strcmp(b, "grid"))
            r->grid = (int)v[0];
        else if (!strcmp(b, "c"))
            r->c = v[0];
        else if (!strcmp(b, "rcomm"))
            r->rcomm = v[0];
        else if (!strcmp(b, "z"))
            r->z = v[0];
        else if (!strcmp(b, "grid_w"))
            r->grid_w = (int)v[0];
        else if (!strcmp(b, "grid_h"))
            r->grid_h = (int)v[0];
        else if (!strcmp(b, "grid_cell"))
            r->grid_cell = v[0];
    }
    close_r(r, f, "swarm.txt");
    if (got != 15 || r->smp <= 0 || r->dur <= 0 || r->n_uav < 1 || r->n_uav >= MAX_ID) {
        fprintf(stderr, "%s: %s/swarm.txt: duration, sample, n_uav or area missing or out "
                "of range\n", r->who, r->dir);
        return -1;
    }
    return r->bad ? -1 : 0;
}

/* "summary": the whole text; "name": from its first line. */
static void write_summary(struct rp *r)
{
    FILE *f = open_r(r, "summary.txt", 1);
    if (!f)
        return;
    static char text[1 << 16];
    static const char cut[] = "\n[... the rest is in summary.txt]\n";
    size_t n = fread(text, 1, sizeof text - sizeof cut, f);
    if (n == sizeof text - sizeof cut && fgetc(f) != EOF) { /* longer: shown cut */
        memcpy(text + n, cut, sizeof cut - 1);
        n += sizeof cut - 1;
    }
    close_r(r, f, "summary.txt");
    text[n] = '\0';
    const char *h = "Vigil swarm run: ";
    const char *name = "";
    size_t nl = 0;
    if (!strncmp(text, h, strlen(h))) {
        name = text + strlen(h);
        nl = strcspn(name, " \n");
    }
    fputs("\"name\":", r->o);
    jstr(r->o, name, nl);
    fputs(",\"summary\":", r->o);
    jstr(r->o, text, n);
}

/* ---- geometry ---------------------------------------------------------------- */

/* obstacles.csv: the area, then the rectangles */
static void write_obstacles(struct rp *r)
{
    FILE *f = open_r(r, "obstacles.csv", 1);
    if (!f)
        return;
    char b[LINE_MAX_B];
    long line = 0, k = 0;
    fputs(",\"obstacles\":[", r->o);
    while (fgets(b, sizeof b, f)) {
        double v[4];
        if (++line == 1 || blank(b))
            continue;
        if (nums(b, ';', v, 4, 4) != 4) {
            row_bad(r, "obstacles.csv", line, "expected x0;y0;x1;y1");
            break;
        }
        if (line == 2)
            continue; /* the area, as swarm.txt has it */
        fprintf(r->o, "%s[", k++ ? "," : "");
        for (int i = 0; i < 4; i++) {
            if (i)
                fputc(',', r->o);
            jnum(r->o, v[i]);
        }
        fputc(']', r->o);
    }
    fputc(']', r->o);
    close_r(r, f, "obstacles.csv");
}

/* polygons.csv (polygon areas only): blocks of x;y, the area first */
static void write_polygons(struct rp *r)
{
    FILE *f = open_r(r, "polygons.csv", 0);
    fputs(",\"polygons\":[", r->o);
    if (f) {
        char b[LINE_MAX_B];
        long line = 0;
        int open = 0, npoly = 0, npt = 0;
        while (fgets(b, sizeof b, f)) {
            double v[2];
            line++;
            if (b[0] == '#') {
                fprintf(r->o, "%s%s[", open ? "]" : "", npoly++ ? "," : "");
                open = 1;
                npt = 0;
                continue;
            }
            if (blank(b))
                continue;
            if (!open || nums(b, ';', v, 2, 2) != 2) {
                row_bad(r, "polygons.csv", line, "expected '# polygon k' then x;y rows");
                break;
            }
            fprintf(r->o, "%s[", npt++ ? "," : "");
            jnum(r->o, v[0]);
            fputc(',', r->o);
            jnum(r->o, v[1]);
            fputc(']', r->o);
        }
        if (open)
            fputc(']', r->o);
        close_r(r, f, "polygons.csv");
    }
    fputc(']', r->o);
}

/* path.csv: "path" as [s, x, y] rows (grid missions: the free cells'
 * centres, s = 0) */
static void write_path(struct rp *r)
{
    FILE *f = open_r(r, "path.csv", 1);
    if (!f)
        return;
    char b[LINE_MAX_B];
    long line = 0, k = 0;
    fputs(",\"path\":[", r->o);
    while (fgets(b, sizeof b, f)) {
        double v[3];
        if (++line == 1 || blank(b))
            continue;
        if (nums(b, ';', v, 3, 3) != 3) {
            row_bad(r, "path.csv", line, "expected s;x;y");
            break;
        }
        fprintf(r->o, "%s[", k++ ? "," : "");
        for (int i = 0; i < 3; i++) {
            if (i)
                fputc(',', r->o);
            jnum(r->o, v[i]);
        }
        fputc(']', r->o);
    }
    fputc(']', r->o);
    close_r(r, f, "path.csv");
}

/* heatmap.csv: "x y visits" per cell, a blank line after each grid row.
 * "heat": {x0, y0, cell, w, h, block, v: row-major from the cell at (x0,
 * y0), -1 blocked}. A grid over REPLAY_MAX_CELLS is averaged over block x
 * block cells (over the free ones; -1 if none is free). Two passes: the
 * first finds the grid's size, the second sums. */
static void write_heat(struct rp *r)
{
    FILE *f = open_r(r, "heatmap.csv", 1);
    if (!f)
        return;
    char b[LINE_MAX_B];
    long line = 0, gw = 0, gh = 0, cells = 0;
    double v[3], xa = 0, ya = 0, cell = 0;
    for (int pass = 0; pass < 2 && !r->bad; pass++) {
        long blk = 1, bw = 0, bh = 0;
        double *sum = NULL;
        long *cnt = NULL;
        if (pass == 1) {
            if (gw < 1 || gh < 1 || cells != gw * gh) {
                row_bad(r, "heatmap.csv", line, "not a grid of rows of equal length");
                break;
            }
            if (cell <= 0)
                cell = r->area[2] - r->area[0] > 0 ? r->area[2] - r->area[0] : 1;
            while (((gw + blk - 1) / blk) * ((gh + blk - 1) / blk) > REPLAY_MAX_CELLS)
                blk++;
            bw = (gw + blk - 1) / blk;
            bh = (gh + blk - 1) / blk;
            sum = calloc((size_t)(bw * bh), sizeof *sum);
            cnt = calloc((size_t)(bw * bh), sizeof *cnt);
            if (!sum || !cnt) {
                row_bad(r, "heatmap.csv", 0, "out of memory");
                free(sum);
                free(cnt);
                break;
            }
            rewind(f);
        }
        long j = 0, i = 0;
        line = 0;
        while (fgets(b, sizeof b, f)) {
            line++;
            if (blank(b)) {
                if (i > 0) {
                    if (pass == 0 && gw == 0)
                        gw = i;
                    else if (pass == 0 && i != gw) {
                        row_bad(r, "heatmap.csv", line, "grid rows of different lengths");
                        break;
                    }
                    j++;
                    i = 0;
                }
                continue;
            }
            if (nums(b, ' ', v, 3, 3) != 3) {
                row_bad(r, "heatmap.csv", line, "expected 'x y visits'");
                break;
            }
            if (pass == 0) {
                if (cells == 0)
                    xa = v[0], ya = v[1];
                else if (cells == 1) /* the next cell in the row, or the next row */
                    cell = j == 0 ? v[0] - xa : v[1] - ya;
                cells++;
            } else if (i < gw && j < gh) {
                long k = (j / blk) * bw + i / blk;
                if (v[2] >= 0) {
                    sum[k] += v[2];
                    cnt[k]++;
                }
            }
            i++;
        }
        if (pass == 0) {
            if (i > 0) { /* a last row without its blank line */
                if (gw == 0)
                    gw = i;
                j++;
            }
            gh = j;
            continue;
        }
        fputs(",\"heat\":{\"x0\":", r->o);
        jnum(r->o, xa - 0.5 * cell);
        fputs(",\"y0\":", r->o);
        jnum(r->o, ya - 0.5 * cell);
        fputs(",\"cell\":", r->o);
        jnum(r->o, cell * (double)blk);
        fprintf(r->o, ",\"w\":%ld,\"h\":%ld,\"block\":%ld,\"v\":[", bw, bh, blk);
        for (long k = 0; k < bw * bh; k++)
            fprintf(r->o, "%s%.0f", k ? "," : "", cnt[k] ? floor(sum[k] / (double)cnt[k] + 0.5) : -1.0);
        fputs("]}", r->o);
        free(sum);
        free(cnt);
    }
    close_r(r, f, "heatmap.csv");
}

/* ---- intruders, events, responders ------------------------------------------- */

/* intruders.csv: [id, x, y, t_appear, t_detect, by, t_all] rows */
static void write_intruders(struct rp *r)
{
    FILE *f = open_r(r, "intruders.csv", 1);
    if (!f)
        return;
    char b[LINE_MAX_B];
    long line = 0, k = 0;
    fputs(",\"intruders\":[", r->o);
    while (fgets(b, sizeof b, f)) {
        double v[7];
        if (++line == 1 || blank(b))
            continue;
        if (nums(b, ';', v, 7, 4) != 7) {
            row_bad(r, "intruders.csv", line, "expected id;x;y;t_appear;t_detect;by;t_all");
            break;
        }
        fprintf(r->o, "%s[", k++ ? "," : "");
        for (int i = 0; i < 7; i++) {
            if (i)
                fputc(',', r->o);
            jnum(r->o, v[i]);
        }
        fputc(']', r->o);
    }
    fputc(']', r->o);
    close_r(r, f, "intruders.csv");
}

/* events.csv (t;kind;uav;intruder;x;y;speed), kept in time order for the
 * decimation of the tracks; "events": every one of them. */
static void read_events(struct rp *r)
{
    FILE *f = open_r(r, "events.csv", 1);
    if (!f)
        return;
    char b[LINE_MAX_B];
    long line = 0, cap = 0;
    while (fgets(b, sizeof b, f)) {
        if (++line == 1 || blank(b))
            continue;
        char *k1 = strchr(b, ';'), *k2 = k1 ? strchr(k1 + 1, ';') : NULL;
        double t[1], v[5];
        if (!k1 || !k2 || k2 - k1 - 1 >= (long)sizeof r->ev[0].kind || k2 == k1 + 1) {
            row_bad(r, "events.csv", line, "expected t;kind;uav;intruder;x;y;speed");
            break;
        }
        *k1 = '\0';
        if (nums(b, ';', t, 1, 1) != 1 || nums(k2 + 1, ';', v, 5, 5) != 5 ||
            (r->n_ev && t[0] < r->ev[r->n_ev - 1].t)) {
            row_bad(r, "events.csv", line, "expected t;kind;uav;intruder;x;y;speed in time order");
            break;
        }
        if (r->n_ev == cap) {
            cap = cap ? 2 * cap : 64;
            struct ev *e = realloc(r->ev, (size_t)cap * sizeof *e);
            if (!e) {
                row_bad(r, "events.csv", line, "out of memory");
                break;
            }
            r->ev = e;
        }
        struct ev *e = &r->ev[r->n_ev++];
        e->t = t[0];
        memcpy(e->kind, k1 + 1, (size_t)(k2 - k1 - 1));
        e->kind[k2 - k1 - 1] = '\0';
        e->uav = (int)v[0];
        e->intruder = (int)v[1];
        e->x = v[2];
        e->y = v[3];
        e->speed = v[4];
    }
    close_r(r, f, "events.csv");
}

static void write_events(struct rp *r)
{
    fputs(",\"events\":[", r->o);
    for (long k = 0; k < r->n_ev; k++) {
        const struct ev *e = &r->ev[k];
        fprintf(r->o, "%s[", k ? "," : "");
        jnum(r->o, e->t);
        fputc(',', r->o);
        jstr(r->o, e->kind, strlen(e->kind));
        fprintf(r->o, ",%d,%d,", e->uav, e->intruder);
        jnum(r->o, e->x);
        fputc(',', r->o);
        jnum(r->o, e->y);
        fputc(',', r->o);
        jnum(r->o, e->speed);
        fputc(']', r->o);
    }
    fputc(']', r->o);
}

/* respond.csv: "responders", the ids of the cooperative run's responders;
 * respond_track.csv: "away", [uav, phase, intruder, t_from, t_to] for each
 * stretch of consecutive samples in one phase. */
static void write_respond(struct rp *r)
{
    char b[LINE_MAX_B];
    long line = 0, k = 0;
    fputs(",\"responders\":[", r->o);
    FILE *f = open_r(r, "respond.csv", 0);
    static uint8_t seen[MAX_ID];
    memset(seen, 0, sizeof seen);
    while (f && fgets(b, sizeof b, f)) {
        double v[6];
        if (++line == 1 || blank(b) || strncmp(b, "coop;", 5))
            continue;
        if (nums(b + 5, ';', v, 6, 3) != 6 || v[1] < 1 || v[1] >= MAX_ID) {
            row_bad(r, "respond.csv", line, "expected mode;intruder;uav;responder;...");
            break;
        }
        int id = (int)v[1];
        if (v[2] == 1 && !seen[id]) {
            seen[id] = 1;
            fprintf(r->o, "%s%d", k++ ? "," : "", id);
        }
    }
    close_r(r, f, "respond.csv");
    fputs("],\"away\":[", r->o);
    f = open_r(r, "respond_track.csv", 0);
    line = k = 0;
    /* open stretches by UAV id: phase, intruder, from, to */
    struct run { int phase, in; double t0, t1; };
    static struct run open_at[MAX_ID];
    memset(open_at, 0, sizeof open_at);
    int *order = NULL, n_open = 0, cap = 0;
    while (f && fgets(b, sizeof b, f)) {
        double v[6];
        if (++line == 1 || blank(b))
            continue;
        if (nums(b, ';', v, 6, 6) != 6 || v[1] < 1 || v[1] >= MAX_ID) {
            row_bad(r, "respond_track.csv", line, "expected t;uav;x;y;phase;intruder");
            break;
        }
        int id = (int)v[1];
        struct run *u = &open_at[id];
        if (u->phase == (int)v[4] && u->in == (int)v[5] && v[0] - u->t1 <= 1.5 * r->smp) {
            u->t1 = v[0];
            continue;
        }
        if (u->phase) {
            fprintf(r->o, "%s[%d,%d,%d,", k++ ? "," : "", id, u->phase, u->in);
            jnum(r->o, u->t0);
            fputc(',', r->o);
            jnum(r->o, u->t1);
            fputc(']', r->o);
        } else {
            if (n_open == cap) {
                cap = cap ? 2 * cap : 16;
                int *o2 = realloc(order, (size_t)cap * sizeof *o2);
                if (!o2) {
                    row_bad(r, "respond_track.csv", line, "out of memory");
                    break;
                }
                order = o2;
            }
            order[n_open++] = id;
        }
        *u = (struct run){ (int)v[4], (int)v[5], v[0], v[0] };
    }
    for (int i = 0; i < n_open; i++) {
        const struct run *u = &open_at[order[i]];
        fprintf(r->o, "%s[%d,%d,%d,", k++ ? "," : "", order[i], u->phase, u->in);
        jnum(r->o, u->t0);
        fputc(',', r->o);
        jnum(r->o, u->t1);
        fputc(']', r->o);
    }
    free(order);
    close_r(r, f, "respond_track.csv");
    fputc(']', r->o);
}

/* ---- tracks ------------------------------------------------------------------- */

static int32_t cm(double m)
{
    double c = floor(m * 100.0 + 0.5);
    return (int32_t)(c > 2e9 ? 2e9 : c < -2e9 ? -2e9 : c);
}

/* Keep the sample in cur (time t) as the next frame. */
static int keep(struct rp *r, double t, const struct cell *cur)
{
    if (r->nf == r->capf) {
        long cap = r->capf ? 2 * r->capf : 256;
        double *ft = realloc(r->ft, (size_t)cap * sizeof *ft);
        if (!ft)
            return -1;
        r->ft = ft;
        struct cell *fc = realloc(r->fc, (size_t)cap * (size_t)r->n_uav * sizeof *fc);
        if (!fc)
            return -1;
        r->fc = fc;
        r->capf = cap;
    }
    r->ft[r->nf] = t;
    memcpy(&r->fc[(size_t)r->nf * (size_t)r->n_uav], cur, (size_t)r->n_uav * sizeof *cur);
    r->nf++;
    return 0;
}

/* tracks.csv, one sample (the rows of one t) at a time: the sample j is
 * kept if j % every == 0, if an event falls after the sample before it
 * and at or before it, or if it is the last. */
static void read_tracks(struct rp *r)
{
    FILE *f = open_r(r, "tracks.csv", 1);
    if (!f)
        return;
    double m = floor(r->dur / r->smp + 1e-9);
    double every = ceil(m * (double)r->n_uav / (double)REPLAY_MAX_POINTS - 1e-9);
    r->every = every < 1 ? 1 : (long)every;
    r->slot = malloc(MAX_ID * sizeof *r->slot);
    r->ids = malloc((size_t)r->n_uav * sizeof *r->ids);
    struct cell *cur = calloc((size_t)r->n_uav, sizeof *cur);
    if (!r->slot || !r->ids || !cur) {
        row_bad(r, "tracks.csv", 0, "out of memory");
        free(cur);
        fclose(f);
        return;
    }
    for (long i = 0; i < MAX_ID; i++)
        r->slot[i] = -1;
    char b[LINE_MAX_B];
    long line = 0, e = 0;
    double t_cur = -1, t_prev = -1e300;
    int have = 0;
    for (;;) {
        int eof = !fgets(b, sizeof b, f);
        double v[11];
        if (!eof) {
            if (++line == 1 || blank(b))
                continue;
            if (nums(b, ';', v, 11, 11) != 11 || v[1] < 1 || v[1] >= MAX_ID) {
                row_bad(r, "tracks.csv", line, "expected t;id;alive;x;y;z;s;a;b;dir;known");
                break;
            }
        }
        if (have && (eof || v[0] != t_cur)) { /* the sample in cur is complete */
            int hit = 0;
            while (e < r->n_ev && r->ev[e].t <= t_cur) {
                hit |= r->ev[e].t > t_prev;
                e++;
            }
            if ((r->samples % r->every == 0 || hit || eof) && keep(r, t_cur, cur) != 0) {
                row_bad(r, "tracks.csv", line, "out of memory");
                break;
            }
            r->samples++;
            t_prev = t_cur;
            memset(cur, 0, (size_t)r->n_uav * sizeof *cur);
            have = 0;
        }
        if (eof)
            break;
        if (have && v[0] < t_cur) {
            row_bad(r, "tracks.csv", line, "rows not in time order");
            break;
        }
        int id = (int)v[1];
        if (r->slot[id] < 0) {
            if (r->n_ids == r->n_uav) {
                row_bad(r, "tracks.csv", line, "more UAVs than swarm.txt's n_uav");
                break;
            }
            r->ids[r->n_ids] = id;
            r->slot[id] = r->n_ids++;
        }
        struct cell *c = &cur[r->slot[id]];
        c->st = v[2] != 0 ? 1 : 2;
        c->x = cm(v[3] - r->area[0]);
        c->y = cm(v[4] - r->area[1]);
        c->a = cm(v[7]);
        c->b = cm(v[8]);
        c->known = v[10] >= 0 && v[10] < 4294967296.0 ? (uint32_t)v[10] : 0;
        r->any_known |= c->known != 0;
        t_cur = v[0];
        have = 1;
    }
    free(cur);
    close_r(r, f, "tracks.csv");
}

static int by_id(const void *a, const void *b)
{
    return (*(const int *)a > *(const int *)b) - (*(const int *)a < *(const int *)b);
}

static void write_tracks(struct rp *r)
{
    FILE *o = r->o;
    fprintf(o, ",\"samples\":%ld,\"every\":%ld,\"t\":[", r->samples, r->every);
    for (long k = 0; k < r->nf; k++) {
        if (k)
            fputc(',', o);
        jnum(o, r->ft[k]);
    }
    fputs("],\"uavs\":[", o);
    /* ascending id: the palette's order */
    int *sorted = malloc((size_t)(r->n_ids ? r->n_ids : 1) * sizeof *sorted);
    if (!sorted) {
        row_bad(r, "tracks.csv", 0, "out of memory");
        return;
    }
    memcpy(sorted, r->ids, (size_t)r->n_ids * sizeof *sorted);
    qsort(sorted, (size_t)r->n_ids, sizeof *sorted, by_id);
    for (int u = 0; u < r->n_ids; u++) {
        int s = r->slot[sorted[u]];
        const size_t n = (size_t)r->n_uav;
        fprintf(o, "%s{\"id\":%d,\"st\":\"", u ? "," : "", sorted[u]);
        for (long k = 0; k < r->nf; k++)
            fputc('0' + r->fc[(size_t)k * n + (size_t)s].st, o);
        fputc('"', o);
        static const char *const field[5] = { "x", "y", "a", "b", "k" };
        for (int q = 0; q < 5; q++) {
            if ((q >= 2 && q < 4 && r->grid) || (q == 4 && !r->any_known))
                continue;
            /* x, y: one value per kept sample; a, b, k change seldom:
             * runs, as value, count pairs */
            fprintf(o, ",\"%s\":[", field[q]);
            long run_v = 0, run_n = 0, out_n = 0;
            for (long k = 0; k <= r->nf; k++) {
                long val = 0;
                if (k < r->nf) {
                    const struct cell *c = &r->fc[(size_t)k * n + (size_t)s];
                    val = !c->st ? 0 : q == 0 ? c->x : q == 1 ? c->y : q == 2 ? c->a
                        : q == 3 ? c->b : (long)c->known;
                }
                if (q < 2) {
                    if (k < r->nf)
                        fprintf(o, k ? ",%ld" : "%ld", val);
                    continue;
                }
                if (run_n && (k == r->nf || val != run_v)) {
                    fprintf(o, out_n++ ? ",%ld,%ld" : "%ld,%ld", run_v, run_n);
                    run_n = 0;
                }
                run_v = val;
                run_n++;
            }
            fputs("]", o);
        }
        fputs("}", o);
    }
    fputc(']', o);
    free(sorted);
}

/* ---- the page ----------------------------------------------------------------- */

static void write_meta(struct rp *r)
{
    FILE *o = r->o;
    fprintf(o, ",\"generator\":\"vigil %s\",\"n_uav\":%d,\"grid\":%d", VIGIL_VERSION_STRING,
            r->n_uav, r->grid);
    const char *k[5] = { "duration", "sample", "c", "rcomm", "z" };
    const double v[5] = { r->dur, r->smp, r->c, r->rcomm, r->z };
    for (int i = 0; i < 5; i++) {
        fprintf(o, ",\"%s\":", k[i]);
        jnum(o, v[i]);
    }
    fputs(",\"area\":[", o);
    for (int i = 0; i < 4; i++) {
        if (i)
            fputc(',', o);
        jnum(o, r->area[i]);
    }
    fputc(']', o);
    if (r->grid) {
        fprintf(o, ",\"grid_w\":%d,\"grid_h\":%d,\"grid_cell\":", r->grid_w, r->grid_h);
        jnum(o, r->grid_cell);
    }
}

int replay_write(const char *dir, const char *out, const char *who, struct replay_info *info)
{
    struct rp r;
    memset(&r, 0, sizeof r);
    r.dir = dir;
    r.who = who;
    char path[1024], tmp[1100];
    int in_place = !out;
    if (in_place) {
        snprintf(path, sizeof path, "%s/replay.html", dir);
        out = path;
    }
    int rc = -1;
    /* everything that is held is read before the page is opened */
    if (read_swarm(&r) != 0)
        goto done;
    read_events(&r);
    if (!r.bad)
        read_tracks(&r);
    if (r.bad)
        goto done;
    /* OUT given: written next to it, renamed over it once complete */
    snprintf(tmp, sizeof tmp, in_place ? "%s" : "%s.tmp", out);
    r.o = fopen(tmp, "w");
    if (!r.o) {
        fprintf(stderr, "%s: cannot create %s: %s\n", who, tmp, strerror(errno));
        goto done;
    }
    fwrite(replay_pre, 1, sizeof replay_pre, r.o);
    fputc('{', r.o);
    write_summary(&r);
    write_meta(&r);
    write_obstacles(&r);
    write_polygons(&r);
    write_path(&r);
    write_heat(&r);
    write_intruders(&r);
    write_events(&r);
    write_respond(&r);
    write_tracks(&r);
    fputs("}", r.o);
    fwrite(replay_post, 1, sizeof replay_post, r.o);
    long bytes = ftell(r.o);
    int werr = close_checked(r.o, who, tmp);
    if (werr || r.bad) {
        remove(tmp);
        goto done;
    }
    if (!in_place && rename(tmp, out) != 0) {
        fprintf(stderr, "%s: cannot rename %s to %s: %s\n", who, tmp, out, strerror(errno));
        remove(tmp);
        goto done;
    }
    if (info) {
        info->samples = r.samples;
        info->frames = r.nf;
        info->every = r.every;
        info->n_uav = r.n_ids;
        info->n_events = r.n_ev;
        info->bytes = bytes;
    }
    rc = 0;
done:
    free(r.ev);
    free(r.slot);
    free(r.ids);
    free(r.ft);
    free(r.fc);
    return rc;
}
