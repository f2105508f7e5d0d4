/* tools/jobs/job_draw_plan.c - the plan view of `zk job draw` (plan.png):
 * the track with its limits and the job's bounds, the arm's reach at the
 * bottom and top rows' place heights from both track ends, every wall's
 * outline, its bottom row's pairs (laid from the plan's cycles, skipped
 * ones marked), its openings, its working face and laying direction, the
 * pallets' bases and stacks and the nozzle stand (the obstacle boxes of
 * cycle 1, zk_job_obstacles). Job coordinates: the track's frame. */
#include "jobs/job_draw_priv.h"
#include "common/fmt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Row 1's pairs (laid, skipped), every wall's outline, openings, working
 * face; the wall's name and laying direction as a label and an arrow. */
static int zk__walls(zk__draw_t *d)
{
    const zk_job_t *j = d->j;
    double L = j->brick[0], D = j->brick[1];
    static const char *const files[5] = {"plan_pairs.dat", "plan_skipped.dat", "plan_outline.dat",
                                         "plan_open.dat", "plan_face.dat"};
    for (int f = 0; f < 5; f++) {
        if (zk__dr_open(d, files[f], 0)) return -1;
        for (int w = 0; w < j->n_walls; w++) {
            const zk_job_wall_t *wl = &j->walls[w];
            const double *u = wl->u, *n = wl->n, *s = wl->start;
            double a, b;
            zk__dr_wall_span(j, w, &a, &b);
            for (int k = 0; f < 2 && k < wl->pairs; k++) {
                const zk_job_cycle_t *c = zk__dr_laid(j, w, 1, k);
                if ((f == 0) != (c != NULL)) continue;
                double cc = c ? c->c : zk_job_pair_c(j, wl, 1, k);
                double p[2] = {c ? c->place[0] : s[0] + cc * u[0], c ? c->place[1] : s[1] + cc * u[1]};
                zk__dr_rect(d, p, u, L, n, D / 2);
            }
            double mid[2] = {s[0] + (a + b) / 2 * u[0], s[1] + (a + b) / 2 * u[1]};
            if (f == 2) zk__dr_rect(d, mid, u, (b - a) / 2, n, D / 2);
            for (int o = 0; f == 3 && o < wl->n_openings; o++) {
                const double *op = wl->openings[o];
                double c[2] = {s[0] + (op[0] + op[1]) / 2 * u[0], s[1] + (op[0] + op[1]) / 2 * u[1]};
                zk__dr_rect(d, c, u, (op[1] - op[0]) / 2, n, 0.9 * D);
            }
            if (f == 4) {
                zk__dr_pt(d, s[0] + a * u[0] - D / 2 * n[0], s[1] + a * u[1] - D / 2 * n[1]);
                zk__dr_pt(d, s[0] + b * u[0] - D / 2 * n[0], s[1] + b * u[1] - D / 2 * n[1]);
                fputc('\n', d->f);
            }
            if (f != 0) continue;
            /* the name behind the wall (+n, away from the robot), the
             * laying direction as an arrow along it */
            double back = D / 2 + 0.12, len = fmin(0.6, (b - a) / 2);
            fprintf(d->gp, "set arrow from %.4f,%.4f to %.4f,%.4f head filled size screen 0.012,25 lw 2 lc rgb '#000000'\n",
                    s[0] + a * u[0] + back * n[0], s[1] + a * u[1] + back * n[1],
                    s[0] + (a + len) * u[0] + back * n[0], s[1] + (a + len) * u[1] + back * n[1]);
            fprintf(d->gp, "set label \"walls[%d] (%d x %d rows)\" at %.4f,%.4f center font \",10\" tc rgb '#000000'\n",
                    w, wl->pairs, wl->rows, mid[0] + (back + 0.3) * n[0], mid[1] + (back + 0.3) * n[1]);
        }
        if (zk__dr_close(d)) return -1;
    }
    return 0;
}

/* A box's floor footprint (boxes turn about z only). */
static void zk__footprint(zk__draw_t *d, const zk_obstacle_t *o)
{
    const double *q = o->q;
    double c = 1 - 2 * (q[2] * q[2] + q[3] * q[3]), s = 2 * (q[0] * q[3] + q[1] * q[2]);
    double e[2] = {c, s}, g[2] = {-s, c};
    zk__dr_rect(d, o->c, e, o->h[0], g, o->h[1]);
}

