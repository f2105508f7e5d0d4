/* zednik/jacobian.h - the geometric Jacobian of joints 1..6 and the two
 * condition numbers of SPEC 3, closed form and allocation-free. */
#ifndef ZEDNIK_JACOBIAN_H
#define ZEDNIK_JACOBIAN_H

#include "zednik/fk.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum zk_cond_mode {
    ZK_COND_ROWS = 0,  /* 3x6 linear and angular blocks at tool0 (default) */
    ZK_COND_WRIST = 1  /* 3x3 blocks of the wrist-centre Jacobian */
} zk_cond_mode;

/* J[row][col], rows 0-2 linear, 3-5 angular, col i = joint i+1, at tool0. */
void zk_jacobian_from_fk(const zk_fk_t *fk, double J[6][6]);
zk_status zk_jacobian(const zk_model_t *m, const double q[ZK_NJ], double J[6][6]);

/* 2-norm condition number sigma_max / sigma_min of the 3 x n matrix whose
 * columns are cols[0..n-1] (3 <= n <= 6), from the invariants of its Gram
 * matrix (no SVD). +inf when it is singular: sigma_min <= n DBL_EPSILON
 * sigma_max (numerical rank below 3, as numpy.linalg.matrix_rank), so every
 * finite value is below 1 / (n DBL_EPSILON), about 7.5e14 for n = 6 and
 * 1.5e15 for n = 3. NaN for n outside 3..6. */
double zk_cond3(const double cols[][3], int n);

zk_status zk_cond_from_fk(const zk_fk_t *fk, zk_cond_mode mode,
                          double *cond_t, double *cond_r);
zk_status zk_cond(const zk_model_t *m, const double q[ZK_NJ], zk_cond_mode mode,
                  double *cond_t, double *cond_r);

#ifdef __cplusplus
}
#endif
#endif
