/* SPDX-License-Identifier: BSD-3-Clause */
/* host_sim/node_target.c - a vigil-node's emulated UAVs; see node_target.h. */
#define _GNU_SOURCE
#include "node_target.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void node_target_init(struct node_target *t)
{
    memset(t, 0, sizeof *t);
    t->o.qemu = "qemu-system-arm";
    t->o.image = "build/arm/uav.elf";
    t->o.icount = 6;
}

int node_target_arg(struct node_target *t, int argc, char **argv, int *i)
{
    static const char *const names[] = { "--target", "--target-image", "--qemu",
                                         "--target-icount", "--target-fault", "--target-out" };
    int which = -1;
    for (int k = 0; k < (int)(sizeof names / sizeof names[0]); k++)
        if (!strcmp(argv[*i], names[k]))
            which = k;
    if (which < 0)
        return 0;
    if (*i + 1 >= argc) {
        fprintf(stderr, "vigil-node: option '%s' needs a value\n", argv[*i]);
        return -1;
    }
    const char *v = argv[++*i];
    switch (which) {
    case 0: t->spec = v; break;
    case 1: t->o.image = v; break;
    case 2: t->o.qemu = v; break;
    case 3: {
        char *e;
        long ic = strtol(v, &e, 10);
        if (e == v || *e || ic < 0 || ic > 10) {
            fprintf(stderr, "vigil-node: --target-icount '%s': expected 0 (off) .. 10\n", v);
            return -1;
        }
        t->o.icount = (int)ic;
        break;
    }
    case 4:
        if (t->n_fault == QB_MAX_FAULTS) {
            fprintf(stderr, "vigil-node: more than %d --target-fault options\n", QB_MAX_FAULTS);
            return -1;
        }
        t->fault[t->n_fault++] = v;
        break;
    default: t->out = v; break;
    }
    return 1;
}

int node_target_setup(struct node_target *t, const struct sim_scenario *sc, char *err,
                      size_t cap)
{
    if (!t->spec) {
        if (t->n_fault) {
            snprintf(err, cap, "--target-fault needs --target");
            return -1;
        }
        return 0;
    }
    if (qb_parse_target(&t->o, t->spec, err, cap) != 0)
        return -1;
    for (int k = 0; k < t->n_fault; k++)
        if (qb_parse_fault(&t->o, t->fault[k], (int)sc->tick_ms, err, cap) != 0)
            return -1;
    /* the image before any HELLO: a missing one stops the node here, not
     * its UAVs lost one by one once the run has started */
    FILE *f = fopen(t->o.image, "rb");
    unsigned char m[4] = { 0 };
    size_t got = f ? fread(m, 1, sizeof m, f) : 0;
    int e = errno;
    if (f)
        fclose(f);
    if (!f || got != sizeof m || memcmp(m, "\177ELF", 4) != 0) {
        snprintf(err, cap, "--target: the flight image %s %s%s%s; build it with `make "
                 "sim-target` (or `make build/arm/uav.elf`), or name another with "
                 "--target-image ELF", t->o.image, f ? "is not an ELF file" : "cannot be read",
                 f ? "" : ": ", f ? "" : strerror(e));
        return -1;
    }
    return 0;
}

int node_target_close(const struct node_target *t, struct qb **qb, int n, int tick_ms,
                      int report)
{
    char *text = NULL;
    size_t len = 0;
    FILE *mf = report && t->out ? open_memstream(&text, &len) : NULL;
    for (int k = 0; k < n; k++)
        if (qb[k]) {
            qb_close(qb[k], mf, tick_ms);
            qb[k] = NULL;
        }
    if (!mf)
        return 0;
    int rc = fclose(mf) == 0 ? 0 : -1;
    char p[4200];
    snprintf(p, sizeof p, "%s/target.txt", t->out);
    int fd = rc == 0 && len ? open(p, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644) : -1;
    if (len && (fd < 0 || write(fd, text, len) != (ssize_t)len)) {
        fprintf(stderr, "vigil-node: writing %s failed: %s\n", p, strerror(errno));
        rc = -1;
    }
    if (fd >= 0 && close(fd) != 0)
        rc = -1;
    free(text);
    return rc;
}
