/* tools/calib/calib_rigid.c - the least-squares rigid fit of SPEC 9 (Arun, Huang
 * and Blostein 1987): the SVD of the 3x3 cross-covariance by one-sided
 * Jacobi rotations, with the reflection fix for planar clouds. */
#include "calib/calib.h"

#include <math.h>
#include <string.h>

static void zk__svd3(double A[3][3], double V[3][3])
{
    memset(V, 0, 9 * sizeof(double));
    for (int i = 0; i < 3; i++) V[i][i] = 1;
    for (int sweep = 0; sweep < 60; sweep++) {
        double off = 0;
        for (int p = 0; p < 2; p++)
            for (int q = p + 1; q < 3; q++) {
                double a = 0, b = 0, g = 0;
                for (int i = 0; i < 3; i++) {
                    a += A[i][p] * A[i][p];
                    b += A[i][q] * A[i][q];
                    g += A[i][p] * A[i][q];
                }
                if (fabs(g) <= 1e-300 || fabs(g) <= 1e-15 * sqrt(a * b)) continue;
                off = fmax(off, fabs(g) / sqrt(a * b));
                double z = (b - a) / (2 * g);
                double t = (z >= 0 ? 1.0 : -1.0) / (fabs(z) + sqrt(1 + z * z));
                double c = 1 / sqrt(1 + t * t), s = c * t;
                for (int i = 0; i < 3; i++) {
                    double x = A[i][p], y = A[i][q];
                    A[i][p] = c * x - s * y;
                    A[i][q] = s * x + c * y;
                    x = V[i][p], y = V[i][q];
                    V[i][p] = c * x - s * y;
                    V[i][q] = s * x + c * y;
                }
            }
        if (off < 1e-15) break;
    }
}

static double zk__det3(const double M[3][3])
{
    return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
           M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
           M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
}

int zk_rigid_fit(const double (*a)[3], const double (*b)[3], int n, double R[3][3], double t[3])
{
    if (n < 3) return -1;
    double ca[3] = {0}, cb[3] = {0};
    for (int i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            ca[c] += a[i][c] / n;
            cb[c] += b[i][c] / n;
        }
    double H[3][3] = {{0}};
    for (int i = 0; i < n; i++)
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) H[r][c] += (a[i][r] - ca[r]) * (b[i][c] - cb[c]);
    double V[3][3], U[3][3], S[3];
    zk__svd3(H, V); /* H now holds U * S */
    int lo = 0;
    for (int j = 0; j < 3; j++) {
        double h[3];
        zk_rot_col(H, j, h);
        S[j] = zk_vec3_norm(h);
        if (S[j] < S[lo]) lo = j;
    }
    double smax = fmax(S[0], fmax(S[1], S[2]));
    int p = (lo + 1) % 3, q = (lo + 2) % 3;
    if (!(smax > 0) || fmin(S[p], S[q]) < 1e-9 * smax) return -1; /* collinear */
    for (int j = 0; j < 3; j++)
        for (int i = 0; i < 3; i++) U[i][j] = H[i][j] / S[j];
    if (S[lo] < 1e-9 * smax) { /* planar: complete U by the cross product */
        double up[3], uq[3], ul[3];
        zk_rot_col(U, p, up);
        zk_rot_col(U, q, uq);
        zk_vec3_cross(up, uq, ul);
        for (int i = 0; i < 3; i++) U[i][lo] = ul[i];
    }
    /* R = V U^T; the reflection fix flips the weakest direction */
    for (int pass = 0; pass < 2; pass++) {
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                R[r][c] = V[r][0] * U[c][0] + V[r][1] * U[c][1] + V[r][2] * U[c][2];
        if (zk__det3(R) > 0) break;
        for (int i = 0; i < 3; i++) V[i][lo] = -V[i][lo];
    }
    zk_rot_apply(R, ca, t);
    for (int r = 0; r < 3; r++) t[r] = cb[r] - t[r];
    return 0;
}
