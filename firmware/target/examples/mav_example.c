/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The MAVLink module in a minimal linked image, for `make size`
 * (tools/mk/size.mk): what a companion speaking to PX4 or ArduPilot calls.
 * It parses signed MAVLink 2 from the autopilot and decodes the messages it
 * reads (HEARTBEAT, the position streams, HOME_POSITION,
 * EXTENDED_SYS_STATE, the mission download, the acks) and sends the ones
 * it writes (HEARTBEAT, COMMAND_LONG, the mission requests and ack,
 * SET_POSITION_TARGET_LOCAL_NED, STATUSTEXT). Linked with --gc-sections
 * against libvigil (nano newlib): the names of the table are not kept.
 * tools/scripts/size-report.sh sums the flash of mavlink*.o and sha256.o
 * in it, and its RAM: the state below, one parser, one signing state with
 * MAV_STREAMS streams, one frame to send.
 */
#include <stdint.h>
#include "vigil/mavlink.h"

#define MAV_STREAMS 4

static struct vigil_mav_rx rx;
static struct vigil_mav_sign sign;
static struct vigil_mav_stream streams[MAV_STREAMS];
static uint8_t txbuf[VIGIL_MAV_FRAME_MAX];
static volatile uint8_t uart_in;
static volatile float sink;

/* one byte from the UART, through a volatile so nothing is folded away */
static void rx_bytes(void)
{
    for (int k = 0; k < 64; k++) {
        uint8_t b = uart_in;
        size_t used;
        struct vigil_mav_frame f;
        int rc = vigil_mav_parse(&rx, &b, 1, &used, &f);
        while (rc != 0) {
            if (rc == VIGIL_MAV_FRAME) {
                union {
                    struct vigil_mav_heartbeat hb;
                    struct vigil_mav_local_position_ned lp;
                    struct vigil_mav_global_position_int gp;
                    struct vigil_mav_home_position home;
                    struct vigil_mav_extended_sys_state es;
                    struct vigil_mav_mission_count mc;
                    struct vigil_mav_mission_item_int it;
                    struct vigil_mav_mission_ack ma;
                    struct vigil_mav_command_ack ca;
                } m;
                switch (f.msgid) {
                case VIGIL_MAV_ID_HEARTBEAT: (void)vigil_mav_heartbeat_decode(&f, &m.hb); sink = (float)m.hb.custom_mode; break;
                case VIGIL_MAV_ID_LOCAL_POSITION_NED: (void)vigil_mav_local_position_ned_decode(&f, &m.lp); sink = m.lp.x; break;
                case VIGIL_MAV_ID_GLOBAL_POSITION_INT: (void)vigil_mav_global_position_int_decode(&f, &m.gp); sink = (float)m.gp.lat; break;
                case VIGIL_MAV_ID_HOME_POSITION: (void)vigil_mav_home_position_decode(&f, &m.home); sink = (float)m.home.latitude; break;
                case VIGIL_MAV_ID_EXTENDED_SYS_STATE: (void)vigil_mav_extended_sys_state_decode(&f, &m.es); sink = m.es.landed_state; break;
                case VIGIL_MAV_ID_MISSION_COUNT: (void)vigil_mav_mission_count_decode(&f, &m.mc); sink = m.mc.count; break;
                case VIGIL_MAV_ID_MISSION_ITEM_INT: (void)vigil_mav_mission_item_int_decode(&f, &m.it); sink = (float)m.it.x; break;
                case VIGIL_MAV_ID_MISSION_ACK: (void)vigil_mav_mission_ack_decode(&f, &m.ma); sink = m.ma.type; break;
                case VIGIL_MAV_ID_COMMAND_ACK: (void)vigil_mav_command_ack_decode(&f, &m.ca); sink = m.ca.result; break;
                default: break;
                }
            }
            rc = vigil_mav_parse(&rx, NULL, 0, &used, &f);
        }
    }
}

static void tx_frames(void)
{
    struct vigil_mav_tx tx = {&sign, 1, 191, 0, 0};
    int n = 0;
    struct vigil_mav_heartbeat hb = {18, 8, 0, 0, 4, 3};
    n += vigil_mav_heartbeat_send(&tx, &hb, txbuf, sizeof txbuf);
    struct vigil_mav_command_long cl = {1, 1, 511, 0, 32.0f, 1e5f, 0, 0, 0, 0, 0};
    n += vigil_mav_command_long_send(&tx, &cl, txbuf, sizeof txbuf);
    struct vigil_mav_mission_request_list rl = {1, 1, 1};
    n += vigil_mav_mission_request_list_send(&tx, &rl, txbuf, sizeof txbuf);
    struct vigil_mav_mission_request_int ri = {1, 1, 3, 1};
    n += vigil_mav_mission_request_int_send(&tx, &ri, txbuf, sizeof txbuf);
    struct vigil_mav_mission_ack ma = {1, 1, 0, 1, 0};
    n += vigil_mav_mission_ack_send(&tx, &ma, txbuf, sizeof txbuf);
    struct vigil_mav_set_position_target_local_ned sp = {0};
    sp.type_mask = 0x0DC0u;
    sp.x = sink;
    n += vigil_mav_set_position_target_local_ned_send(&tx, &sp, txbuf, sizeof txbuf);
    struct vigil_mav_statustext st = {6, "vigil", 0, 0};
    n += vigil_mav_statustext_send(&tx, &st, txbuf, sizeof txbuf);
    sink = (float)n;
}

int main(void)
{
    static const uint8_t key[VIGIL_MAV_KEY_LEN] = {1};
    (void)vigil_mav_sign_init(&sign, key, 0, 0, streams, MAV_STREAMS);
    vigil_mav_rx_init(&rx, &sign);
    rx_bytes();
    tx_frames();
    return 0;
}

/* Nothing from the C runtime is needed but an entry point and a stack. */
extern uint32_t __stack;
void mav_reset(void);
void mav_reset(void)
{
    (void)main();
    for (;;) {
    }
}
__attribute__((section(".vectors"), used))
static const void *const mav_vectors[2] = {&__stack, (const void *)mav_reset};
