/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/scenario_int.h - what the parts of the scenario parser share.
 *
 *   scenario_lex.c     bytes to lines, sections, keys and values; numbers
 *   scenario_keys.c    the key table, its dispatch, the defaults
 *   scenario_check.c   cross-field checks after the last line
 *   scenario_events.c  the [event] blocks and the event timeline
 *   scenario_path.c    the patrol path and the run's estimate
 *   scenario.c         the public entry points and --set overrides
 *
 * Not part of the harness's interface: only these files and the parser's
 * own suite include it.
 */
#ifndef HOST_SIM_SCENARIO_INT_H
#define HOST_SIM_SCENARIO_INT_H

#include <stddef.h>
#include <stdint.h>

#include "scenario.h"

enum { SEC_NONE, SEC_WORLD, SEC_AREA, SEC_AGENT, SEC_RADIO, SEC_METRICS,
       SEC_UAV, SEC_EVENT, SEC_GRID, SEC_OUTPUT, SEC_TEAM, SEC_AUTOPILOT, SEC_COUNT };

/* Section names by SEC_ value ("" for SEC_NONE). */
extern const char *const scn_sec_names[SEC_COUNT];

/* The parse in progress: where it is (for messages) and what it fills. */
struct pctx {
    struct sim_scenario *sc;
    const char *file;
    int line;                /* < 0: the (-line - 1)th --set override */
    int sec;
    const char *key;         /* NULL: the message names no field */
    char *err;
    size_t errcap;
    int seen_once[16];       /* line of each once-only section header, 0 if absent */
};

/* ---- scenario_lex.c ------------------------------------------------------ */

/* "file:line: [section] key: message" (or "file:line: message" without a
 * key) into c->err; returns -1. */
int scn_fail(struct pctx *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Point the next message at section, key and line (the key's own line
 * when it was given, else the fallback, e.g. the section header). */
void scn_at(struct pctx *c, int sec, const char *key, int line, int fallback);
char *scn_trim(char *s);
/* A number, optionally "pi", "pi/N", "Kpi", "Kpi/N", "K*pi/N"; finite only. */
int scn_parse_num(const char *v, double *out);
/* One number / integer in [lo, hi], or a message naming it. */
int scn_num(struct pctx *c, const char *v, double lo, double hi, double *out);
int scn_numf(struct pctx *c, const char *v, double lo, double hi, float *out);
int scn_numi(struct pctx *c, const char *v, long lo, long hi, int *out);
/* v split at spaces, commas and tabs into buf (SIM_MAX_LINE + 1 bytes):
 * at most max + 1 tokens, so a caller sees one too many; their count or -1. */
int scn_split_vals(struct pctx *c, const char *v, char *buf, char **tok, int max);
/* Exactly n (1..5) numbers in [lo, hi]; exactly n (1..4) integers. */
int scn_nums_in(struct pctx *c, const char *v, int n, double lo, double hi, float *out);
int scn_ints(struct pctx *c, const char *v, int n, long lo, long hi, int *out);
/* v as the index of one of n names. */
int scn_choice(struct pctx *c, const char *v, const char *const *names, int n, int *out);
/* Read a whole regular file of at most cap - 1 bytes into buf
 * (NUL-terminated). Returns its length, -1 (errno) if it cannot be read,
 * -2 if too large, -3 if not a regular file. */
long scn_read_file(const char *path, char *buf, size_t cap);
/* What a key = value line becomes: the lexer finds sections and lines, and
 * hands each key to this (scn_key_set: the key table), so that the lexer
 * knows no key. 0 or -1 (c->err holds the message). */
typedef int (*scn_key_fn)(struct pctx *c, int sec, const char *key, const char *value);
/* The lines of text into c->sc (already set to its defaults), each key
 * through on_key; on success *c is left at the last line. */
int scn_parse_text(struct pctx *c, const char *text, size_t len, scn_key_fn on_key);

/* ---- scenario_keys.c ----------------------------------------------------- */

enum scn_type {
    KT_REAL = 1,             /* double in [lo, hi] */
    KT_FLOAT,                /* float in [lo, hi] */
    KT_INT,                  /* int in [lo, hi] */
    KT_CHOICE,               /* int: index of the value in choices, plus base */
    KT_CUSTOM,               /* set() parses it (lists, strings, polygons) */
};

#define KF_PATHLOSS 1u       /* a path-loss key: needs model = pathloss */
#define KF_DYN 2u            /* an autopilot key of the dynamics: not with kind = ideal */

struct scn_key;
/* Parses v into field: the key's field, or the section's struct when the
 * key has no field of its own (off = 0). Returns 0 or scn_fail(). */
typedef int (*scn_setter)(struct pctx *c, const struct scn_key *k, void *field, const char *v);

/* One key of one section: what the parser does with it and what
 * docs/scenario.md says of it. */
struct scn_key {
    int sec;                 /* SEC_ value */
    const char *name;
    int type;                /* enum scn_type */
    const char *unit;        /* "m", "s", "rad", ...; "-" for none */
    double lo, hi;           /* range of the value (of each number of a list) */
    const char *def;         /* the default, as the documentation writes it */
    const char *example;     /* a value the key accepts */
    const char *help;        /* one line */
    size_t off;              /* the field, in the section's struct (the
                                scenario, its radio, grid or team, or the
                                [uav] / [event] block being read) */
    size_t line_off;         /* the field that keeps the key's line; 0: none */
    scn_setter set;          /* KT_CUSTOM */
    const char *const *choices; /* KT_CHOICE, and custom keys that choose */
    int n_choices;
    int base;                /* KT_CHOICE: field = index + base */
    unsigned flags;          /* KF_ */
    const char *form;        /* the value's shape for the doc; NULL: from type */
};

extern const struct scn_key scn_keys[];
extern const int scn_n_keys;

/* The key of a section, or NULL. */
const struct scn_key *scn_key_find(int sec, const char *name);
/* Parse value v of key k of section sec into the current block. */
int scn_key_set(struct pctx *c, int sec, const char *k, const char *v);
/* Everything the file does not set, but the UAV slots from n_uav on. */
void scn_defaults(struct sim_scenario *sc, const char *name);

/* ---- scenario_check.c ---------------------------------------------------- */

/* Cross-field checks after the last line, reported at the line of the
 * block at fault; expands a [team]. */
int scn_finish(struct pctx *c);

/* ---- scenario_events.c --------------------------------------------------- */

/* Every [event] block complete and about a known UAV. */
int scn_check_events(struct pctx *c);
/* Replay each UAV's joins, failures and departures in the world's order;
 * refuse the first impossible one. Sets absent0. */
int scn_check_timeline(struct pctx *c);

#endif
