/* zednik/geometry.h - poses and rigid transforms of the public API.
 *
 * A pose is a position and a unit quaternion (w, x, y, z); a transform is a
 * rotation matrix (row-major) and a translation. Conversions and the
 * quaternion check of SPEC 5.1 live here. */
#ifndef ZEDNIK_GEOMETRY_H
#define ZEDNIK_GEOMETRY_H

#include "zednik/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct zk_pose_t {
    double p[3]; /* position, metres */
    double q[4]; /* orientation quaternion (w, x, y, z) */
} zk_pose_t;

typedef struct zk_tf_t {
    double R[3][3]; /* rotation, row-major: R[i][j], column j = axis j */
    double p[3];    /* origin */
} zk_tf_t;

/* Quaternions whose norm is within this of 1 are accepted and normalized. */
#define ZK_QUAT_NORM_TOL 1e-3

/* Checks finiteness and the quaternion norm, writes the normalized pose.
 * ZK_ENONFINITE for a NaN/inf, ZK_EQUAT for a norm off by more than
 * ZK_QUAT_NORM_TOL (zero included). out may equal in. */
zk_status zk_pose_normalize(const zk_pose_t *in, zk_pose_t *out);

/* Unit quaternion -> transform (the quaternion is assumed unit). */
void zk_tf_from_pose(const zk_pose_t *pose, zk_tf_t *out);

/* Transform -> pose; the quaternion has w >= 0. */
void zk_pose_from_tf(const zk_tf_t *tf, zk_pose_t *out);

/* out = a * b; out may alias either. */
void zk_tf_mul(const zk_tf_t *a, const zk_tf_t *b, zk_tf_t *out);

/* out = inverse(a); out may alias a. */
void zk_tf_inv(const zk_tf_t *a, zk_tf_t *out);

/* out = R v (a direction); out = T p (a point: R p + T.p). out may alias
 * the input. */
void zk_rot_apply(const double R[3][3], const double v[3], double out[3]);
void zk_tf_apply(const zk_tf_t *T, const double p[3], double out[3]);

/* Identity transform. */
void zk_tf_identity(zk_tf_t *out);

/* Position distance (m) and rotation angle (rad) between two transforms. */
void zk_tf_distance(const zk_tf_t *a, const zk_tf_t *b, double *dpos, double *drot);

#ifdef __cplusplus
}
#endif
#endif
