/* tools/calib/calib_spqr.h - the calibrator's linear algebra through SuiteSparseQR:
 * damped least-squares steps and the rank-revealing QR of the scaled
 * Jacobian. Matrices come in dense column-major (m rows, n columns) and are
 * handed to SPQR as sparse ones (track-offset and reflector columns are
 * mostly zero). The only file that sees SuiteSparse. */
#ifndef ZK_TOOLS_CALIB_SPQR_H
#define ZK_TOOLS_CALIB_SPQR_H

typedef struct zk_lsq_t zk_lsq_t;

zk_lsq_t *zk_lsq_start(void);
void zk_lsq_finish(zk_lsq_t *c);

/* x = argmin |J x - b|^2 + mu^2 |x|^2 (mu >= 0). 0, or -1 on failure. */
int zk_lsq_damped(zk_lsq_t *c, const double *J, int m, int n, const double *b, double mu,
                  double *x);

/* QR of J in the given column order (no pivoting): a column whose part
 * orthogonal to the live columns before it has norm <= tol is dead.
 * live[j] = 1/0; R (n x n, column-major, zero-filled) gets the squeezed R:
 * row i belongs to the i-th live column; a dead column's entries are its
 * coordinates in those rows. Returns the rank, or -1. */
int zk_lsq_qr(zk_lsq_t *c, const double *J, int m, int n, double tol, int *live, double *R);

#endif
