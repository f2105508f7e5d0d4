/* tools/jobs/job_draw_wall.c - one elevation per wall of `zk job draw`
 * (wall_N.png, N = 1 for walls[0]): every row's pairs at their place along
 * the wall (laid ones from the plan's cycles, with the cycle that lays
 * them; the even rows' shift shows), the pairs skipped at openings marked,
 * the openings, the ground; seen from the robot, at the working face. */
#include "jobs/job_draw_priv.h"
#include "common/fmt.h"

#include <math.h>
#include <string.h>

/* Laid pairs (f 0), skipped ones (1), openings (2) of wall w; labels for
 * the pairs when there are few enough to read. */
static int zk__wall_data(zk__draw_t *d, int w, int count[2], int cyc[2])
{
    const zk_job_t *j = d->j;
    const zk_job_wall_t *wl = &j->walls[w];
    double L = j->brick[0], H = j->brick[2];
    static const double e[2] = {1, 0}, g[2] = {0, 1};
    static const char *const files[3] = {"wall_%d_laid.dat", "wall_%d_skipped.dat", "wall_%d_open.dat"};
    int labels = wl->pairs * wl->rows <= 400;
    count[0] = count[1] = 0;
    cyc[0] = cyc[1] = 0;
    for (int f = 0; f < 3; f++) {
        if (zk__dr_open(d, files[f], w + 1)) return -1;
        for (int r = 1; f < 2 && r <= wl->rows; r++)
            for (int k = 0; k < wl->pairs; k++) {
                const zk_job_cycle_t *c = zk__dr_laid(j, w, r, k);
                if ((f == 0) != (c != NULL)) continue;
                double p[2] = {c ? c->c : zk_job_pair_c(j, wl, r, k), (r - 0.5) * H};
                zk__dr_rect(d, p, e, L, g, H / 2);
                count[f]++;
                if (c && (!cyc[0] || c->cycle < cyc[0])) cyc[0] = c->cycle;
                if (c && c->cycle > cyc[1]) cyc[1] = c->cycle;
                if (!labels) continue;
                if (c) fprintf(d->gp, "set label \"%d\" at %.4f,%.4f center font \",9\" front\n", c->cycle, p[0], p[1]);
                else fprintf(d->gp, "set label \"skip\" at %.4f,%.4f center font \",8\" tc rgb '#d00000' front\n", p[0], p[1]);
            }
        for (int o = 0; f == 2 && o < wl->n_openings; o++) {
            const double *op = wl->openings[o];
            double c[2] = {(op[0] + op[1]) / 2, (op[2] + op[3]) / 2};
            zk__dr_rect(d, c, e, (op[1] - op[0]) / 2, g, (op[3] - op[2]) / 2);
            fprintf(d->gp, "set label \"opening %d\\nu %.3f-%.3f m\\nz %.3f-%.3f m\" at %.4f,%.4f center font \",9\" "
                    "tc rgb '#0050c0' boxed front\n", o + 1, op[0], op[1], op[2], op[3], c[0], op[3] + 0.08);
        }
        if (zk__dr_close(d)) return -1;
    }
    return 0;
}

int zk__dr_wall(zk__draw_t *d, int w)
{
    const zk_job_t *j = d->j;
    const zk_job_wall_t *wl = &j->walls[w];
    const double *u = wl->u, *n = wl->n;
    FILE *g = d->gp;
    /* seen from the robot (at -n, looking along n) the wall's u points
     * right when the robot works from its right face (n = z_W x u) */
    int right = n[1] * u[0] - n[0] * u[1] > 0;
    fprintf(g, "\n# ---- wall_%d.png: walls[%d] in elevation\nreset\n", w + 1, w);
    d->lo[0] = d->lo[1] = INFINITY;
    d->hi[0] = d->hi[1] = -INFINITY;
    int count[2], cyc[2];
    if (zk__wall_data(d, w, count, cyc)) return -1;
    double x0 = fmin(d->lo[0], 0) - 0.25, x1 = d->hi[0] + 0.25, y1 = d->hi[1] + 0.35;
    int height = (int)fmin(1300, fmax(520, 1400 * (y1 + 0.3) / (x1 - x0) + 260));
    fprintf(g, "set terminal pngcairo size 1400,%d font \",11\" noenhanced\nset output \"wall_%d.png\"\n", height, w + 1);
    fprintf(g, "set title \"%s: walls[%d] in elevation, seen from the robot at its working face (the %s face of the "
               "laying direction)\\nstart (%.3f, %.3f) m, direction %.1f deg, %d pairs x %d rows, even rows shifted "
               "%.3f m: %d pairs laid (cycles %d-%d, numbered), %d skipped at openings\"\n",
            d->name, w, right ? "right" : "left", wl->start[0], wl->start[1], wl->direction_deg, wl->pairs, wl->rows,
            wl->even_row_shift, count[0], cyc[0], cyc[1], count[1]);
    fprintf(g, "set xlabel \"along the wall from its start [m] (u = (%.3f, %.3f)%s)\"\nset ylabel \"height z [m]\"\n",
            u[0], u[1], right ? "" : "; increasing to the left, as the robot sees it");
    fprintf(g, "set size ratio -1; set grid lc rgb '#e0e0e0'\nset bmargin at screen 0.11\nset key at screen 0.5,screen 0.005 center bottom horizontal box\n"
               "set style fill solid 0.6 border\nset style textbox opaque noborder\nset xrange [%.3f:%.3f]; set yrange [-0.3:%.3f]\n",
            right ? x0 : x1, right ? x1 : x0, y1); /* from the left face u runs right to left: the range
                                                    itself reversed (gnuplot ignores `reverse` on an
                                                    explicit range) */
    fprintf(g, "set arrow from %.4f,0 to %.4f,0 nohead lw 3 lc rgb '#505050' back\n", x0, x1);
    fprintf(g, "set label \"start\" at 0,-0.15 center font \",10\"\nset arrow from 0,-0.08 to 0,0 lw 2\n");
    fputs("set link y2; set y2label \"row\"; set y2tics (", g);
    for (int r = 1; r <= wl->rows; r++) fprintf(g, "%s\"%d\" %.4f", r > 1 ? ", " : "", r, (r - 0.5) * j->brick[2]);
    fputs(") font \",9\"\n", g);
    const char *sep = "plot ";
    if (count[0]) {
        fprintf(g, "%s\"wall_%d_laid.dat\" with filledcurves closed lc rgb '#c0602a' title \"pair laid (its cycle)\"",
                sep, w + 1);
        sep = ", \\\n     ";
    }
    if (count[1]) {
        fprintf(g, "%s\"wall_%d_skipped.dat\" with filledcurves closed fc rgb '#d00000' fs pattern 4 border lc rgb '#d00000' "
                   "title \"pair skipped at an opening\"", sep, w + 1);
        sep = ", \\\n     ";
    }
    if (wl->n_openings)
        fprintf(g, "%s\"wall_%d_open.dat\" with lines lw 3 lc rgb '#0050c0' title \"opening [u0, u1] x [z0, z1]\"",
                sep, w + 1);
    fputs("\n", g);
    return 0;
}
