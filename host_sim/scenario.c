/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/scenario.c - the scenario parser's entry points (scenario.h):
 * parse a text or a file, with command-line overrides. The work is done by
 * scenario_lex.c, scenario_keys.c, scenario_check.c and scenario_events.c
 * (scenario_int.h). */
#include "scenario_int.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Everything of a scenario but the UAV slots beyond n_uav: each [uav] block
 * initialises its own slot, so the unused ones (most of the struct) are
 * neither cleared nor copied. */
static void copy_used(struct sim_scenario *dst, const struct sim_scenario *src)
{
    size_t a = offsetof(struct sim_scenario, uav);
    size_t b = offsetof(struct sim_scenario, n_uav);
    memcpy(dst, src, a);
    memcpy(dst->uav, src->uav, (size_t)src->n_uav * sizeof src->uav[0]);
    memcpy((char *)dst + b, (const char *)src + b, sizeof *dst - b);
}

int sim_scenario_parse(struct sim_scenario *out, const char *name,
                       const char *text, size_t len, char *err, size_t errcap)
{
    struct pctx c = { .file = name, .err = err, .errcap = errcap };
    struct sim_scenario *sc = malloc(sizeof *sc);
    if (!sc)
        return scn_fail(&c, "out of memory");
    c.sc = sc;
    scn_defaults(sc, name);
    int rc = scn_parse_text(&c, text, len, scn_key_set);
    if (rc == 0)
        rc = scn_finish(&c);
    if (rc == 0)
        copy_used(out, sc);
    free(sc);
    return rc;
}

int sim_scenario_load(struct sim_scenario *sc, const char *path, char *err,
                      size_t errcap)
{
    char *buf = malloc(SIM_MAX_FILE);
    if (!buf) {
        snprintf(err, errcap, "%s: out of memory", path);
        return -1;
    }
    long n = scn_read_file(path, buf, SIM_MAX_FILE);
    int rc = -1;
    if (n == -1)
        snprintf(err, errcap, "%s: cannot read: %s", path, strerror(errno));
    else if (n == -2)
        snprintf(err, errcap, "%s: larger than %d bytes", path, SIM_MAX_FILE - 1);
    else if (n == -3)
        snprintf(err, errcap, "%s: not a regular file", path);
    else
        rc = sim_scenario_parse(sc, path, buf, (size_t)n, err, errcap);
    free(buf);
    return rc;
}

int sim_scenario_slot(const struct sim_scenario *sc, int id)
{
    for (int i = 0; i < sc->n_uav; i++)
        if (sc->uav[i].id == id)
            return i;
    return -1;
}

/* Command-line overrides (scenario.h).
 * Each "section.key=value" goes through the key table, as a line of the
 * file would, after the file. An override's messages carry the
 * line number -(k + 1); sim_scenario_load_set rewrites "FILE:-K: " into
 * "FILE: --set ARG: ". */
static void set_msg(const char *file, const char *const *sets, int nsets, char *err,
                    size_t errcap)
{
    size_t fl = strlen(file);
    if (strncmp(err, file, fl) != 0 || err[fl] != ':' || err[fl + 1] != '-')
        return;
    char *end;
    long k = strtol(err + fl + 2, &end, 10);
    if (k < 1 || k > nsets || strncmp(end, ": ", 2) != 0)
        return;
    char rest[SIM_ERR_LEN];
    snprintf(rest, sizeof rest, "%s", end + 2);
    snprintf(err, errcap, "%s: --set %s: %s", file, sets[k - 1], rest);
}

static int apply_set(struct pctx *c, int k, const char *arg)
{
    char buf[SIM_MAX_LINE + 1];
    c->line = -(k + 1);
    c->key = NULL;
    c->sec = SEC_NONE;
    if (strlen(arg) > SIM_MAX_LINE)
        return scn_fail(c, "longer than %d characters", SIM_MAX_LINE);
    strcpy(buf, arg);
    char *eq = strchr(buf, '=');
    char *dot = strchr(buf, '.');
    if (!eq || !dot || dot > eq)
        return scn_fail(c, "expected section.key=value");
    *eq = '\0';
    *dot = '\0';
    char *key = scn_trim(dot + 1), *v = scn_trim(eq + 1), *secname = scn_trim(buf);
    int sec = SEC_NONE;
    for (int i = 1; i < (int)(sizeof scn_sec_names / sizeof scn_sec_names[0]); i++)
        if (!strcmp(secname, scn_sec_names[i]))
            sec = i;
    if (sec == SEC_NONE || sec == SEC_EVENT)
        return scn_fail(c, "unknown section '%s' (world, area, agent, radio, metrics, grid, "
                        "team, autopilot, uav.ID)", secname);
    if (sec == SEC_UAV) {
        char *dot2 = strchr(key, '.'), *end;
        if (!dot2)
            return scn_fail(c, "expected uav.ID.key=value");
        *dot2 = '\0';
        errno = 0;
        long id = strtol(key, &end, 10);
        int slot = (errno || *end || end == key) ? -1 : sim_scenario_slot(c->sc, (int)id);
        if (slot < 0)
            return scn_fail(c, "no [uav] block with id '%s'", key);
        /* a [uav] key edits the last block: bring this one there and back */
        struct sim_uav tmp = c->sc->uav[c->sc->n_uav - 1];
        c->sc->uav[c->sc->n_uav - 1] = c->sc->uav[slot];
        c->sc->uav[slot] = tmp;
        c->sec = SEC_UAV;
        c->key = key = scn_trim(dot2 + 1);
        int rc = *v ? scn_key_set(c, SEC_UAV, key, v) : scn_fail(c, "empty value");
        tmp = c->sc->uav[c->sc->n_uav - 1];
        c->sc->uav[c->sc->n_uav - 1] = c->sc->uav[slot];
        c->sc->uav[slot] = tmp;
        return rc;
    }
    c->sec = sec;
    c->key = key;
    if (*v == '\0')
        return scn_fail(c, "empty value");
    return scn_key_set(c, sec, key, v);
}

int sim_scenario_load_set(struct sim_scenario *out, const char *path,
                          const char *const *sets, int nsets, char *err, size_t errcap)
{
    if (nsets == 0)
        return sim_scenario_load(out, path, err, errcap);
    char *buf = malloc(SIM_MAX_FILE);
    struct sim_scenario *sc = malloc(sizeof *sc);
    struct pctx c = { .file = path, .err = err, .errcap = errcap, .sc = sc };
    int rc = -1;
    long n = buf ? scn_read_file(path, buf, SIM_MAX_FILE) : -1;
    if (!buf || !sc)
        snprintf(err, errcap, "%s: out of memory", path);
    else if (n == -1)
        snprintf(err, errcap, "%s: cannot read: %s", path, strerror(errno));
    else if (n == -2)
        snprintf(err, errcap, "%s: larger than %d bytes", path, SIM_MAX_FILE - 1);
    else if (n == -3)
        snprintf(err, errcap, "%s: not a regular file", path);
    else if (scn_defaults(sc, path), scn_parse_text(&c, buf, (size_t)n, scn_key_set) == 0) {
        int last = c.line;
        rc = 0;
        for (int k = 0; k < nsets && rc == 0; k++)
            rc = apply_set(&c, k, sets[k]);
        if (rc == 0) {
            c.line = last;
            c.key = NULL;
            rc = scn_finish(&c);
        }
        if (rc == 0)
            copy_used(out, sc);
        else
            set_msg(path, sets, nsets, err, errcap);
    }
    free(sc);
    free(buf);
    return rc;
}
