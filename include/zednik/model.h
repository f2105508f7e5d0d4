/* zednik/model.h - the kinematic model of the cell (SPEC 1): DH rows, joint
 * types, limits, speeds, the world-to-track and tool transforms, and the
 * per-row error terms the calibrator fills (SPEC 9).
 *
 * A model is plain data. zk_model_validate() checks it and fills the derived
 * part (`prep`); every function that takes a model expects a validated one.
 * zk_model_nominal() and zk_model_parse() return validated models; after
 * changing a field by hand, call zk_model_validate() again.
 *
 * Row transform (standard DH plus the error terms and Hayati's beta):
 *   T_k = Rz(theta + dtheta [+ q_k]) Tz(d + dd [+ q_k]) Tx(a + da)
 *         Rx(alpha + dalpha) Ry(beta)
 * T_W^tool0 = world_base * T_0(q0) * ... * T_6(q6); the tool frame of every
 * pose in requests and on the command line is tool0 * tool (identity by
 * default, so it is tool0 as in SPEC 1). */
#ifndef ZEDNIK_MODEL_H
#define ZEDNIK_MODEL_H

#include <stddef.h>
#include <stdint.h>
#include "zednik/geometry.h"
#include "zednik/maxima.h"
#include "zednik/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum zk_joint_type { ZK_REVOLUTE = 0, ZK_PRISMATIC = 1 } zk_joint_type;

typedef struct zk_joint_t {
    zk_joint_type type;
    double theta, d, a, alpha;          /* nominal DH row (rad, m) */
    double dtheta, dd, da, dalpha, beta;/* error terms, 0 in the nominal model */
    double min, max;                    /* limits (rad or m) */
    double vmax;                        /* max speed (rad/s or m/s), > 0 */
    double amax;                        /* max acceleration (rad/s^2 or m/s^2) for
                                           SPEC 13's executed time; 0: none given */
} zk_joint_t;

/* The closed-form IK's constants for an arm other than the GP180-120's rows
 * (prep.canon_identity 0), filled with the canonical form (ik.c's
 * zk__ik_map_prep): the map back to the robot's joints, q = wrap(s raw + C),
 * raw the canonical angle before its wrap, and the arm's fixed ratios. */
typedef struct zk_model_ikmap_t {
    double s[6];           /* sigma of joints 1..6 */
    double c[6];           /* wrap(-sigma delta) */
    double c1[2];          /* q1, b = 0: C for K = -pi/2 (front), pi/2 (back) */
    double g3;             /* q3 = wrap(g3 -+ sigma acos): C for K = gamma */
    double c4[2], c6[2];   /* q4, q6: unflipped (K = pi), flipped (K = 0) */
    double cg, sg;         /* cos, sin of gamma: a3 / l3, -d4 / l3 */
    double cc, ic;         /* elbow: a2^2 + l3^2 and 1 / (2 a2 l3) */
    double b4[3];          /* bulge4 (below) */
    int b4_x;              /* bulge4 is (1, 0, 0) exactly */
    int id[6];             /* joint k + 1: sigma 1 and delta 0 (no map) */
    double R0[3][3];       /* canonical frame 0's rotation at q0 = 0:
                              frame0.R, times Rx(pi) when flip0 (every model) */
    int perm;              /* R0 is a signed permutation (an axis-aligned
                              base, the usual cell): column i of R0 is
                              psg[i] e_pk[i] */
    int pk[3];
    double psg[3];
} zk_model_ikmap_t;

/* Derived data, filled by zk_model_validate(); never edit by hand. */
typedef struct zk_model_prep_t {
    zk_tf_t row[ZK_NJ];    /* Tz(d+dd) Tx(a+da) Rx(alpha+dalpha) Ry(beta) */
    int kind[ZK_NJ];       /* row[k].R is: 0 generic, 1 Rx(+90), 2 Rx(-90),
                              3 Rx(180), 4 identity (fast FK steps) */
    double theta0[ZK_NJ];  /* theta + dtheta */
    zk_tf_t frame0;        /* DH frame 0 at q0 = 0 (world_base * T_0(0)) */
    double track_dir[3];   /* frame 0 moves by q0 * track_dir */
    zk_tf_t tool_inv;      /* inverse of the model's tool transform */
    int tool_identity;     /* 1: the tool transform is exactly identity */
    int closed_form;       /* 1: rows 1..6 are exactly an OPW arm's structure
                              (exact structural doubles, no error terms) */
    /* Arm geometry of the canonical nominal rows (below), for the
     * closed-form IK and seeds. */
    double a1, d1, a2, a3, d4, d6, l3, gamma;
    /* The canonical form (SPEC 12): every OPW arm's rows 1..6 turned, by
     * exact flips of joint axes and offset shifts, into the GP180-120's
     * pattern (theta offsets 90, -90, 0, 0, 0, 0 deg; alpha -90, 180, -90,
     * 90, -90, 180 deg). The closed forms work on it: the canonical joint
     * value is qc_k = sigma[k] * q_k + delta[k] (k = 1..6; index 0 unused). */
    double sigma[ZK_NJ];   /* +1 or -1 */
    double delta[ZK_NJ];   /* rad */
    int flip0;             /* 1: canonical frame 0 is frame0 * Rx(pi) */
    double b;              /* lateral offset along the L axis (OPW b), m */
    int canon_identity;    /* 1: sigma 1, delta 0, flip0 0, b 0: no mapping */
    double bulge4[3];      /* SPEC 2's bulge vector in canonical frame 4:
                              up (+z_W) at the robot's q = 0; (1, 0, 0), x
                              of frame 4, when canon_identity */
    zk_model_ikmap_t ikmap;/* the IK's constants when not canon_identity */
    int gp180;             /* 1: nominal rows 1..6 are the GP180-120's (1e-9) */
    int workspace;         /* resolved SPEC 12.4 choice: ZK_WORKSPACE_THESIS
                              or ZK_WORKSPACE_DERIVED */
    uint32_t magic;        /* set by zk_model_validate */
} zk_model_prep_t;

