/* SPDX-License-Identifier: BSD-3-Clause */
/* Hand-written config.h for building CMocka 1.1.5 with arm-none-eabi newlib.
 * newlib has setjmp/longjmp but not sigsetjmp; no clock_gettime, no TLS. */
#ifndef VIGIL_CMOCKA_CONFIG_H
#define VIGIL_CMOCKA_CONFIG_H
#define HAVE_ASSERT_H 1
#define HAVE_INTTYPES_H 1
#define HAVE_MALLOC_H 1
#define HAVE_SETJMP_H 1
#define HAVE_SIGNAL_H 1
#define HAVE_STDARG_H 1
#define HAVE_STDDEF_H 1
#define HAVE_STDINT_H 1
#define HAVE_STDLIB_H 1
#define HAVE_STRING_H 1
#define HAVE_STRINGS_H 1
#define HAVE_SYS_TYPES_H 1
#define HAVE_TIME_H 1
#define HAVE_SIGNAL 1
#define HAVE_STRSIGNAL 1
#define HAVE_MALLOC_H 1
#define HAVE_SNPRINTF 1
#define HAVE_VSNPRINTF 1
#define PRIdS "d"
#endif
