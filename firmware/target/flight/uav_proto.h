/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * firmware/target/flight/uav_proto.h - the messages between the flight image
 * (uav_image.c) and whoever drives it over the UART: the harness's bridge
 * (host_sim/qemu_bridge.c) on the emulated board, the flight controller or
 * a companion computer on a real one.
 *
 * Each message is the payload of one link frame (vigil/link.h: COBS,
 * length, CRC-32). All numbers little-endian, floats IEEE-754 single.
 * Every message starts with its type (1 byte) and a request number (u16);
 * a reply carries the number of the request it answers.
 *
 * Host -> image (one reply each; a request repeated with the same number is
 * answered again from the stored reply and not executed twice, so a lost
 * or refused frame is simply sent again):
 *   'B' boot    id u16, division u8, vmax z rcomm s0 f32, beacon_ms
 *               info_ms contact_ms u32, has_key u8, key[16], seed u64,
 *               caps u8 (VIGIL_CAP_*), dwell_ms lease_ms u32, nev u8,
 *               nev x event id u16 (<= UAV_MAX_EVENTS: the events whose
 *               life words each tick reply carries), npts u16, npts x
 *               (x, y) f32
 *               -> 'b' rc i16, boot u32 (the agent starts with
 *               seq0 = boot << UAV_SEQ_SHIFT)
 *   'G' boot    a grid mission: the fields of 'B' up to the event ids, then w h
 *               start d u16, alg u8, grid seed u64, cell x0 y0 f32, and
 *               ceil(w h / 8) bytes of blocked cells (cell i, row-major,
 *               is bit i % 8 of byte i / 8)                    -> 'b'
 *   'R' frames  now u32, n u8, n x (len u8, bytes)         -> 'r' n u8, n x rc i8
 *   'T' tick    now u32, x y z f32, flags u8 (UAV_TICK_*), then only the
 *               parts the flags name: speed f32; det_id i16, det_x det_y
 *               f32; n u8, n x (len u8, bytes) (frames heard). The usual
 *               tick is 20 bytes, 29 on the wire: the UART's byte rate is
 *               what an emulated UAV's tick costs.
 *               -> 't' n u8, n x rc i8 (verdicts, in order), ntx u8,
 *               ntx x (len u8, bytes) (frames to send), rc i16 (step),
 *               what u8 (UAV_WHAT_*), cmd x y z speed f32, mode u8,
 *               has_view u8, s a b vmax f32, dir i8, known i32, rx_ok u32,
 *               rx_rej u32, moves home_moves u32 (grid: edges flown searching
 *               and home), rphase u8 (VIGIL_RESP_*), rev u16 (the event
 *               it responds to), claims resolved yielded u32 (the agent's
 *               stats), nev x life u32 (each boot event's life word in its
 *               info, 0xFFFFFFFF absent), work u32 (FPGAIO counter ticks spent on this
 *               tick's work, from the request decoded to the reply built)
 *   'S' stats   -> 's' boot u32, link_bad u32, stack_used u32, stack_size
 *               u32, ticks u32, work_sum u64, work_max u32
 *   'X' reset   -> 'x', then the MCU resets (SYSRESETREQ)
 * Image -> host, unrequested:
 *   'H' hello   (number 0) boot u32: sent once after every reset
 *   'N' refused (number 0) link_bad u32, err i16: a frame failed the
 *               framing; the host sends its request again
 */
#ifndef VIGIL_UAV_PROTO_H
#define VIGIL_UAV_PROTO_H

#define UAV_SEQ_SHIFT 20      /* seq0 = boot << 20: 2^20 frames per boot */
#define UAV_MSG_MAX 6144u     /* largest message either way (the boot message
                                 with VIGIL_PATH_MAX_PTS points is 4.1 KB) */
#define UAV_MAX_FRAMES 64     /* frames per tick either way */
#define UAV_MAX_EVENTS 8      /* event ids a boot names (responders' record) */

#define UAV_TICK_LEAVE 0x1u   /* announce the leave */
#define UAV_TICK_SPEED 0x2u   /* a new vmax follows */
#define UAV_TICK_DETECT 0x4u  /* a detection follows */
#define UAV_TICK_FRAMES 0x8u  /* frames heard follow */

#define UAV_WHAT_NONE 0u
#define UAV_WHAT_DETECT 1u
#define UAV_WHAT_STEP 2u
#define UAV_WHAT_TX 3u
#define UAV_WHAT_TOO_MANY 4u  /* more than UAV_MAX_FRAMES to send */
#define UAV_WHAT_NOSPC 5u     /* the reply does not fit UAV_MSG_MAX */
#define UAV_WHAT_CMDS 6u      /* vigil_agent_set_speed */
#define UAV_WHAT_NOBOOT 7u    /* a tick before a successful boot */

#endif
