/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/autopilot_model.h - the autopilot's side of a companion's
 * MAVLink 2 link, and the vehicle it flies, for one UAV of the harness.
 *
 * The model speaks MAVLink through the core's own mavlink module: it sends
 * HEARTBEAT with its mode at 1 Hz, the streams the companion asks for with
 * MAV_CMD_SET_MESSAGE_INTERVAL (LOCAL_POSITION_NED, GLOBAL_POSITION_INT,
 * HOME_POSITION, EXTENDED_SYS_STATE), answers COMMAND_LONG with
 * COMMAND_ACK, and serves the scenario's area and obstacles as a geofence
 * over the mission protocol (MISSION_COUNT, MISSION_ITEM_INT). It takes
 * SET_POSITION_TARGET_LOCAL_NED and flies a point mass after it with a
 * position and a velocity controller, bounded speed and acceleration,
 * wind and gusts, and reports its position with GPS noise.
 *
 * kind (sim_ap_kind): ideal reports the true position and moves like the
 * harness's own kinematics (straight at the setpoint's speed, no
 * acceleration limit, no wind); px4 has PX4's OFFBOARD rules (a setpoint
 * stream above 2 Hz for more than 1 s before the mode is entered; a gap
 * of of_detect loses it, and COM_OF_LOSS_T later the failsafe holds in
 * Position mode); ardupilot has ArduPilot Copter's GUIDED (entered at once;
 * a setpoint older than GUID_TIMEOUT stops the vehicle). A pilot (the
 * operator) engages OFFBOARD or GUIDED whenever the autopilot allows it
 * and the pilot does not hold the UAV (apm_takeover).
 *
 * Frames: the vehicle's state is in the mission frame (x east, y north,
 * z up, metres, about the scenario's origin); the autopilot's local NED
 * origin and home are that origin, at [autopilot] home.
 * Every random draw comes from the model's own generator, seeded from the
 * scenario seed and the UAV id: a run is reproducible bit for bit.
 * docs/design/autopilot.md, "The autopilot model".
 */
#ifndef HOST_SIM_AUTOPILOT_MODEL_H
#define HOST_SIM_AUTOPILOT_MODEL_H

#include <stddef.h>
#include <stdint.h>

#include "scenario.h"
#include "vigil/mavlink.h"

#define APM_STREAMS 4      /* LOCAL, GLOBAL, HOME, EXTENDED_SYS_STATE */
#define APM_QUEUE 32       /* responses waiting for the next apm_out */
#define APM_ITEMS_MAX (VIGIL_POLY_MAX_TOTAL + VIGIL_POLY_MAX_OBST)
#define APM_SYS 1u         /* the autopilot's system and component ids */
#define APM_COMP 1u        /* MAV_COMP_ID_AUTOPILOT1 */

/* The mode (apm.mode). */
enum { APM_HOLD = 0,       /* the pilot's, a failsafe's or after a boot: hold */
       APM_AUTO = 1 };     /* OFFBOARD (ideal, px4) or GUIDED (ardupilot) */

struct apm_counts {
    uint32_t entries;      /* OFFBOARD / GUIDED entered */
    uint32_t refused;      /* entries refused by the rule (DO_SET_MODE) */
    uint32_t lost;         /* px4: offboard lost (a setpoint gap) */
    uint32_t failsafes;    /* px4: COM_OF_LOSS_T ran out: Position mode */
    uint32_t timeouts;     /* ardupilot: GUID_TIMEOUT stopped the vehicle */
    uint32_t setpoints;    /* SET_POSITION_TARGET_LOCAL_NED taken */
    uint32_t items;        /* fence items served */
    uint32_t fences;       /* fence downloads acknowledged as accepted */
    uint32_t frames_out, bytes_out, bytes_in;
    uint32_t rx_refused;   /* frames the model's parser refused */
    uint32_t reboots;
};

struct apm_item { int32_t lat, lon; uint16_t cmd; uint16_t n; };

struct apm {
    const struct sim_autopilot *p;
    int kind;               /* enum sim_ap_kind */
    struct vigil_mav_rx rx;
    struct vigil_mav_tx tx;
    struct apm_counts count;
    /* the vehicle, mission frame */
    double pos[3], vel[3], hold[3];
    float vmax;
    /* the mode and the pilot */
    int mode, pilot_holds;
    int64_t pilot_until;    /* ms: the takeover ends; < 0 none */
    int64_t silent_until;   /* ms: rebooting until; < 0 not */
    int64_t t_sp, t_run;    /* ms: last setpoint; start of the stream's run */
    int64_t t_lost;         /* ms: offboard loss detected; < 0 not */
    int has_sp, sp_stopped;
    float sp[7];            /* NED x y z vx vy vz yaw of the last setpoint */
    /* streams */
    int64_t interval[APM_STREAMS], next[APM_STREAMS]; /* ms; interval 0: off */
    int64_t t_hb;
    /* the fence served */
    struct apm_item item[APM_ITEMS_MAX];
    int n_items;
    int32_t home_lat, home_lon;
    /* responses to send: kind, then one argument each */
    struct { uint8_t what; uint8_t result; uint16_t arg; } q[APM_QUEUE];
    int nq;
    uint8_t peer_sys, peer_comp;
    /* noise */
    uint64_t rng;
    double bias[2], gust[2];
};

/* From the scenario: the fence from its area and obstacles (degE7 about
 * [autopilot] home), seed from sc->seed and the id of UAV slot. The
 * vehicle at pos (mission frame), at rest. */
void apm_init(struct apm *m, const struct sim_scenario *sc, int slot, const float pos[3]);
/* The vehicle put at pos, at rest (a take-off); its mode kept. */
void apm_place(struct apm *m, const float pos[3]);
/* The pilot takes the UAV at now_ms for dur_ms: the mode goes to hold. */
void apm_takeover(struct apm *m, int64_t now_ms, int64_t dur_ms);
/* The autopilot reboots at now_ms and is silent for dur_ms; it comes back
 * in hold, every stream off, the fence kept (it is stored). */
void apm_reboot(struct apm *m, int64_t now_ms, int64_t dur_ms);
/* The mode rules at now_ms, then every frame due, appended to out (cap
 * bytes). Returns the bytes written. */
size_t apm_out(struct apm *m, int64_t now_ms, uint8_t *out, size_t cap);
/* Bytes from the companion. */
void apm_in(struct apm *m, const uint8_t *in, size_t n, int64_t now_ms);
/* The vehicle flies dt seconds; *pos gets its true position. */
void apm_fly(struct apm *m, double dt, float vmax, float pos[3]);
/* 1 when the companion's setpoints fly the vehicle. */
static inline int apm_auto(const struct apm *m) { return m->mode == APM_AUTO; }

/* The area and obstacles of sc as a companion reads them from the fence
 * the model serves: each vertex to degE7 about [autopilot] home and back
 * with vigil_geo_local, into out (a copy of sc): out's area_poly is the
 * fence's inclusion polygon, its obstacle_poly the exclusion polygons, no
 * rect obstacle. 0, or -1 when a vertex is out of the geodesy's reach. */
int apm_fence_scenario(const struct sim_scenario *sc, struct sim_scenario *out);

/* (x east, y north) metres about (lat0, lon0) degE7 on the WGS-84
 * tangent plane to degE7, in double (the inverse of vigil_geo_local). */
void apm_geodetic(int32_t lat0, int32_t lon0, double x, double y, int32_t *lat, int32_t *lon);

#endif
