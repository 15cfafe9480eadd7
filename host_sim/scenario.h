/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/scenario.h - scenario files of the swarm harness (INI).
 *
 * A scenario is a small INI file: `[section]` headers, `key = value` lines,
 * `;` or `#` comments. Sections [world], [area], [agent], [radio],
 * [metrics], [grid], [output], [team] and [autopilot] appear at most once;
 * [uav] and [event] repeat, one block per UAV / event. Lengths in metres,
 * speeds in m/s, times in seconds, angles in radians (`pi/8` and `0.125pi`
 * are accepted).
 *
 * Every error names the file, the line and the field, e.g.
 *     host_sim/scenarios/x.ini:12: [radio] loss: 2 outside [0, 1]
 * and nothing of the half-parsed scenario is used. A UTF-8 byte order mark
 * is skipped; a NUL or other control byte (but tab and CR) is an error;
 * comments do not count towards the SIM_MAX_LINE limit.
 *
 * docs/scenario.md documents every key (unit, range, default, example);
 * host_sim/scenarios/urban6.ini is a commented example.
 */
#ifndef HOST_SIM_SCENARIO_H
#define HOST_SIM_SCENARIO_H

#include <stddef.h>
#include <stdint.h>

#include "vigil/config.h"
#include "vigil/path.h"

#define SIM_MAX_UAV 65534   /* slots of a scenario: the wire's id space (1 .. 65534) */
#define SIM_MAX_NODES 64    /* UAVs --target ID,ID,... names */
#define SIM_MAX_EVENTS 64
#define SIM_MAX_OBST 16
#define SIM_MAX_POINTS 512
#define SIM_MAX_INTRUDERS 8
#define SIM_ERR_LEN 512

/* Parse-time bounds of the harness (not of the core, whose limits live in
 * include/vigil/config.h and are mirrored by the parser). A value past one
 * of them is refused with file, line and field, never clamped. */
#define SIM_COORD_MAX 1e5          /* |x|, |y| of any point, metres */
#define SIM_MAX_FILE (1 << 20)     /* bytes of a scenario file */
#define SIM_MAX_MAP_FILE (1 << 16) /* bytes of a Moving AI map file */
#define SIM_MAX_LINE 511           /* characters of a line, comment excluded */
#define SIM_MAX_IDLE_CELLS (1L << 24) /* cells of the area idleness grid */
#define SIM_MAX_PATH_M 1e6         /* patrol path length (path metrics, m) */
#define SIM_MAX_SAMPLE_BYTES 1e9   /* metric samples held in memory */
#define SIM_MAX_OUTPUT_BYTES 4e9   /* tracks.csv + idleness.csv + event log */
#define SIM_MAX_RADIO_BYTES 2e9    /* the radio's deliveries held in memory */
#define SIM_SAMPLE_BYTES 64        /* one metric sample in memory */
#define SIM_TRACK_BYTES 64         /* one tracks.csv line (upper estimate) */
#define SIM_IDLE_BYTES 32          /* one idleness.csv line */
#define SIM_LOG_POSE_BYTES 96      /* one VIGIL_POSE event in the log */
#define SIM_LOG_FRAME_BYTES 320    /* one VIGIL_TX event in the log */

enum sim_path_src { SIM_PATH_PLAN = 0, SIM_PATH_PERIMETER = 1, SIM_PATH_INLINE = 2 };
enum sim_ev_kind {
    SIM_EV_JOIN = 1, SIM_EV_FAIL = 2, SIM_EV_LEAVE = 3, SIM_EV_SPEED = 4,
    SIM_EV_INTRUDER = 5, SIM_EV_TAKEOVER = 6, SIM_EV_AP_REBOOT = 7
};

struct sim_rect { float x0, y0, x1, y1; };

struct sim_uav {
    int id;          /* 1..65534 */
    float vmax;      /* m/s */
    float x, y, z;   /* start pose, metres (z defaults to [area] z) */
    float s;         /* start along the path, m; < 0: from (x, y) */
    int has_xy;
    double join;     /* s; 0 = from the start */
    int absent0;     /* 1: not flying at t = 0 (join > 0, or its first
                        event in time order is a join) */
    int line;        /* line of its [uav] header */
    int line_start, line_s, line_z, line_join; /* lines of those keys, 0 if absent */
    int respond;     /* 1: a responder, VIGIL_CAP_RESPOND (respond.h) */
    int line_respond;
};

