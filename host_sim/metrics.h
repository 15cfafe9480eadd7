/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/metrics.h - the measures of DESIGN.md "Metrics".
 *
 * Area idleness, eq. (7): h(r, t) = t - (last time any UAV footprint, a
 * disc of radius c(z) = z tan(theta) (eq. 3), covered cell r), over the
 * cells of a uniform grid whose centres lie in the free area; max and mean
 * over free cells. Cells never covered count from t = 0.
 * Path idleness: the same on bins of [0, L] visited by a UAV's position
 * along the path; its steady max compares with 2 L / sum v (eq. 15).
 * Segment error: max_i |L_i - L v_i / sum v| / L over live UAVs (eq. 13),
 * with L_i = b_i - a_i; partition error: (|a_(1)| + sum |a_(k+1) - b_(k)|
 * + |L - b_(N)|) / L with segments sorted by a: 0 iff the segments tile
 * [0, L] without gaps or overlaps.
 *
 * Node idleness (the metric set of patrolling_sim, Portugal and Iocchi):
 * nodes every ~c metres of [0, L], node 0 at s = 0 and the last at s = L.
 * A UAV moving from s0 to s1 visits the nodes it reaches, s0 excluded and
 * s1 included. As in patrolling_sim, the first visit of a node opens its
 * first interval; every later visit closes one, of length t - previous
 * visit. Global idleness: min, average, standard deviation and max over all
 * intervals of all nodes; per node: average and standard deviation of its
 * intervals, then over the nodes the worst average (and its node), the
 * average, the median and the standard deviation of the node averages and
 * the average of the node standard deviations (nodes without an interval
 * are left out and counted); visits (every arrival); complete patrol
 * cycles = the fewest intervals of any node. Standard deviations are of the
 * population (divide by the count).
 *
 * Interferences (as in patrolling_sim, where a robot reports one when
 * another robot is within 2 m, at most once per 10 s): a UAV counts one
 * when another live UAV is within INTERF_DIST_M (3-D, send-time positions
 * of the tick), at most once per INTERF_WINDOW_S of simulated time per
 * UAV. The count is cumulative over the run.
 */
#ifndef HOST_SIM_METRICS_H
#define HOST_SIM_METRICS_H

#include <stdint.h>
#include "scenario.h"

#define INTERF_DIST_M 1.0f    /* m: two UAVs closer than this interfere */
#define INTERF_WINDOW_S 10.0  /* s: at most one interference per UAV per window */

/* Per cell, what the summary's window ([metrics] warmup) counts.
 * A visit of a cell starts when a footprint covers it after more than
 * area_idle.gap s without one (a UAV flying over it covers it for several
 * ticks: one visit); the interval between two visits is the idleness the
 * later one ends, t - the previous cover. The cell's counting opens at
 * its first visit at t >= from (rule "seconds": the start, t = 0, counts
 * as a visit of every cell, as h counts from 0), or at its first visit
 * (rule first_visit: patrolling_sim's, the first visit only opens the
 * first interval). Samples count at t >= from (rule "seconds"), or once
 * the cell has been visited (first_visit). */
struct cell_acc {
    uint32_t visits;     /* visits (not ticks covered) */
    uint32_t intervals;  /* counted intervals */
    uint32_t samples;    /* counted samples */
    uint8_t open;        /* counting opened */
    double isum, isq, imax; /* of the counted intervals, s */
    double hsum, hmax;   /* of h at the counted samples, s */
};

struct area_idle {
    float x0, y0, cell;
    int gw, gh;
    unsigned char *free;
    double *last;  /* s */
    int nfree;
    unsigned *visits; /* footprint hits per cell (heatmap) */
    /* the summary's window (area_idle_window) */
    double gap;       /* s: one and a half ticks */
    double from;      /* s: rule "seconds" */
    int first_visit;  /* 1: rule first_visit */
    struct cell_acc *acc;
    uint32_t win_n;   /* samples with a counted cell */
    double win_pk, win_smax, win_smean; /* max / sums of their max and mean */
};

/* area_idle_init*: rule "seconds" from 0 with a gap of 1.5 sc->tick_ms;
 * area_idle_rule sets the rule (before the first cover). */
int area_idle_init(struct area_idle *m, const struct sim_scenario *sc);
/* Grid search runs: one idleness cell per free grid cell. */
int area_idle_init_grid(struct area_idle *m, const struct sim_scenario *sc);
void area_idle_rule(struct area_idle *m, int first_visit, double from);
void area_idle_free(struct area_idle *m);
void area_idle_cover(struct area_idle *m, float x, float y, float c, double t);
void area_idle_stat(const struct area_idle *m, double t, double *max, double *mean);
/* A sample at t: area_idle_stat's max and mean over every free cell and
 * their population standard deviation over the cells (the time series);
 * then the counted cells into their accumulators and the window. */
void area_idle_sample(struct area_idle *m, double t, double *max, double *mean,
                      double *std);

/* The window over the cells (cells without a counted sample or interval
 * are left out and counted). Standard deviations of the population. */
