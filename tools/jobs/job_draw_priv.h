/* tools/jobs/job_draw_priv.h - what the drawing's files (job_draw.c, the
 * plan in job_draw_plan.c, the elevations in job_draw_wall.c) share: the
 * data file being written and the picture's extent. Private to them. */
#ifndef ZK_TOOLS_JOBS_JOB_DRAW_PRIV_H
#define ZK_TOOLS_JOBS_JOB_DRAW_PRIV_H

#include "jobs/job_draw.h"

#include <stdio.h>

typedef struct zk__draw_t {
    const zk_job_t *j;
    const zk_model_t *m;
    const char *dir;
    const char *name;    /* the job, in titles (no quotes) */
    char *msg;
    size_t cap;
    double lo[2], hi[2]; /* the extent of what was written */
    FILE *f;             /* the data file being written */
    char file[64];       /* its name in dir */
    FILE *gp;            /* the script */
} zk__draw_t;

/* DIR/(fmt with k) opened for writing into d->f; -1 with msg naming it. */
int zk__dr_open(zk__draw_t *d, const char *fmt, int k);
int zk__dr_close(zk__draw_t *d);
/* A point (the extent follows it); a rectangle about c, half a along e and
 * half b along g, closed and followed by a break; a circle. */
void zk__dr_pt(zk__draw_t *d, double x, double y);
void zk__dr_rect(zk__draw_t *d, const double c[2], const double e[2], double a, const double g[2], double b);
void zk__dr_circle(zk__draw_t *d, const double c[2], double r);
/* The S axis at track value t in the job frame. */
void zk__dr_axis_at(const zk_model_t *m, const zk_job_frame_t *f, double t, double out[2]);
/* The track, its bounds and the reach at nh heights (plan_track.dat,
 * plan_reach_H.dat, plan_reach_H_in.dat). */
int zk__dr_plan_track(zk__draw_t *d, const zk_job_reach_t *rc, int nh);
/* Pair k of row r of wall w: its cycle, or NULL (skipped at an opening;
 * its centre: zk_job_pair_c). */
const zk_job_cycle_t *zk__dr_laid(const zk_job_t *j, int w, int r, int k);
/* The wall's extent along u over its pairs, laid and skipped. */
void zk__dr_wall_span(const zk_job_t *j, int w, double *a, double *b);
/* A file of dir exists and is non-empty. */
int zk__dr_has(const zk__draw_t *d, const char *fmt, int k);
/* Text for a gnuplot string in double quotes. */
void zk__dr_quote(char *out, size_t cap, const char *in);

/* The plan's data and its part of the script (plan.png). */
int zk__dr_plan(zk__draw_t *d);
/* Wall w's elevation: data and script (wall_W+1.png). */
int zk__dr_wall(zk__draw_t *d, int w);

#endif
