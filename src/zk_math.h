/* src/zk_math.h - small private math of the core: angle wrapping, the
 * finiteness check, the angle between two rotations. The 3-vector and
 * rotation helpers are public (zednik/geometry.h: the tools use them too).
 * Header-only and inline so the hot paths pay no call overhead. */
#ifndef ZK_MATH_H
#define ZK_MATH_H

#include <math.h>
#include "zednik/geometry.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define ZK__2PI (2.0 * M_PI)

/* Wrap to (-pi, pi]: the general case (any magnitude). */
static __attribute__((noinline, cold, unused)) double zk__wrap_slow(double a)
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

/* Wrap to (-pi, pi]; one add covers the usual (-3 pi, 3 pi]. Branch-free
 * there (the IK's angles are random: a branch would mispredict), the same
 * doubles as zk__wrap_slow (a - 2 pi k with k in {-1, 0, 1}: a - 0 = a,
 * a - (-2 pi) = a + 2 pi exactly); k from the two compares as integers
 * (setcc, no jump), and the bounds' check is one compare (|r| = pi
 * exactly goes the slow way too, which returns pi for a = pi). */
static inline double zk__wrap(double a)
{
    double k = (double)((a > M_PI) - (a <= -M_PI));
    double r = a - ZK__2PI * k;
    if (!(fabs(r) < M_PI)) return zk__wrap_slow(a);
    return r;
}

/* zk__wrap for an a known to lie in (-3 pi, 3 pi] (e.g. a sum of two angles
 * in [-pi, pi]): the same step, without the bounds' check (x - 2 pi and
 * x + 2 pi are exact there, so the result is in (-pi, pi]). */
static inline double zk__wrap_near(double a)
{
    double k = (double)((a > M_PI) - (a <= -M_PI));
    return a - ZK__2PI * k;
}

/* cos and sin, exact for the structural angles 0, +-pi/2, pi (the DH rows'
 * alphas and offsets: FK's fast row kinds need exact 0 and +-1). */
static inline void zk__cs_exact(double ang, double *c, double *s)
{
    if (ang == 0.0) { *c = 1; *s = 0; }
    else if (ang == M_PI / 2) { *c = 0; *s = 1; }
    else if (ang == -M_PI / 2) { *c = 0; *s = -1; }
    else if (ang == M_PI || ang == -M_PI) { *c = -1; *s = 0; }
    else { *c = cos(ang); *s = sin(ang); }
}

/* 1 if v[0..n) are all finite: v - v is 0 for a finite v, NaN for inf and
 * NaN, so one compare on the sum (no branch per element). */
static inline int zk__all_finite(const double *v, int n)
{
    double z = 0;
    for (int i = 0; i < n; i++) z += v[i] - v[i];
    return z == 0;
}

/* zk__all_finite of a transform's 12 numbers, unrolled into four
 * independent sums (the IK's entry check: no loop, no long chain). */
static inline int zk__tf_finite(const zk_tf_t *t)
{
    const double *r = &t->R[0][0], *p = t->p;
    double z0 = (r[0] - r[0]) + (r[1] - r[1]) + (r[2] - r[2]);
    double z1 = (r[3] - r[3]) + (r[4] - r[4]) + (r[5] - r[5]);
    double z2 = (r[6] - r[6]) + (r[7] - r[7]) + (r[8] - r[8]);
    double z3 = (p[0] - p[0]) + (p[1] - p[1]) + (p[2] - p[2]);
    return (z0 + z1) + (z2 + z3) == 0;
}

/* Rotation angle of R_a^T R_b, robust for small and large angles. */
static inline double zk__rot_angle_between(const double A[3][3], const double B[3][3])
{
    /* M = A^T B; angle = atan2(|vee(M - M^T)| / 2, (tr M - 1) / 2) */
    double M[3][3];
    zk_rot_tmul(A, B, M);
    double vx = M[2][1] - M[1][2], vy = M[0][2] - M[2][0], vz = M[1][0] - M[0][1];
    double s = 0.5 * sqrt(vx * vx + vy * vy + vz * vz);
    double c = 0.5 * (M[0][0] + M[1][1] + M[2][2] - 1.0);
    return atan2(s, c);
}

#endif
