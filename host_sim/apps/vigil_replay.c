/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/apps/vigil_replay.c - `vigil-replay DIR [--out FILE] [--quiet]`:
 * replay.html of an existing output folder of vigil-sim (the page the run
 * writes itself unless [output] replay = 0 or --no-replay; docs/replay.md).
 */
#include <stdio.h>
#include <string.h>

#include "replay/replay.h"
#include "vigil/version.h"

static void usage(FILE *f)
{
    fprintf(f, "usage: vigil-replay DIR [--out FILE] [--quiet]\n"
               "       vigil-replay --help | --version\n"
               "Writes DIR/replay.html (or FILE) from the output folder DIR of a vigil-sim run.\n");
}

int main(int argc, char **argv)
{
    const char *dir = NULL, *out = NULL;
    int quiet = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--version")) {
            printf("vigil-replay %s\n", VIGIL_VERSION_STRING);
            return 0;
        } else if (!strcmp(argv[i], "--out")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "vigil-replay: option '--out' needs a value\n");
                usage(stderr);
                return 2;
            }
            out = argv[++i];
        } else if (!strcmp(argv[i], "--quiet")) {
            quiet = 1;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "vigil-replay: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else if (dir) {
            fprintf(stderr, "vigil-replay: '%s': one folder only (already given: %s)\n",
                    argv[i], dir);
            usage(stderr);
            return 2;
        } else {
            dir = argv[i];
        }
    }
    if (!dir) {
        fprintf(stderr, "vigil-replay: no output folder given\n");
        usage(stderr);
        return 2;
    }
    char def[1024];
    if (!out) { /* replaced only once the new page is complete */
        snprintf(def, sizeof def, "%s/replay.html", dir);
        out = def;
    }
    struct replay_info in;
    if (replay_write(dir, out, "vigil-replay", &in) != 0)
        return 1;
    if (!quiet)
        printf("%s: %d UAVs, %ld events, %ld of %ld samples (one in %ld, and one at each "
               "event), %ld bytes\n", out, in.n_uav, in.n_events, in.frames, in.samples,
               in.every, in.bytes);
    return 0;
}