/* The pallets' bases and stacks and the nozzle stand: the obstacles of
 * cycle 1 (nothing laid yet, every stack full), in the job frame. */
static int zk__pallets(zk__draw_t *d)
{
    const zk_job_t *j = d->j;
    int max = 1 + ZK_JOB_MAX_PALLETS * (1 + 2 * ZK_JOB_MAX_STACK);
    zk_obstacle_t *ob = malloc((size_t)max * sizeof *ob);
    if (!ob) return zk_fail_msg(d->msg, d->cap, "out of memory");
    zk_job_box_label_t lab[1 + ZK_JOB_MAX_PALLETS * (1 + 2 * ZK_JOB_MAX_STACK)];
    int n = zk_job_obstacles(j, 1, ob, max), rc = 0;
    if (n > max) n = max; /* not reached: cycle 1 has no wall boxes */
    zk_job_obstacle_labels(j, 1, lab, max); /* what each box is: the generator's own names */
    static const char *const files[3] = {"plan_bases.dat", "plan_stacks.dat", "plan_nozzle.dat"};
    for (int f = 0; f < 3 && !rc; f++) {
        if (zk__dr_open(d, files[f], 0)) {
            rc = -1;
            break;
        }
        for (int k = 0; k < n; k++)
            if (lab[k].kind == (f == 0 ? ZK_JOB_BOX_PALLET_BASE : f == 1 ? ZK_JOB_BOX_STACK : ZK_JOB_BOX_NOZZLE))
                zk__footprint(d, &ob[k]);
        if (f == 2) { /* the foam pass over the nozzle */
            zk__dr_pt(d, j->nozzle[0], j->nozzle[1] - j->pass_half);
            zk__dr_pt(d, j->nozzle[0], j->nozzle[1] + j->pass_half);
        }
        rc = zk__dr_close(d);
    }
    /* one label per pallet beyond its far edge (away from the track) */
    for (int q = 0; q < j->n_pallets && !rc; q++) {
        double top = 0, ylo = INFINITY, yhi = -INFINITY, x = 0;
        for (int k = 0; k < n; k++) {
            int base = lab[k].kind == ZK_JOB_BOX_PALLET_BASE;
            if ((!base && lab[k].kind != ZK_JOB_BOX_STACK) || lab[k].index != q) continue;
            top = fmax(top, ob[k].c[2] + ob[k].h[2]);
            if (base) x = ob[k].c[0], ylo = ob[k].c[1] - ob[k].h[1], yhi = ob[k].c[1] + ob[k].h[1];
        }
        const zk_job_pallet_t *pl = &j->pallets[q];
        int far_low = (ylo + yhi) / 2 < 0;
        fprintf(d->gp, "set label \"pallets[%d]\\n%d x %d layers\\ntop %.2f m\" at %.4f,%.4f center font \",9\"\n",
                q, pl->depth_rows, pl->layers, top, x, far_low ? ylo - 0.25 : yhi + 0.25);
        d->lo[1] = fmin(d->lo[1], ylo - 0.45);
        d->hi[1] = fmax(d->hi[1], yhi + 0.45);
    }
    if (!rc) {
        const zk_obstacle_t *nz = &ob[n - 1];
        fprintf(d->gp, "set label \"nozzle\\nz %.2f m\" at %.4f,%.4f left font \",9\"\n", j->nozzle[2],
                nz->c[0] + nz->h[0] + 0.08, nz->c[1]);
    }
    free(ob);
    return rc;
}

/* One plot clause when its file has data ("" starts the list). */
static void zk__clause(zk__draw_t *d, int *first, const char *file, int k, const char *style)
{
    if (!zk__dr_has(d, file, k)) return;
    char name[64];
    snprintf(name, sizeof name, file, k);
    fprintf(d->gp, "%s\"%s\" %s", *first ? "plot " : ", \\\n     ", name, style);
    *first = 0;
}

/* The reach's heights: the bottom and top rows' place heights. */
static int zk__heights(const zk_job_t *j, double z[2])
{
    z[0] = INFINITY;
    z[1] = -INFINITY;
    for (int i = 0; i < j->n_cycles; i++) {
        z[0] = fmin(z[0], j->cycles[i].place[2]);
        z[1] = fmax(z[1], j->cycles[i].place[2]);
    }
    return z[1] > z[0] ? 2 : 1;
}

