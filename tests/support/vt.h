/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tests/support/vt.h - what every Vigil test suite includes first.
 *
 * CMocka needs stdarg/stddef/setjmp before its header. Suites run unchanged
 * on the host and on the Cortex-M4 target, so they use no files, no fork and
 * no wall clock; randomness comes from seeded vigil_rng streams.
 */
#ifndef VIGIL_VT_H
#define VIGIL_VT_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <cmocka.h>

/* assert that |a - b| <= tol for floats, with a readable failure message */
#define assert_near(a, b, tol)                                                    \
    do {                                                                          \
        double vt_a_ = (double)(a), vt_b_ = (double)(b), vt_t_ = (double)(tol);   \
        if (!(fabs(vt_a_ - vt_b_) <= vt_t_)) {                                    \
            fail_msg("%s = %.9g, expected %s = %.9g within %.3g", #a, vt_a_, #b,  \
                     vt_b_, vt_t_);                                               \
        }                                                                         \
    } while (0)

#endif
