/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * geo.c - WGS-84 latitude and longitude to the mission frame (geo.h).
 *
 * For a point P (phi, lam) and home H (phi0, lam0) on the ellipsoid, with
 * N(phi) = a / w, w = sqrt(1 - e^2 sin^2 phi), the ECEF difference P - H
 * turned into east and north at H gives exactly
 *
 *   x = N cos(phi) sin(dlam)
 *   y = N [sin(dphi) + 2 sin(phi0) cos(phi) sin^2(dlam / 2)]
 *       - e^2 cos(phi0) [N sin(phi) - N0 sin(phi0)]
 *
 *   N sin(phi) - N0 sin(phi0) = (N - N0) sin(phi) + N0 ds,
 *   ds = sin(phi) - sin(phi0) = cos(phi0) sin(dphi) - sin(phi0) (1 - cos(dphi)),
 *   N - N0 = N N0 e^2 ds (sin(phi) + sin(phi0)) / (a (w0 + w)),
 *
 * where dphi and dlam come from the int32 differences alone, so no term
 * is a difference of two large numbers. Derivation: docs/design/geo.md.
 */
#include <math.h>
#include <stddef.h>
#include "vigil/fmath.h"
#include "vigil/geo.h"

#define GEO_A 6378137.0f           /* WGS-84 semi-major axis, m */
#define GEO_E2 6.69437999014e-3f   /* WGS-84 first eccentricity squared */
#define GEO_RAD_E7 1.74532925199e-9f /* pi / 180 * 1e-7: rad per degE7 */

static int bad_latlon(int32_t lat_e7, int32_t lon_e7)
{
    return lat_e7 < -900000000 || lat_e7 > 900000000 || lon_e7 < -1800000000 ||
           lon_e7 > 1800000000;
}

int vigil_geo_home(struct vigil_geo_home *h, int32_t lat_e7, int32_t lon_e7)
{
    if (h == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (bad_latlon(lat_e7, lon_e7)) {
        return VIGIL_ERR_RANGE;
    }
    /* both as sines of exact ints: cos(lat) as the sine of the
     * colatitude, so that near a pole, where it is small, it keeps its
     * digits */
    const int32_t alat = lat_e7 < 0 ? -lat_e7 : lat_e7;
    const float s0 = vigil_sinf((float)alat * GEO_RAD_E7);
    h->lat_e7 = lat_e7;
    h->lon_e7 = lon_e7;
    h->c0 = vigil_sinf((float)(900000000 - alat) * GEO_RAD_E7);
    h->s0 = lat_e7 < 0 ? -s0 : s0;
    h->w0 = sqrtf(1.0f - GEO_E2 * h->s0 * h->s0);
    h->n0 = GEO_A / h->w0;
    return VIGIL_OK;
}

int vigil_geo_local(const struct vigil_geo_home *h, int32_t lat_e7, int32_t lon_e7,
                    float *x, float *y)
{
    if (h == NULL || x == NULL || y == NULL) {
        return VIGIL_ERR_INVAL;
    }
    if (bad_latlon(lat_e7, lon_e7)) {
        return VIGIL_ERR_RANGE;
    }
    int64_t dla = (int64_t)lat_e7 - h->lat_e7, dlo = (int64_t)lon_e7 - h->lon_e7;
    if (dlo > 1800000000) {
        dlo -= 3600000000;
    } else if (dlo < -1800000000) {
        dlo += 3600000000;
    }
    /* both within +-1.8e9 now: int32 converts to float in one instruction */
    const float dphi = (float)(int32_t)dla * GEO_RAD_E7, dlam = (float)(int32_t)dlo * GEO_RAD_E7;
    /* sin and cos of phi = phi0 + dphi by the addition formulas, and
     * ds = sin(phi) - sin(phi0), none of them a difference of near-equal
     * numbers (1 - cos(dphi) = 2 sin^2(dphi / 2)) */
    const float sd = vigil_sinf(dphi), hd = vigil_sinf(0.5f * dphi), vd = 2.0f * hd * hd;
    const float ds = h->c0 * sd - h->s0 * vd;
    const float s = h->s0 + ds, c = h->c0 - h->c0 * vd - h->s0 * sd;
    const float w = sqrtf(1.0f - GEO_E2 * s * s), n = GEO_A / w;
    const float dn = n * h->n0 * GEO_E2 * ds * (s + h->s0) / (GEO_A * (h->w0 + w));
    const float hl = vigil_sinf(0.5f * dlam);
    const float ex = n * c * vigil_sinf(dlam);
    const float ny = n * (sd + 2.0f * h->s0 * c * hl * hl) - GEO_E2 * h->c0 * (dn * s + h->n0 * ds);
    if (!(ex * ex + ny * ny <= VIGIL_GEO_RANGE_M * VIGIL_GEO_RANGE_M)) {
        return VIGIL_ERR_RANGE;
    }
    *x = ex;
    *y = ny;
    return VIGIL_OK;
}
