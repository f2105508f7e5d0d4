/* src/zk_trig.h - private inline sin/cos for the hot paths (FK, IK).
 *
 * A libm call costs ~9 ns here and cannot overlap with the FK chain; this
 * inline version reduces by pi/2 in three parts (Cody-Waite: exact for the
 * joint angles we see, |x| < 1e5) and evaluates the classic degree-13/14
 * minimax kernels on [-pi/4, pi/4] (about 1 ulp). Larger |x| falls back
 * to libm. */
#ifndef ZK_TRIG_H
#define ZK_TRIG_H

#include <math.h>

static inline __attribute__((always_inline)) void zk__sincos(double x, double *s_out,
                                                            double *c_out)
{
    if (!(fabs(x) < 1e5)) {
        *s_out = sin(x);
        *c_out = cos(x);
        return;
    }
    /* pi/2 = P1 + P2 + P3 (P1, P2 with trailing zero bits: k * P exact) */
    const double P1 = 1.57079632673412561417e+00;
    const double P2 = 6.07710050630396597660e-11;
    const double P3 = 2.02226624879595063154e-21;
    double fk = x * 0.63661977236758134308;
    long k = (long)(fk + (fk >= 0 ? 0.5 : -0.5));
    double dk = (double)k;
    double r = ((x - dk * P1) - dk * P2) - dk * P3;
    double z = r * r;
    /* sin(r) = r + r^3 S(z), cos(r) = 1 - z/2 + z^2 C(z) */
    double S = -1.66666666666666324348e-01 +
               z * (8.33333333332248946124e-03 +
               z * (-1.98412698298579493134e-04 +
               z * (2.75573137070700676789e-06 +
               z * (-2.50507602534068634195e-08 +
               z * 1.58969099521155010221e-10))));
    double C = 4.16666666666666019037e-02 +
               z * (-1.38888888888741095749e-03 +
               z * (2.48015872894767294178e-05 +
               z * (-2.75573143513906633035e-07 +
               z * (2.08757232129817482790e-09 +
               z * -1.13596475577881948265e-11))));
    double sn = r + r * z * S;
    double hz = 0.5 * z, w = 1.0 - hz;
    double cs = w + (((1.0 - w) - hz) + z * z * C);
    /* Quadrant k & 3 without branches (random angles would mispredict):
     * odd k swaps sin and cos (products with exact 0/1, so no rounding);
     * bit 1 of k flips sin, bit 1 of k + 1 flips cos. */
    double sw = (double)(k & 1), v = 1.0 - sw;
    double ss = 1.0 - 2.0 * (double)((k >> 1) & 1);
    double sc = 1.0 - 2.0 * (double)(((k + 1) >> 1) & 1);
    *s_out = ss * (sn * v + cs * sw);
    *c_out = sc * (cs * v + sn * sw);
}

#endif
