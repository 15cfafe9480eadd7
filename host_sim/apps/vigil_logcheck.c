/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/apps/vigil_logcheck.c - `vigil-logcheck [--lcm URL] [--expect N]
 * [--idle S]`: subscribes to every VIGIL_* channel, decodes each message
 * with the generated types and counts them; exits 0 once at least N
 * messages decoded (or after S s without traffic, then 0 only if every
 * message decoded and N was reached). --count FILE: print the number of
 * events in an LCM log and exit. Used to check that lcm-logplayer
 * replays a run's log into a second process.
 */
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>

#include "vigil_event_t.h"
#include "vigil_frame_t.h"
#include "vigil_pose_t.h"

static long n_ok, n_bad, n_frame, n_pose, n_event;

static void on_any(const lcm_recv_buf_t *rb, const char *chan, void *user)
{
    (void)user;
    int rc = -1;
    if (!strcmp(chan, "VIGIL_TX")) {
        vigil_frame_t m;
        rc = vigil_frame_t_decode(rb->data, 0, (int)rb->data_size, &m);
        if (rc >= 0 && (m.len < 0 || m.len > 255))
            rc = -1;
        n_frame += rc >= 0;
    } else if (!strcmp(chan, "VIGIL_POSE")) {
        vigil_pose_t m;
        rc = vigil_pose_t_decode(rb->data, 0, (int)rb->data_size, &m);
        n_pose += rc >= 0;
    } else if (!strcmp(chan, "VIGIL_EVENT")) {
        vigil_event_t m;
        rc = vigil_event_t_decode(rb->data, 0, (int)rb->data_size, &m);
        n_event += rc >= 0;
    }
    if (rc >= 0)
        n_ok++;
    else
        n_bad++;
}

int main(int argc, char **argv)
{
    const char *url = NULL;
    long expect = 1;
    int idle = 10;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--lcm") && i + 1 < argc)
            url = argv[++i];
        else if (!strcmp(argv[i], "--expect") && i + 1 < argc)
            expect = atol(argv[++i]);
        else if (!strcmp(argv[i], "--count") && i + 1 < argc) {
            lcm_eventlog_t *lg = lcm_eventlog_create(argv[++i], "r");
            if (!lg)
                return 1;
            long n = 0;
            lcm_eventlog_event_t *e;
            while ((e = lcm_eventlog_read_next_event(lg)) != NULL) {
                n++;
                lcm_eventlog_free_event(e);
            }
            lcm_eventlog_destroy(lg);
            printf("%ld\n", n);
            return 0;
        } else if (!strcmp(argv[i], "--idle") && i + 1 < argc)
            idle = atoi(argv[++i]);
        else {
            fprintf(stderr, "usage: vigil-logcheck [--lcm URL] [--expect N] [--idle S]\n");
            return 2;
        }
    }
    lcm_t *lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "vigil-logcheck: lcm_create failed\n");
        return 1;
    }
    lcm_subscription_t *s = lcm_subscribe(lcm, "VIGIL_.*", on_any, NULL);
    lcm_subscription_set_queue_capacity(s, 0);
    printf("vigil-logcheck: ready\n");
    fflush(stdout);
    int fd = lcm_get_fileno(lcm);
    time_t last = time(NULL);
    while (n_ok < expect && time(NULL) - last < idle) {
        struct pollfd p = { fd, POLLIN, 0 };
        if (poll(&p, 1, 200) > 0) {
            lcm_handle(lcm);
            last = time(NULL);
        }
    }
    printf("vigil-logcheck: decoded %ld messages (%ld frames, %ld poses, %ld events), "
           "%ld failed\n", n_ok, n_frame, n_pose, n_event, n_bad);
    lcm_destroy(lcm);
    return (n_bad == 0 && n_ok >= expect) ? 0 : 1;
}
