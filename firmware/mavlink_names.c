/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * The names of the message table (firmware/mavlink_table.c), apart so
 * that an image which never prints a message links none of them. Field
 * names in definition order, as common.xml, standard.xml and minimal.xml
 * (mavlink/mavlink) spell them.
 */
#include <string.h>
#include "vigil/mavlink.h"

static const char *const n_heartbeat[] = {
    "type", "autopilot", "base_mode", "custom_mode", "system_status",
    "mavlink_version", NULL};
static const char *const n_system_time[] = {
    "time_unix_usec", "time_boot_ms", NULL};
static const char *const n_local_position_ned[] = {
    "time_boot_ms", "x", "y", "z", "vx", "vy", "vz", NULL};
static const char *const n_global_position_int[] = {
    "time_boot_ms", "lat", "lon", "alt", "relative_alt", "vx", "vy", "vz", "hdg",
    NULL};
static const char *const n_mission_item[] = {
    "target_system", "target_component", "seq", "frame", "command", "current",
    "autocontinue", "param1", "param2", "param3", "param4", "x", "y", "z",
    "mission_type", NULL};
static const char *const n_mission_request[] = {
    "target_system", "target_component", "seq", "mission_type", NULL};
static const char *const n_mission_request_list[] = {
    "target_system", "target_component", "mission_type", NULL};
static const char *const n_mission_count[] = {
    "target_system", "target_component", "count", "mission_type", "opaque_id",
    NULL};
static const char *const n_mission_clear_all[] = {
    "target_system", "target_component", "mission_type", NULL};
static const char *const n_mission_ack[] = {
    "target_system", "target_component", "type", "mission_type", "opaque_id", NULL};
static const char *const n_mission_request_int[] = {
    "target_system", "target_component", "seq", "mission_type", NULL};
static const char *const n_mission_item_int[] = {
    "target_system", "target_component", "seq", "frame", "command", "current",
    "autocontinue", "param1", "param2", "param3", "param4", "x", "y", "z",
    "mission_type", NULL};
static const char *const n_command_long[] = {
    "target_system", "target_component", "command", "confirmation", "param1",
    "param2", "param3", "param4", "param5", "param6", "param7", NULL};
static const char *const n_command_ack[] = {
    "command", "result", "progress", "result_param2", "target_system",
    "target_component", NULL};
static const char *const n_set_position_target_local_ned[] = {
    "time_boot_ms", "target_system", "target_component", "coordinate_frame",
    "type_mask", "x", "y", "z", "vx", "vy", "vz", "afx", "afy", "afz", "yaw",
    "yaw_rate", NULL};
static const char *const n_position_target_local_ned[] = {
    "time_boot_ms", "coordinate_frame", "type_mask", "x", "y", "z", "vx", "vy",
    "vz", "afx", "afy", "afz", "yaw", "yaw_rate", NULL};
static const char *const n_home_position[] = {
    "latitude", "longitude", "altitude", "x", "y", "z", "q", "approach_x",
    "approach_y", "approach_z", "time_usec", NULL};
static const char *const n_extended_sys_state[] = {
    "vtol_state", "landed_state", NULL};
static const char *const n_statustext[] = {
    "severity", "text", "id", "chunk_seq", NULL};

/* indexed like vigil_mav_msgs */
static const char *const msg_name[VIGIL_MAV_MSG_COUNT] = {
#define X_(N, n, id) #N,
    VIGIL_MAV_MESSAGES(X_)
#undef X_
};
static const char *const *const field_names[VIGIL_MAV_MSG_COUNT] = {
#define X_(N, n, id) n_##n,
    VIGIL_MAV_MESSAGES(X_)
#undef X_
};

static size_t msg_index(const struct vigil_mav_msg *m)
{
    if (m == NULL || m < vigil_mav_msgs || m >= vigil_mav_msgs + VIGIL_MAV_MSG_COUNT) {
        return VIGIL_MAV_MSG_COUNT;
    }
    return (size_t)(m - vigil_mav_msgs);
}

const char *vigil_mav_msg_name(const struct vigil_mav_msg *m)
{
    size_t i = msg_index(m);
    return i < VIGIL_MAV_MSG_COUNT ? msg_name[i] : NULL;
}

const char *vigil_mav_field_name(const struct vigil_mav_msg *m, unsigned i)
{
    size_t k = msg_index(m);
    if (k >= VIGIL_MAV_MSG_COUNT || i >= vigil_mav_msgs[k].nfields) {
        return NULL;
    }
    return field_names[k][i];
}

const char *vigil_mav_type_name(unsigned type)
{
    static const char *const name[VIGIL_MAV_TYPE_COUNT] = {
        "uint8_t", "int8_t", "char", "uint16_t", "int16_t",
        "uint32_t", "int32_t", "float", "uint64_t", "int64_t"};
    return type < VIGIL_MAV_TYPE_COUNT ? name[type] : NULL;
}

const struct vigil_mav_msg *vigil_mav_msg_by_name(const char *name)
{
    if (name == NULL) {
        return NULL;
    }
    for (size_t i = 0; i < VIGIL_MAV_MSG_COUNT; i++) {
        if (strcmp(name, msg_name[i]) == 0) {
            return &vigil_mav_msgs[i];
        }
    }
    return NULL;
}
