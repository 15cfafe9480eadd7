/*
 * host_sim/scenario.h - scenario files of the swarm harness (INI).
 *
 * A scenario is a small INI file: `[section]` headers, `key = value` lines,
 * `;` or `#` comments. Sections [world], [area], [agent], [radio],
 * [metrics] and [grid] appear at most once; [uav] and [event] repeat, one
 * block per UAV / event. Lengths in metres, speeds in m/s, times in
 * seconds, angles in radians (`pi/8` and `0.125pi` are accepted).
 *
 * Every error names the file, the line and the field, e.g.
 *     host_sim/scenarios/x.ini:12: [radio] loss: must be in [0, 1]
 * and nothing of the half-parsed scenario is used.
 *
 * See host_sim/scenarios/urban6.ini for a commented example of every key.
 */
#ifndef HOST_SIM_SCENARIO_H
#define HOST_SIM_SCENARIO_H

#include <stddef.h>
#include <stdint.h>

#define SIM_MAX_UAV 65534   /* slots of a scenario: the wire's id space (1 .. 65534) */
#define SIM_MAX_NODES 64    /* slots of a distributed run (clock_t arrays) */
#define SIM_MAX_EVENTS 64
#define SIM_MAX_OBST 16
#define SIM_MAX_POINTS 512
#define SIM_MAX_INTRUDERS 8
#define SIM_ERR_LEN 512

enum sim_path_src { SIM_PATH_PLAN = 0, SIM_PATH_PERIMETER = 1, SIM_PATH_INLINE = 2 };
enum sim_ev_kind {
    SIM_EV_JOIN = 1, SIM_EV_FAIL = 2, SIM_EV_LEAVE = 3, SIM_EV_SPEED = 4,
    SIM_EV_INTRUDER = 5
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
    float replay;    /* probability a replayed frame follows a delivery */
    int use_key;     /* 1: team key (MAC) in every frame */
    uint8_t key[16];
};

struct sim_grid {
    int present;
    char map[256];           /* Moving AI .map file (relative to the scenario) */
    int map_line;            /* line of the map key, for errors */
    int line;                /* line of the [grid] header */
    int w, h;                /* inline grid size */
    char rows[64][65];       /* inline grid rows ('.' free, '@' / 'T' blocked) */
    int nrows;
    char algorithm[16];      /* nc, lrta, ec, pg, rw, frontier */
    int alg;                 /* index of algorithm in that list */
    int d;                   /* visits per vertex D */
    int start_x, start_y;    /* start cell */
    float cell;              /* metres per grid cell */
};

struct sim_scenario {
    char file[256];
    char name[64];
    uint64_t seed;
    double duration;         /* s */
    int tick_ms;             /* 100 */
    double sample;           /* metrics / CSV sample period, s */
    int baseline;            /* 1: also run the non-cooperative baseline */
    int mission;             /* 1 patrol (grid: see [grid]) */

    struct sim_rect area;
    struct sim_rect obst[SIM_MAX_OBST];
    int n_obst;
    float z, theta, a_max;
    int path_src;            /* enum sim_path_src */
    int plan_method;         /* 0 paper, 1 merged */
    float pts[SIM_MAX_POINTS][2];
    int n_pts;
    float idle_cell;         /* area idleness grid cell, m */

    int division;            /* 0 paper, 1 fast */
    int beacon_ms, info_ms, contact_ms;

    struct sim_radio radio;

    float converge_eps;      /* segment error threshold for convergence */
    float converge_hold;     /* s the error must stay below eps */

    struct sim_uav uav[SIM_MAX_UAV];
    int n_uav;
    struct sim_event ev[SIM_MAX_EVENTS];
    int n_ev;
    struct sim_grid grid;
};

/* Parse `text` (len bytes) as if read from file `name`. Returns 0, or -1
 * with "file:line: [section] field: message" in err. */
int sim_scenario_parse(struct sim_scenario *sc, const char *name,
                       const char *text, size_t len, char *err, size_t errcap);

/* Read and parse a file. Same contract. */
int sim_scenario_load(struct sim_scenario *sc, const char *path, char *err,
                      size_t errcap);

/* Index of UAV `id` in sc->uav, or -1. */
int sim_scenario_slot(const struct sim_scenario *sc, int id);

#endif