/* SPEC 12.4: which region of the wrist centre the intervals use. AUTO (the
 * model file has no `workspace` key): THESIS for the GP180-120's rows,
 * DERIVED for every other arm. */
typedef enum zk_region {
    ZK_WORKSPACE_AUTO = 0,
    ZK_WORKSPACE_THESIS = 1,
    ZK_WORKSPACE_DERIVED = 2
} zk_region;

typedef struct zk_model_t {
    char name[ZK_MODEL_NAME_MAX];
    zk_joint_t joint[ZK_NJ];  /* 0 = track, 1..6 = S L U R B T */
    zk_tf_t world_base;       /* T_W^0 */
    zk_tf_t tool;             /* tool0 -> tool frame */
    double carriage_height;   /* z of the robot base frame R in W (0.456) */
    double cable_limit;       /* |q4 + q6| <= cable_limit (3 pi / 4); 0: the
                                 arm has no cable limit (SPEC 12) */
    double link_radius[ZK_NLINKS]; /* capsule radii of SPEC 10.1: base 0.30,
                                      lower_arm 0.15, elbow 0.15, forearm 0.12 */
    zk_region workspace;      /* SPEC 12.4; AUTO unless the file says */
    zk_model_prep_t prep;
} zk_model_t;

/* The GP180-120 on its track, SPEC 1.1-1.2 (row 6 d = -0.225). */
void zk_model_nominal(zk_model_t *out);

/* Checks every field and fills m->prep. Rows 1..6 must be an OPW arm's
 * (SPEC 12.2: nominal values within 1e-9, error terms free). On failure
 * msg (may be NULL) names the field and the rule, e.g. "joint 3 min: must
 * be < max", "joint 3 vmax: 1e+300 outside (0, 100] rad/s" (the
 * plausibility box of SPEC 6.6) or "joint 5 d: 0.1 must be 0 (the wrist
 * axes must meet: an OPW arm's spherical wrist)".
 * ZK_EINVAL (NULL), ZK_ENONFINITE, ZK_ERANGE or ZK_EMODEL. */
zk_status zk_model_validate(zk_model_t *m, char *msg, size_t msglen);

/* 1 if m was validated (and not zeroed since). */
int zk_model_ready(const zk_model_t *m);

/* Parses the text model format (SPEC 6.6); len bytes of
 * text, no NUL needed; `format` must be the first key. On failure msg
 * names the line: "line 12: unknown key 'foo'", "line 8: carriage_height:
 * 1e+300 outside [0, 5] m" (ZK_ERANGE). The result is validated.
 * ZK_EINVAL (NULL), ZK_EPARSE or a validation status. */
zk_status zk_model_parse(const char *text, size_t len, zk_model_t *out,
                         char *msg, size_t msglen);

/* zk_model_parse, telling whether the text states its hash. The optional
 * `hash = 16 hex digits` key, the second key (right after format; SPEC
 * 6.6), must be zk_model_hash() of the parsed model: else ZK_EPARSE,
 * "line 2: hash: the file states X but its numbers give Y: ..." (a file cut
 * short or a number edited). *hashed (may be NULL) is 1 if the key was
 * there (and matched), 0 if the text has none (an older or hand-written
 * file: it loads, but a cut cannot be told; the tools warn). */
zk_status zk_model_parse_hashed(const char *text, size_t len, zk_model_t *out, int *hashed,
                                char *msg, size_t msglen);

/* SPEC 2's cable rule: 1 when |q4 + q6| <= m->cable_limit, or when the
 * model has no cable limit (cable_limit 0); else 0 (also for NaN). */
int zk_model_cable_ok(const zk_model_t *m, double q4, double q6);

/* 64-bit FNV-1a over the defining fields (not prep): the model's identity
 * in logs and heartbeats. The acceleration limits (amax, SPEC 13) count
 * only when some joint has one, so every model without them keeps the hash
 * it had before they existed. */
uint64_t zk_model_hash(const zk_model_t *m);

#ifdef __cplusplus
}
#endif
#endif
