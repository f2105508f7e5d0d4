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
 * formula, the two others from Vieta without cancellation. */
#include "zednik/jacobian.h"
#include "zk_math.h"
#include "zk_trig.h"

/* sqrt(lmax / lmin) for the eigenvalues of a 3x3 SPD matrix given its
 * characteristic polynomial l^3 - c2 l^2 + c1 l - c0. */
static inline __attribute__((always_inline)) double zk__cond_from_invariants(double c2, double c1, double c0)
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
    /* The other two: product pr = c0 / lmax, sum s = (c1 - pr) / lmax. */
    double pr = c0 / lmax;
    double s = (c1 - pr) / lmax;
    double disc = s * s - 4.0 * pr;
    if (disc < 0) disc = 0;
    double lmid = 0.5 * (s + sqrt(disc));
    double lmin = lmid > 0 ? pr / lmid : 0;
    if (!(lmin > 0)) return INFINITY;
    return sqrt(lmax / lmin);
}

void zk_jacobian_from_fk(const zk_fk_t *fk, double J[6][6])
{
    const double *pe = fk->frame[6].p;
    for (int i = 0; i < 6; i++) {
        double z[3], r[3], v[3];
        zk__col(fk->frame[i].R, 2, z);
        zk__sub(pe, fk->frame[i].p, r);
        zk__cross(z, r, v);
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

/* Inlined with a constant n (3 or 6) so the row loops unroll. */
static inline __attribute__((always_inline)) double zk__cond3_n(const double cols[][3],
                                                               const int n)
{
    /* A = L Q by modified Gram-Schmidt on the rows r_k (k = 0..2) of A. */
    double r0[6], r1[6], r2[6];
    for (int j = 0; j < n; j++) {
        r0[j] = cols[j][0];
        r1[j] = cols[j][1];
        r2[j] = cols[j][2];
    }
    double l00 = 0;
    for (int j = 0; j < n; j++) l00 += r0[j] * r0[j];
    l00 = sqrt(l00);
    if (!(l00 > 0)) return INFINITY;
    double l10 = 0, l20 = 0, i00 = 1.0 / l00;
    for (int j = 0; j < n; j++) {
        r0[j] *= i00;
        l10 += r1[j] * r0[j];
        l20 += r2[j] * r0[j];
    }
    double l11 = 0;
    for (int j = 0; j < n; j++) {
        r1[j] -= l10 * r0[j];
        r2[j] -= l20 * r0[j];
        l11 += r1[j] * r1[j];
    }
    l11 = sqrt(l11);
    if (!(l11 > 0)) return INFINITY;
    double l21 = 0, i11 = 1.0 / l11;
    for (int j = 0; j < n; j++) {
        r1[j] *= i11;
        l21 += r2[j] * r1[j];
    }
    double l22 = 0;
    for (int j = 0; j < n; j++) {
        double v = r2[j] - l21 * r1[j];
        l22 += v * v;
    }
    l22 = sqrt(l22);
    /* Invariants of G = L L^T from L itself (Cauchy-Binet on a triangle). */
    double c2 = l00 * l00 + l10 * l10 + l11 * l11 + l20 * l20 + l21 * l21 + l22 * l22;
    double m = l10 * l21 - l11 * l20;
    double c1 = l00 * l00 * (l11 * l11 + l21 * l21 + l22 * l22) + m * m +
                l22 * l22 * (l10 * l10 + l11 * l11);
    double det = l00 * l11 * l22;
    double c0 = det * det;
    if (!(c0 > 0)) return INFINITY;
    return zk__cond_from_invariants(c2, c1, c0);
}

double zk_cond3(const double cols[][3], int n)
{
    if (n == 6) return zk__cond3_n(cols, 6);
    if (n == 3) return zk__cond3_n(cols, 3);
    if (n < 3 || n > 6) return NAN;
    double pad[6][3] = {{0}};
    for (int j = 0; j < n; j++)
        for (int i = 0; i < 3; i++) pad[j][i] = cols[j][i];
    return zk__cond3_n((const double(*)[3])pad, 6); /* zero columns change nothing */
}

zk_status zk_cond_from_fk(const zk_fk_t *fk, zk_cond_mode mode, double *cond_t,
                          double *cond_r)
{
    if (!fk || !cond_t || !cond_r) return ZK_EINVAL;
    double lin[6][3], ang[6][3];
    if (mode == ZK_COND_ROWS) {
        const double *pe = fk->frame[6].p;
        for (int i = 0; i < 6; i++) {
            double r[3];
            zk__col(fk->frame[i].R, 2, ang[i]);
            zk__sub(pe, fk->frame[i].p, r);
            zk__cross(ang[i], r, lin[i]);
        }
        *cond_t = zk_cond3((const double(*)[3])lin, 6);
        *cond_r = zk_cond3((const double(*)[3])ang, 6);
        return ZK_OK;
    }
    if (mode == ZK_COND_WRIST) {
        const double *pw = fk->frame[5].p;
        for (int i = 0; i < 3; i++) {
            double z[3], r[3];
            zk__col(fk->frame[i].R, 2, z);
            zk__sub(pw, fk->frame[i].p, r);
            zk__cross(z, r, lin[i]);
            zk__col(fk->frame[3 + i].R, 2, ang[i]);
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
