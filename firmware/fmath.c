/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Float sine and arc tangent (vigil/fmath.h).
 *
 * sin: x in [-3 pi/2, 3 pi/2] is folded to [-pi/2, pi/2] by
 * sin(x) = sin(pi - x) (sin(-pi - x) below -pi/2); there sin(x) = x + x^3 P(x^2),
 * P of degree 3 fitted by weighted least squares on Chebyshev points of
 * [0, (pi/2)^2] (error of the fit: 5e-9, under float's rounding).
 *
 * cos and tan come from the sine: cos(x) = sin(pi/2 - |x|) up to pi and
 * sin(|x| - 3 pi/2) beyond, the constants split in two floats so that the
 * subtraction (exact there, by Sterbenz's lemma) loses nothing;
 * tan(x) = sin(x) / cos(x), whose relative error stays that of the two
 * (cos near pi/2 is a small argument of the sine, accurate relative to it).
 *
 * atan2: the ratio a = min(|x|, |y|) / max(|x|, |y|) in [0, 1]; above
 * tan(pi/8) it becomes (a - 1) / (a + 1) and pi/4 is added, so the
 * polynomial atan(a) = a + a^3 Q(a^2) (degree 3, fitted the same way on
 * [0, tan^2(pi/8)], error 5.4e-9) only sees |a| <= 0.415; the octant
 * (which of |x|, |y| is larger, the signs) gives the angle.
 *
 * tools/scripts/fmath-fit.py computes both fits and prints their errors.
 */
#include <math.h>
#include "vigil/fmath.h"

/* pi = PI_HI + PI_LO: PI_HI the nearest float (above pi), PI_LO < 0 */
#define PI_HI 3.14159274101257324f
#define PI_LO -8.74227766e-8f
#define HALF_PI 1.57079637f
/* pi/2 = HALF_PI + HALF_PI_LO, 3 pi/2 = THREE_HALF_PI + THREE_HALF_PI_LO */
#define HALF_PI_LO -4.37113901e-8f
#define THREE_HALF_PI_LO -1.19248806e-8f
#define TWO_PI 6.28318548f
#define QUARTER_PI 0.785398163f
#define THREE_HALF_PI 4.71238898f
#define TAN_PI_8 0.414213562f

float vigil_sinf(float x)
{
    if (!(fabsf(x) <= THREE_HALF_PI)) {
        return NAN;
    }
    if (x > HALF_PI) {
        x = (PI_HI - x) + PI_LO;
    } else if (x < -HALF_PI) {
        x = (-PI_HI - x) - PI_LO;
    }
    const float t = x * x;
    const float p = ((2.599278020e-06f * t - 1.980620192e-04f) * t + 8.333010325e-03f) * t -
                    1.666665673e-01f;
    return x + x * t * p;
}

float vigil_cosf(float x)
{
    const float a = fabsf(x);
    if (!(a <= TWO_PI)) {
        return NAN;
    }
    if (a <= PI_HI) {
        return vigil_sinf((HALF_PI - a) + HALF_PI_LO);
    }
    return vigil_sinf((a - THREE_HALF_PI) - THREE_HALF_PI_LO);
}

float vigil_tanf(float x)
{
    if (!(fabsf(x) < HALF_PI)) {
        return NAN;
    }
    return vigil_sinf(x) / vigil_cosf(x);
}

float vigil_atan2f(float y, float x)
{
    if (isnan(x) || isnan(y)) {
        return x + y;
    }
    const float ax = fabsf(x), ay = fabsf(y);
    const float hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
    /* lo == hi: both infinite (the ratio is 1), or both 0 (the angle 0) */
    float a = lo < hi ? lo / hi : (hi > 0.0f ? 1.0f : 0.0f), r = 0.0f;
    if (a > TAN_PI_8) {
        a = (a - 1.0f) / (a + 1.0f);
        r = QUARTER_PI;
    }
    const float t = a * a;
    const float q = ((7.882428335e-02f * t - 1.381710883e-01f) * t + 1.997103619e-01f) * t -
                    3.333272682e-01f;
    r += a + a * t * q;
    if (ay > ax) {
        r = HALF_PI - r;
    }
    if (x < 0.0f) {
        r = PI_HI - r;
    }
    return y < 0.0f ? -r : r;
}
