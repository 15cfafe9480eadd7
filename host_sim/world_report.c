/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * host_sim/world_report.c - the world's own lines of the summary and
 * results.txt: lost nodes and emulators, reboots, refused messages, the
 * tampering medium's counts.
 */
#include <stdio.h>

#include "world.h"
#include "qemu_bridge.h"

void world_report(const struct world *w, FILE *f, FILE *r)
{
    if (w->o.remote || w->n_lost > 0) {
        if (w->o.remote)
            fprintf(f, "\nDistributed run: %d vigil-node(s) lost (silent after %d ms), "
                       "%llu scenario event(s) aimed at a lost UAV\n",
                    w->n_lost, WORLD_NODE_WAIT_MS, (unsigned long long)w->ev_not_applied);
        else
            fprintf(f, "\nEmulated UAVs: %d emulator(s) lost (exited, or silent after %d "
                       "ms), %llu scenario event(s) aimed at a lost UAV\n",
                    w->n_lost, QB_WAIT_MS, (unsigned long long)w->ev_not_applied);
        for (int d = 0; d < w->n_dist; d++) {
            const struct disturbance *ds = &w->dist[d];
            if (!ds->lost)
                continue;
            if (ds->conv >= 0)
                fprintf(f, "  UAV %d lost at t = %.1f s: the team converged %.0f s after\n",
                        ds->uav, ds->t, ds->conv);
            else
                fprintf(f, "  UAV %d lost at t = %.1f s: the team did NOT converge after\n",
                        ds->uav, ds->t);
            fprintf(r, "lost_%d_t = %.1f\n", ds->uav, ds->t);
            if (ds->conv >= 0) /* did not converge: no time, the key is left out */
                fprintf(r, "lost_%d_conv = %.1f\n", ds->uav, ds->conv);
        }
        for (int i = 0; i < w->n; i++)
            if (w->u[i].boot > 0)
                fprintf(f, "  UAV %d booted %u time(s) more (rejoined)\n", w->sc->uav[i].id,
                        (unsigned)w->u[i].boot);
        if (w->o.remote)
            fprintf(f, "  control channel (%s): %llu message(s) to the world refused; by kind, "
                       "and what each node refused, in control.txt\n",
                    w->ckey.on ? "keyed" : "no key", (unsigned long long)world_control_refused(w));
        fprintf(r, "n_lost = %d\nevents_not_applied = %llu\n", w->n_lost,
                (unsigned long long)w->ev_not_applied);
    }
    if (tamper_on(&w->tamper)) {
        const struct tamper_stats *t = &w->tamper.st;
        uint64_t made = t->made[1] + t->made[2] + t->made[3];
        uint64_t acc = t->accepted[1] + t->accepted[2] + t->accepted[3];
        uint64_t layout = t->rej_layout[1] + t->rej_layout[2] + t->rej_layout[3];
        fprintf(f, "\nTampering (valid CRC, %s team): %llu rewritten, %llu forged, %llu "
                   "replayed; accepted %llu (%llu rewritten, %llu forged, %llu replayed), "
                   "rejected %llu (%llu tag, %llu replay, %llu layout, %llu other); "
                   "%llu of the forged frames were INFO claims or resolutions\n",
                w->sc->radio.use_key ? "keyed" : "keyless",
                (unsigned long long)t->made[1], (unsigned long long)t->made[2],
                (unsigned long long)t->made[3], (unsigned long long)acc,
                (unsigned long long)t->accepted[1], (unsigned long long)t->accepted[2],
                (unsigned long long)t->accepted[3], (unsigned long long)(made - acc),
                (unsigned long long)t->rej_auth, (unsigned long long)t->rej_replay,
                (unsigned long long)layout, (unsigned long long)t->rej_other,
                (unsigned long long)t->forged_info);
        fprintf(r, "tamper_made = %llu\ntamper_rewritten = %llu\ntamper_forged = %llu\n"
                   "tamper_replayed = %llu\ntamper_accepted = %llu\n"
                   "tamper_accepted_rewritten = %llu\ntamper_accepted_forged = %llu\n"
                   "tamper_accepted_replayed = %llu\ntamper_rej_auth = %llu\n"
                   "tamper_rej_replay = %llu\ntamper_rej_other = %llu\n",
                (unsigned long long)made, (unsigned long long)t->made[1],
                (unsigned long long)t->made[2], (unsigned long long)t->made[3],
                (unsigned long long)acc, (unsigned long long)t->accepted[1],
                (unsigned long long)t->accepted[2], (unsigned long long)t->accepted[3],
                (unsigned long long)t->rej_auth, (unsigned long long)t->rej_replay,
                (unsigned long long)t->rej_other);
        fprintf(r, "tamper_rej_layout = %llu\ntamper_rej_layout_forged = %llu\n"
                   "tamper_forged_info = %llu\n",
                (unsigned long long)layout, (unsigned long long)t->rej_layout[TAMPER_FORGE],
                (unsigned long long)t->forged_info);
    }
    if (w->ap)
        world_ap_report(w, f, r);
    int reboots = 0;
    for (int i = 0; i < w->n; i++)
        reboots += (int)w->u[i].boot;
    fprintf(r, "reboots = %d\n", reboots);
}