/* Events of one UAV run in time order (ties: file order), after the [uav]
 * join of the same tick. Allowed: join of an absent, failed or departed
 * UAV (a rejoin reboots it with lost state), fail / leave / speed of a
 * flying UAV; anything else is refused at parse time naming its line. */
struct sim_event {
    double at;       /* s */
    int kind;        /* enum sim_ev_kind */
    int uav;         /* UAV id (join, fail, leave, speed) */
    float speed;     /* speed change, m/s */
    int intruder;    /* intruder id (1..15) */
    float x, y;      /* intruder position, metres */
    double dur;      /* takeover, autopilot_reboot: s (the `for` key) */
    int line;
};

struct sim_radio {
    float rcomm;     /* m, 3-D */
    float loss;      /* probability a delivery is lost */
    float dup;       /* probability a delivery is duplicated */
    float reorder;   /* probability a delivery is held back 1..reorder_max ticks */
    int reorder_max; /* ticks */
    float corrupt;   /* probability a delivery gets 1..3 bits flipped */
    int delay;       /* extra ticks beyond the next tick */
    float tamper;    /* tamper.h: probability a delivery is rewritten (CRC fixed) */
    float forge;     /* probability a forged frame follows a delivery */
    int forge_max;   /* at most this many forged frames in the run (0: no limit) */
    float forge_from; /* s: no forged frame before this time */
    float replay;    /* probability a replayed frame follows a delivery */
    int use_key;     /* 1: team key (MAC) in every frame */
    uint8_t key[16];
    /* the radio models (radio.h): all off is the disk of eq. (6) */
    int model;       /* 0 disk, 1 pathloss */
    int occlusion;   /* 1: buildings block (disk) / attenuate (pathloss) */
    float tx_dbm, l0_db, exponent, sigma_db, noise_dbm, sens_dbm, max_range, wall_db, tau_s;
    int burst;       /* 1: Gilbert-Elliott, parameters below */
    float p_gb, p_bg, loss_good, loss_bad;
    double bitrate;  /* bit/s; 0: no airtime */
    int csma;
    int line_pl;     /* line of the first path-loss key, 0 if none */
    const char *key_pl; /* its name (a string constant) */
    int line_wall, line_bitrate, line_csma;
};

/* [autopilot]: the autopilot model of every UAV (autopilot_model.h).
 * kind 0: no section, the UAVs fly the harness's own kinematics. */
enum sim_ap_kind { SIM_AP_NONE = 0, SIM_AP_IDEAL = 1, SIM_AP_PX4 = 2, SIM_AP_ARDUPILOT = 3 };
struct sim_autopilot {
    int kind;            /* enum sim_ap_kind */
    int line;            /* line of the [autopilot] header */
    float accel;         /* m/s^2: top horizontal acceleration */
    float pos_gain;      /* 1/s: position error to velocity */
    float vel_gain;      /* 1/s: velocity error to acceleration */
    float drag;          /* 1/s: the air's pull on the velocity (wind) */
    float gps_sigma;     /* m: white noise of each position axis */
    float gps_bias;      /* m: steady standard deviation of the bias */
    float gps_tau;       /* s: correlation time of the bias */
    float wind[2];       /* m/s: mean wind, east and north */
    float gust;          /* m/s: standard deviation of the gusts, each axis */
    float gust_tau;      /* s: correlation time of the gusts */
    float of_detect;     /* s: setpoint gap after which offboard is lost */
    float of_loss_t;     /* s: PX4 COM_OF_LOSS_T, lost to failsafe */
    float guid_timeout;  /* s: ArduPilot GUID_TIMEOUT */
    int home_lat, home_lon; /* degE7: the scenario's origin (0, 0) */
    int line_noise;      /* line of the first key that needs dynamics, 0 if none */
    const char *key_noise;
};

struct sim_grid {
    int present;
    char map[256];           /* Moving AI .map file (relative to the scenario) */
    int map_line;            /* line of the map key, for errors */
    int line;                /* line of the [grid] header */
    int w, h;                /* grid size, 1..VIGIL_GRID_MAX_W / _H */
    char rows[VIGIL_GRID_MAX_H][VIGIL_GRID_MAX_W + 1]; /* '.' free, '@' blocked */
    int nrows;
    char algorithm[16];      /* nc, lrta, ec, pg, rw, frontier */
    int alg;                 /* index of algorithm in that list */
    int d;                   /* visits per vertex D */
    int start_x, start_y;    /* start cell */
    float cell;              /* metres per grid cell */
    int line_start, line_cell, line_row; /* lines of those keys, 0 if absent */
};

