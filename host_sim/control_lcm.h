/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/control_lcm.h - the control messages on the wire (control.h,
 * lockstep.h): each is published as its LCM encoding, with, under
 * --control-key, its tag (SipHash-2-4 over the encoding with the tag field
 * zero; the tag is the last field of every type, so the receiver checks it
 * over the bytes it got with their last 8 zeroed, without re-encoding).
 *
 * Every type's dynamic counts come first, right after LCM's 8-byte type
 * hash. A receiver reads them, requires each in 0 .. the message's size
 * and the size LCM's encoding gives for them equal to the bytes received,
 * and only then decodes: a forged count can never make the decoder
 * allocate more than the message holds. The messages are bounded by
 * CTL_MSG_MAX.
 */
#ifndef HOST_SIM_CONTROL_LCM_H
#define HOST_SIM_CONTROL_LCM_H
#include <stddef.h>
#include <stdio.h>
#include <stdint.h>
#include <lcm/lcm.h>

#include "control.h"
#include "vigil_clock_t.h"
#include "vigil_done_t.h"
#include "vigil_hello_t.h"
#include "vigil_rx_t.h"

/* The largest control message either side sends or takes: the udpm
 * URL's receive buffer (recv_buf_size=4194304 in netns.sh and the tests),
 * so that one whole message fits the kernel's queue of a receiver that is
 * busy stepping; well under LCM's own limits (1.3: 65535 fragments of
 * 1423 bytes sent, LCM_MAX_MESSAGE_SIZE = 256 MiB and 16 MiB of fragments
 * being reassembled received). */
#define CTL_MSG_MAX (4 << 20)

/* A growable encoding buffer. */
struct ctl_buf {
    uint8_t *p;
    size_t cap;
};
void ctl_buf_free(struct ctl_buf *b);

/* Publish m on chan: encoded with tag 0, tagged under k when it is on
 * (m->tag is set too). Returns 0, -1 when the message is over
 * CTL_MSG_MAX or does not encode, -2 when LCM could not send it (the
 * network: a link down). */
int ctl_pub_clock(lcm_t *lcm, const char *chan, const struct ctl_key *k, vigil_clock_t *m,
                  struct ctl_buf *b);
int ctl_pub_done(lcm_t *lcm, const char *chan, const struct ctl_key *k, vigil_done_t *m,
                 struct ctl_buf *b);
int ctl_pub_hello(lcm_t *lcm, const char *chan, const struct ctl_key *k, vigil_hello_t *m,
                  struct ctl_buf *b);
int ctl_pub_rx(lcm_t *lcm, const char *chan, const struct ctl_key *k, vigil_rx_t *m,
               struct ctl_buf *b);

/* Decode a received message into out after the checks above (under a key
 * the tag is checked first). Returns 1 (decoded), 0 (the tag is wrong) or
 * -1 (malformed: counts that do not match the size, or not this type);
 * only 1 decodes, and the message is then freed with
 * vigil_*_t_decode_cleanup(out). */
int ctl_dec_clock(const lcm_recv_buf_t *rb, const struct ctl_key *k, vigil_clock_t *out,
                  struct ctl_buf *scratch);
int ctl_dec_done(const lcm_recv_buf_t *rb, const struct ctl_key *k, vigil_done_t *out,
                 struct ctl_buf *scratch);
int ctl_dec_hello(const lcm_recv_buf_t *rb, const struct ctl_key *k, vigil_hello_t *out,
                  struct ctl_buf *scratch);
int ctl_dec_rx(const lcm_recv_buf_t *rb, const struct ctl_key *k, vigil_rx_t *out,
               struct ctl_buf *scratch);

/* The channel of a shard's frames: VIGIL_RX_<nonce, 16 hex digits>. */
void ctl_rx_channel(int64_t nonce, char *out, size_t cap);

/* The encoded size of each control message, from LCM's own size functions,
 * and the largest shard and window CTL_MSG_MAX allows, to f (vigil-node
 * --sizes). 0 or -1. */
int ctl_print_sizes(FILE *f);

#endif
