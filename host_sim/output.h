/*
 * host_sim/output.h - files a run leaves in out/<scenario>/:
 *   summary.txt       the summary (also printed)
 *   results.txt       the same numbers as key = value lines, for tests
 *   timeseries.csv    t; max/mean area idleness (coop, baseline); path
 *                     idleness; segment and partition error; live UAVs
 *   tracks*.csv       per UAV and sample: pose, s, segment, info bits
 *                     (written during the run by world.c)
 *   idleness*.csv     patrolling_sim style Time;Robot;Node;Idleness;Interferences
 *   info.csv          per UAV and intruder: when it knew (coop, baseline)
 *   path.csv, obstacles.csv, heatmap.csv   for the map figures
 *   vigil.lcmlog      LCM event log (lcm-logplayer replays it)
 * Nothing in them depends on the wall clock; wallclock.txt holds the only
 * wall-clock numbers of a run.
 */
#ifndef HOST_SIM_OUTPUT_H
#define HOST_SIM_OUTPUT_H

#include <stdio.h>
#include "world.h"

/* nc may be NULL (no baseline). Writes the files and prints the summary to
 * `to` (may be NULL). Returns 0 or -1. */
int sim_write_outputs(const struct world *coop, const struct world *nc,
                      const char *dir, FILE *to);

#endif