int zk__dr_plan(zk__draw_t *d)
{
    const zk_job_t *j = d->j;
    d->lo[0] = d->lo[1] = INFINITY;
    d->hi[0] = d->hi[1] = -INFINITY;
    double z[2];
    zk_job_reach_t rc[2];
    int nh = zk__heights(j, z);
    for (int h = 0; h < nh; h++)
        if (zk_job_reach(d->m, z[h], &rc[h], d->msg, d->cap)) return -1;
    FILE *g = d->gp;
    fprintf(g, "\n# ---- plan.png: the plan view\nreset\n"
               "set terminal pngcairo size 1500,1000 font \",11\" noenhanced\nset output \"plan.png\"\n"
               "set title \"%s: plan view (model %s)\\n%d cycles, %d pairs skipped at openings; "
               "job coordinates: the track's frame, x along the track\"\n"
               "set xlabel \"x [m] (along the track)\"; set ylabel \"y [m]\"\n"
               "set size ratio -1; set grid lc rgb '#d0d0d0'\n"
               "set key outside right top box opaque spacing 1.2 title \"reach: from either track end, where tool0\\npointing down has its wrist centre in the\\nmodel's region (SPEC 4 / 12.4)\" left\n"
               "set style fill transparent solid 0.55 border\n",
            d->name, d->m->name[0] ? d->m->name : "nominal", j->n_cycles, j->n_skipped);
    if (zk__dr_plan_track(d, rc, nh) || zk__walls(d) || zk__pallets(d)) return -1;
    for (int e = 0; e < 2; e++)
        fprintf(g, "set label \"track %s\\nt = %.3f m\" at %.4f,%.4f center font \",9\" front\n", e ? "max" : "min",
                rc[0].t[e], rc[0].end[e][0], rc[0].end[e][1] - 0.22);
    double m = 0.3;
    fprintf(g, "set xrange [%.3f:%.3f]; set yrange [%.3f:%.3f]\n", d->lo[0] - m, d->hi[0] + m, d->lo[1] - m,
            d->hi[1] + m);
    int first = 1;
    static const char *const rcol[2] = {"#2e8b57", "#1e60d0"};
    static const char *const rname[2] = {"bottom", "top"};
    for (int h = 0; h < nh; h++) {
        char style[256];
        snprintf(style, sizeof style, "with lines lw 1.5 lc rgb '%s' title \"reach, %s row (tool0 z %.2f m)\"",
                 rcol[h], nh == 1 ? "every" : rname[h], z[h]);
        zk__clause(d, &first, "plan_reach_%d.dat", h, style);
        snprintf(style, sizeof style, "with lines lw 1.5 dt 2 lc rgb '%s' title \"   its inner limit\"", rcol[h]);
        zk__clause(d, &first, "plan_reach_%d_in.dat", h, style);
    }
    zk__clause(d, &first, "plan_track.dat", 0, "index 0 with linespoints lw 9 pt 7 ps 1.2 lc rgb '#606060' "
               "title \"track (joint 0's limits)\"");
    zk__clause(d, &first, "plan_track.dat", 0, "index 1 with linespoints lw 3 pt 2 ps 1.5 lc rgb '#e08000' "
               "title \"request.extaxis_bounds\"");
    zk__clause(d, &first, "plan_outline.dat", 0, "with lines lw 1 lc rgb '#000000' title \"wall outline\"");
    zk__clause(d, &first, "plan_pairs.dat", 0, "with filledcurves closed lc rgb '#c0602a' title \"pairs of row 1\"");
    zk__clause(d, &first, "plan_skipped.dat", 0, "with filledcurves closed fc rgb '#d00000' fs pattern 4 border lc rgb '#d00000' "
               "title \"  skipped (opening)\"");
    zk__clause(d, &first, "plan_open.dat", 0, "with filledcurves closed lc rgb '#ff9900' "
               "fs transparent solid 0.35 border title \"openings (heights: wall_N.png)\"");
    zk__clause(d, &first, "plan_face.dat", 0, "with lines lw 4 lc rgb '#00a000' title \"working face\"");
    zk__clause(d, &first, "plan_bases.dat", 0, "with filledcurves closed lc rgb '#b08850' fs solid 0.5 border "
               "title \"pallet bases\"");
    zk__clause(d, &first, "plan_stacks.dat", 0, "with filledcurves closed lc rgb '#8a5a30' fs solid 0.6 border "
               "title \"pallet stacks\"");
    zk__clause(d, &first, "plan_nozzle.dat", 0, "with lines lw 2 lc rgb '#000000' title \"nozzle stand, foam pass\"");
    fputs("\n", g);
    return 0;
}