enum sim_warmup { SIM_WARMUP_AUTO, SIM_WARMUP_SECONDS, SIM_WARMUP_FIRST_VISIT };
enum sim_format { SIM_FORMAT_VIGIL, SIM_FORMAT_PSIM, SIM_FORMAT_BOTH };

struct sim_scenario {
    char file[256];
    char name[64];
    uint64_t seed;
    double duration;         /* s */
    int tick_ms;             /* 100 */
    double sample;           /* metrics / CSV sample period, s */
    int baseline;            /* 1: also run the non-cooperative baseline */
    int mission;             /* 1 patrol, 2 grid search (see [grid]) */
    int line_duration, line_sample, line_rect, line_point, line_idle, line_z;

    struct sim_rect area;
    struct sim_rect obst[SIM_MAX_OBST];
    int n_obst;
    int obst_line[SIM_MAX_OBST]; /* line of each obstacle key */
    float obst_h[SIM_MAX_OBST]; /* building heights, m; INFINITY: taller than any flight */
    float z, theta, a_max;
    int path_src;            /* enum sim_path_src */
    int plan_method;         /* 0 paper, 1 merged, 2 sweep */
    float overlap;           /* lateral image overlap, [0, 0.9]; 0: none */
    float clearance;         /* vehicle radius + margin, m; 0: none */
    float pts[SIM_MAX_POINTS][2];
    int n_pts;
    float idle_cell;         /* area idleness grid cell, m */

    int division;            /* 0 paper, 1 fast */
    int beacon_ms, info_ms, contact_ms;
    /* [agent] dwell (s) and lease (s, 0: the core's VIGIL_CLAIM_LEASE_MS)
     * of every responder */
    double dwell, lease;

    struct sim_radio radio;
    struct sim_autopilot ap;

    float converge_eps;      /* segment error threshold for convergence */
    float converge_hold;     /* s the error must stay below eps */
    /* [metrics] warmup: the area idleness window of the summary (metrics.h
     * struct cell_acc): SIM_WARMUP_AUTO (2 L / sum v of the starting team,
     * at least a tenth of the run), _SECONDS (warmup s) or _FIRST_VISIT */
    int warmup_rule;
    double warmup;
    int line_warmup;         /* line of the warmup key, 0 if absent */

    struct sim_uav uav[SIM_MAX_UAV];
    int n_uav;
    struct sim_event ev[SIM_MAX_EVENTS];
    int n_ev;
    struct sim_grid grid;

    /* polygon areas: [area] area_poly / obstacle_poly */
    float apoly[VIGIL_POLY_MAX_VERTS][2]; /* the area, when area_poly is set */
    int n_apoly, line_apoly;
    float opoly[VIGIL_POLY_MAX_TOTAL][2];  /* obstacle polygons, one after the other */
    int opoly_n[VIGIL_POLY_MAX_OBST];
    int n_opoly, n_opoly_pts, line_opoly;

    /* [output]: optional products of a run (output.h) */
    int gif;                 /* 1 (default): tools/plot/plot_sim.sh draws swarm.gif */
    int format;              /* enum sim_format: Vigil's files, patrolling_sim's, or both */
    int line_format;
    int replay;              /* 1 (default): the run writes replay.html (replay/replay.h) */
    /* [team]: a generated team */
    struct sim_team {
        int present;         /* 1: the UAVs come from [team], not [uav] blocks */
        int line;            /* line of the [team] header (or of its first --set) */
        int n;               /* UAVs, ids 1 .. n */
        float vmin, vmax;    /* speeds from vmin to vmax, m/s */
        int speeds;          /* 0 even (v_i = vmin + (vmax - vmin) i / (n - 1)), 1 random */
        int spread;          /* 0 even (s_i = i L / n), 1 random, uniform on [0, L) */
    } team;
};

/* Parse `text` (len bytes) as if read from file `name`. Returns 0, or -1
 * with "file:line: [section] field: message" in err and *sc untouched.
 * Beyond the syntax it checks what the core and the harness would refuse
 * later (it plans the path, loads and checks the grid map, estimates the
 * run's memory and files): a scenario it accepts initialises every agent
 * and the world. On success the UAV slots from n_uav on are left as they
 * were. Needs the core library (vigil_plan) and host_sim/mapload.c. */
