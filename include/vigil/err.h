/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/err.h - error codes shared by every module of the core.
 *
 * Every fallible function returns an int: 0 (VIGIL_OK) or a positive count on
 * success, a negative vigil_err on failure. Functions that parse outside input
 * (frames, configs, maps) leave all caller state untouched when they fail.
 */
#ifndef VIGIL_ERR_H
#define VIGIL_ERR_H

#ifdef __cplusplus
extern "C" {
#endif

enum vigil_err {
    VIGIL_OK = 0,
    VIGIL_ERR_INVAL = -1,     /* bad argument (NULL, out of domain)          */
    VIGIL_ERR_RANGE = -2,     /* a field is outside its documented range     */
    VIGIL_ERR_NOSPC = -3,     /* caller buffer or table too small            */
    VIGIL_ERR_LIMIT = -4,     /* input exceeds a compile-time limit          */
    VIGIL_ERR_TRUNC = -5,     /* frame shorter than its header says          */
    VIGIL_ERR_TOOBIG = -6,    /* frame longer than VIGIL_FRAME_MAX / header  */
    VIGIL_ERR_VERSION = -7,   /* unknown wire version                        */
    VIGIL_ERR_KIND = -8,      /* unknown frame kind                          */
    VIGIL_ERR_CRC = -9,       /* integrity check failed                      */
    VIGIL_ERR_AUTH = -10,     /* MAC missing, forged or tampered             */
    VIGIL_ERR_REPLAY = -11,   /* sequence number already seen / too old      */
    VIGIL_ERR_NONFINITE = -12,/* NaN or infinity where a number was expected */
    VIGIL_ERR_ID = -13,       /* bad or reserved id (e.g. own id, 0)         */
    VIGIL_ERR_INFEASIBLE = -14,/* no solution (area fully blocked, c = 0)    */
    VIGIL_ERR_STATE = -15,    /* call not valid in the current state         */
    VIGIL_ERR_LENGTH = -16,   /* payload length wrong for its kind           */
    VIGIL_ERR_MISMATCH = -17, /* teammate built with other limits / version  */
    VIGIL_ERR_UNSIGNED = -18, /* signature required (key set) but absent     */
    VIGIL_ERR_STALE = -19,    /* signing timestamp too far behind the clock  */
    VIGIL_ERR_FLAGS = -20,    /* a frame sets a flag this build does not know */
    VIGIL_ERR_EOF = -21,      /* the input ended inside a frame              */
    /* polygon input (poly); numbered from -24 to leave room below */
    VIGIL_ERR_POLY_FEW = -24, /* polygon with fewer than 3 vertices          */
    VIGIL_ERR_POLY_DUP = -25, /* two vertices of a polygon coincide          */
    VIGIL_ERR_POLY_SELF = -26,/* polygon edges cross or touch (not simple)   */
    VIGIL_ERR_POLY_AREA = -27 /* polygon of (near) zero area                 */
};

/* Short, static, human-readable name of an error code ("frame truncated").
 * Never NULL; unknown codes give "unknown error". */
const char *vigil_strerror(int err);

#ifdef __cplusplus
}
#endif

#endif
