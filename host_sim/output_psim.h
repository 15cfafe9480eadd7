/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/output_psim.h - the files of patrolling_sim's monitor ([output]
 * format = patrolling_sim or both; docs/outputs.md), so that its analysis
 * scripts read a Vigil run as they read one of its experiments:
 *
 *   results/<map>_<N>/<alg>/<host>/<stamp>_idleness.csv
 *       Time;Robot;Node;Idleness;Interferences, one row per interval of a
 *       path node (metrics.h "Node idleness"), written as the run goes
 *   .../<stamp>_timeresults.csv
 *       Time;Idleness min;Idleness avg;Idleness stddev;Idleness max;
 *       Interferences, a row whenever more than PSIM_REPORT_S s passed
 *       since the last one (the global idleness so far)
 *   .../<stamp>_results.txt
 *       one report block per complete patrol cycle: per node its average,
 *       standard deviation and count of intervals, the node and global
 *       idleness, interferences, visits, time
 *   .../<stamp>_info.csv
 *       one line at the end: the run's parameters and results
 *   experiments.txt (in the run's folder)
 *       results/<map>_<N>/<alg>/<host>/<stamp>, one line per run
 *
 * map: the [world] name; N: the UAVs; alg: "vigil", the baseline
 * "vigil_noncoop"; host: "vigil-sim"; stamp: the seed in the 14 digits of
 * patrolling_sim's YYYYMMDD_HHMMSS (the wall clock would break the
 * determinism of the outputs). Times are seconds of simulated time since
 * the start.
 */
#ifndef HOST_SIM_OUTPUT_PSIM_H
#define HOST_SIM_OUTPUT_PSIM_H

#include <stdint.h>
#include <stdio.h>

/* patrolling_sim's TIMEOUT_WRITE_RESULTS_FOREVER: s between the rows of
 * _timeresults.csv */
#define PSIM_REPORT_S 900.0

struct world;

struct psim_out {
    int on;
    char stem[640];          /* DIR/results/<map>_<N>/<alg>/<host>/<stamp> */
    FILE *idl, *tres, *rep, *info;
    uint32_t cycles;         /* report blocks written up to this cycle count */
    uint64_t seen;           /* node visits when the cycles were last counted */
    double last_report;      /* s: time of the last _timeresults.csv row */
    int bad;                 /* _info.csv could not be created */
};

/* The results/ path of a run below the run's folder ("results/..."), for
 * experiments.txt and the summary. */
void psim_rel(const struct world *w, char *out, size_t cap);
/* Creates the folders and files of w's run under w->o.outdir and appends
 * its line to experiments.txt. 0, or -1 with w->errmsg. */
int psim_open(struct world *w);
/* One interval h (s) of node k closed by UAV slot i at t. */
void psim_interval(struct world *w, int i, int k, double h, double t);
/* After the tick's visits at t: a report block per new complete patrol
 * cycle, a _timeresults.csv row when due. */
void psim_tick(struct world *w, double t);
/* After the run: _info.csv. */
void psim_finish(struct world *w);
/* Checked close of the files (outfile.h). 0 or -1 (named on stderr). */
int psim_close(struct psim_out *p);

#endif
