/* tools/jobs/job_strip.c - SPEC 11.4: what a job's layout must keep clear of
 * once the model (its track) is known: the track's own strip, which no wall
 * may cross, and (with obstacles) the values that would make an invalid
 * obstacle box. zk_job_check runs it first (so `zk job check` and `zk wall
 * --job` both do). */
#include "jobs/job.h"

#include <math.h>

/* The extent [*s0, *s1] along u of every pair of wall w: pairs x 2 L from
 * the start, and the even rows' shift when there are even rows. */
static void zk__extent(const zk_job_t *j, const zk_job_wall_t *w, double *s0, double *s1)
{
    double shift = w->rows > 1 ? w->even_row_shift : 0.0;
    *s0 = fmin(0.0, shift);
    *s1 = 2 * j->brick[0] * w->pairs + fmax(0.0, shift);
}

/* Does the wall's footprint (a rectangle: centre c, half-lengths hu along u
 * and hn along n) overlap the strip (centre (sx, 0), half-lengths hx, hy)
 * with a positive area? Separating axes: x, y, u, n. */
static int zk__crosses(const double c[2], const double u[2], double hu, double hn, double sx, double hx,
                       double hy)
{
    const double n[2] = {-u[1], u[0]};
    const double axes[4][2] = {{1, 0}, {0, 1}, {u[0], u[1]}, {n[0], n[1]}};
    for (int k = 0; k < 4; k++) {
        const double *e = axes[k];
        double d = fabs((c[0] - sx) * e[0] + c[1] * e[1]);
        double rw = hu * fabs(u[0] * e[0] + u[1] * e[1]) + hn * fabs(n[0] * e[0] + n[1] * e[1]);
        double rs = hx * fabs(e[0]) + hy * fabs(e[1]);
        if (d >= rw + rs) return 0;
    }
    return 1;
}

int zk_job_check_layout(const zk_job_t *j, const zk_model_t *m, FILE *out, int *n_strip)
{
    int fails = 0;
    if (n_strip) *n_strip = 0;
    char msg[ZK_MSG_MAX];
    if (j->obstacles && zk_job_obstacle_values(j, msg, sizeof msg)) {
        if (out) fprintf(out, "%s\n", msg);
        fails++;
    }
    zk_job_frame_t f;
    if (zk_job_frame(m, &f, msg, sizeof msg)) return fails; /* zk_job_check says why */
    /* the carriage's path: the track's limits in the job's frame */
    double x[2];
    for (int e = 0; e < 2; e++) {
        double t = e ? m->joint[0].max : m->joint[0].min, w[3], jp[3];
        for (int i = 0; i < 3; i++) w[i] = m->prep.frame0.p[i] + t * m->prep.track_dir[i];
        zk_job_frame_point_inv(&f, w, jp);
        x[e] = jp[0];
    }
    double xlo = fmin(x[0], x[1]), xhi = fmax(x[0], x[1]);
    for (int i = 0; i < j->n_walls; i++) {
        const zk_job_wall_t *w = &j->walls[i];
        double s0, s1;
        zk__extent(j, w, &s0, &s1);
        double sm = (s0 + s1) / 2, c[2] = {w->start[0] + sm * w->u[0], w->start[1] + sm * w->u[1]};
        if (!zk__crosses(c, w->u, (s1 - s0) / 2, j->brick[1] / 2, (xlo + xhi) / 2, (xhi - xlo) / 2,
                         ZK_JOB_STRIP_HALF))
            continue;
        if (out)
            fprintf(out,
                    "walls[%d]: its footprint (from (%.4f, %.4f) to (%.4f, %.4f), %g m deep) crosses the track's "
                    "strip (the carriage's path: x in [%.4f, %.4f], |y| <= %g m); move the wall off it (beyond "
                    "the track's ends a wall may cross the axis)\n",
                    i, w->start[0] + s0 * w->u[0], w->start[1] + s0 * w->u[1], w->start[0] + s1 * w->u[0],
                    w->start[1] + s1 * w->u[1], j->brick[1], xlo, xhi, ZK_JOB_STRIP_HALF);
        fails++;
        if (n_strip) ++*n_strip;
    }
    return fails;
}
