/* src/zk_math.h - small private math shared by the core: 3-vectors, 3x3
 * matrices, angle wrapping. Header-only and inline so the hot paths (FK, IK,
 * condition numbers) pay no call overhead; nothing else re-derives these. */
#ifndef ZK_MATH_H
#define ZK_MATH_H

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define ZK__2PI (2.0 * M_PI)

static inline double zk__dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void zk__cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x; out[1] = y; out[2] = z;
}

static inline void zk__sub(const double a[3], const double b[3], double out[3])
{
    out[0] = a[0] - b[0]; out[1] = a[1] - b[1]; out[2] = a[2] - b[2];
}

static inline double zk__norm(const double a[3]) { return sqrt(zk__dot(a, a)); }

/* out = R * v */
static inline void zk__mat_vec(const double R[3][3], const double v[3], double out[3])
{
    double x = R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2];
    double y = R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2];
    double z = R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2];
    out[0] = x; out[1] = y; out[2] = z;
}

/* out = R^T * v */
static inline void zk__mat_tvec(const double R[3][3], const double v[3], double out[3])
{
    double x = R[0][0] * v[0] + R[1][0] * v[1] + R[2][0] * v[2];
    double y = R[0][1] * v[0] + R[1][1] * v[1] + R[2][1] * v[2];
    double z = R[0][2] * v[0] + R[1][2] * v[1] + R[2][2] * v[2];
    out[0] = x; out[1] = y; out[2] = z;
}

/* Column j of R. */
static inline void zk__col(const double R[3][3], int j, double out[3])
{
    out[0] = R[0][j]; out[1] = R[1][j]; out[2] = R[2][j];
}

/* Wrap to (-pi, pi]; one add covers the usual (-3 pi, 3 pi]. */
static inline double zk__wrap(double a)
{
    if (a > M_PI) {
        a -= ZK__2PI;
        if (a > M_PI) {
            a = fmod(a, ZK__2PI);
            if (a > M_PI) a -= ZK__2PI;
            else if (a <= -M_PI) a += ZK__2PI;
        }
    } else if (a <= -M_PI) {
        a += ZK__2PI;
        if (a <= -M_PI) {
            a = fmod(a, ZK__2PI);
            if (a > M_PI) a -= ZK__2PI;
            else if (a <= -M_PI) a += ZK__2PI;
        }
    }
    return a;
}

static inline int zk__all_finite(const double *v, int n)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(v[i])) return 0;
    return 1;
}

/* Rotation angle of R_a^T R_b, robust for small and large angles. */
static inline double zk__rot_angle_between(const double A[3][3], const double B[3][3])
{
    /* M = A^T B; angle = atan2(|vee(M - M^T)| / 2, (tr M - 1) / 2) */
    double M[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            M[i][j] = A[0][i] * B[0][j] + A[1][i] * B[1][j] + A[2][i] * B[2][j];
    double vx = M[2][1] - M[1][2], vy = M[0][2] - M[2][0], vz = M[1][0] - M[0][1];
    double s = 0.5 * sqrt(vx * vx + vy * vy + vz * vz);
    double c = 0.5 * (M[0][0] + M[1][1] + M[2][2] - 1.0);
    return atan2(s, c);
}

#endif
