/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * vigil/version.h - the release version of Vigil (semantic versioning).
 *
 * It names a release of the sources, the library and the programs; it is
 * not sent on the radio. What teammates compare is the protocol version in
 * the build id (VIGIL_PROTO_VERSION, wire.h) and the wire format version
 * (VIGIL_WIRE_VERSION), each with its own rule for when it changes.
 *
 * While the major version is 0, a minor release may change the API.
 */
#ifndef VIGIL_VERSION_H
#define VIGIL_VERSION_H

#define VIGIL_VERSION_MAJOR 0
#define VIGIL_VERSION_MINOR 4
#define VIGIL_VERSION_PATCH 0

/* "MAJOR.MINOR.PATCH", built from the three numbers above. */
#define VIGIL_VERSION_STR_(x) #x
#define VIGIL_VERSION_XSTR_(x) VIGIL_VERSION_STR_(x)
#define VIGIL_VERSION_STRING                                                  \
    VIGIL_VERSION_XSTR_(VIGIL_VERSION_MAJOR) "." VIGIL_VERSION_XSTR_(        \
        VIGIL_VERSION_MINOR) "." VIGIL_VERSION_XSTR_(VIGIL_VERSION_PATCH)

/* One number that orders releases: MAJOR * 10000 + MINOR * 100 + PATCH
 * (0.4.0 is 400), for #if VIGIL_VERSION >= ... */
#define VIGIL_VERSION                                                         \
    (VIGIL_VERSION_MAJOR * 10000 + VIGIL_VERSION_MINOR * 100 + VIGIL_VERSION_PATCH)

#endif
