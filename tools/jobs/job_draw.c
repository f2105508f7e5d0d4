/* tools/jobs/job_draw.c - the drawing of a job (reference 11.6, `zk job draw`):
 * the data of a plan view (the track with its limits and bounds, the
 * arm's reach at both ends, the walls with their bottom row's pairs,
 * openings and working face, the pallets' bases and stacks, the nozzle)
 * and of one elevation per wall (rows, pairs, openings, skipped pairs),
 * and the gnuplot script drawing them. Every position comes from the
 * job's own data: the walls' start, u and n, the plan's cycles (their c
 * and place), the obstacle boxes of zk_job_obstacles at cycle 1; the
 * track from the model (joint 0 in the job frame, SPEC 12.3). */
#include "jobs/job_draw_priv.h"
#include "common/fmt.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* tool0 pointing down (x = +x_J) */
static const double zk__q_down[4] = {0, 1, 0, 0};

int zk__dr_open(zk__draw_t *d, const char *fmt, int k)
{
    char path[4096];
    snprintf(d->file, sizeof d->file, fmt, k);
    snprintf(path, sizeof path, "%s/%s", d->dir, d->file);
    d->f = fopen(path, "w");
    return d->f ? 0 : zk_fail_msg(d->msg, d->cap, "--out: cannot write %s: %s", path, strerror(errno));
}

int zk__dr_close(zk__draw_t *d)
{
    int bad = ferror(d->f);
    if (fclose(d->f) || bad) return zk_fail_msg(d->msg, d->cap, "--out: %s/%s: write failed", d->dir, d->file);
    return 0;
}

void zk__dr_pt(zk__draw_t *d, double x, double y)
{
    fprintf(d->f, "%.6f %.6f\n", x, y);
    d->lo[0] = fmin(d->lo[0], x);
    d->lo[1] = fmin(d->lo[1], y);
    d->hi[0] = fmax(d->hi[0], x);
    d->hi[1] = fmax(d->hi[1], y);
}

/* A rectangle about c: half a along e, half b along g; closed, then a break. */
void zk__dr_rect(zk__draw_t *d, const double c[2], const double e[2], double a, const double g[2], double b)
{
    static const int s[5][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}, {1, 1}};
    for (int k = 0; k < 5; k++)
        zk__dr_pt(d, c[0] + s[k][0] * a * e[0] + s[k][1] * b * g[0], c[1] + s[k][0] * a * e[1] + s[k][1] * b * g[1]);
    fputc('\n', d->f);
}

void zk__dr_circle(zk__draw_t *d, const double c[2], double r)
{
    for (int k = 0; k <= 180; k++) zk__dr_pt(d, c[0] + r * cos(k * M_PI / 90), c[1] + r * sin(k * M_PI / 90));
    fputc('\n', d->f);
}

/* The S axis at track value t, in the job frame (x, y). */
void zk__dr_axis_at(const zk_model_t *m, const zk_job_frame_t *f, double t, double out[2])
{
    double w[3], jp[3];
    for (int i = 0; i < 3; i++) w[i] = m->prep.frame0.p[i] + t * m->prep.track_dir[i];
    zk_job_frame_point_inv(f, w, jp);
    out[0] = jp[0];
    out[1] = jp[1];
}

/* Is tool0 pointing down at distance r from the S axis (along the track)
 * and height z inside the region, the carriage at r's end? */
static int zk__reached(const zk_model_t *m, const zk_job_frame_t *f, const zk_job_reach_t *o, double r)
{
    const double pj[3] = {o->end[0][0] + r, o->end[0][1], o->z};
    zk_pose_t p;
    zk_interval_t iv[2];
    zk_job_frame_point(f, pj, p.p);
    zk_job_frame_quat(f, zk__q_down, p.q);
    return zk_pose_track_set(m, &p, o->t[0], o->t[0], iv) > 0;
}

int zk_job_reach(const zk_model_t *m, double z, zk_job_reach_t *o, char *msg, size_t cap)
{
    zk_job_frame_t f;
    if (zk_job_frame(m, &f, msg, cap)) return -1;
    memset(o, 0, sizeof *o);
    o->z = z;
    for (int e = 0; e < 2; e++) {
        o->t[e] = e ? m->joint[0].max : m->joint[0].min;
        zk__dr_axis_at(m, &f, o->t[e], o->end[e]);
    }
    /* the region is the same at every t in the track's frame: probe at
     * the min end every 5 mm out to 8 m, each change of state bisected */
    const double step = 0.005, rmax = 8.0;
    int prev = 0;
    for (int k = 0; k <= (int)(rmax / step); k++) {
        double r = k * step;
        int in = zk__reached(m, &f, o, r);
        if (in == prev) continue;
        double a = k ? r - step : 0, b = r; /* a has prev's state */
        while (k && b - a > 1e-6) {
            double c = 0.5 * (a + b);
            if (zk__reached(m, &f, o, c) == prev) a = c;
            else b = c;
        }
        if (in && o->n < ZK_JOB_DRAW_MAX_BANDS) o->r[o->n][0] = b;
        if (!in && o->n < ZK_JOB_DRAW_MAX_BANDS) o->r[o->n++][1] = a;
        prev = in;
    }
    if (prev && o->n < ZK_JOB_DRAW_MAX_BANDS) o->r[o->n++][1] = rmax;
    return 0;
}

