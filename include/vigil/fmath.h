/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/fmath.h - the core's own float sine, cosine, tangent and
 * two-argument arc tangent, small enough for the companion's flash budget:
 * the sine for the home's latitude and the small angles of vigil/geo.h,
 * the arc tangent for the setpoint's yaw and the planner's sweep
 * directions, the cosine and sine for its rotations, the tangent for the
 * footprint c(z) = z tan(theta). Each is a short polynomial after range
 * reduction (firmware/fmath.c) and gives the same bits on every IEEE-754
 * target (no fused multiply-add, no libm), so that a path planned on the
 * Cortex-M4 is the path the host plans, bit for bit.
 *
 * Accuracy (tests/core/test_fmath.c, against libm's double functions):
 * vigil_sinf within 1.5e-7 absolute on [-3 pi/2, 3 pi/2] and 3e-7 relative
 * on [-pi, pi]; vigil_cosf within 1.5e-7 absolute on [-2 pi, 2 pi];
 * vigil_tanf within 4e-7 relative on (-pi/2, pi/2);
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

/* cos(x) for |x| <= 2 pi (the planner's rotations go to 3 pi/2); NaN
 * beyond it and for NaN. */
float vigil_cosf(float x);

/* tan(x) for |x| < pi/2 (the float nearest pi/2 lies above it); NaN
 * otherwise. */
float vigil_tanf(float x);

/* atan2(y, x) in [-pi, pi]: the angle of (x, y) from the +x axis. 0 for
 * (0, 0); NaN when either is NaN. */
float vigil_atan2f(float y, float x);

#ifdef __cplusplus
}
#endif

#endif
