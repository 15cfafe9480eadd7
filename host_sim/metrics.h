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
 */
#ifndef HOST_SIM_METRICS_H
#define HOST_SIM_METRICS_H

#include "scenario.h"

struct area_idle {
    float x0, y0, cell;
    int gw, gh;
    unsigned char *free;
    double *last;  /* s */
    int nfree;
    unsigned *visits; /* footprint hits per cell (heatmap) */
};

int area_idle_init(struct area_idle *m, const struct sim_scenario *sc);
/* Grid search runs: one idleness cell per free grid cell. */
int area_idle_init_grid(struct area_idle *m, const struct sim_scenario *sc);
void area_idle_free(struct area_idle *m);
void area_idle_cover(struct area_idle *m, float x, float y, float c, double t);
void area_idle_stat(const struct area_idle *m, double t, double *max, double *mean);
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
/* Returns segment error; *part gets the partition error. n >= 1. */
double segment_error(const struct seg_view *v, int n, float length, double *part);

/* ---- convergence ----------------------------------------------------------
 * One sample of the time series (the world takes one every `sample` s). */
struct sample {
    double t, hmax, hmean, phmax, seg, part, sumv;
    int nlive;       /* live UAVs counted in seg and part */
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
