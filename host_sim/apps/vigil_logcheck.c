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
#include "vigil/version.h"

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

/* The usage on f, then exit: --help to stdout (0), a wrong command line
 * to stderr after the message naming what is wrong (2). */
static void usage(FILE *f, int status)
{
    fprintf(f, "usage: vigil-logcheck [--lcm URL] [--expect N] [--idle S]\n"
               "       vigil-logcheck --count FILE\n"
               "       vigil-logcheck --help | --version\n"
               "  --lcm URL     the LCM provider to listen on (default LCM_DEFAULT_URL)\n"
               "  --expect N    exit 0 once N messages decoded (default 1)\n"
               "  --idle S      give up after S s without traffic (default 10)\n"
               "  --count FILE  print the number of events in an LCM log\n");
    exit(status);
}

/* An integer in [lo, hi], or a usage error naming the option. */
static long int_arg(const char *opt, const char *s, long lo, long hi)
{
    char *e;
    long v = strtol(s, &e, 10);
    if (*s == '\0' || *e != '\0' || v < lo || v > hi) {
        fprintf(stderr, "vigil-logcheck: %s '%s': expected an integer in %ld .. %ld\n", opt, s,
                lo, hi);
        usage(stderr, 2);
    }
    return v;
}

static int count_events(const char *file)
{
    lcm_eventlog_t *lg = lcm_eventlog_create(file, "r");
    if (!lg) {
        fprintf(stderr, "vigil-logcheck: %s: cannot read the LCM log\n", file);
        return 1;
    }
    long n = 0;
    lcm_eventlog_event_t *e;
    while ((e = lcm_eventlog_read_next_event(lg)) != NULL) {
        n++;
        lcm_eventlog_free_event(e);
    }
    lcm_eventlog_destroy(lg);
    printf("%ld\n", n);
    return 0;
}

int main(int argc, char **argv)
{
    const char *url = NULL, *count = NULL;
    long expect = 1;
    int idle = 10;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int has = i + 1 < argc;
        if (!strcmp(a, "--help") || !strcmp(a, "-h"))
            usage(stdout, 0);
        else if (!strcmp(a, "--version")) {
            printf("vigil-logcheck %s\n", VIGIL_VERSION_STRING);
            return 0;
        } else if (!strcmp(a, "--lcm") && has)
            url = argv[++i];
        else if (!strcmp(a, "--expect") && has)
            expect = int_arg(a, argv[++i], 0, 1000000000L);
        else if (!strcmp(a, "--idle") && has)
            idle = (int)int_arg(a, argv[++i], 1, 86400);
        else if (!strcmp(a, "--count") && has)
            count = argv[++i];
        else {
            if (!strcmp(a, "--lcm") || !strcmp(a, "--expect") || !strcmp(a, "--idle") ||
                !strcmp(a, "--count"))
                fprintf(stderr, "vigil-logcheck: option '%s' needs a value\n", a);
            else if (a[0] == '-')
                fprintf(stderr, "vigil-logcheck: unknown option '%s'\n", a);
            else
                fprintf(stderr, "vigil-logcheck: '%s': no arguments but options\n", a);
            usage(stderr, 2);
        }
    }
    if (count)
        return count_events(count);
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
