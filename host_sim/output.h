/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/output.h - files a run leaves in out/<scenario>/:
 *   summary.txt       the summary (also printed)
 *   results.txt       the same numbers as key = value lines, for tests
 *   timeseries.csv    t; max/mean area idleness (coop, baseline); path
 *                     idleness; segment and partition error; live UAVs
 *   tracks*.csv       per UAV and sample: pose, s, segment, info bits
 *                     (written during the run, world_measure.c)
 *   idleness*.csv     patrolling_sim style Time;Robot;Node;Idleness;Interferences
 *   info.csv          per UAV and intruder: when it knew (coop, baseline)
 *   path.csv, obstacles.csv, heatmap.csv   for the map figures
 *   cells*.csv        per idleness cell: visits, intervals, idleness over
 *                     the summary's window ([metrics] warmup)
 *   vigil.lcmlog      LCM event log (lcm-logplayer replays it)
 *   swarm.txt, intruders.csv   what tools/plot/plot_swarm.sh needs for swarm.gif
 *                     (below)
 * Nothing in them depends on the wall clock; wallclock.txt holds the only
 * wall-clock numbers of a run.
 */
#ifndef HOST_SIM_OUTPUT_H
#define HOST_SIM_OUTPUT_H

#include <stdio.h>
#include "outfile.h" /* sim_close_file, for the caller's own files */
#include "world.h"

/* swarm.gif (tools/plot/plot_swarm.sh): the run animated, one frame every
 * frame_every s of simulated time, frame_every the smallest multiple of
 * the sample period that keeps the frames at or under SIM_GIF_MAX_FRAMES
 * (the summary says which period was used). swarm.txt holds that and the
 * run's geometry as key = value lines (gif = 0: [output] gif = 0 or
 * --no-gif, no animation); intruders.csv holds each intruder's place and
 * times (id;x;y;t_appear;t_detect;by;t_all, < 0: never). */
#ifndef SIM_GIF_MAX_FRAMES
#define SIM_GIF_MAX_FRAMES 120
#endif
#if SIM_GIF_MAX_FRAMES < 2 || SIM_GIF_MAX_FRAMES > 10000
#error "SIM_GIF_MAX_FRAMES (frames of swarm.gif at most) must be in 2..10000"
#endif

/* nc may be NULL (no baseline). Writes the files and prints the summary to
 * `to` (may be NULL). Returns 0 or -1. */
int sim_write_outputs(const struct world *coop, const struct world *nc,
                      const char *dir, FILE *to);

#endif
