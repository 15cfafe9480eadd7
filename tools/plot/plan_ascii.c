/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * plan_ascii - a planner case drawn in text, for places a PNG cannot go
 * (the README, a terminal on the bench): '#' obstacle, '*' path, ' ' free,
 * one column per half metre and one row per metre, y up.
 *
 *   plan_ascii CASE [paper|merged]
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "plan_cases.h"
#include "vigil/err.h"

#define COLS_MAX 200
#define ROWS_MAX 100

static struct vigil_plan_ws ws;
static struct vigil_path path;
static char pic[ROWS_MAX][COLS_MAX + 1];

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: plan_ascii CASE [paper|merged]\n");
        return 2;
    }
    const struct plan_case *pc = NULL;
    for (size_t k = 0; k < PLAN_N_CASES; k++) {
        if (strcmp(plan_cases[k].name, argv[1]) == 0) {
            pc = &plan_cases[k];
        }
    }
    if (pc == NULL) {
        fprintf(stderr, "plan_ascii: no case '%s'\n", argv[1]);
        return 2;
    }
    uint8_t method = argc > 2 && strcmp(argv[2], "paper") == 0 ? VIGIL_PLAN_PAPER
                                                               : VIGIL_PLAN_MERGED;
    struct plan_rcfg cfg = plan_case_cfg(pc, method);
    struct vigil_plan_stats st;
    int rc = plan_rect(&cfg, &ws, &path, &st);
    if (rc < 0) {
        fprintf(stderr, "plan_ascii: %s: %s\n", pc->name, vigil_plan_why(&ws));
        return 1;
    }
    float w = pc->area.x1 - pc->area.x0, h = pc->area.y1 - pc->area.y0;
    int cols = (int)(2.0f * w) + 1, rows = (int)h + 1;
    if (cols > COLS_MAX || rows > ROWS_MAX) {
        fprintf(stderr, "plan_ascii: %s is too large to draw\n", pc->name);
        return 1;
    }
    for (int r = 0; r < rows; r++) {
        for (int c = 0; c < cols; c++) {
            float x = pc->area.x0 + (float)c * 0.5f, y = pc->area.y0 + (float)r;
            char ch = ' ';
            for (uint16_t k = 0; k < pc->n_obst; k++) {
                const struct vigil_rect *o = &pc->obst[k];
                if (x > o->x0 && x < o->x1 && y > o->y0 && y < o->y1) {
                    ch = '#';
                }
            }
            pic[r][c] = ch;
        }
        pic[r][cols] = '\0';
    }
    float L = vigil_path_length(&path);
    for (float s = 0.0f; s <= L; s += 0.1f) {
        struct vigil_pt q = vigil_path_at(&path, s);
        int c = (int)lroundf((q.x - pc->area.x0) * 2.0f);
        int r = (int)lroundf(q.y - pc->area.y0);
        if (r >= 0 && r < rows && c >= 0 && c < cols) {
            pic[r][c] = '*';
        }
    }
    printf("%s, %s: %u cells, %u turns, L = %.1f m, L_opt = %.1f m, Q = %.3f\n", pc->name,
           method == VIGIL_PLAN_PAPER ? "paper" : "merged", (unsigned)st.cells,
           (unsigned)st.turns, (double)st.length, (double)st.l_opt, (double)st.q);
    for (int r = rows - 1; r >= 0; r--) {
        printf("|%s|\n", pic[r]);
    }
    return 0;
}
