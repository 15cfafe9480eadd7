/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The MAVLink and autopilot modules in a minimal linked image, for
 * `make size` (tools/mk/size.mk): a companion that feeds the autopilot's
 * bytes to vigil_ap_rx, ticks, sends what vigil_ap_tx writes, reads the
 * pose, streams the agent's setpoint and reports a text. Signed MAVLink 2
 * with a stream table of AP_STREAMS, as firmware/target/examples/
 * mav_example.c. Linked with --gc-sections against libvigil (nano newlib).
 * tools/scripts/size-report.sh sums the flash of mavlink*.o, sha256.o,
 * autopilot.o, geo.o, fmath.o and libm in it, and its RAM: the state
 * below but the fence storage (the planner's input) and the planner's
 * workspace, both counted with the planner; the download's stage is lent
 * by that workspace (vigil/autopilot.h, vigil_ap_init).
 */
#include <stdint.h>
#include "vigil/autopilot.h"

#define AP_STREAMS 4

static struct vigil_ap ap;
static struct vigil_mav_sign sign;
static struct vigil_mav_stream streams[AP_STREAMS];
static uint8_t txbuf[VIGIL_MAV_FRAME_MAX];
/* caller-owned: the planner's input, and its workspace, idle while the
 * fence downloads, which holds the download's stage meanwhile */
static struct vigil_ap_fence fence __attribute__((section(".bss.ap_fence")));
static union {
    struct vigil_plan_ws ws;
    struct vigil_ap_fence stage;
} plan_ws __attribute__((section(".bss.ap_plan_ws")));
static volatile uint8_t uart_in;
static volatile uint32_t clock_ms;
static volatile float sink;

int main(void)
{
    static const uint8_t key[VIGIL_MAV_KEY_LEN] = {1};
    (void)vigil_mav_sign_init(&sign, key, 0, 0, streams, AP_STREAMS);
    struct vigil_ap_cfg cfg = {&sign, 1, 1};
    if (vigil_ap_init(&ap, &cfg, &fence, &plan_ws.stage) != 0) {
        return 1;
    }
    for (int k = 0; k < 64; k++) {
        uint8_t b = uart_in;
        uint32_t now = clock_ms;
        int n = vigil_ap_rx(&ap, &b, 1, now);
        unsigned ev = vigil_ap_tick(&ap, now);
        struct vigil_pose pose;
        if (vigil_ap_pose(&ap, now, &pose) == 0) {
            struct vigil_cmd cmd = {pose.x + 1.0f, pose.y, pose.z, 2.0f, VIGIL_CMD_FLY};
            n += vigil_ap_setpoint(&ap, &cmd, now);
        }
        if (ev & VIGIL_AP_EV_AREA) {
            sink = fence.area[0].x;
            n += vigil_ap_text(&ap, 6, "area read", txbuf, sizeof txbuf);
        }
        sink = (float)n;
        while ((n = vigil_ap_tx(&ap, txbuf, sizeof txbuf, now)) > 0) {
            sink = (float)txbuf[n - 1];
        }
    }
    return 0;
}

/* Nothing from the C runtime is needed but an entry point and a stack. */
extern uint32_t __stack;
void ap_reset(void);
void ap_reset(void)
{
    (void)main();
    for (;;) {
    }
}
__attribute__((section(".vectors"), used))
static const void *const ap_vectors[2] = {&__stack, (const void *)ap_reset};
