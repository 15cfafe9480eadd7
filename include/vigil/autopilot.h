/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/autopilot.h - the companion's side of a MAVLink 2 conversation with
 * a PX4 or ArduPilot autopilot: discovery by HEARTBEAT, stream requests,
 * the geofence download into the polygon planner's input, the setpoint
 * stream, the mode the operator owns, join and leave.
 *
 * Fed with bytes (vigil_ap_rx) and a tick (vigil_ap_tick, which returns
 * events), it writes the frames to send into the caller's buffer
 * (vigil_ap_tx). All state is the caller's; nothing is allocated.
 * docs/design/autopilot.md: the state machine, the messages, the timeouts,
 * the frames and the failure table.
 *
 * Frames. The mission frame is x east, y north, z up, metres, about home.
 * LOCAL_POSITION_NED (x north, y east, z down about the autopilot's local
 * origin) maps to it with HOME_POSITION's x, y, z (the same local frame)
 * as the offset:
 *   mission x = ned.y - home.y, mission y = ned.x - home.x,
 *   mission z = home.z - ned.z   (height above home)
 * and back for the setpoint. Yaw is the NED one: radians clockwise from
 * north, the direction of the setpoint velocity.
 */
#ifndef VIGIL_AUTOPILOT_H
#define VIGIL_AUTOPILOT_H

#include <stddef.h>
#include <stdint.h>
#include "vigil/config.h"
#include "vigil/err.h"
#include "vigil/agent.h"
#include "vigil/geo.h"
#include "vigil/mavlink.h"
#include "vigil/path.h"
#include "vigil/plan.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VIGIL_AP_COMP 191u          /* MAV_COMP_ID_ONBOARD_COMPUTER          */
#define VIGIL_AP_HB_MS 1000u        /* own HEARTBEAT period                  */
#define VIGIL_AP_HB_LOST_MS 3000u   /* autopilot heartbeat lost after        */
#define VIGIL_AP_SP_MS 100u         /* setpoint period (10 Hz)               */
#define VIGIL_AP_STALE_MS 500u      /* a position older than this is stale   */
#define VIGIL_AP_MODE_AFTER_MS 1000u/* stream run before the mode request    */
#define VIGIL_AP_CMD_MS 1000u       /* COMMAND_ACK timeout                   */
#define VIGIL_AP_MIS_MS 1000u       /* MISSION_COUNT / MISSION_ITEM timeout  */
#define VIGIL_AP_RETRIES 4u         /* retries after the first send          */
#define VIGIL_AP_CIRCLE_N 8u        /* vertices of a circle's polygon        */
/* Fence items taken, at most (a count over it is refused). */
#define VIGIL_AP_ITEMS_MAX (VIGIL_POLY_MAX_TOTAL + VIGIL_POLY_MAX_OBST)

/* Requested stream intervals, microseconds. */
#define VIGIL_AP_LOCAL_US 50000     /* LOCAL_POSITION_NED, 20 Hz             */
#define VIGIL_AP_GLOBAL_US 200000   /* GLOBAL_POSITION_INT, 5 Hz             */
#define VIGIL_AP_HOME_US 1000000    /* HOME_POSITION, 1 Hz                   */
#define VIGIL_AP_EXT_US 1000000     /* EXTENDED_SYS_STATE, 1 Hz              */

/* SET_POSITION_TARGET_LOCAL_NED.type_mask: position, velocity and yaw
 * used; acceleration (0x1C0) and yaw rate (0x800) ignored. */
#define VIGIL_AP_TYPE_MASK 0x09C0u

/* The autopilot found (vigil_ap.kind). */
#define VIGIL_AP_NONE 0u
#define VIGIL_AP_PX4 12u            /* MAV_AUTOPILOT_PX4                     */
#define VIGIL_AP_ARDUPILOT 3u       /* MAV_AUTOPILOT_ARDUPILOTMEGA           */

/* Events (vigil_ap_tick's bit mask). */
#define VIGIL_AP_EV_LEAVE 1u   /* control lost: call vigil_agent_leave       */
#define VIGIL_AP_EV_JOIN 2u    /* control (back): the agent flies again      */
#define VIGIL_AP_EV_AREA 4u    /* a validated fence is in the storage: plan  */
#define VIGIL_AP_EV_FOUND 8u   /* an autopilot heartbeat (first, or after a  */
                               /* loss)                                      */

