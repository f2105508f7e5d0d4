/* tests/testutil.c - shared test helpers (see testutil.h). */
#include "testutil.h"

#include <math.h>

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
