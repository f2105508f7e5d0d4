/* src/exec.c - the executed time of a joint path with acceleration limits
 * (SPEC 13; see zednik/exec.h): per-axis trapezoids, the moves split at
 * the stops. */
#include "zednik/exec.h"
#include "strbuf.h"
#include "zk_math.h"

#include <string.h>

static int zk__pos(double x) { return isfinite(x) && x > 0; }

double zk_exec_axis_time(double d, double v, double a)
{
    if (!(d >= 0) || !zk__pos(v) || !zk__pos(a) || isinf(d)) return NAN;
    if (d >= v * v / a) return d / v + v / a;
    return 2 * sqrt(d / a);
}

/* T(d) - d / v: what acceleration adds to the velocity-only time (v / a
 * once the axis reaches its speed). */
static double zk__excess(double d, double v, double a)
{
    if (d >= v * v / a) return v / a;
    return 2 * sqrt(d / a) - d / v;
}

static zk_status zk__bad(zk__sb_t *sb, zk_status st, const char *what, int i, double v,
                         const char *rule)
{
    zk__sb_str(sb, what);
    zk__sb_str(sb, "[");
    zk__sb_int(sb, i);
    zk__sb_str(sb, "]: ");
    zk__sb_num(sb, v);
    zk__sb_str(sb, rule);
    return st;
}

zk_status zk_exec_check(const double speeds[ZK_NJ], const double accel[ZK_NJ], char *msg,
                        size_t msglen)
{
    zk__sb_t sb;
    zk__sb_init(&sb, msg, msglen);
    if (!speeds || !accel) {
        zk__sb_str(&sb, !speeds ? "speeds: NULL" : "accel: NULL");
        return ZK_EINVAL;
    }
    for (int r = 0; r < 2; r++) {
        const char *w = r ? "accel" : "speeds";
        for (int i = 0; i < ZK_NJ; i++) {
            double x = r ? accel[i] : speeds[i];
            if (!isfinite(x)) return zk__bad(&sb, ZK_ENONFINITE, w, i, x, " is not a finite number");
            if (!(x > 0)) return zk__bad(&sb, ZK_ERANGE, w, i, x, " must be > 0");
        }
    }
    return ZK_OK;
}

zk_status zk_exec_accel(const zk_model_t *m, const double speeds[ZK_NJ], double k,
                        double accel[ZK_NJ], char *msg, size_t msglen)
{
    zk__sb_t sb;
    zk__sb_init(&sb, msg, msglen);
    if (!m || !speeds || !accel) {
        zk__sb_str(&sb, !m ? "model: NULL" : !speeds ? "speeds: NULL" : "accel: NULL");
        return ZK_EINVAL;
    }
    if (!isfinite(k) || !(k == 0 || (k >= ZK_ACCEL_K_MIN && k <= ZK_ACCEL_K_MAX))) {
        zk__sb_str(&sb, "acceleration factor: ");
        zk__sb_num(&sb, k);
        zk__sb_str(&sb, " 1/s: want 0 (the model's amax only) or within [0.001, 1000]");
        return isfinite(k) ? ZK_ERANGE : ZK_ENONFINITE;
    }
    for (int i = 0; i < ZK_NJ; i++) {
        double a = m->joint[i].amax;
        if (a == 0 && k == 0) {
            zk__sb_str(&sb, "joint ");
            zk__sb_int(&sb, i);
            zk__sb_str(&sb, " amax: the model has none and no acceleration factor was given");
            return ZK_EMODEL;
        }
        accel[i] = a != 0 ? a : k * speeds[i];
    }
    return zk_exec_check(speeds, accel, msg, msglen);
}

/* One move's state: its segments so far. */
typedef struct zk__move_t {
    int nseg;
    double vsum;        /* criterion 1's sum over the segments */
    double L[ZK_NJ];    /* per axis, the distance over the move */
} zk__move_t;

static double zk__close(zk__move_t *mv, const double *v, const double *a)
{
    double t = 0;
    if (mv->nseg == 1) { /* rest to rest, synchronized */
        for (int i = 0; i < ZK_NJ; i++) t = fmax(t, zk_exec_axis_time(mv->L[i], v[i], a[i]));
    } else if (mv->nseg > 1) { /* through entry points: the line at speed, one ramp */
        double x = 0;
        for (int i = 0; i < ZK_NJ; i++) x = fmax(x, zk__excess(mv->L[i], v[i], a[i]));
        t = mv->vsum + x;
    }
    memset(mv, 0, sizeof *mv);
    return t;
}

zk_status zk_exec_parts(const double q[][ZK_NJ], const unsigned char *feasible,
                        const short *group, const short *pose, int n,
                        const double speeds[ZK_NJ], const double accel[ZK_NJ],
                        double *times, int n_groups)
{
    zk_status st = zk_exec_check(speeds, accel, NULL, 0);
    if (st) return st;
    if (!q || !feasible || !pose || !times || n < 1 || n_groups < 1) return ZK_EINVAL;
    for (int k = 1; group && k < n; k++) /* first, so that times stay untouched on failure */
        if (feasible[k] && (group[k] < 0 || group[k] >= n_groups)) return ZK_EINVAL;
    for (int g = 0; g < n_groups; g++) times[g] = 0;
    zk__move_t mv;
    memset(&mv, 0, sizeof mv);
    const double *prev = q[0];
    int last_g = 0;
    for (int k = 1; k < n; k++) {
        if (!feasible[k]) continue;
        int g = group ? group[k] : 0;
        double seg = 0;
        for (int i = 0; i < ZK_NJ; i++) {
            double d = fabs(q[k][i] - prev[i]);
            seg = fmax(seg, d / speeds[i]);
            mv.L[i] += d;
        }
        mv.vsum += seg;
        mv.nseg++;
        prev = q[k];
        last_g = g;
        if (pose[k] >= 0) times[g] += zk__close(&mv, speeds, accel); /* a stop */
    }
    /* a path whose last stop was infeasible: its move ends where it got */
    if (mv.nseg) times[last_g] += zk__close(&mv, speeds, accel);
    return ZK_OK;
}

zk_status zk_exec_time(const double q[][ZK_NJ], const unsigned char *feasible,
                       const short *pose, int n, const double speeds[ZK_NJ],
                       const double accel[ZK_NJ], double *total)
{
    if (!total) return ZK_EINVAL;
    double t;
    zk_status st = zk_exec_parts(q, feasible, NULL, pose, n, speeds, accel, &t, 1);
    if (!st) *total = t;
    return st;
}
