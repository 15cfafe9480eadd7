/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/control_lcm.h - the tag of each control message (control.h):
 * SipHash-2-4 under the run's key over the message's LCM encoding with its
 * tag field zero. LCM's encoding is fixed (big-endian, fixed-size arrays),
 * so both sides compute it from the decoded message.
 */
#ifndef HOST_SIM_CONTROL_LCM_H
#define HOST_SIM_CONTROL_LCM_H
#include <stdint.h>

#include "control.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_hello_t.h"
#include "vigil_netframe_t.h"

#define CTL_ENC_MAX 8192 /* > the largest encoded control message */

#define CTL_TAG_FN(name, T)                                                        \
    static inline int64_t name(const struct ctl_key *k, const T *m)               \
    {                                                                              \
        static T c;                                                                \
        static uint8_t buf[CTL_ENC_MAX];                                           \
        c = *m;                                                                    \
        c.tag = 0;                                                                 \
        int n = T##_encode(buf, 0, (int)sizeof buf, &c);                           \
        return n > 0 ? ctl_tag(k, buf, (size_t)n) : 0;                             \
    }

CTL_TAG_FN(ctl_tag_clock, vigil_clock_t)
CTL_TAG_FN(ctl_tag_done, vigil_done_t)
CTL_TAG_FN(ctl_tag_hello, vigil_hello_t)
CTL_TAG_FN(ctl_tag_netframe, vigil_netframe_t)

/* 1 when the message may be taken: no key, or its tag is right. */
#define CTL_TAG_OK(key, fn, m) (!(key)->on || (m)->tag == fn((key), (m)))

#endif
