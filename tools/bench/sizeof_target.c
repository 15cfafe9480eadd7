/* SPDX-License-Identifier: BSD-3-Clause */
/* Sizes of the core's public state structs as the target compiler lays
 * them out. Each array below has exactly the size of one struct; the size
 * report reads them back with nm -S. Compiled for Cortex-M4, never run. */
#include "vigil/agent.h"
#include "vigil/grid.h"
#include "vigil/info.h"
#include "vigil/mavlink.h"
#include "vigil/path.h"
#include "vigil/patrol.h"
#include "vigil/plan.h"
#include "vigil/wire.h"

#define SZ(name, type) char vigil_sizeof_##name[sizeof(type)]
SZ(agent, struct vigil_agent);
SZ(patrol, struct vigil_patrol);
SZ(path, struct vigil_path);
SZ(info, struct vigil_info);
SZ(replay, struct vigil_replay);
SZ(plan_ws, struct vigil_plan_ws);
SZ(poly_ws, struct vigil_poly_ws); /* polygon planner */
SZ(grid, struct vigil_grid);
SZ(grid_ws, struct vigil_grid_ws);
SZ(mav_rx, struct vigil_mav_rx);
SZ(mav_sign, struct vigil_mav_sign);
SZ(mav_stream, struct vigil_mav_stream);
