/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/close_checked.h - one checked fclose for the host programs
 * (vigil-sim, bench_poly, plot_plan): a write that failed, which on a full
 * disk often shows only at the flush, is reported with the file's name.
 */
#ifndef VIGIL_CLOSE_CHECKED_H
#define VIGIL_CLOSE_CHECKED_H

#include <errno.h>
#include <stdio.h>
#include <string.h>

/* Flush and close f (NULL: nothing, 0). On a failed write or close prints
 * "WHO: writing PATH failed: REASON" to stderr and returns 1; else 0. */
static inline int close_checked(FILE *f, const char *who, const char *path)
{
    if (f == NULL) {
        return 0;
    }
    errno = 0;
    int bad = fflush(f) != 0 || ferror(f);
    int e = errno;
    if (fclose(f) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        fprintf(stderr, "%s: writing %s failed: %s\n", who, path, e ? strerror(e) : "write error");
    }
    return bad;
}

#endif
