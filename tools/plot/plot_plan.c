/* SPDX-License-Identifier: BSD-3-Clause */
/*
 * tools/plot/plot_plan.c - render a coverage plan with gnuplot.
 *
 * Writes DIR/NAME.gp (a gnuplot script) and DIR/NAME.dat (the path); run
 * `cd DIR && gnuplot NAME.gp` to get DIR/NAME.png: area, obstacles (dark),
 * decomposition cells (dashed), the closed path and its start point.
 *
 *   plot_plan DIR NAME CASE METHOD
 *       CASE from tests/support/plan_cases.h (urban6, holes160, ...), METHOD paper
 *       or merged
 *   plot_plan DIR NAME --area X0 Y0 X1 Y1 --z Z --theta T --amax A
 *             [--method paper|merged] [--perimeter] [--obst X0 Y0 X1 Y1]...
 *       any input (what the harness uses for its scenarios)
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vigil/err.h"
#include "vigil/plan.h"
#include "plan_cases.h"
#include "close_checked.h"

static struct vigil_plan_ws ws;
static struct vigil_path path;
static struct vigil_rect obst[VIGIL_PLAN_MAX_OBST + 1];

static int usage(void)
{
    fprintf(stderr,
            "usage: plot_plan DIR NAME CASE paper|merged\n"
            "       plot_plan DIR NAME --area X0 Y0 X1 Y1 --z Z --theta T --amax A\n"
            "                 [--method paper|merged] [--perimeter] [--obst X0 Y0 X1 Y1]...\n");
    return 2;
}

static int parse_method(const char *s, uint8_t *m)
{
    if (strcmp(s, "paper") == 0) {
        *m = VIGIL_PLAN_PAPER;
    } else if (strcmp(s, "merged") == 0) {
        *m = VIGIL_PLAN_MERGED;
    } else {
        fprintf(stderr, "plot_plan: unknown method '%s'\n", s);
        return -1;
    }
    return 0;
}

static int parse_floats(int argc, char **argv, int *i, float *out, int n)
{
    if (*i + n >= argc) {
        fprintf(stderr, "plot_plan: %s needs %d numbers\n", argv[*i], n);
        return -1;
    }
    for (int k = 0; k < n; k++) {
        char *end;
        out[k] = strtof(argv[*i + 1 + k], &end);
        if (*end != '\0') {
            fprintf(stderr, "plot_plan: %s: bad number '%s'\n", argv[*i], argv[*i + 1 + k]);
            return -1;
        }
    }
    *i += n;
    return 0;
}

static int parse_args(int argc, char **argv, struct plan_rcfg *cfg, char *label,
                      size_t label_n)
{
    memset(cfg, 0, sizeof *cfg);
    if (argc == 5 && argv[3][0] != '-') {
        for (size_t k = 0; k < PLAN_N_CASES; k++) {
            if (strcmp(plan_cases[k].name, argv[3]) == 0) {
                uint8_t m;
                if (parse_method(argv[4], &m) != 0) {
                    return -1;
                }
                *cfg = plan_case_cfg(&plan_cases[k], m);
                snprintf(label, label_n, "%s", plan_cases[k].name);
                return 0;
            }
        }
        fprintf(stderr, "plot_plan: unknown case '%s'\n", argv[3]);
        return -1;
    }
    int have_area = 0;
    cfg->method = VIGIL_PLAN_MERGED;
    cfg->obst = obst;
    snprintf(label, label_n, "%s", argv[2]);
    for (int i = 3; i < argc; i++) {
        float v[4];
        if (strcmp(argv[i], "--area") == 0) {
            if (parse_floats(argc, argv, &i, v, 4) != 0) {
                return -1;
            }
            cfg->area.x0 = v[0];
            cfg->area.y0 = v[1];
            cfg->area.x1 = v[2];
            cfg->area.y1 = v[3];
            have_area = 1;
        } else if (strcmp(argv[i], "--obst") == 0) {
            if (parse_floats(argc, argv, &i, v, 4) != 0) {
                return -1;
            }
            if (cfg->n_obst > VIGIL_PLAN_MAX_OBST) {
                fprintf(stderr, "plot_plan: more than VIGIL_PLAN_MAX_OBST (%d) obstacles\n",
                        VIGIL_PLAN_MAX_OBST);
                return -1;
            }
            struct vigil_rect r = {v[0], v[1], v[2], v[3]};
            obst[cfg->n_obst++] = r;
        } else if (strcmp(argv[i], "--z") == 0) {
            if (parse_floats(argc, argv, &i, &cfg->z, 1) != 0) {
                return -1;
            }
        } else if (strcmp(argv[i], "--theta") == 0) {
            if (parse_floats(argc, argv, &i, &cfg->theta, 1) != 0) {
                return -1;
            }
        } else if (strcmp(argv[i], "--amax") == 0) {
            if (parse_floats(argc, argv, &i, &cfg->a_max, 1) != 0) {
                return -1;
            }
        } else if (strcmp(argv[i], "--method") == 0 && i + 1 < argc) {
            if (parse_method(argv[++i], &cfg->method) != 0) {
                return -1;
            }
        } else if (strcmp(argv[i], "--perimeter") == 0) {
            cfg->mode = VIGIL_PLAN_PERIMETER;
        } else {
            fprintf(stderr, "plot_plan: unknown argument '%s'\n", argv[i]);
            return -1;
        }
    }
    if (!have_area) {
        fprintf(stderr, "plot_plan: --area is required\n");
        return -1;
    }
    return 0;
}

static FILE *open_out(const char *dir, const char *name, const char *ext)
{
    char fn[1024];
    snprintf(fn, sizeof fn, "%s/%s.%s", dir, name, ext);
    FILE *f = fopen(fn, "w");
    if (f == NULL) {
        fprintf(stderr, "plot_plan: cannot create %s: %s\n", fn, strerror(errno));
    }
    return f;
}

/* Checked close: a failed write (a full disk shows at the flush) names the
 * file; 0 or 1 (the exit status). */