/* Fence states (vigil_ap.fstate). */
#define VIGIL_AP_F_WAIT 0u     /* no home yet                                */
#define VIGIL_AP_F_LIST 1u     /* MISSION_REQUEST_LIST sent                  */
#define VIGIL_AP_F_ITEM 2u     /* MISSION_REQUEST_INT item fidx sent         */
#define VIGIL_AP_F_DONE 3u     /* read (or empty)                            */
#define VIGIL_AP_F_FAILED 4u   /* refused or timed out; vigil_ap_fence_reload */

/* The fence as the polygon planner takes it (vigil_ap_fence_cfg): the
 * inclusion polygon is the area, every exclusion polygon and circle an
 * obstacle. Caller-owned; written only with a whole validated fence. */
struct vigil_ap_fence {
    struct vigil_pt area[VIGIL_POLY_MAX_VERTS];
    struct vigil_pt obst[VIGIL_POLY_MAX_TOTAL];
    uint16_t obst_n[VIGIL_POLY_MAX_OBST];
    uint16_t n_area, n_obst, n_pts; /* n_pts: obstacle vertices in obst */
};

/* Points a planner config at the fence (the other fields are the caller's). */
static inline void vigil_ap_fence_cfg(const struct vigil_ap_fence *f, struct vigil_plan_cfg *cfg)
{
    cfg->area = f->area;
    cfg->n_area = f->n_area;
    cfg->obst = f->obst;
    cfg->obst_n = f->obst_n;
    cfg->n_obst = f->n_obst;
}

struct vigil_ap_cfg {
    struct vigil_mav_sign *sign; /* NULL: unsigned; else rx and tx signed   */
    uint8_t sys;                 /* own system id (usually the autopilot's) */
    uint8_t request_mode;        /* 1: request OFFBOARD / GUIDED once the   */
                                 /* stream runs; 0: never change the mode   */
};

struct vigil_ap_counts {
    uint32_t hb_lost;        /* autopilot heartbeat lost for 3 s            */
    uint32_t leaves, joins;  /* EV_LEAVE / EV_JOIN given                    */
    uint32_t cmd_retries;    /* COMMAND_LONG sent again                     */
    uint32_t cmd_refused;    /* COMMAND_ACK other than accepted             */
    uint32_t cmd_failed;     /* command given up after its retries          */
    uint32_t fence_retries;  /* mission request sent again after a timeout  */
    uint32_t fence_order;    /* item of another seq than the one requested  */
    uint32_t fence_errors;   /* fences refused or timed out                 */
    uint32_t fence_ok;       /* fences validated into the storage           */
    uint32_t held;           /* setpoints refused, a position being stale   */
    uint32_t setpoints;      /* SET_POSITION_TARGET_LOCAL_NED sent          */
    uint32_t texts;          /* STATUSTEXT frames sent                      */
    uint32_t rx_refused;     /* frames the parser refused                   */
};

struct vigil_ap {
    struct vigil_mav_rx rx;
    struct vigil_mav_tx tx;
    struct vigil_ap_counts count;
    struct vigil_ap_fence *fence, *stage;   /* caller's storage and scratch */
    struct vigil_geo_home geo;
    float home[3];                /* HOME_POSITION x, y, z (local NED)      */
    float pos[3];                 /* last position, mission frame           */
    float sp[7];                  /* NED x y z vx vy vz yaw being streamed   */
    uint32_t t_hb_rx, t_hb_tx, t_pos, t_sp, t_run, t_cmd, t_mis;
    uint32_t custom_mode;
    uint16_t pend_text;           /* bit i: fixed STATUSTEXT i to send      */
    uint16_t fcount, fidx;        /* fence items, the one requested         */
    uint16_t open_n, open_got;    /* open polygon: its count, vertices read */
    uint16_t open_cmd;            /* its command, 0 when none is open       */
    uint8_t kind, ap_sys, ap_comp, request_mode;
    uint8_t hb_ok, control, has_home, has_pos, has_sp, held_now;
    uint8_t cmd;                  /* 0..3: stream requests, 4: mode, 5: idle */
    uint8_t cmd_tries, cmd_due, mode_done;
    uint8_t fstate, mis_tries, mis_due, ack_due, ack_type;
    uint8_t started;              /* a heartbeat went out: timers are valid */
    uint8_t setpoints_;           /* a setpoint went out                    */
    uint8_t events;
};

