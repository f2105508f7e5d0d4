/* src/criteria.c - the criteria table of criteria.h: one row per
 * criterion, read by the loss's messages, the request's weights rule and
 * every tool that names a criterion. */
#include "zednik/criteria.h"

_Static_assert(ZK_NCRIT_BASE >= 1 && ZK_NCRIT_BASE <= ZK_NCRIT, "ZK_NCRIT_BASE within 1 .. ZK_NCRIT");

const zk_criterion_t zk_crit_table[ZK_NCRIT] = {
    [ZK_CRIT_TIME] = {.name = "time", .unit = "s", .what = "the path's time: each segment at its slowest joint's "
                      "speed limit (SPEC 3; as executed with acceleration limits, SPEC 13)",
                      .inf = ZK_CRIT_INF_LIMIT},
    [ZK_CRIT_COND_T] = {.name = "cond_t", .unit = "1", .what = "the worst condition number of the translational "
                        "Jacobian block over the path", .inf = ZK_CRIT_INF_SINGULAR},
    [ZK_CRIT_COND_R] = {.name = "cond_r", .unit = "1", .what = "the worst condition number of the rotational "
                        "Jacobian block over the path", .inf = ZK_CRIT_INF_SINGULAR},
    [ZK_CRIT_LIMITS] = {.name = "limits", .unit = "1", .what = "1 / the least normalized distance of an arm joint "
                        "to its limits over the path", .inf = ZK_CRIT_INF_LIMIT},
    [ZK_CRIT_TRACK] = {.name = "track", .unit = "1", .what = "1 / the least normalized distance of the track to "
                       "its limits over the path", .inf = ZK_CRIT_INF_LIMIT},
    [ZK_CRIT_CLEARANCE] = {.name = "clearance", .unit = "1", .what = "0.1 m / the least clearance of the arm to "
                           "the obstacles over the path (SPEC 10.3; 0 without obstacles)",
                           .obstacles_only = 1, .inf = ZK_CRIT_INF_NONE},
};
