/* src/jacobian.c - geometric Jacobian of joints 1..6 and the condition
 * numbers of SPEC 3.
 *
 * cond of a 3 x n block A comes from the characteristic polynomial of its
 * Gram matrix G = A A^T, whose coefficients are computed from A itself by
 * Cauchy-Binet: tr G = sum |a_i|^2, the sum of G's principal 2x2 minors =
 * sum_{i<j} |a_i x a_j|^2, det G = sum_{i<j<k} (a_i . (a_j x a_k))^2.
 * Forming G first would square the conditioning (sigma_min^2 only to
 * eps * sigma_max^2); the minors keep sigma_min to about eps * sigma_max,
 * as an SVD of A would. The largest root comes from the trigonometric cubic
 * formula, the two others from Vieta without cancellation. */
#include "zednik/jacobian.h"
#include "zk_math.h"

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

double zk_cond3(const double cols[][3], int n)
{
    double c2 = 0, c1 = 0, c0 = 0;
    double x[15][3];
    int idx[6][6];
    int np = 0;
    for (int i = 0; i < n; i++) c2 += zk__dot(cols[i], cols[i]);
    for (int j = 0; j < n; j++)
        for (int k = j + 1; k < n; k++) {
            zk__cross(cols[j], cols[k], x[np]);
            c1 += zk__dot(x[np], x[np]);
            idx[j][k] = np++;
        }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            for (int k = j + 1; k < n; k++) {
                double t = zk__dot(cols[i], x[idx[j][k]]);
                c0 += t * t;
            }
    if (!(c0 > 0) || !(c2 > 0)) return INFINITY;
    /* Largest root of l^3 - c2 l^2 + c1 l - c0: l = c2/3 + 2 sqrt(p) cos(phi). */
    double m3 = c2 / 3.0;
    double p = m3 * m3 - c1 / 3.0;      /* = sum (l_i - m3)^2 / 6 >= 0 */
    double lmax;
    if (p <= 0) {
        lmax = m3;
    } else {
        double sp = sqrt(p);
        /* q = (l1-m)(l2-m)(l3-m) / 2 = -(cubic at m3) / 2 */
        double q = 0.5 * (m3 * m3 * m3 - c2 * m3 * m3 + c1 * m3 - c0);
        q = -q;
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
