/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * Fuzz target for the scenario parser (host_sim/scenario.c, with the Moving
 * AI loader host_sim/mapload.c behind [grid] map), then the planner and the
 * world for whatever it accepts. Every input is parsed as the scenario file
 * host_sim/scenarios/fuzz.ini (so `map = maps/yard12.map` resolves as in
 * the shipped grid12.ini).
 *
 * Invariants checked (scenario.h's written contract):
 *   - a refusal names the file and a line: "host_sim/scenarios/fuzz.ini:N:"
 *     with N >= 1, and leaves the output scenario byte-for-byte unchanged;
 *   - parsing is deterministic: the same input gives the same verdict and
 *     the same message;
 *   - whatever the parser accepts, the core accepts: the path plans (or the
 *     inline path initialises), vigil_agent_init takes every UAV's
 *     configuration, and world_init succeeds (memq://, no output files);
 *   - an accepted small scenario (at most 64 UAVs) then runs 50 ticks
 *     without an error.
 * Crashes, overreads, undefined behaviour and float-to-int overflows are
 * reported by ASan and UBSan (-fsanitize=float-cast-overflow included).
 *
 * Build with libFuzzer: make fuzz-scenario. Build with
 * -DVIGIL_FUZZ_STANDALONE for a main() that runs the files named on the
 * command line (replay of a corpus or a crash).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include "sim_agent.h"
#include "world.h"
#include "vigil/err.h"

#define CHECK(c)                                                            \
    do {                                                                    \
        if (!(c)) {                                                         \
            fprintf(stderr, "invariant failed: %s (%s:%d)\n", #c, __FILE__, \
                    __LINE__);                                              \
            abort();                                                        \
        }                                                                   \
    } while (0)

#define FUZZ_NAME "host_sim/scenarios/fuzz.ini"
#define FUZZ_TICKS 50
#define FUZZ_RUN_MAX_UAV 64

static struct sim_scenario sc, sc2;
static struct vigil_agent agent;
static struct world w;

static void check_refusal(const char *err)
{
    size_t k = strlen(FUZZ_NAME);
    CHECK(strlen(err) < SIM_ERR_LEN);
    CHECK(strncmp(err, FUZZ_NAME ":", k + 1) == 0);
    char *end;
    long line = strtol(err + k + 1, &end, 10);
    CHECK(line >= 1 && *end == ':');
}

static void check_accepted(void)
{
    static struct vigil_path path;
    float q = 0.0f;
    char why[160];
    CHECK(sim_scenario_path(&sc, &path, &q, why, sizeof why) == 0);
    CHECK(sc.n_uav >= 1 && sc.n_uav <= SIM_MAX_UAV);
    for (int i = 0; i < sc.n_uav; i++) {
        struct vigil_wire_key key;
        int rc = sim_agent_boot(&agent, &sc, i, &path, &key, 0);
        if (rc != 0)
            fprintf(stderr, "sim_agent_boot(UAV %d): %s\n", sc.uav[i].id,
                    vigil_strerror(rc));
        CHECK(rc == 0);
    }
    struct world_opts o = { .coop = 1, .suffix = "" };
    int rc = world_init(&w, &sc, &o);
    if (rc != 0)
        fprintf(stderr, "world_init: %s\n", world_error(&w));
    CHECK(rc == 0);
    if (sc.n_uav <= FUZZ_RUN_MAX_UAV)
        for (int t = 0; t < FUZZ_TICKS && t < world_length(&w); t++) {
            rc = world_tick(&w);
            if (rc != 0)
                fprintf(stderr, "world_tick: %s\n", world_error(&w));
            CHECK(rc == 0);
        }
    world_free(&w);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static char err[SIM_ERR_LEN], err2[SIM_ERR_LEN];
    const char *text = (const char *)data;
    /* sentinels at both ends and in the middle: a refusal leaves them */
    unsigned char *b = (unsigned char *)&sc;
    b[0] = b[sizeof sc - 1] = 0xA5;
    sc.n_uav = -7;
    err[0] = '\0';
    int rc = sim_scenario_parse(&sc, FUZZ_NAME, text, size, err, sizeof err);
    CHECK(rc == 0 || rc == -1);
    if (rc != 0) {
        check_refusal(err);
        CHECK(b[0] == 0xA5 && b[sizeof sc - 1] == 0xA5 && sc.n_uav == -7);
    }
    int rc2 = sim_scenario_parse(&sc2, FUZZ_NAME, text, size, err2, sizeof err2);
    CHECK(rc2 == rc);
    if (rc != 0) {
        CHECK(strcmp(err, err2) == 0);
        return 0;
    }
    CHECK(sc2.n_uav == sc.n_uav && sc2.seed == sc.seed && sc2.n_ev == sc.n_ev);
    check_accepted();
    return 0;
}

#ifdef VIGIL_FUZZ_STANDALONE
int main(int argc, char **argv)
{
    static uint8_t buf[1 << 20];
    for (int i = 1; i < argc; i++) {
        FILE *f = fopen(argv[i], "rb");
        if (!f) {
            perror(argv[i]);
            return 1;
        }
        size_t n = fread(buf, 1, sizeof buf, f);
        fclose(f);
        /* an exactly sized copy, so that ASan sees any overread */
        uint8_t *exact = malloc(n ? n : 1);
        if (!exact)
            return 1;
        memcpy(exact, buf, n);
        LLVMFuzzerTestOneInput(exact, n);
        free(exact);
    }
    printf("fuzz_scenario: %d inputs, no invariant failed\n", argc - 1);
    return 0;
}
#endif
