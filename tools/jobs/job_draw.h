/* tools/jobs/job_draw.h - `zk job draw JOB.json --out DIR` (reference 11.6): a
 * drawing of a job before anything runs, from the job's own data (the
 * walls' u and n, the plan's cycles, the obstacle boxes of
 * zk_job_obstacles) and the model (the track's limits, the reach): the
 * gnuplot data and script (draw.gp) written into DIR, then gnuplot run on
 * them (plan.png, wall_1.png ..). */
#ifndef ZK_TOOLS_JOBS_JOB_DRAW_H
#define ZK_TOOLS_JOBS_JOB_DRAW_H

#include "jobs/job.h"

#include <stddef.h>

/* The script gnuplot runs in DIR. */
#define ZK_JOB_DRAW_SCRIPT "draw.gp"
/* gnuplot is stopped (and the drawing refused) after this many seconds. */
#define ZK_JOB_DRAW_TIMEOUT_S 120

/* The reach of the arm at one height (job z of tool0), the carriage at
 * either end of the track: the horizontal radii about the S axis where a
 * tool0 pose pointing down has its wrist centre inside the model's region
 * (SPEC 4's circles or 12.4's derived region: the check's first test, a
 * necessary condition). */
#define ZK_JOB_DRAW_MAX_BANDS 4
typedef struct zk_job_reach_t {
    double z;                               /* tool0's height, job frame */
    double end[2][2];                       /* the S axis at the track's min, max (job x, y) */
    double t[2];                            /* the track's min, max */
    int n;                                  /* radius intervals (0: nothing reached) */
    double r[ZK_JOB_DRAW_MAX_BANDS][2];     /* [inner, outer] radii, ascending */
} zk_job_reach_t;

/* The reach at height z on model m (-1 with msg when the model's track
 * has no job frame). */
int zk_job_reach(const zk_model_t *m, double z, zk_job_reach_t *out, char *msg, size_t cap);

/* Writes the drawing's data files and DIR/draw.gp (DIR must exist).
 * name: the job's name in titles. 0, or -1 with msg naming the file. */
int zk_job_draw_write(const zk_job_t *j, const zk_model_t *m, const char *dir, const char *name, char *msg,
                      size_t cap);

/* Runs gnuplot on DIR/draw.gp in DIR (stdout discarded, stderr passed on),
 * stopped after timeout_s seconds; then every picture must exist and be
 * non-empty. 0, or -1 with msg. */
int zk_job_draw_run(const char *gnuplot, const char *dir, const zk_job_t *j, int timeout_s, char *msg,
                    size_t cap);

/* `zk job draw` (tools/jobs/zk_job_draw.c): argv after "draw". */
int zk_cmd_job_draw(int argc, char **argv);

#endif