struct area_window {
    uint32_t samples;            /* samples with a counted cell */
    double peak, avg_max, avg_mean; /* max of h; time-averages of the max and mean over cells */
    int cells, cells_no_sample;  /* free cells; of them without a counted sample */
    double idle_avg, idle_avg_std; /* per cell: time-average of h; its mean and std over cells */
    double idle_max, idle_max_std; /* per cell: max of h; their max and std over cells */
    uint64_t intervals;          /* counted intervals, all cells */
    int cells_no_interval;
    double iv_avg, iv_std, iv_max; /* over all intervals */
    double iv_cell_std;          /* std over cells of the cells' mean interval */
};
void area_idle_window(const struct area_idle *m, struct area_window *out);
int area_point_free(const struct sim_scenario *sc, float x, float y);

struct path_idle {
    float bin;
    int nb;
    double *last;
};

int path_idle_init(struct path_idle *m, float length, float bin);
void path_idle_free(struct path_idle *m);
/* Visit from s0 to s1 (all bins in between, the UAV flew through them). */
void path_idle_visit(struct path_idle *m, float s0, float s1, double t);
double path_idle_max(const struct path_idle *m, double t);

struct seg_view { float a, b, vmax; };
/* Returns segment error; *part gets the partition error. n >= 1. Sorts v
 * by a (in place: no copy, no limit on n). */
double segment_error(struct seg_view *v, int n, float length, double *part);

/* ---- node idleness (patrolling_sim) ---- */
struct node_idle {
    int n;            /* nodes */
    float step;       /* m between nodes */
    double *last;     /* s, last visit; < 0 never */
    uint32_t *visits; /* arrivals */
    double *sum, *sq; /* of the node's intervals */
    uint64_t visits_all, intervals;
    double gsum, gsq, gmin, gmax; /* over all intervals */
};

/* n >= 1 nodes over a path of `length` m (step = length / (n - 1)). Returns
 * 0 or -1 (no memory). */
int node_idle_init(struct node_idle *m, float length, int n);
void node_idle_free(struct node_idle *m);
/* The nodes a UAV moving from s0 to s1 reaches (s0 excluded, s1
 * included): *first .. *last in visiting order, *dir = +1 or -1. Returns
 * their number (0: none). */
int node_idle_span(const struct node_idle *m, float s0, float s1, int *first, int *dir);
/* A visit of node k at t. Returns the interval it closes (s), or -1 for a
 * first visit. */
double node_idle_visit(struct node_idle *m, int k, double t);

struct node_stats {
    uint64_t visits, intervals;
    double gmin, gavg, gstd, gmax;  /* global, over all intervals */
    double worst_avg; int worst_node;
    double avg_avg, median_avg, std_avg, avg_std; /* over nodes with an interval */
    int nodes, nodes_no_interval;
    uint32_t cycles;                /* complete patrol cycles */
};
/* ws: m->n doubles of scratch (caller-owned). */
void node_idle_stats(const struct node_idle *m, struct node_stats *st, double *ws);

/* ---- interferences ---- */
struct interf {
    int n;
    double *next;    /* s: slot i may count again from next[i] */
    uint64_t count;  /* cumulative */
};
int interf_init(struct interf *m, int n);
void interf_free(struct interf *m);
/* 1 when slot i may count an interference at t (ask for `near` only then). */
int interf_open(const struct interf *m, int i, double t);
/* Slot i at t; near: another live UAV is within INTERF_DIST_M. Returns 1
 * if an interference was counted. */
int interf_update(struct interf *m, int i, int near, double t);

/* ---- convergence ----------------------------------------------------------
 * One sample of the time series (the world takes one every `sample` s). */
struct sample {
    double t, hmax, hmean, phmax, seg, part, sumv;
    double hstd;     /* s: standard deviation of h over the free cells */
    int nlive;       /* live UAVs counted in seg and part */
};

/* A disturbance of the team, and how long the samples after it took to
 * converge. Several in one tick are one disturbance (the first one's kind
 * and UAV, n_more others): each would otherwise get an empty window up to
 * the next and could never converge. */
struct disturbance {
    double t;
    int kind;          /* 0 start, SIM_EV_JOIN, _FAIL, _LEAVE, _SPEED */
    int uav;
    int n_more;        /* further disturbances in the same tick */
    int lost;          /* 1: a distributed node or an emulator stopped answering */
    double conv;       /* s to converge; < 0: did not converge */
};

/* Threshold on the segment and partition errors of a sample with n live
 * UAVs: eps / n, i.e. eps of the expected segment L / n as a fraction of
 * L. Both errors are fractions of L, so a fixed eps is blind when
 * n >= 1 / eps: one missing UAV leaves a gap of about 1 / n. */
double converge_threshold(float eps, int n);

/* Seconds from t0 until the samples with t0 <= t < t1 stay below
 * converge_threshold up to t1 (the next disturbance), provided they do so
 * for at least hold s; -1 when they do not (an empty window included). */
double converge_after(const struct sample *smp, int n_smp, double t0, double t1,
                      float eps, float hold);

#endif
