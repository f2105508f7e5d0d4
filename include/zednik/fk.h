/* zednik/fk.h - forward kinematics: every DH frame, tool0, the tool frame and
 * the wrist centre P, in the world frame W (SPEC 1.1). */
#ifndef ZEDNIK_FK_H
#define ZEDNIK_FK_H

#include "zednik/model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct zk_fk_t {
    zk_tf_t base;          /* T_W^0: the track runs along base z */
    zk_tf_t frame[ZK_NJ];  /* frame[k]: after DH row k; joint k+1 turns about
                              frame[k] z; frame[5].p = P; frame[6] = tool0 */
    zk_tf_t tool;          /* frame[6] * model tool */
} zk_fk_t;

/* All frames for q = (q0..q6). ZK_ENONFINITE for a NaN/inf joint value;
 * joint limits are not checked here. */
zk_status zk_fk(const zk_model_t *m, const double q[ZK_NJ], zk_fk_t *out);

/* Only the tool frame (faster). */
zk_status zk_fk_tool(const zk_model_t *m, const double q[ZK_NJ], zk_tf_t *tool);

/* Wrist centre P in W. */
zk_status zk_fk_wrist(const zk_model_t *m, const double q[ZK_NJ], double p[3]);

#ifdef __cplusplus
}
#endif
#endif
