/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/bench/gtab_table.h - the files of the grid cover-time table: maps
 * read from a directory, the list of rows, the append-only CSV (checked and
 * repaired on open) and the summary (mean and 95 % interval per map, M, D
 * and chooser). Host tool code.
 */
#ifndef VIGIL_TOOLS_GTAB_TABLE_H
#define VIGIL_TOOLS_GTAB_TABLE_H

#include "gtab.h"

#define GTAB_HEADER "map,size,free,M,D,chooser,seed,max_l,sum_l,lb,frames,decisions,covered"
#define GTAB_FIELDS 13
#define GTAB_LINE_MAX 256

struct gtab_task {
    int map, m, d, alg, seed;
};

/* Every *.map of dir in name order (the name without .map); the count, or
 * -1 after a message (a file refused, none found, dir unreadable). */
int gtab_load_dir(const char *dir, struct gtab_map **maps);
int gtab_load_file(const char *path, struct gtab_map *m);

/* The rows in table order: map, M, D, chooser, seed 1..seeds. Lists are
 * comma-separated (alist chooser names, "" = every chooser); M above a
 * map's free cells is left out. The count, or -1 after a message. */
int gtab_tasks(const struct gtab_map *maps, int nmaps, const char *mlist, const char *dlist,
               const char *alist, int seeds, struct gtab_task **tasks);

/* Open (or create, with the header) the CSV for appending. A last line
 * without its newline is cut off (a write interrupted); every other line
 * must be a complete row. *done[i] = 1 for each task already there. The
 * number of tasks done, or -1 after a message. */
int gtab_csv_open(const char *path, const struct gtab_map *maps,
                  const struct gtab_task *tasks, int ntasks, int *fd, unsigned char **done);

/* Mean and half-width of the 95 % Student-t interval of n values with the
 * given sum and sum of squares (half-width NAN for n < 2). */
void gtab_mean_ci(int n, double sum, double sumsq, double *mean, double *half);

/* Read outdir/grid-table.csv and write grid-table-summary.csv and .md for
 * the tasks' groups; 0 or -1 after a message. */
int gtab_summary(const char *outdir, const struct gtab_map *maps,
                 const struct gtab_task *tasks, int ntasks);

#endif
