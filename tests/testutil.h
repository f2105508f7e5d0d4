/* tests/testutil.h - shared test helpers: a deterministic RNG, random
 * configurations inside the limits, pose comparison, a near-equality
 * assertion that explains its failures. */
#ifndef ZK_TESTUTIL_H
#define ZK_TESTUTIL_H

#include <stdint.h>
#include "zednik/zednik.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Fails the cmocka test unless |got - want| <= tol (NaN fails). The
 * message names the expression, got, want, the difference, the tolerance,
 * the case (printf-style, required) and the caller's file:line: cmocka's
 * assert_float_equal casts to float and says neither value nor case. */
#define zk_assert_near(got, want, tol, ...) \
    zk__assert_near((got), (want), (tol), #got, __FILE__, __LINE__, __VA_ARGS__)
void zk__assert_near(double got, double want, double tol, const char *expr, const char *file,
                     int line, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 7, 8)))
#endif
    ;

typedef struct zk_rng_t { uint64_t s; } zk_rng_t;

void zk_rng_seed(zk_rng_t *r, uint64_t seed);
double zk_rng_uniform(zk_rng_t *r, double lo, double hi);

/* q0..q6 strictly inside the model's limits (margin from each end). */
void zk_rand_config(zk_rng_t *r, const zk_model_t *m, double margin, double q[ZK_NJ]);

/* Position and rotation distance of two transforms. */
double zk_tf_pos_err(const zk_tf_t *a, const zk_tf_t *b);
double zk_tf_rot_err(const zk_tf_t *a, const zk_tf_t *b);

/* Angle difference wrapped to (-pi, pi]. */
double zk_angdiff(double a, double b);

/* The geometric Jacobian by central differences of FK (tool frame), step
 * h: linear rows from positions, angular rows from vee(dR R^T). */
void zk_fd_jacobian(const zk_model_t *m, const double q[ZK_NJ], double h, double J[6][6]);

/* Empties r (defaults) and puts the start at q = 0 (pose, track 0, zero
 * seed); poses, groups and lin_interpolation are the caller's. */
void zk_test_start_at_zero(zk_request_t *r, const zk_model_t *m);

/* A model perturbed by realistic calibration errors (1-2 mrad, 1 mm). */
void zk_perturbed_model(zk_rng_t *r, zk_model_t *m);

#ifdef __cplusplus
}
#endif
#endif
