/* src/jacobian.c - geometric Jacobian of joints 1..6 and the condition
 * numbers of SPEC 3.
 *
 * cond of a 3 x n block A comes from the characteristic polynomial of its
 * Gram matrix G = A A^T. Forming G first would square the conditioning
 * (sigma_min^2 only to eps * sigma_max^2), so the coefficients come from a
 * factor instead: modified Gram-Schmidt on A's rows gives A = L Q with L
 * 3x3 lower triangular and G = L L^T; then tr G, the sum of G's principal
 * 2x2 minors and det G = (l00 l11 l22)^2 are sums of squares of L's entries
 * and minors (Cauchy-Binet), accurate to about eps * sigma_max as an SVD
 * of A would be. The largest root comes from the trigonometric cubic
 * formula, the two others from Vieta without cancellation.
 *
 * Singular is +inf (SPEC 3): a block whose sigma_min <= n eps sigma_max
 * (n its column count, eps DBL_EPSILON) has a smallest singular value
 * that is rounding, indistinguishable from 0 - the numerical rank of
 * LAPACK and numpy.linalg.matrix_rank (tol = sigma_max max(M, N) eps). A
 * computed 8.7e48 at q5 = 0 is noise, not a number to compare. */
#include "zednik/jacobian.h"
#include "zk_math.h"
#include "zk_trig.h"

#include <float.h>

/* sqrt(lmax / lmin) for the eigenvalues of a 3x3 SPD matrix given its
 * characteristic polynomial l^3 - c2 l^2 + c1 l - c0; +inf when
 * sqrt(lmin / lmax) <= tol (numerically singular). */
static inline __attribute__((always_inline)) double zk__cond_from_invariants(double c2, double c1, double c0,
                                                                           double tol)
{
    /* Largest root: l = c2/3 + 2 sqrt(p) cos(phi). */
    double m3 = c2 / 3.0;
    double p = m3 * m3 - c1 / 3.0; /* = sum (l_i - m3)^2 / 6 >= 0 */
    double lmax;
    if (p <= 0) {
        lmax = m3;
    } else {
        double sp = sqrt(p);
        /* q = (l1-m)(l2-m)(l3-m) / 2 = -(cubic at m3) / 2 */
        double q = -0.5 * (m3 * m3 * m3 - c2 * m3 * m3 + c1 * m3 - c0);
        double r = q / (p * sp);
        if (r > 1) r = 1;
        if (r < -1) r = -1;
        lmax = m3 + 2.0 * sp * cos(acos(r) / 3.0);
    }
    /* The other two have product c0 / lmax and sum (c1 - c0 / lmax) / lmax
     * (Vieta); with S = c1 - c0 / lmax = lmax (lmid + lmin):
     * lmax lmid = (S + sqrt(S^2 - 4 c0 lmax)) / 2 and
     * lmax / lmin = lmax^2 lmid / c0, no cancellation anywhere. */
    double S = c1 - c0 / lmax;
    double disc = S * S - 4.0 * c0 * lmax;
    if (disc < 0) disc = 0;
    double r2 = lmax * 0.5 * (S + sqrt(disc)) / c0;
    if (!(r2 >= 1)) return r2 >= 0 ? 1.0 : INFINITY; /* round-off at cond ~ 1 */
    if (r2 * (tol * tol) >= 1) return INFINITY; /* sigma_min / sigma_max <= tol */
    return sqrt(r2);
}

/* Joint i's column of the geometric Jacobian at the point pe: the linear
 * part z_i x (pe - p_i) and the angular part z_i. */
static inline __attribute__((always_inline)) void zk__column(const zk_fk_t *fk, int i,
                                                            const double pe[3], double lin[3],
                                                            double ang[3])
{
    double r[3];
    zk_rot_col(fk->frame[i].R, 2, ang);
    zk_vec3_sub(pe, fk->frame[i].p, r);
    zk_vec3_cross(ang, r, lin);
}

void zk_jacobian_from_fk(const zk_fk_t *fk, double J[6][6])
{
    const double *pe = fk->frame[6].p;
    for (int i = 0; i < 6; i++) {
        double z[3], v[3];
        zk__column(fk, i, pe, v, z);
        for (int k = 0; k < 3; k++) {
            J[k][i] = v[k];
            J[3 + k][i] = z[k];
        }
    }
}

zk_status zk_jacobian(const zk_model_t *m, const double q[ZK_NJ], double J[6][6])
{
    zk_fk_t fk;
    if (!J) return ZK_EINVAL;
    zk_status st = zk_fk(m, q, &fk);
    if (st) return st;
    zk_jacobian_from_fk(&fk, J);
    return ZK_OK;
}

