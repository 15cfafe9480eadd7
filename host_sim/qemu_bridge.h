/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/qemu_bridge.h - emulated UAVs: the flight image
 * (firmware/target/flight/uav_image.c) on qemu-system-arm (mps2-an386), one
 * emulator per UAV, standing where an in-process agent stands.
 *
 * The bridge launches the emulator with its UART0 on a socket pair, speaks
 * the image's messages (firmware/target/flight/uav_proto.h) in link frames
 * (vigil/link.h) and turns the world's tick into a tick request: the
 * commands, the frames heard, the detection and the pose go in; the
 * verdicts, the setpoint, the view and the frames to send come out. A
 * frame refused by either side's framing is sent again (the image answers
 * a repeated request from its stored reply). An emulator that exits, or
 * does not answer within QB_WAIT_MS, is lost: the world turns it into that
 * UAV's silent failure.
 *
 * A rejoin (the world reboots the agent) resets the emulated MCU
 * (SYSRESETREQ), or starts a lost emulator again; the image's boot count
 * in .noinit RAM (the board's PSRAM, a file that outlives the emulator)
 * must then equal the world's, which the bridge checks.
 */
#ifndef HOST_SIM_QEMU_BRIDGE_H
#define HOST_SIM_QEMU_BRIDGE_H

#include <stdint.h>
#include <stdio.h>

#include "respond.h"
#include "scenario.h"
#include "sim_agent.h"
#include "vigil/agent.h"
#include "vigil/path.h"

#define QB_WAIT_MS 2000    /* an emulator silent this long is lost */
#define QB_RETRIES 8       /* a request refused this often in a row: lost */
#define QB_MAX_FAULTS 16
#define QB_LOST (-1000)    /* returned when the emulator is lost */

/* A fault to inject, for tests: at tick `tick`, UAV `id`'s emulator is
 * killed (SIGKILL), or one bit of the tick request on its UART is flipped
 * (flip: the image refuses the frame; flipin: the reply, the bridge refuses
 * it and asks again, and the image answers from its stored reply),
 * or (restart) a lost emulator is started again: a new process, but the
 * board's PSRAM (a file, where the image keeps its boot count) is the
 * same, as a battery-backed RAM would be; the UAV rejoins. */
struct qb_fault {
    int id;
    int32_t tick;
    int kind;          /* QB_FAULT_* */
};
#define QB_FAULT_KILL 1
#define QB_FAULT_FLIP 2
#define QB_FAULT_RESTART 3
#define QB_FAULT_FLIPIN 4  /* one bit of the reply, as the host reads it */
#define QB_FAULT_STOP 5    /* SIGSTOP: a hung emulator, found by the timeout */

struct qb_opts {
    uint8_t all;                /* every UAV emulated */
    int ids[SIM_MAX_NODES];     /* else these */
    int n_ids;
    const char *qemu;           /* qemu-system-arm */
    const char *image;          /* the flight image (ELF) */
    int icount;                 /* > 0: -icount shift=icount,sleep=off; the image's
                                   counter then counts instructions */
    struct qb_fault fault[QB_MAX_FAULTS];
    int n_fault;
};

/* --target SPEC ("all" or "1,3,5"), --target-fault SPEC ("kill:3@1500",
 * "flip:2@100", "restart:3@1600": UAV @ seconds, ticks of tick_ms). Return 0 or -1 with a
 * message in err. */
int qb_parse_target(struct qb_opts *o, const char *spec, char *err, size_t cap);
int qb_parse_fault(struct qb_opts *o, const char *spec, int tick_ms, char *err,
                   size_t cap);
/* Is UAV id emulated? */
int qb_selected(const struct qb_opts *o, int id);
/* The first tick after `after` with a fault of that kind (QB_FAULT_*) for
 * any UAV, or INT32_MAX; is one due for UAV id at tick? */
int32_t qb_fault_next(const struct qb_opts *o, int kind, int32_t after);
int qb_fault_due(const struct qb_opts *o, int id, int32_t tick, int kind);

struct qb;

/* A bridge for UAV `id` (the emulator starts at the first boot). outdir:
 * where its emulator's log goes (NULL: nowhere). */
struct qb *qb_new(const struct qb_opts *o, int id, const char *outdir);

/* Boot the agent: launch the emulator (or reset it, when it ran before),
 * check that its boot count is `boot`, send the configuration and the
 * path. Returns 0, QB_LOST (the emulator is lost: qb_error says why), or a
 * negative VIGIL_ERR_* of the agent's init or of the boot count check (fatal). */
int qb_boot(struct qb *b, const struct sim_scenario *sc, int slot,
            const struct vigil_path *path, uint32_t boot);

/* What the tampering medium made of a frame heard (tamper.h's TAMPER_*). */
#define QB_KIND_CLEAN 0
#define QB_KIND_REPLAY 3  /* a request, length 0: the bridge fills it with the last
                             clean frame the image accepted, or drops it */

/* Commands for the next tick (leave, new vmax when > 0). */
void qb_cmds(struct qb *b, int leave, float speed);
/* A frame heard, for the next tick (flipped: the radio corrupted it; kind:
 * the tampering medium's, QB_KIND_CLEAN without it). */
int qb_rx(struct qb *b, const uint8_t *frame, int len, int flipped, int kind);

/* Send the tick request (tick: the world's tick number, for faults). Returns
 * 0 or QB_LOST. */
int qb_send_tick(struct qb *b, int32_t tick, uint32_t now_ms,
                 const struct vigil_pose *pose, int det_id, float det_x,
                 float det_y);

/* Verdict counters of the frames heard this tick (the world's). */
struct qb_counts {
    uint64_t *ok, *rej, *corrupt_ok;
    uint64_t *code;    /* [32], by -rc */
    /* the tampering medium: each verdict of a frame it made (kind, rc; a
     * replay only once filled), or NULL */
    void (*medium)(void *user, int kind, int rc);
    void *user;
    /* or NULL: the verdict of the j-th frame qb_rx took this tick goes to
     * verd[at[j]]; a replay with nothing to replay leaves its byte alone */
    int8_t *verd;
    const int *at;
};

/* Wait for the tick's reply: frames out through emit, view in *out.
 * Returns 0, QB_LOST (qb_error says why), or a negative VIGIL_ERR_* of the
 * agent (fatal) with *what naming the call. */
int qb_finish_tick(struct qb *b, sim_emit_fn emit, void *user, struct sim_view *out,
                   const struct qb_counts *cnt, const char **what);

/* The responders' record of the image's agent after its last tick
 * (respond_read's, from the tick reply). */
void qb_respond(const struct qb *b, struct resp_agent *out);

/* A restart of this lost emulator is due at `tick`. */
int qb_restart_due(const struct qb *b, int32_t tick);

const char *qb_error(const struct qb *b);
int qb_lost(const struct qb *b);

/* Ask the image for its counters (boot count, refused frames, stack
 * high-water mark, work per tick) and write them to f (one block per UAV,
 * key = value), then stop the emulator and free. f may be NULL. */
void qb_close(struct qb *b, FILE *f, int tick_ms);

#endif