static int close_out(FILE *f, const char *dir, const char *name, const char *ext)
{
    char p[600];
    snprintf(p, sizeof p, "%s/%s.%s", dir, name, ext);
    return close_checked(f, "plot_plan", p);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        return usage();
    }
    const char *dir = argv[1], *name = argv[2];
    struct plan_rcfg cfg;
    char label[128];
    if (parse_args(argc, argv, &cfg, label, sizeof label) != 0) {
        return usage();
    }
    struct vigil_plan_stats st;
    int rc = plan_rect(&cfg, &ws, &path, &st);
    if (rc != VIGIL_OK) {
        fprintf(stderr, "plot_plan: %s: %s (%s)\n", label, vigil_strerror(rc),
                vigil_plan_why(&ws));
        return 1;
    }
    FILE *d = open_out(dir, name, "dat");
    if (d == NULL) {
        return 1;
    }
    fprintf(d, "# x y (metres), closed path of %u vertices\n", (unsigned)path.n);
    for (uint16_t i = 0; i < path.n; i++) {
        fprintf(d, "%.4f %.4f\n", (double)path.pt[i].x, (double)path.pt[i].y);
    }
    if (close_out(d, dir, name, "dat") != 0) {
        return 1;
    }

    FILE *g = open_out(dir, name, "gp");
    if (g == NULL) {
        return 1;
    }
    const struct vigil_rect *a = &cfg.area;
    float w = a->x1 - a->x0, h = a->y1 - a->y0, m = 0.04f * (w > h ? w : h);
    /* one column wide (tools/plot/terminal.gp), as tall as the area asks
     * plus the title and the key */
    double hin = 3.5 * (double)((h + 2.0f * m) / (w + 2.0f * m)) + 0.6;
    fprintf(g, "# generated by plot_plan: %s; tools/plot/draw_gp.sh draws it\n", label);
    fprintf(g, "fmt = exists('fmt') ? fmt : 'png'\nhere = exists('here') ? here : 'tools/plot'\n"
               "load here.'/terminal.gp'\nload here.'/palette.gp'\n");
    fprintf(g, "eval figure('%s', %.2f)\n", name, hin);
    fprintf(g, "set size ratio -1\nset key outside bottom horizontal\nset grid lc rgb '#e8e8e8'\n");
    fprintf(g, "set xrange [%g:%g]\nset yrange [%g:%g]\n", (double)(a->x0 - m),
            (double)(a->x1 + m), (double)(a->y0 - m), (double)(a->y1 + m));
    fprintf(g, "set xlabel 'x [m]'\nset ylabel 'y [m]'\n");
    if (cfg.mode == VIGIL_PLAN_PERIMETER) {
        fprintf(g, "set title \"%s, perimeter: L = %.1f m\" font ',7'\n", label, (double)st.length);
    } else {
        fprintf(g,
                "set title \"%s, %s: %u cells, %u turns,\\nc = %.2f m, L = %.1f m, "
                "L_{opt} = %.1f m, Q = %.3f\" font ',7'\n",
                label, cfg.method == VIGIL_PLAN_PAPER ? "paper (Alg. 3)" : "merged",
                (unsigned)st.cells, (unsigned)st.turns, (double)st.c, (double)st.length,
                (double)st.l_opt, (double)st.q);
    }
    int obj = 1;
    const struct vigil_rect *cells;
    uint16_t nc = vigil_plan_cells(&ws, &cells);
    for (uint16_t k = 0; nc > 1u && k < nc; k++) {
        fprintf(g,
                "set object %d rect from %g,%g to %g,%g back fc rgb '#eef3ff' "
                "fs solid 1.0 border lc rgb '#7090d0' dt 2\n",
                obj++, (double)cells[k].x0, (double)cells[k].y0, (double)cells[k].x1,
                (double)cells[k].y1);
    }
    for (uint16_t k = 0; k < cfg.n_obst; k++) {
        fprintf(g,
                "set object %d rect from %g,%g to %g,%g back fc rgb '#8c8c8c' "
                "fs solid 1.0 border lc rgb 'black'\n",
                obj++, (double)cfg.obst[k].x0, (double)cfg.obst[k].y0,
                (double)cfg.obst[k].x1, (double)cfg.obst[k].y1);
    }
    fprintf(g,
            "set object %d rect from %g,%g to %g,%g back fs empty border lc rgb 'black' lw 1.5\n",
            obj++, (double)a->x0, (double)a->y0, (double)a->x1, (double)a->y1);
    fprintf(g,
            "plot '%s.dat' using 1:2 with lines lc rgb 'black' lw 1 title 'path', \\\n"
            "     '' every ::0::0 using 1:2 with points pt 7 ps 0.8 lc rgb 'black' "
            "title 'start (s = 0)', \\\n"
            "     NaN with boxes fs solid 1.0 lc rgb '#8c8c8c' title 'obstacle', \\\n"
            "     NaN with boxes fs solid 1.0 lc rgb '#eef3ff' title 'cell'\n",
            name);
    if (close_out(g, dir, name, "gp") != 0) {
        return 1;
    }
    printf("plot_plan: %s/%s.gp, %s/%s.dat (L = %.1f m, Q = %.3f)\n", dir, name, dir, name,
           (double)st.length, (double)st.q);
    return 0;
}
