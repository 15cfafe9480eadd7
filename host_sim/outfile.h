/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/outfile.h - the checked close of a run's output files.
 * sim_close_file() flushes and closes f (NULL: nothing to do) and returns
 * 0, or -1 after naming path and the error on stderr ("vigil-sim: writing
 * PATH failed: ..."): a disk that fills up shows only at the flush, and
 * must fail the run, not leave a short file.
 */
#ifndef HOST_SIM_OUTFILE_H
#define HOST_SIM_OUTFILE_H

#include <stdio.h>
#include "close_checked.h"

static inline int sim_close_file(FILE *f, const char *path)
{
    return close_checked(f, "vigil-sim", path) ? -1 : 0;
}

#endif