/* plan_track.dat: the track (index 0), the job's bounds (1); per height h
 * with a reach, plan_reach_H.dat: the outer circles at both ends and the
 * band's edges; plan_reach_H_in.dat: the inner circles, if any. */
int zk__dr_plan_track(zk__draw_t *d, const zk_job_reach_t *rc, int nh)
{
    zk_job_frame_t f;
    if (zk_job_frame(d->m, &f, d->msg, d->cap) || zk__dr_open(d, "plan_track.dat", 0)) return -1;
    zk__dr_pt(d, rc[0].end[0][0], rc[0].end[0][1]);
    zk__dr_pt(d, rc[0].end[1][0], rc[0].end[1][1]);
    fputs("\n\n", d->f);
    for (int e = 0; e < 2; e++) {
        double b[2];
        zk__dr_axis_at(d->m, &f, d->j->bounds[e], b);
        zk__dr_pt(d, b[0], b[1]);
    }
    if (zk__dr_close(d)) return -1;
    for (int h = 0; h < nh; h++) {
        const zk_job_reach_t *o = &rc[h];
        double dx = o->end[1][0] - o->end[0][0], dy = o->end[1][1] - o->end[0][1], l = hypot(dx, dy);
        double nrm[2] = {l > 0 ? -dy / l : 0, l > 0 ? dx / l : 1};
        if (!o->n) continue;
        if (zk__dr_open(d, "plan_reach_%d.dat", h)) return -1;
        for (int k = 0; k < o->n; k++) {
            double r = o->r[k][1];
            for (int e = 0; e < 2; e++) zk__dr_circle(d, o->end[e], r);
            for (int s = -1; s <= 1; s += 2) {
                zk__dr_pt(d, o->end[0][0] + s * r * nrm[0], o->end[0][1] + s * r * nrm[1]);
                zk__dr_pt(d, o->end[1][0] + s * r * nrm[0], o->end[1][1] + s * r * nrm[1]);
                fputc('\n', d->f);
            }
        }
        if (zk__dr_close(d)) return -1;
        if (!(o->r[0][0] > 0) && o->n == 1) continue;
        if (zk__dr_open(d, "plan_reach_%d_in.dat", h)) return -1;
        for (int k = 0; k < o->n; k++)
            if (o->r[k][0] > 0)
                for (int e = 0; e < 2; e++) zk__dr_circle(d, o->end[e], o->r[k][0]);
        if (zk__dr_close(d)) return -1;
    }
    return 0;
}

/* Pair k of row r of wall w: laid (its cycle) or NULL (skipped). */
const zk_job_cycle_t *zk__dr_laid(const zk_job_t *j, int w, int r, int k)
{
    for (int i = 0; i < j->n_cycles; i++) {
        const zk_job_cycle_t *c = &j->cycles[i];
        if (c->wall == w && c->row == r && c->pair == k) return c;
    }
    return NULL;
}

/* The wall's extent along u over every row (laid and skipped pairs). */
void zk__dr_wall_span(const zk_job_t *j, int w, double *a, double *b)
{
    const zk_job_wall_t *wl = &j->walls[w];
    double L = j->brick[0];
    *a = INFINITY;
    *b = -INFINITY;
    for (int r = 1; r <= wl->rows && r <= 2; r++)
        for (int k = 0; k < wl->pairs; k += wl->pairs - 1 > 0 ? wl->pairs - 1 : 1) {
            const zk_job_cycle_t *c = zk__dr_laid(j, w, r, k);
            double cc = c ? c->c : zk_job_pair_c(j, wl, r, k);
            *a = fmin(*a, cc - L);
            *b = fmax(*b, cc + L);
        }
}


int zk__dr_has(const zk__draw_t *d, const char *fmt, int k)
{
    char name[64], path[4096];
    snprintf(name, sizeof name, fmt, k);
    snprintf(path, sizeof path, "%s/%s", d->dir, name);
    FILE *f = fopen(path, "r");
    int c = f ? fgetc(f) : EOF;
    if (f) fclose(f);
    return c != EOF;
}

void zk__dr_quote(char *out, size_t cap, const char *in)
{
    size_t n = 0;
    for (; *in && n + 1 < cap; in++) out[n++] = *in == '"' || *in == '\\' ? '\'' : *in;
    out[n] = 0;
}

int zk_job_draw_write(const zk_job_t *j, const zk_model_t *m, const char *dir, const char *name, char *msg,
                      size_t cap)
{
    zk__draw_t d = {.j = j, .m = m, .dir = dir, .name = name, .msg = msg, .cap = cap};
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, ZK_JOB_DRAW_SCRIPT);
    d.gp = fopen(path, "w");
    if (!d.gp) return zk_fail_msg(msg, cap, "--out: cannot write %s: %s", path, strerror(errno));
    fprintf(d.gp, "# written by zk job draw: `gnuplot %s` in this folder draws plan.png and wall_N.png\n",
            ZK_JOB_DRAW_SCRIPT);
    int bad = zk__dr_plan(&d);
    for (int w = 0; w < j->n_walls && !bad; w++) bad = zk__dr_wall(&d, w);
    int werr = ferror(d.gp);
    if (fclose(d.gp) || werr) return bad ? -1 : zk_fail_msg(msg, cap, "--out: %s: write failed", path);
    return bad ? -1 : 0;
}