/* Inlined with a constant n (3 or 6) so the row loops unroll; tol is the
 * singular threshold of the block's true column count. */
static inline __attribute__((always_inline)) double zk__cond3_n(const double cols[][3],
                                                               const int n, double tol)
{
    /* A = L Q by Gram-Schmidt on A's rows r0, r1, r2, kept unnormalized
     * (u0 = r0, u1 = r1 - a u0, u2 = r2 - b u0 - c u1) so that only squares
     * of L's entries appear: no square roots on the critical path. */
    double u0[6], u1[6], r2[6];
    double n0 = 0, d10 = 0, d20 = 0;
    for (int j = 0; j < n; j++) {
        u0[j] = cols[j][0];
        u1[j] = cols[j][1];
        r2[j] = cols[j][2];
        n0 += u0[j] * u0[j];
        d10 += u1[j] * u0[j];
        d20 += r2[j] * u0[j];
    }
    if (!(n0 > 0)) return INFINITY;
    double i0 = 1.0 / n0, a = d10 * i0, b = d20 * i0;
    double n1 = 0, d21 = 0;
    for (int j = 0; j < n; j++) {
        u1[j] -= a * u0[j];
        r2[j] -= b * u0[j];
        n1 += u1[j] * u1[j];
        d21 += r2[j] * u1[j];
    }
    if (!(n1 > 0)) return INFINITY;
    double i1 = 1.0 / n1, c = d21 * i1, n2 = 0;
    for (int j = 0; j < n; j++) {
        double v = r2[j] - c * u1[j];
        n2 += v * v;
    }
    /* squares of L: l00^2 = n0, l10^2 = d10^2/n0, l20^2 = d20^2/n0,
     * l11^2 = n1, l21^2 = d21^2/n1, l22^2 = n2, and
     * m = l10 l21 - l11 l20 with m^2 = (d10 d21 - n1 d20)^2 / (n0 n1). */
    double s10 = d10 * d10 * i0, s20 = d20 * d20 * i0, s21 = d21 * d21 * i1;
    double mm = d10 * d21 - n1 * d20;
    double m2 = mm * mm * i0 * i1;
    double c2 = n0 + s10 + n1 + s20 + s21 + n2;
    double c1 = n0 * (n1 + s21 + n2) + m2 + n2 * (s10 + n1);
    double c0 = n0 * n1 * n2;
    if (!(c0 > 0)) return INFINITY;
    return zk__cond_from_invariants(c2, c1, c0, tol);
}

double zk_cond3(const double cols[][3], int n)
{
    if (n == 6) return zk__cond3_n(cols, 6, 6 * DBL_EPSILON);
    if (n == 3) return zk__cond3_n(cols, 3, 3 * DBL_EPSILON);
    if (n < 3 || n > 6) return NAN;
    double pad[6][3] = {{0}};
    for (int j = 0; j < n; j++)
        for (int i = 0; i < 3; i++) pad[j][i] = cols[j][i];
    /* zero columns change nothing; the threshold stays that of n columns */
    return zk__cond3_n((const double(*)[3])pad, 6, n * DBL_EPSILON);
}

zk_status zk_cond_from_fk(const zk_fk_t *fk, zk_cond_mode mode, double *cond_t,
                          double *cond_r)
{
    if (!fk || !cond_t || !cond_r) return ZK_EINVAL;
    double lin[6][3], ang[6][3];
    if (mode == ZK_COND_ROWS) {
        const double *pe = fk->frame[6].p;
        for (int i = 0; i < 6; i++) zk__column(fk, i, pe, lin[i], ang[i]);
        *cond_t = zk_cond3((const double(*)[3])lin, 6);
        *cond_r = zk_cond3((const double(*)[3])ang, 6);
        return ZK_OK;
    }
    if (mode == ZK_COND_WRIST) {
        const double *pw = fk->frame[5].p;
        for (int i = 0; i < 3; i++) {
            double z[3];
            zk__column(fk, i, pw, lin[i], z);
            zk_rot_col(fk->frame[3 + i].R, 2, ang[i]);
        }
        *cond_t = zk_cond3((const double(*)[3])lin, 3);
        *cond_r = zk_cond3((const double(*)[3])ang, 3);
        return ZK_OK;
    }
    return ZK_EINVAL;
}

zk_status zk_cond(const zk_model_t *m, const double q[ZK_NJ], zk_cond_mode mode,
                  double *cond_t, double *cond_r)
{
    zk_fk_t fk;
    zk_status st = zk_fk(m, q, &fk);
    if (st) return st;
    return zk_cond_from_fk(&fk, mode, cond_t, cond_r);
}
