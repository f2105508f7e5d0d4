/* zednik/exec.h - the executed time of a joint path (SPEC 13): criterion
 * 1's velocity limits plus per-axis acceleration limits, rest to rest at
 * every stop (the start and every pose), a trapezoid (or triangle) per
 * axis, the axes synchronized.
 *
 * A move of one segment (a joint move, or consecutive poses of a group)
 * costs max_i T_i(|dq_i|); a move through entry points (a linear move: the
 * point before, its entry points, the group's first pose) costs criterion
 * 1's velocity-only sum over its segments plus max_i (T_i(L_i) - L_i / v_i),
 * L_i the sum of |dq_i| over the move. Allocation-free, no printing. */
#ifndef ZEDNIK_EXEC_H
#define ZEDNIK_EXEC_H

#include <stddef.h>
#include "zednik/maxima.h"
#include "zednik/model.h"
#include "zednik/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The acceleration factor K (a_i = K v_i), per second: 0 (none), or
 * within [ZK_ACCEL_K_MIN, ZK_ACCEL_K_MAX] (below, a_i is so small that a
 * path's time is no number worth a request: 1e-300 gave 1e151 s). */
#define ZK_ACCEL_K_MIN 0.001
#define ZK_ACCEL_K_MAX 1000.0

/* T(d) of SPEC 13 for one axis: d / v + v / a when d >= v^2 / a (a
 * trapezoid), else 2 sqrt(d / a) (a triangle); 0 for d = 0. NaN when d is
 * negative or NaN, or v or a is not a finite number > 0. */
double zk_exec_axis_time(double d, double v, double a);

/* The accelerations of the seven axes (track first): the model's amax
 * where it has one, else k * speeds[i] (k > 0: the `--accel K` rule;
 * k = 0: the model's limits only). ZK_EMODEL naming the joint when an axis
 * has none ("joint 3 amax: the model has none and no acceleration factor
 * was given"); ZK_ERANGE / ZK_ENONFINITE for k outside [0, 1000] or a
 * speed that is not > 0; ZK_EINVAL for NULL. msg may be NULL. */
zk_status zk_exec_accel(const zk_model_t *m, const double speeds[ZK_NJ], double k,
                        double accel[ZK_NJ], char *msg, size_t msglen);

/* Checks speeds and accelerations: finite and > 0 (ZK_ENONFINITE, ZK_ERANGE
 * naming the axis: "accel[2]: -1 must be > 0"). */
zk_status zk_exec_check(const double speeds[ZK_NJ], const double accel[ZK_NJ], char *msg,
                        size_t msglen);

/* The executed time of a path of n points q[0..n-1] (q[k] = track,
 * q1..q6), per group: times[g] (g = 0..n_groups-1) is the sum of the
 * moves that end in group g (group[k] of the move's last point; group NULL:
 * every point in group 0). pose[k] < 0 marks an entry point (the path
 * plan's and the response's pose index), every other point is a stop.
 * Points with feasible[k] == 0 are skipped, as criterion 1 skips them.
 * Returns zk_exec_check's status (times untouched on failure). */
zk_status zk_exec_parts(const double q[][ZK_NJ], const unsigned char *feasible,
                        const short *group, const short *pose, int n,
                        const double speeds[ZK_NJ], const double accel[ZK_NJ],
                        double *times, int n_groups);

/* The executed time of the whole path into *total (zk_exec_parts with
 * every point in one group). */
zk_status zk_exec_time(const double q[][ZK_NJ], const unsigned char *feasible,
                       const short *pose, int n, const double speeds[ZK_NJ],
                       const double accel[ZK_NJ], double *total);

#ifdef __cplusplus
}
#endif
#endif
