/* zednik/status.h - the one error enum of the library and its messages.
 *
 * Every function that can fail returns a zk_status: 0 on success, a negative
 * value on failure. Results travel through out-pointers. The values are part
 * of the ABI and of the wire (LCM status codes): never renumber, only append. */
#ifndef ZEDNIK_STATUS_H
#define ZEDNIK_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum zk_status {
    ZK_OK = 0,
    ZK_EINVAL = -1,       /* an argument is invalid (NULL, wrong size, bad enum) */
    ZK_ENONFINITE = -2,   /* a number is NaN or infinite */
    ZK_EQUAT = -3,        /* a quaternion is zero or too far from unit norm */
    ZK_EUNREACHABLE = -4, /* no IK solution at all: the pose is out of reach */
    ZK_ENOADMISSIBLE = -5,/* IK solutions exist, none is admissible (SPEC 2) */
    ZK_ENOCONVERGE = -6,  /* Newton refinement did not reach 1e-10 */
    ZK_EPARSE = -7,       /* text input (model file, request) is malformed */
    ZK_ERANGE = -8,       /* a value is outside its allowed range */
    ZK_ESIZE = -9,        /* a count exceeds a compile-time maximum or sizes disagree */
    ZK_EMODEL = -10,      /* the model is inconsistent or not of the supported structure */
    ZK_EEMPTY = -11,      /* an empty interval (a group that can stand nowhere) */
    ZK_ESEED = -12,       /* joint_state_seed does not reproduce the start pose */
    ZK_EINFEASIBLE = -13, /* the best path found has points without admissible IK */
    ZK_ETWOPIECE = -14,   /* a pose's track interval is two pieces (too near the axis) */
    ZK_ENOFINITE = -15    /* every evaluated loss was +inf (a singular point on every path) */
} zk_status;

/* The last (most negative) value: every status lies in [ZK_STATUS_MIN, 0].
 * Move it when appending; tests/test_status.c checks the value below it has
 * no name, and -Wswitch makes status.c name every value. */
#define ZK_STATUS_MIN ZK_ENOFINITE

/* A short stable identifier ("empty_interval", "quaternion", ...) for
 * machine-readable output (JSON, LCM logs); never NULL. */
const char *zk_status_name(zk_status s);

/* A short, static, human-readable description; never NULL. */
const char *zk_strerror(zk_status s);

#ifdef __cplusplus
}
#endif
#endif
