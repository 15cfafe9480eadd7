/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/fmath.h - the two float functions the MAVLink side needs, small
 * enough for the companion's flash budget: a sine for the home's
 * latitude and the small angles of vigil/geo.h, and a two-argument arc
 * tangent for the setpoint's yaw. Each is a short polynomial after range
 * reduction (firmware/fmath.c); both give the same bits on every
 * IEEE-754 target (no fused multiply-add, no libm).
 *
 * Accuracy (tests/core/test_fmath.c, against libm's double functions):
 * vigil_sinf within 1.5e-7 absolute on [-3 pi/2, 3 pi/2] and 3e-7 relative
 * on [-pi, pi];
 * vigil_atan2f within 3e-7 rad (1.7e-5 degrees) everywhere. The suite
 * prints the worst errors it meets.
 */
#ifndef VIGIL_FMATH_H
#define VIGIL_FMATH_H

#ifdef __cplusplus
extern "C" {
#endif

/* sin(x) for |x| <= 3 pi / 2 (the angles of geo.c are within pi); NaN
 * beyond it and for NaN. */
float vigil_sinf(float x);

/* atan2(y, x) in [-pi, pi]: the angle of (x, y) from the +x axis. 0 for
 * (0, 0); NaN when either is NaN. */
float vigil_atan2f(float y, float x);

#ifdef __cplusplus
}
#endif

#endif
