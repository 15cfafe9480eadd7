/* SPDX-License-Identifier: BSD-3-Clause */
#include "vigil/err.h"

const char *vigil_strerror(int err)
{
    switch (err) {
    case VIGIL_OK: return "ok";
    case VIGIL_ERR_INVAL: return "invalid argument";
    case VIGIL_ERR_RANGE: return "value out of range";
    case VIGIL_ERR_NOSPC: return "buffer or table too small";
    case VIGIL_ERR_LIMIT: return "compile-time limit exceeded";
    case VIGIL_ERR_TRUNC: return "frame truncated";
    case VIGIL_ERR_TOOBIG: return "frame too long";
    case VIGIL_ERR_VERSION: return "unknown wire version";
    case VIGIL_ERR_KIND: return "unknown frame kind";
    case VIGIL_ERR_CRC: return "checksum mismatch";
    case VIGIL_ERR_AUTH: return "authentication failed";
    case VIGIL_ERR_REPLAY: return "replayed or stale frame";
    case VIGIL_ERR_NONFINITE: return "non-finite number";
    case VIGIL_ERR_ID: return "bad id";
    case VIGIL_ERR_INFEASIBLE: return "no feasible solution";
    case VIGIL_ERR_STATE: return "invalid in current state";
    case VIGIL_ERR_LENGTH: return "payload length wrong for kind";
    case VIGIL_ERR_MISMATCH: return "teammate built with other limits";
    case VIGIL_ERR_UNSIGNED: return "signature missing";
    case VIGIL_ERR_STALE: return "timestamp too old";
    case VIGIL_ERR_FLAGS: return "unknown frame flag";
    case VIGIL_ERR_EOF: return "input ended inside a frame";
    case VIGIL_ERR_POLY_FEW: return "polygon has fewer than 3 vertices";
    case VIGIL_ERR_POLY_DUP: return "polygon has duplicate vertices";
    case VIGIL_ERR_POLY_SELF: return "polygon is self-intersecting";
    case VIGIL_ERR_POLY_AREA: return "polygon has zero area";
    default: return "unknown error";
    }
}
