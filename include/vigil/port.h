/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/port.h - the few compiler and platform hooks the core uses.
 *
 * Override any of these with -D on the command line or in a header included
 * before the core (for example, route VIGIL_ASSERT_FAIL to your flight
 * firmware's fault handler). Asserts guard programming errors only: every
 * input from outside (frames, configs) is validated and gets an error code.
 *
 * The rule for pointer arguments, the same in every module: a pointer a
 * function needs is never dereferenced unchecked. A function that returns
 * an error code returns VIGIL_ERR_INVAL for a NULL one (and changes
 * nothing); a function that has no error to return (an accessor, a void
 * function, a pure computation) stops at VIGIL_ASSERT, as littlefs does
 * with LFS_ASSERT. Pointers documented as optional (a key, a table) may be
 * NULL and say what NULL means.
 */
#ifndef VIGIL_PORT_H
#define VIGIL_PORT_H

#ifdef __cplusplus
extern "C" {
#endif

#ifndef VIGIL_ASSERT_FAIL
#define VIGIL_ASSERT_FAIL() __builtin_trap()
#endif

#ifndef VIGIL_ASSERT
#define VIGIL_ASSERT(c) do { if (!(c)) { VIGIL_ASSERT_FAIL(); } } while (0)
#endif

/* C99 has no _Static_assert; the negative-array trick works everywhere. */
#define VIGIL_CAT_(a, b) a##b
#define VIGIL_CAT(a, b) VIGIL_CAT_(a, b)
#define VIGIL_STATIC_ASSERT(cond, msg) \
    typedef char VIGIL_CAT(vigil_static_assert_, __LINE__)[(cond) ? 1 : -1]

#if defined(__GNUC__)
#define VIGIL_CHECK __attribute__((warn_unused_result))
#else
#define VIGIL_CHECK
#endif

#ifdef __cplusplus
}
#endif

#endif
