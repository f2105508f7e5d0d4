/* tools/calib/calib_spqr.c - see calib_spqr.h. SPQR works on 64-bit indices, so
 * everything here is cholmod_l_*. */
#include "calib/calib_spqr.h"

#include <stdlib.h>
#include <string.h>
#include <suitesparse/SuiteSparseQR_C.h>

struct zk_lsq_t { cholmod_common cc; };

zk_lsq_t *zk_lsq_start(void)
{
    zk_lsq_t *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    cholmod_l_start(&c->cc);
    c->cc.print = 0;
    return c;
}

void zk_lsq_finish(zk_lsq_t *c)
{
    if (!c) return;
    cholmod_l_finish(&c->cc);
    free(c);
}

/* Dense J (and mu I below it when mu > 0) as a sparse matrix. */
static cholmod_sparse *zk__sparse(zk_lsq_t *c, const double *J, int m, int n, double mu)
{
    size_t nnz = 0;
    for (size_t k = 0; k < (size_t)m * (size_t)n; k++) nnz += J[k] != 0;
    int rows = m + (mu > 0 ? n : 0);
    cholmod_sparse *A = cholmod_l_allocate_sparse((size_t)rows, (size_t)n, nnz + (size_t)n, 1, 1,
                                                  0, CHOLMOD_REAL, &c->cc);
    if (!A) return NULL;
    SuiteSparse_long *p = A->p, *ix = A->i;
    double *x = A->x;
    SuiteSparse_long k = 0;
    for (int j = 0; j < n; j++) {
        p[j] = k;
        for (int i = 0; i < m; i++) {
            double v = J[(size_t)j * (size_t)m + (size_t)i];
            if (v != 0) {
                ix[k] = i;
                x[k++] = v;
            }
        }
        if (mu > 0) {
            ix[k] = m + j;
            x[k++] = mu;
        }
    }
    p[n] = k;
    return A;
}

int zk_lsq_damped(zk_lsq_t *c, const double *J, int m, int n, const double *b, double mu,
                  double *xout)
{
    cholmod_sparse *A = zk__sparse(c, J, m, n, mu);
    if (!A) return -1;
    int rows = (int)A->nrow;
    cholmod_dense *B = cholmod_l_zeros((size_t)rows, 1, CHOLMOD_REAL, &c->cc);
    if (!B) {
        cholmod_l_free_sparse(&A, &c->cc);
        return -1;
    }
    memcpy(B->x, b, sizeof(double) * (size_t)m);
    cholmod_dense *X = SuiteSparseQR_C_backslash(SPQR_ORDERING_DEFAULT, SPQR_NO_TOL, A, B, &c->cc);
    int rc = -1;
    if (X) {
        memcpy(xout, X->x, sizeof(double) * (size_t)n);
        rc = 0;
        cholmod_l_free_dense(&X, &c->cc);
    }
    cholmod_l_free_dense(&B, &c->cc);
    cholmod_l_free_sparse(&A, &c->cc);
    return rc;
}

int zk_lsq_qr(zk_lsq_t *c, const double *J, int m, int n, double tol, int *live, double *R)
{
    cholmod_sparse *A = zk__sparse(c, J, m, n, 0);
    if (!A) return -1;
    cholmod_sparse *Rs = NULL;
    SuiteSparse_long *E = NULL;
    SuiteSparse_long rank =
        SuiteSparseQR_C(SPQR_ORDERING_FIXED, tol, n, 0, A, NULL, NULL, NULL, NULL, &Rs, &E,
                        NULL, NULL, NULL, &c->cc);
    cholmod_l_free_sparse(&A, &c->cc);
    if (E) cholmod_l_free((size_t)n, sizeof *E, E, &c->cc); /* NULL for the fixed order */
    if (rank < 0 || !Rs) {
        if (Rs) cholmod_l_free_sparse(&Rs, &c->cc);
        return -1;
    }
    memset(R, 0, sizeof(double) * (size_t)n * (size_t)n);
    const SuiteSparse_long *p = Rs->p, *ix = Rs->i;
    const double *x = Rs->x;
    int row = 0;
    for (int j = 0; j < n; j++) {
        int last = -1;
        for (SuiteSparse_long k = p[j]; k < p[j + 1]; k++) {
            if (ix[k] < n) R[(size_t)j * (size_t)n + (size_t)ix[k]] = x[k];
            if (x[k] != 0 && ix[k] > last) last = (int)ix[k];
        }
        live[j] = last == row;
        if (live[j]) row++;
    }
    cholmod_l_free_sparse(&Rs, &c->cc);
    return row == rank ? (int)rank : -1;
}
