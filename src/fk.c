/* src/fk.c - forward kinematics over the model's rows (SPEC 1.1): every
 * frame, the tool frame, the wrist centre. One row step is
 * F <- F * Rz(theta) [* Tz(q) for the track] * prep.row[k]. */
#include "zednik/fk.h"
#include "zk_math.h"

/* F <- F * Rz(angle) * K (K: the row's constant part). */
static inline void zk__step_rev(zk_tf_t *F, double c, double s, const zk_tf_t *K)
{
    double R[3][3];
    for (int i = 0; i < 3; i++) {
        double x = F->R[i][0], y = F->R[i][1];
        R[i][0] = c * x + s * y;
        R[i][1] = -s * x + c * y;
        R[i][2] = F->R[i][2];
    }
    for (int i = 0; i < 3; i++) {
        F->p[i] += R[i][0] * K->p[0] + R[i][2] * K->p[2]; /* K->p[1] == 0 */
        for (int j = 0; j < 3; j++)
            F->R[i][j] = R[i][0] * K->R[0][j] + R[i][1] * K->R[1][j] + R[i][2] * K->R[2][j];
    }
}

/* Row 0 (track): F <- F * Rz(theta0) * Tz(q0) * K. */
static inline void zk__step_track(const zk_model_t *m, zk_tf_t *F, double q0)
{
    double c = cos(m->prep.theta0[0]), s = sin(m->prep.theta0[0]);
    for (int i = 0; i < 3; i++) F->p[i] += q0 * F->R[i][2];
    zk__step_rev(F, c, s, &m->prep.row[0]);
}

static zk_status zk__check(const zk_model_t *m, const double *q, const void *out)
{
    if (!zk_model_ready(m) || !q || !out) return ZK_EINVAL;
    if (!zk__all_finite(q, ZK_NJ)) return ZK_ENONFINITE;
    return ZK_OK;
}

zk_status zk_fk(const zk_model_t *m, const double q[ZK_NJ], zk_fk_t *out)
{
    zk_status st = zk__check(m, q, out);
    if (st) return st;
    zk_tf_t F = m->world_base;
    out->base = F;
    zk__step_track(m, &F, q[0]);
    out->frame[0] = F;
    for (int k = 1; k < ZK_NJ; k++) {
        double a = m->prep.theta0[k] + q[k];
        zk__step_rev(&F, cos(a), sin(a), &m->prep.row[k]);
        out->frame[k] = F;
    }
    zk_tf_mul(&F, &m->tool, &out->tool);
    return ZK_OK;
}

zk_status zk_fk_tool(const zk_model_t *m, const double q[ZK_NJ], zk_tf_t *tool)
{
    zk_status st = zk__check(m, q, tool);
    if (st) return st;
    zk_tf_t F = m->world_base;
    zk__step_track(m, &F, q[0]);
    for (int k = 1; k < ZK_NJ; k++) {
        double a = m->prep.theta0[k] + q[k];
        zk__step_rev(&F, cos(a), sin(a), &m->prep.row[k]);
    }
    zk_tf_mul(&F, &m->tool, tool);
    return ZK_OK;
}

zk_status zk_fk_wrist(const zk_model_t *m, const double q[ZK_NJ], double p[3])
{
    zk_status st = zk__check(m, q, p);
    if (st) return st;
    zk_tf_t F = m->world_base;
    zk__step_track(m, &F, q[0]);
    for (int k = 1; k <= 5; k++) {
        double a = m->prep.theta0[k] + q[k];
        zk__step_rev(&F, cos(a), sin(a), &m->prep.row[k]);
    }
    for (int i = 0; i < 3; i++) p[i] = F.p[i];
    return ZK_OK;
}
