/* zednik/geometry.h - poses and rigid transforms of the public API, and the
 * one set of 3-vector, quaternion and rotation helpers that the library and
 * the tools share (nothing else re-derives a dot product, a cross product,
 * a quaternion's norm, R^T v or a rotation vector).
 *
 * A pose is a position and a unit quaternion (w, x, y, z); a transform is a
 * rotation matrix (row-major) and a translation. Conversions and the
 * quaternion check of SPEC 5.1 live here. */
#ifndef ZEDNIK_GEOMETRY_H
#define ZEDNIK_GEOMETRY_H

#include <math.h>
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

/* Transform -> pose; the quaternion has w > 0, or w = +0 and its first
 * nonzero of x, y, z positive (one rotation, one quaternion). */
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

/* Rotation matrix of a rotation vector w (axis * angle; Rodrigues), and
 * back: the rotation vector of R, angle in [0, pi]. */
void zk_rot_exp(const double w[3], double R[3][3]);
void zk_rot_log(const double R[3][3], double w[3]);

/* ---- 3-vectors and 3x3 rotations, inline: the hot paths (FK, IK,
 * condition numbers) pay no call. The sums run in index order (results
 * are bit for bit those of the written-out formulas); every output may
 * alias an input. */

static inline double zk_vec3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* out = a - b */
static inline void zk_vec3_sub(const double a[3], const double b[3], double out[3])
{
    out[0] = a[0] - b[0]; out[1] = a[1] - b[1]; out[2] = a[2] - b[2];
}

/* out = a x b */
static inline void zk_vec3_cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x; out[1] = y; out[2] = z;
}

static inline double zk_vec3_norm(const double a[3]) { return sqrt(zk_vec3_dot(a, a)); }

/* |q| of a quaternion (w, x, y, z), its squares summed in that order. */
static inline double zk_quat_norm(const double q[4])
{
    return sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
}

/* |a - b| */
static inline double zk_vec3_dist(const double a[3], const double b[3])
{
    double d[3];
    zk_vec3_sub(a, b, d);
    return zk_vec3_norm(d);
}

/* Column j of R (axis j of the frame). */
static inline void zk_rot_col(const double R[3][3], int j, double out[3])
{
    out[0] = R[0][j]; out[1] = R[1][j]; out[2] = R[2][j];
}

/* out = R^T v (a direction into the frame of R). */
static inline void zk_rot_tapply(const double R[3][3], const double v[3], double out[3])
{
    double x = R[0][0] * v[0] + R[1][0] * v[1] + R[2][0] * v[2];
    double y = R[0][1] * v[0] + R[1][1] * v[1] + R[2][1] * v[2];
    double z = R[0][2] * v[0] + R[1][2] * v[1] + R[2][2] * v[2];
    out[0] = x; out[1] = y; out[2] = z;
}

/* out = A B */
static inline void zk_rot_mul(const double A[3][3], const double B[3][3], double out[3][3])
{
    double r[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out[i][j] = r[i][j];
}

/* out = A^T B (B seen from A) */
static inline void zk_rot_tmul(const double A[3][3], const double B[3][3], double out[3][3])
{
    double r[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r[i][j] = A[0][i] * B[0][j] + A[1][i] * B[1][j] + A[2][i] * B[2][j];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out[i][j] = r[i][j];
}

#ifdef __cplusplus
}
#endif
#endif
