/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The message table: for each message its id, CRC_EXTRA, minimum and
 * maximum payload length and its fields in definition order, each with its
 * type, array length, wire offset and offset in the typed struct. The
 * definitions are the facts of common.xml, standard.xml and minimal.xml
 * (mavlink/mavlink, message_definitions/v1.0/); tests/core/test_mavlink.c
 * recomputes every CRC_EXTRA, length and wire offset from the field list
 * by the specification's rules and compares the CRC_EXTRA with the values
 * published for those definitions.
 */
#include <stddef.h>
#include "vigil/mavlink.h"

#define FLD(msg, member, type, count, wire)                                   \
    {VIGIL_MAV_##type, count, wire, (uint8_t)offsetof(struct vigil_mav_##msg, member)}

static const struct vigil_mav_field f_heartbeat[] = {
    FLD(heartbeat, type, UINT8, 0, 4),
    FLD(heartbeat, autopilot, UINT8, 0, 5),
    FLD(heartbeat, base_mode, UINT8, 0, 6),
    FLD(heartbeat, custom_mode, UINT32, 0, 0),
    FLD(heartbeat, system_status, UINT8, 0, 7),
    FLD(heartbeat, mavlink_version, UINT8, 0, 8),
};
static const struct vigil_mav_field f_system_time[] = {
    FLD(system_time, time_unix_usec, UINT64, 0, 0),
    FLD(system_time, time_boot_ms, UINT32, 0, 8),
};
static const struct vigil_mav_field f_local_position_ned[] = {
    FLD(local_position_ned, time_boot_ms, UINT32, 0, 0),
    FLD(local_position_ned, x, FLOAT, 0, 4),
    FLD(local_position_ned, y, FLOAT, 0, 8),
    FLD(local_position_ned, z, FLOAT, 0, 12),
    FLD(local_position_ned, vx, FLOAT, 0, 16),
    FLD(local_position_ned, vy, FLOAT, 0, 20),
    FLD(local_position_ned, vz, FLOAT, 0, 24),
};
static const struct vigil_mav_field f_global_position_int[] = {
    FLD(global_position_int, time_boot_ms, UINT32, 0, 0),
    FLD(global_position_int, lat, INT32, 0, 4),
    FLD(global_position_int, lon, INT32, 0, 8),
    FLD(global_position_int, alt, INT32, 0, 12),
    FLD(global_position_int, relative_alt, INT32, 0, 16),
    FLD(global_position_int, vx, INT16, 0, 20),
    FLD(global_position_int, vy, INT16, 0, 22),
    FLD(global_position_int, vz, INT16, 0, 24),
    FLD(global_position_int, hdg, UINT16, 0, 26),
};
static const struct vigil_mav_field f_mission_item[] = {
    FLD(mission_item, target_system, UINT8, 0, 32),
    FLD(mission_item, target_component, UINT8, 0, 33),
    FLD(mission_item, seq, UINT16, 0, 28),
    FLD(mission_item, frame, UINT8, 0, 34),
    FLD(mission_item, command, UINT16, 0, 30),
    FLD(mission_item, current, UINT8, 0, 35),
    FLD(mission_item, autocontinue, UINT8, 0, 36),
    FLD(mission_item, param1, FLOAT, 0, 0),
    FLD(mission_item, param2, FLOAT, 0, 4),
    FLD(mission_item, param3, FLOAT, 0, 8),
    FLD(mission_item, param4, FLOAT, 0, 12),
    FLD(mission_item, x, FLOAT, 0, 16),
    FLD(mission_item, y, FLOAT, 0, 20),
    FLD(mission_item, z, FLOAT, 0, 24),
    FLD(mission_item, mission_type, UINT8, 0, 37),
};
static const struct vigil_mav_field f_mission_request[] = {
    FLD(mission_request, target_system, UINT8, 0, 2),
    FLD(mission_request, target_component, UINT8, 0, 3),
    FLD(mission_request, seq, UINT16, 0, 0),
    FLD(mission_request, mission_type, UINT8, 0, 4),
};
static const struct vigil_mav_field f_mission_request_list[] = {
    FLD(mission_request_list, target_system, UINT8, 0, 0),
    FLD(mission_request_list, target_component, UINT8, 0, 1),
    FLD(mission_request_list, mission_type, UINT8, 0, 2),
};
static const struct vigil_mav_field f_mission_count[] = {
    FLD(mission_count, target_system, UINT8, 0, 2),
    FLD(mission_count, target_component, UINT8, 0, 3),
    FLD(mission_count, count, UINT16, 0, 0),
    FLD(mission_count, mission_type, UINT8, 0, 4),
    FLD(mission_count, opaque_id, UINT32, 0, 5),
};
static const struct vigil_mav_field f_mission_clear_all[] = {
    FLD(mission_clear_all, target_system, UINT8, 0, 0),
    FLD(mission_clear_all, target_component, UINT8, 0, 1),
    FLD(mission_clear_all, mission_type, UINT8, 0, 2),
};
static const struct vigil_mav_field f_mission_ack[] = {
    FLD(mission_ack, target_system, UINT8, 0, 0),
    FLD(mission_ack, target_component, UINT8, 0, 1),
    FLD(mission_ack, type, UINT8, 0, 2),
    FLD(mission_ack, mission_type, UINT8, 0, 3),
    FLD(mission_ack, opaque_id, UINT32, 0, 4),
};
static const struct vigil_mav_field f_mission_request_int[] = {
    FLD(mission_request_int, target_system, UINT8, 0, 2),
    FLD(mission_request_int, target_component, UINT8, 0, 3),
    FLD(mission_request_int, seq, UINT16, 0, 0),
    FLD(mission_request_int, mission_type, UINT8, 0, 4),
};
static const struct vigil_mav_field f_mission_item_int[] = {
    FLD(mission_item_int, target_system, UINT8, 0, 32),
    FLD(mission_item_int, target_component, UINT8, 0, 33),
    FLD(mission_item_int, seq, UINT16, 0, 28),
    FLD(mission_item_int, frame, UINT8, 0, 34),
    FLD(mission_item_int, command, UINT16, 0, 30),
    FLD(mission_item_int, current, UINT8, 0, 35),
    FLD(mission_item_int, autocontinue, UINT8, 0, 36),
    FLD(mission_item_int, param1, FLOAT, 0, 0),
    FLD(mission_item_int, param2, FLOAT, 0, 4),
    FLD(mission_item_int, param3, FLOAT, 0, 8),
    FLD(mission_item_int, param4, FLOAT, 0, 12),
    FLD(mission_item_int, x, INT32, 0, 16),
    FLD(mission_item_int, y, INT32, 0, 20),
    FLD(mission_item_int, z, FLOAT, 0, 24),
    FLD(mission_item_int, mission_type, UINT8, 0, 37),
};
static const struct vigil_mav_field f_command_long[] = {
    FLD(command_long, target_system, UINT8, 0, 30),
    FLD(command_long, target_component, UINT8, 0, 31),
    FLD(command_long, command, UINT16, 0, 28),
    FLD(command_long, confirmation, UINT8, 0, 32),
    FLD(command_long, param1, FLOAT, 0, 0),
    FLD(command_long, param2, FLOAT, 0, 4),
    FLD(command_long, param3, FLOAT, 0, 8),
    FLD(command_long, param4, FLOAT, 0, 12),
    FLD(command_long, param5, FLOAT, 0, 16),
    FLD(command_long, param6, FLOAT, 0, 20),
    FLD(command_long, param7, FLOAT, 0, 24),
};
static const struct vigil_mav_field f_command_ack[] = {
    FLD(command_ack, command, UINT16, 0, 0),
    FLD(command_ack, result, UINT8, 0, 2),
    FLD(command_ack, progress, UINT8, 0, 3),
    FLD(command_ack, result_param2, INT32, 0, 4),
    FLD(command_ack, target_system, UINT8, 0, 8),
    FLD(command_ack, target_component, UINT8, 0, 9),
};
static const struct vigil_mav_field f_set_position_target_local_ned[] = {
    FLD(set_position_target_local_ned, time_boot_ms, UINT32, 0, 0),
    FLD(set_position_target_local_ned, target_system, UINT8, 0, 50),
    FLD(set_position_target_local_ned, target_component, UINT8, 0, 51),
    FLD(set_position_target_local_ned, coordinate_frame, UINT8, 0, 52),
    FLD(set_position_target_local_ned, type_mask, UINT16, 0, 48),
    FLD(set_position_target_local_ned, x, FLOAT, 0, 4),
    FLD(set_position_target_local_ned, y, FLOAT, 0, 8),
    FLD(set_position_target_local_ned, z, FLOAT, 0, 12),
    FLD(set_position_target_local_ned, vx, FLOAT, 0, 16),
    FLD(set_position_target_local_ned, vy, FLOAT, 0, 20),
    FLD(set_position_target_local_ned, vz, FLOAT, 0, 24),
    FLD(set_position_target_local_ned, afx, FLOAT, 0, 28),
    FLD(set_position_target_local_ned, afy, FLOAT, 0, 32),
    FLD(set_position_target_local_ned, afz, FLOAT, 0, 36),
    FLD(set_position_target_local_ned, yaw, FLOAT, 0, 40),
    FLD(set_position_target_local_ned, yaw_rate, FLOAT, 0, 44),
};
static const struct vigil_mav_field f_position_target_local_ned[] = {
    FLD(position_target_local_ned, time_boot_ms, UINT32, 0, 0),
    FLD(position_target_local_ned, coordinate_frame, UINT8, 0, 50),
    FLD(position_target_local_ned, type_mask, UINT16, 0, 48),
    FLD(position_target_local_ned, x, FLOAT, 0, 4),
    FLD(position_target_local_ned, y, FLOAT, 0, 8),
    FLD(position_target_local_ned, z, FLOAT, 0, 12),
    FLD(position_target_local_ned, vx, FLOAT, 0, 16),
    FLD(position_target_local_ned, vy, FLOAT, 0, 20),
    FLD(position_target_local_ned, vz, FLOAT, 0, 24),
    FLD(position_target_local_ned, afx, FLOAT, 0, 28),
    FLD(position_target_local_ned, afy, FLOAT, 0, 32),
    FLD(position_target_local_ned, afz, FLOAT, 0, 36),
    FLD(position_target_local_ned, yaw, FLOAT, 0, 40),
    FLD(position_target_local_ned, yaw_rate, FLOAT, 0, 44),
};
static const struct vigil_mav_field f_home_position[] = {
    FLD(home_position, latitude, INT32, 0, 0),
    FLD(home_position, longitude, INT32, 0, 4),
    FLD(home_position, altitude, INT32, 0, 8),
    FLD(home_position, x, FLOAT, 0, 12),
    FLD(home_position, y, FLOAT, 0, 16),
    FLD(home_position, z, FLOAT, 0, 20),
    FLD(home_position, q, FLOAT, 4, 24),
    FLD(home_position, approach_x, FLOAT, 0, 40),
    FLD(home_position, approach_y, FLOAT, 0, 44),
    FLD(home_position, approach_z, FLOAT, 0, 48),
    FLD(home_position, time_usec, UINT64, 0, 52),
};
static const struct vigil_mav_field f_extended_sys_state[] = {
    FLD(extended_sys_state, vtol_state, UINT8, 0, 0),
    FLD(extended_sys_state, landed_state, UINT8, 0, 1),
};
static const struct vigil_mav_field f_statustext[] = {
    FLD(statustext, severity, UINT8, 0, 0),
    FLD(statustext, text, CHAR, 50, 1),
    FLD(statustext, id, UINT16, 0, 51),
    FLD(statustext, chunk_seq, UINT8, 0, 53),
};

#define MSG(msg, id, crc_extra, min_len, max_len)                                   \
    {f_##msg, id, crc_extra, min_len, max_len,                                       \
     (uint8_t)(sizeof f_##msg / sizeof f_##msg[0]), (uint8_t)sizeof(struct vigil_mav_##msg)}

const struct vigil_mav_msg vigil_mav_msgs[VIGIL_MAV_MSG_COUNT] = {
    MSG(heartbeat, 0, 50, 9, 9),
    MSG(system_time, 2, 137, 12, 12),
    MSG(local_position_ned, 32, 185, 28, 28),
    MSG(global_position_int, 33, 104, 28, 28),
    MSG(mission_item, 39, 254, 37, 38),
    MSG(mission_request, 40, 230, 4, 5),
    MSG(mission_request_list, 43, 132, 2, 3),
    MSG(mission_count, 44, 221, 4, 9),
    MSG(mission_clear_all, 45, 232, 2, 3),
    MSG(mission_ack, 47, 153, 3, 8),
    MSG(mission_request_int, 51, 196, 4, 5),
    MSG(mission_item_int, 73, 38, 37, 38),
    MSG(command_long, 76, 152, 33, 33),
    MSG(command_ack, 77, 143, 3, 10),
    MSG(set_position_target_local_ned, 84, 143, 53, 53),
    MSG(position_target_local_ned, 85, 140, 51, 51),
    MSG(home_position, 242, 104, 52, 60),
    MSG(extended_sys_state, 245, 130, 2, 2),
    MSG(statustext, 253, 83, 51, 54),
};

const struct vigil_mav_msg *vigil_mav_msg_by_id(uint32_t id)
{
    /* the table is in id order: a binary search */
    size_t lo = 0, hi = VIGIL_MAV_MSG_COUNT;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2u;
        if (vigil_mav_msgs[mid].id == id) {
            return &vigil_mav_msgs[mid];
        }
        if (vigil_mav_msgs[mid].id < id) {
            lo = mid + 1u;
        } else {
            hi = mid;
        }
    }
    return NULL;
}

int vigil_mav_field_is_ext(const struct vigil_mav_msg *m, const struct vigil_mav_field *f)
{
    return f->wire >= m->min_len;
}

unsigned vigil_mav_type_size(unsigned type)
{
    static const uint8_t size[VIGIL_MAV_TYPE_COUNT] = {1, 1, 1, 2, 2, 4, 4, 4, 8, 8};
    return type < VIGIL_MAV_TYPE_COUNT ? size[type] : 0u;
}
