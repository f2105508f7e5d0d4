/* tests/testutil.c - shared test helpers (see testutil.h). */
#include "testutil.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

void zk__assert_near(double got, double want, double tol, const char *expr, const char *file,
                     int line, const char *fmt, ...)
{
    double d = got - want;
    if (fabs(d) <= tol) return;
    char what[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    print_error("%s:%d: %s: %s = %.17g, want %.17g (difference %.3g, tolerance %.3g)\n", file,
                line, what, expr, got, want, d, tol);
    _fail(file, line);
}

void zk_rng_seed(zk_rng_t *r, uint64_t seed) { r->s = seed ? seed : 0x9e3779b97f4a7c15ull; }

static uint64_t zk__next(zk_rng_t *r)
{
    /* xorshift64* */
    r->s ^= r->s >> 12;
    r->s ^= r->s << 25;
    r->s ^= r->s >> 27;
    return r->s * 2685821657736338717ull;
}

double zk_rng_uniform(zk_rng_t *r, double lo, double hi)
{
    double u = (double)(zk__next(r) >> 11) * (1.0 / 9007199254740992.0);
    return lo + (hi - lo) * u;
}

void zk_rand_config(zk_rng_t *r, const zk_model_t *m, double margin, double q[ZK_NJ])
{
    for (int k = 0; k < ZK_NJ; k++)
        q[k] = zk_rng_uniform(r, m->joint[k].min + margin, m->joint[k].max - margin);
}

double zk_tf_pos_err(const zk_tf_t *a, const zk_tf_t *b)
{
    double d;
    zk_tf_distance(a, b, &d, NULL);
    return d;
}

double zk_tf_rot_err(const zk_tf_t *a, const zk_tf_t *b)
{
    double d;
    zk_tf_distance(a, b, NULL, &d);
    return d;
}

double zk_angdiff(double a, double b)
{
    double d = fmod(a - b, 2 * M_PI);
    if (d > M_PI) d -= 2 * M_PI;
    if (d <= -M_PI) d += 2 * M_PI;
    return d;
}

void zk_perturbed_model(zk_rng_t *r, zk_model_t *m)
{
    zk_model_nominal(m);
    for (int k = 0; k < ZK_NJ; k++) {
        zk_joint_t *j = &m->joint[k];
        if (k > 0) j->dtheta = zk_rng_uniform(r, -2e-3, 2e-3);
        j->dalpha = zk_rng_uniform(r, -1e-3, 1e-3);
        j->da = zk_rng_uniform(r, -1e-3, 1e-3);
        j->dd = zk_rng_uniform(r, -1e-3, 1e-3);
    }
    m->joint[2].beta = zk_rng_uniform(r, -1e-3, 1e-3); /* Hayati at L-U */
    m->joint[2].dd = 0;
    zk_model_validate(m, NULL, 0);
}

void zk_fd_jacobian(const zk_model_t *m, const double q[ZK_NJ], double h, double J[6][6])
{
    for (int c = 0; c < 6; c++) {
        double qp[ZK_NJ], qm[ZK_NJ];
        memcpy(qp, q, sizeof qp);
        memcpy(qm, q, sizeof qm);
        qp[c + 1] += h;
        qm[c + 1] -= h;
        zk_tf_t a, b;
        zk_fk_tool(m, qp, &a);
        zk_fk_tool(m, qm, &b);
        double W[3][3];
        for (int i = 0; i < 3; i++) {
            J[i][c] = (a.p[i] - b.p[i]) / (2 * h);
            for (int j = 0; j < 3; j++) {
                double s = 0;
                for (int k = 0; k < 3; k++) s += (a.R[i][k] - b.R[i][k]) * a.R[j][k];
                W[i][j] = s / (2 * h);
            }
        }
        J[3][c] = 0.5 * (W[2][1] - W[1][2]);
        J[4][c] = 0.5 * (W[0][2] - W[2][0]);
        J[5][c] = 0.5 * (W[1][0] - W[0][1]);
    }
}

void zk_test_start_at_zero(zk_request_t *r, const zk_model_t *m)
{
    zk_request_defaults(r, m);
    double q0[ZK_NJ] = {0};
    zk_tf_t t;
    zk_fk_tool(m, q0, &t);
    zk_pose_from_tf(&t, &r->poses[0]);
    r->n_poses = 1;
    r->has_seed = 1;
    r->start_extaxis = 0;
}
