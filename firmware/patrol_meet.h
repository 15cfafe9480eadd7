/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * patrol_meet.h - internal to the core (not installed): the division step
 * of the patrol module without the validation, for the agent, which has
 * validated the view at its boundary (vigil_beacon_decode checks every
 * field, the agent checks the path length, clamps to its own L and refuses
 * its own id). Everyone else calls vigil_patrol_contact().
 */
#ifndef VIGIL_PATROL_MEET_H
#define VIGIL_PATROL_MEET_H

#include "vigil/patrol.h"

/* vigil_patrol_contact() after its checks. Precondition: *peer passes
 * them (asserted where cheap: the ids and the segment order). Returns 1 if
 * the segment was divided, 0 for an information-only contact. */
int vigil_patrol_meet(struct vigil_patrol *p, const struct vigil_patrol_view *peer);

#endif
