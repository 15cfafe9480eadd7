/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/scenario_lex.c - the scenario lexer: bytes to lines, sections,
 * keys and values, the number syntax, and the messages that name file,
 * line and field. */
#include "scenario_int.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

const char *const scn_sec_names[SEC_COUNT] = { "", "world", "area", "agent", "radio",
                                               "metrics", "uav", "event", "grid",
                                               "output", "team", "autopilot" };

int scn_fail(struct pctx *c, const char *fmt, ...)
{
    char msg[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (c->key)
        snprintf(c->err, c->errcap, "%s:%d: [%s] %s: %s", c->file, c->line,
                 scn_sec_names[c->sec], c->key, msg);
    else
        snprintf(c->err, c->errcap, "%s:%d: %s", c->file, c->line, msg);
    return -1;
}

/* Set the position of a message: section, key and line (the key's own
 * line when it was given, else the fallback, e.g. the section header). */
void scn_at(struct pctx *c, int sec, const char *key, int line, int fallback)
{
    c->sec = sec;
    c->key = key;
    c->line = line > 0 ? line : fallback > 0 ? fallback : 1;
}

char *scn_trim(char *s)
{
    while (*s && isspace((unsigned char)*s))
        s++;
    size_t n = strlen(s);
    while (n > 0 && isspace((unsigned char)s[n - 1]))
        s[--n] = '\0';
    return s;
}

/* A number, optionally "pi", "pi/N", "Kpi", "Kpi/N", "K*pi/N". */
int scn_parse_num(const char *v, double *out)
{
    char buf[64];
    if (strlen(v) >= sizeof buf || *v == '\0')
        return -1;
    strcpy(buf, v);
    char *pi = strstr(buf, "pi");
    if (pi) {
        double k = 1.0, d = 1.0;
        char *end;
        if (pi != buf) {
            char *star = pi - 1;
            if (*star == '*')
                *star = '\0';
            else
                *pi = '\0';
            errno = 0;
            k = strtod(buf, &end);
            if (errno || *end != '\0' || end == buf || !isfinite(k))
                return -1;
        }
        const char *rest = pi + 2;
        if (*rest == '/') {
            errno = 0;
            d = strtod(rest + 1, &end);
            if (errno || *end != '\0' || end == rest + 1 || d == 0.0 || !isfinite(d))
                return -1;
        } else if (*rest != '\0') {
            return -1;
        }
        double x = k * 3.14159265358979323846 / d;
        if (!isfinite(x))
            return -1;
        *out = x;
        return 0;
    }
    char *end;
    errno = 0;
    double x = strtod(buf, &end);
    if (errno || *end != '\0' || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

int scn_num(struct pctx *c, const char *v, double lo, double hi, double *out)
{
    double x = 0;
    if (scn_parse_num(v, &x) != 0)
        return scn_fail(c, "'%s' is not a number", v);
    if (!(x >= lo && x <= hi))
        return scn_fail(c, "%g outside [%g, %g]", x, lo, hi);
    *out = x;
    return 0;
}

int scn_numf(struct pctx *c, const char *v, double lo, double hi, float *out)
{
    double x = 0;
    if (scn_num(c, v, lo, hi, &x) != 0)
        return -1;
    *out = (float)x;
    return 0;
}

int scn_numi(struct pctx *c, const char *v, long lo, long hi, int *out)
{
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    if (errno || *end != '\0' || end == v)
        return scn_fail(c, "'%s' is not an integer", v);
    if (x < lo || x > hi)
        return scn_fail(c, "%ld outside [%ld, %ld]", x, lo, hi);
    *out = (int)x;
    return 0;
}

/* The values of v separated by spaces, commas or tabs: pointers into buf
 * (SIM_MAX_LINE + 1 bytes) in tok, at most max + 1 of them, so that a
 * caller sees one too many; their count, or -1 (v too long). */
int scn_split_vals(struct pctx *c, const char *v, char *buf, char **tok, int max)
{
    if (strlen(v) >= SIM_MAX_LINE + 1)
        return scn_fail(c, "value too long");
    strcpy(buf, v);
    int k = 0;
    char *save = NULL;
    for (char *t = strtok_r(buf, " ,\t", &save); t && k <= max; t = strtok_r(NULL, " ,\t", &save))
        tok[k++] = t;
    return k;
}

/* Exactly n numbers in [lo, hi], separated by spaces or commas. */
int scn_nums_in(struct pctx *c, const char *v, int n, double lo, double hi, float *out)
{
    char buf[SIM_MAX_LINE + 1], *tok[6];
    float tmp[5];
    if (n < 1 || n > 5)
        return scn_fail(c, "internal: %d numbers", n);
    int k = scn_split_vals(c, v, buf, tok, n);
    if (k < 0)
        return -1;
    for (int i = 0; i < k; i++) {
        double x;
        if (i >= n)
            return scn_fail(c, "expected %d numbers, got more", n);
        if (scn_num(c, tok[i], lo, hi, &x) != 0)
            return -1;
        tmp[i] = (float)x;
    }
    if (k != n)
        return scn_fail(c, "expected %d numbers, got %d", n, k);
    memcpy(out, tmp, (size_t)n * sizeof *out);
    return 0;
}

/* Exactly n integers in [lo, hi], separated by spaces or commas. */
int scn_ints(struct pctx *c, const char *v, int n, long lo, long hi, int *out)
{
    char buf[SIM_MAX_LINE + 1], *tok[5];
    int tmp[4];
    if (n < 1 || n > 4)
        return scn_fail(c, "internal: %d integers", n);
    int k = scn_split_vals(c, v, buf, tok, n);
    if (k < 0)
        return -1;
    for (int i = 0; i < k; i++) {
        if (i >= n)
            return scn_fail(c, "expected %d integers, got more", n);
        if (scn_numi(c, tok[i], lo, hi, &tmp[i]) != 0)
            return -1;
    }
    if (k != n)
        return scn_fail(c, "expected %d integers, got %d", n, k);
    memcpy(out, tmp, (size_t)n * sizeof *out);
    return 0;
}

int scn_choice(struct pctx *c, const char *v, const char *const *names, int n,
                  int *out)
{
    char list[160] = "";
    for (int i = 0; i < n; i++) {
        if (strcmp(v, names[i]) == 0) {
            *out = i;
            return 0;
        }
        strncat(list, i ? ", " : "", sizeof list - strlen(list) - 1);
        strncat(list, names[i], sizeof list - strlen(list) - 1);
    }
    return scn_fail(c, "'%s' is not one of: %s", v, list);
}

/* Read a whole regular file of at most cap - 1 bytes into buf
 * (NUL-terminated). Returns its length, -1 (errno) if it cannot be read,
 * -2 if too large, -3 if not a regular file (a FIFO or a device would block
 * or never end). */
long scn_read_file(const char *path, char *buf, size_t cap)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return -1;
    if (!S_ISREG(st.st_mode))
        return -3;
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    size_t n = fread(buf, 1, cap - 1, f);
    int bad = ferror(f);
    int big = !bad && n == cap - 1 && fgetc(f) != EOF;
    int e = errno;
    fclose(f);
    if (bad) {
        errno = e ? e : EIO;
        return -1;
    }
    if (big)
        return -2;
    buf[n] = '\0';
    return (long)n;
}

/* Line by line: a line ends at LF (a CR before it is white space), a
 * comment runs from ';' or '#' to the end of the line, a section header
 * opens a block, any other non-blank line is key = value. */
int scn_parse_text(struct pctx *pc, const char *text, size_t len, scn_key_fn on_key)
{
    struct pctx c = *pc;
    struct sim_scenario *sc = c.sc;
    size_t pos = 0;
    /* a UTF-8 byte order mark is not part of the first line */
    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0)
        pos = 3;
    while (pos < len) {
        size_t end = pos, cut = (size_t)-1;
        c.line++;
        c.key = NULL;
        for (; end < len && text[end] != '\n'; end++) {
            unsigned char ch = (unsigned char)text[end];
            if (ch == '\0')
                return scn_fail(&c, "NUL byte at column %zu", end - pos + 1);
            if ((ch < 0x20 && ch != '\t' && ch != '\r') || ch == 0x7f)
                return scn_fail(&c, "control character 0x%02x at column %zu", ch, end - pos + 1);
            if ((ch == ';' || ch == '#') && cut == (size_t)-1)
                cut = end;
        }
        size_t n = (cut == (size_t)-1 ? end : cut) - pos;
        char line[SIM_MAX_LINE + 1];
        if (n > SIM_MAX_LINE)
            return scn_fail(&c, "line longer than %d characters (comments excluded)",
                            SIM_MAX_LINE);
        memcpy(line, text + pos, n);
        line[n] = '\0';
        pos = end + 1;
        char *s = scn_trim(line);
        if (*s == '\0')
            continue;
        if (*s == '[') {
            char *e = strchr(s, ']');
            if (!e || e[1] != '\0')
                return scn_fail(&c, "malformed section header '%s'", s);
            *e = '\0';
            int sec = SEC_NONE;
            for (int i = 1; i < (int)(sizeof scn_sec_names / sizeof scn_sec_names[0]); i++)
                if (!strcmp(s + 1, scn_sec_names[i]))
                    sec = i;
            if (sec == SEC_NONE)
                return scn_fail(&c, "unknown section [%s]", s + 1);
            if (sec == SEC_GRID)
                sc->grid.line = c.line;
            if (sec == SEC_AUTOPILOT)
                sc->ap.line = c.line;
            if (sec == SEC_UAV) {
                if (sc->n_uav >= SIM_MAX_UAV)
                    return scn_fail(&c, "more than %d [uav] blocks", SIM_MAX_UAV);
                sc->uav[sc->n_uav] = (struct sim_uav){ .s = -1.0f, .line = c.line };
                sc->n_uav++;
            } else if (sec == SEC_EVENT) {
                if (sc->n_ev >= SIM_MAX_EVENTS)
                    return scn_fail(&c, "more than %d [event] blocks", SIM_MAX_EVENTS);
                sc->ev[sc->n_ev] = (struct sim_event){ .line = c.line };
                sc->n_ev++;
            } else {
                if (c.seen_once[sec])
                    return scn_fail(&c, "section [%s] appears twice (first at line %d)",
                                    scn_sec_names[sec], c.seen_once[sec]);
                c.seen_once[sec] = c.line;
            }
            c.sec = sec;
            continue;
        }
        char *eq = strchr(s, '=');
        if (!eq)
            return scn_fail(&c, "expected 'key = value' or '[section]', got '%s'", s);
        *eq = '\0';
        char *k = scn_trim(s), *v = scn_trim(eq + 1);
        c.key = k;
        if (c.sec == SEC_NONE)
            return scn_fail(&c, "key outside any section");
        if (*v == '\0')
            return scn_fail(&c, "empty value");
        if (on_key(&c, c.sec, k, v) != 0)
            return -1;
    }
    *pc = c;
    return 0;
}
