/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/replay/replay.h - replay.html: a run's output folder as one
 * self-contained page that plays the run in a browser (docs/replay.md).
 *
 * The page is the template host_sim/replay/replay.html.in with
 * host_sim/replay/replay.js inlined, embedded into the program at build
 * time, and the run's data as one JSON object read from the folder's
 * files: swarm.txt, summary.txt, obstacles.csv, polygons.csv, path.csv,
 * heatmap.csv, intruders.csv, events.csv, tracks.csv and, with responders,
 * respond.csv and respond_track.csv. Tracks are decimated for drawing (at
 * most REPLAY_MAX_POINTS UAV positions, every event's sample kept); every
 * event is kept. Nothing in the page loads anything from elsewhere.
 */
#ifndef HOST_SIM_REPLAY_H
#define HOST_SIM_REPLAY_H

#include <stdio.h>

/* UAV positions (samples kept x UAVs) at most in the page; the samples
 * kept are every k-th, k the smallest that keeps their number at or under
 * this, plus the first sample at or after each event and the last one. */
#ifndef REPLAY_MAX_POINTS
#define REPLAY_MAX_POINTS 200000L
#endif
/* heatmap cells at most in the page; a larger grid is averaged over
 * square blocks of cells */
#ifndef REPLAY_MAX_CELLS
#define REPLAY_MAX_CELLS 262144L
#endif

/* What replay_write() did, for the caller's message. */
struct replay_info {
    long samples;      /* samples in tracks.csv */
    long frames;       /* samples kept in the page */
    long every;        /* k: every k-th sample kept */
    int n_uav;         /* UAVs in the page */
    long n_events;     /* events in the page (all of events.csv) */
    long bytes;        /* size of the page */
};

/* Write the page of the output folder DIR to OUT, or with OUT NULL to
 * DIR/replay.html directly (for a folder being made, published only once
 * complete, as vigil-sim's is). OUT is written as OUT.tmp and renamed over
 * OUT once complete: a failure leaves OUT as it was. Messages go to stderr
 * prefixed "WHO: " and name the file and line at fault; a failed write
 * removes what it wrote. Returns 0 or -1. */
int replay_write(const char *dir, const char *out, const char *who,
                 struct replay_info *info);

#endif