int sim_scenario_parse(struct sim_scenario *sc, const char *name,
                       const char *text, size_t len, char *err, size_t errcap);

/* Read and parse a file. Same contract. */
int sim_scenario_load(struct sim_scenario *sc, const char *path, char *err,
                      size_t errcap);

/* The patrol path of a scenario (planner, perimeter or inline points; empty
 * for a grid mission). Returns 0, or a negative vigil_err with a short
 * reason in why. The parser calls it, so a scenario it accepted plans. */
int sim_scenario_path(const struct sim_scenario *sc, struct vigil_path *path,
                      float *q, char *why, size_t whycap);

/* ---- polygon areas (poly) ---------------------------------------------
 * With area_poly or obstacle_poly in [area], the patrol path comes from the
 * polygon planner (vigil/plan.h, method sweep): the area is area_poly (or rect as a
 * 4-vertex polygon), the obstacles are the obstacle_poly polygons plus the
 * rect obstacles as 4-vertex polygons; rect is then the area's bounding box.
 * A grid mission without map or row lines rasterises the same polygons: a
 * cell is free when its centre is inside the area and outside every
 * obstacle. */
static inline int sim_scenario_is_poly(const struct sim_scenario *sc)
{
    return sc->n_apoly > 0 || sc->n_opoly > 0;
}

static inline int sim_poly_inside(const float (*v)[2], int n, float x, float y)
{
    int in = 0;
    for (int i = 0, j = n - 1; i < n; j = i++)
        if ((v[j][1] <= y) != (v[i][1] <= y) &&
            v[j][0] + (y - v[j][1]) * (v[i][0] - v[j][0]) / (v[i][1] - v[j][1]) > x)
            in = !in;
    return in;
}

/* Inside the area polygon (or rect) and outside every obstacle (polygon or
 * rect); without polygons the rect tests alone. Header-only, so metrics.c
 * needs nothing else (its area_point_free is this). */
static inline int sim_poly_point_free(const struct sim_scenario *sc, float x, float y)
{
    if (sc->n_apoly > 0 ? !sim_poly_inside((const float (*)[2])sc->apoly, sc->n_apoly, x, y)
                        : (x < sc->area.x0 || x > sc->area.x1 || y < sc->area.y0 ||
                           y > sc->area.y1))
        return 0;
    for (int i = 0; i < sc->n_obst; i++) {
        const struct sim_rect *o = &sc->obst[i];
        if (x > o->x0 && x < o->x1 && y > o->y0 && y < o->y1)
            return 0;
    }
    for (int i = 0, at = 0; i < sc->n_opoly; at += sc->opoly_n[i++])
        if (sim_poly_inside((const float (*)[2])(sc->opoly + at), sc->opoly_n[i], x, y))
            return 0;
    return 1;
}

/* Estimated memory and output of a run of `duration` seconds (the
 * scenario's when <= 0), with or without the LCM event log. */
struct sim_estimate {
    double samples;          /* metric samples */
    double ram;              /* bytes of samples held in memory */
    double tracks, idle, log; /* bytes of tracks.csv, idleness.csv, log */
    double radio;            /* bytes of the radio's deliveries at the start
                                positions (every frame of a tick to every
                                UAV in range, in every bucket of its ring) */
};
void sim_scenario_estimate(const struct sim_scenario *sc, const struct vigil_path *path,
                           double duration, int with_log, struct sim_estimate *e);

/* sim_scenario_load with overrides "section.key=value" (or "uav.ID.key=value"
 * for the [uav] block of UAV ID) applied after the file and before the
 * cross-field checks, through the same key parsers: a value the file would
 * refuse is refused with "FILE: --set ARG: [section] key: message". Sections
 * world, area, agent, radio, metrics, grid, team and autopilot; a key that
 * the file repeats (obstacle, point, row) gets one more entry. Same
 * contract as sim_scenario_load. */
int sim_scenario_load_set(struct sim_scenario *sc, const char *path,
                          const char *const *sets, int nsets, char *err, size_t errcap);

/* Index of UAV `id` in sc->uav, or -1. */
int sim_scenario_slot(const struct sim_scenario *sc, int id);

#endif
