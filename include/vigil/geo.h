/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/geo.h - geodetic positions (WGS-84 latitude and longitude in 1e-7
 * degrees, as MAVLink carries them) to the mission frame about a home
 * position: x east, y north, metres, on the local tangent plane of the
 * ellipsoid at home (the east and north of ENU, for points on the
 * ellipsoid; height is not used).
 *
 * Float only. The inputs are int32 degE7 and only their int differences
 * from home enter the small angles (exact in float up to 1.67 degrees,
 * then within float's relative precision, as the result is);
 * the formulas are the exact ENU ones rearranged so nothing cancels
 * (docs/design/geo.md). Error against a double-precision ECEF reference:
 * tests/core/test_geo.c, within 10 km of home.
 */
#ifndef VIGIL_GEO_H
#define VIGIL_GEO_H

#include <stdint.h>
#include "vigil/config.h"
#include "vigil/err.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Farthest a point may lie from home in the mission frame, m: beyond it
 * the tangent plane no longer stands for the ground (it is 785 m above
 * it at 100 km) and the point is refused. */
#ifndef VIGIL_GEO_RANGE_M
#define VIGIL_GEO_RANGE_M 100000.0f
#endif

/* Home and the factors every conversion about it needs. Internal; set by
 * vigil_geo_home. */
struct vigil_geo_home {
    int32_t lat_e7, lon_e7;
    float s0, c0, w0, n0; /* sine and cosine of the latitude,
                             sqrt(1 - e^2 s0^2), a / w0 */
};

/* Set home. Returns 0, or VIGIL_ERR_INVAL (NULL) / _RANGE (latitude outside
 * +-90 degrees or longitude outside +-180), h untouched on error. */
VIGIL_CHECK int vigil_geo_home(struct vigil_geo_home *h, int32_t lat_e7, int32_t lon_e7);

/* (lat_e7, lon_e7) in the mission frame about h: *x east, *y north, m.
 * The longitude difference wraps across +-180 degrees. Returns 0, or
 * VIGIL_ERR_INVAL (NULL) / _RANGE (latitude outside +-90 degrees,
 * longitude outside +-180, or farther than VIGIL_GEO_RANGE_M from home),
 * *x and *y untouched on error. */
VIGIL_CHECK int vigil_geo_local(const struct vigil_geo_home *h, int32_t lat_e7,
                                int32_t lon_e7, float *x, float *y);

#ifdef __cplusplus
}
#endif

#endif
