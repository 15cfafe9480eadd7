/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The smallest flight-firmware shape that uses the patrol core: one agent
 * in .bss, a 10 Hz loop feeding pose and frames in and taking setpoints and
 * frames out. Linked with --gc-sections against a patrol-only libvigil (no
 * semihosting, nano newlib) it shows what the core costs in a real image;
 * `make size` sums the core's symbols in it. The "radio" loops frames back
 * and the "vehicle" flies straight to the setpoint, so that every entry
 * point a flight firmware uses is called and kept by the linker.
 */
#include <stdint.h>
#include "vigil/agent.h"
#include "vigil/err.h"

static struct vigil_agent agent;
static struct vigil_path path;
static uint8_t frame[VIGIL_FRAME_MAX];
static volatile float sink;

int main(void)
{
    static const struct vigil_pt square[5] = {
        {0.0f, 0.0f}, {20.0f, 0.0f}, {20.0f, 20.0f}, {0.0f, 20.0f}, {0.0f, 0.0f}};
    static const struct vigil_wire_key key = {{1, 2, 3, 4, 5, 6, 7, 8,
                                               9, 10, 11, 12, 13, 14, 15, 16}};
    if (vigil_path_init(&path, square, 5) != 0) {
        return 1;
    }
    struct vigil_agent_cfg cfg = {
        .id = 1, .mission = VIGIL_MISSION_PATROL, .division = VIGIL_DIV_PAPER,
        .vmax = 0.5f, .z = 5.0f, .rcomm = 2.0f, .path = &path, .s0 = -1.0f,
        .dir0 = 1, .beacon_ms = 1000u, .info_ms = 1000u, .contact_ms = 2500u,
        .key = &key, .seed = 1u,
    };
#if VIGIL_AGENT_RESPOND
    /* the patrol+respond line of `make size`: this UAV responds */
    cfg.caps = VIGIL_CAP_RESPOND;
    cfg.dwell_ms = 30000u;
#endif
    if (vigil_agent_init(&agent, &cfg) != 0) {
        return 2;
    }
    struct vigil_pose pose = {1.0f, 0.0f, 5.0f};
    for (uint32_t now = 0; now < 600000u; now += 100u) {
        struct vigil_cmd cmd;
        if (vigil_agent_step(&agent, now, &pose, &cmd) != 0) {
            return 3;
        }
        float dx = cmd.x - pose.x, dy = cmd.y - pose.y;
        float d = dx * dx + dy * dy, step = cmd.speed * 0.1f;
        if (d <= step * step) {
            pose.x = cmd.x;
            pose.y = cmd.y;
        } else {
            float k = step / __builtin_sqrtf(d);
            pose.x += dx * k;
            pose.y += dy * k;
        }
        int n;
        while ((n = vigil_agent_tx(&agent, frame, sizeof frame, now)) > 0) {
            /* own frame, looped back: refused with VIGIL_ERR_ID */
            if (vigil_agent_rx(&agent, frame, (size_t)n, now) != VIGIL_ERR_ID) {
                return 4;
            }
        }
        if (now == 300000u) {
            if (vigil_agent_detect(&agent, 1u, pose.x, pose.y, now) != 1) {
                return 5;
            }
        }
        if (now == 400000u && vigil_agent_set_speed(&agent, 0.4f) != 0) {
            return 6; /* a speed-change event (battery, payload) */
        }
        if (now == 590000u) {
            vigil_agent_leave(&agent); /* end of the mission: hand over */
        }
    }
    sink = (float)vigil_agent_stats(&agent)->rx_rejected +
           (float)vigil_agent_info(&agent)->n_ev;
    sink = vigil_agent_view(&agent)->b;
#if VIGIL_AGENT_RESPOND
    sink = (float)vigil_agent_responding(&agent, NULL);
#endif
    return 0;
}

/* Nothing from the C runtime is needed but an entry point and a stack. */
extern uint32_t __stack;
void flight_reset(void);
void flight_reset(void)
{
    (void)main();
    for (;;) {
    }
}
__attribute__((section(".vectors"), used))
static const void *const flight_vectors[2] = {&__stack, (const void *)flight_reset};
