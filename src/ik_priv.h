/* src/ik_priv.h - what ik.c's closed form gives ik_select.c: the target
 * in the canonical frame and the branches, filtered. */
#ifndef ZK_IK_PRIV_H
#define ZK_IK_PRIV_H

#include "zednik/ik.h"

#define ZK__ONLY_FRONT 1u /* zk__ik_branches filters */
#define ZK__ONLY_UP 2u

/* Everything about the target that the branches share. */
typedef struct zk__target_t {
    double R6[3][3]; /* tool0 rotation in B; any arm other than the
                        GP180-120's rows: [x6, -y6, -z6] (ik.c) */
    double P[3];     /* wrist centre in B */
    double wz[3];    /* world z axis expressed in B (for the bulge) */
} zk__target_t;

/* Target tool frame in W -> tool0 in canonical frame B. */
void zk__ik_target(const zk_model_t *m, const zk_tf_t *tool_w, double q0, zk__target_t *t);
/* The closed-form branches of t (only: ZK__ONLY_* filters; ref: the
 * reference for free angles, may be NULL); returns how many. */
int zk__ik_branches(const zk_model_t *m, const zk__target_t *t, const double *ref, unsigned only,
                    zk_ik_sol_t *out);
/* ZK_EINVAL (NULL, unvalidated), ZK_ENONFINITE, or ZK_OK. */
zk_status zk__ik_check_in(const zk_model_t *m, const zk_tf_t *tool_w, double q0);

#endif