/* cfg is copied; fence is the planner's input storage, stage scratch of
 * the same shape (both caller-owned, distinct). VIGIL_ERR_INVAL for NULL
 * or fence == stage; *ap untouched then.
 *
 * The stage is written and read only while a download runs
 * (vigil_ap_fence_busy): memory idle then may be lent to it, such as the
 * planner's workspace in a union with it (the flight image's way, which
 * spares a second fence of RAM). The caller then plans only when no
 * download runs (as on VIGIL_AP_EV_AREA, which ends one); if the memory is
 * used during a download, vigil_ap_fence_reload afterwards starts it over,
 * so no item written before is kept. */
VIGIL_CHECK int vigil_ap_init(struct vigil_ap *ap, const struct vigil_ap_cfg *cfg,
                              struct vigil_ap_fence *fence, struct vigil_ap_fence *stage);

/* Bytes from the autopilot's serial port. Returns the number of frames
 * the parser accepted (those of other systems or components than the
 * autopilot's are then ignored; refusals are counted in count.rx_refused),
 * or VIGIL_ERR_INVAL. */
VIGIL_CHECK int vigil_ap_rx(struct vigil_ap *ap, const uint8_t *in, size_t n, uint32_t now_ms);

/* Timeouts, heartbeat loss, control changes. Returns the VIGIL_AP_EV_*
 * bits raised since the last call (each given once). */
unsigned vigil_ap_tick(struct vigil_ap *ap, uint32_t now_ms);

/* Next frame to send, written to buf (cap >= VIGIL_MAV_FRAME_MAX). Returns
 * its length, 0 when nothing is due, VIGIL_ERR_NOSPC (cap too small,
 * nothing sent) or VIGIL_ERR_INVAL. Call until it returns 0. */
VIGIL_CHECK int vigil_ap_tx(struct vigil_ap *ap, uint8_t *buf, size_t cap, uint32_t now_ms);

/* The position in the mission frame. 0, VIGIL_ERR_STATE (no home or no
 * position yet) or VIGIL_ERR_STALE (older than VIGIL_AP_STALE_MS: *pose is
 * still written, with the last position). */
VIGIL_CHECK int vigil_ap_pose(const struct vigil_ap *ap, uint32_t now_ms, struct vigil_pose *pose);

/* The agent's setpoint, streamed at 10 Hz from now on. VIGIL_CMD_FLY: towards
 * (x, y, z) at speed from the current position, yaw along the velocity;
 * HOLD and DONE: at (x, y, z), zero velocity, yaw kept. Returns 0,
 * VIGIL_ERR_INVAL / _NONFINITE / _STATE (no home or position), or
 * VIGIL_ERR_STALE: the position is stale, the last setpoint is held and
 * counted (count.held). Nothing changes on an error. */
VIGIL_CHECK int vigil_ap_setpoint(struct vigil_ap *ap, const struct vigil_cmd *cmd, uint32_t now_ms);

/* Text to the operator (e.g. the planner's result) as STATUSTEXT frames
 * written one after the other into buf: one frame for up to 50 bytes,
 * else chunks of 50 with a common non-zero id and chunk_seq 0, 1, ...
 * (the last one shorter or followed by a NUL). severity is MAV_SEVERITY
 * (0 emergency .. 7 debug). Returns the bytes written, VIGIL_ERR_INVAL,
 * VIGIL_ERR_RANGE (severity > 7, or over 255 chunks) or VIGIL_ERR_NOSPC
 * (nothing written: cap must be at least (chunks - 1) x 79 +
 * VIGIL_MAV_FRAME_MAX, 79 B being a signed chunk's frame). */
VIGIL_CHECK int vigil_ap_text(struct vigil_ap *ap, uint8_t severity, const char *text,
                              uint8_t *buf, size_t cap);

/* 1 while a fence download runs (the stage is in use), else 0. */
static inline int vigil_ap_fence_busy(const struct vigil_ap *ap)
{
    return ap->fstate == VIGIL_AP_F_LIST || ap->fstate == VIGIL_AP_F_ITEM;
}

/* Downloads the fence again (after a failure, or when the operator changed
 * it; from its start when one runs). VIGIL_ERR_STATE without home. */
VIGIL_CHECK int vigil_ap_fence_reload(struct vigil_ap *ap, uint32_t now_ms);

#ifdef __cplusplus
}
#endif

#endif
