/* src/status.c - messages of the zk_status enum. */
#include "zednik/status.h"
#include "zednik/request.h"

const char *zk_strerror(zk_status s)
{
    switch (s) {
    case ZK_OK: return "ok";
    case ZK_EINVAL: return "invalid argument";
    case ZK_ENONFINITE: return "non-finite number";
    case ZK_EQUAT: return "quaternion is not of unit norm";
    case ZK_EUNREACHABLE: return "pose is out of reach";
    case ZK_ENOADMISSIBLE: return "no admissible IK solution";
    case ZK_ENOCONVERGE: return "IK refinement did not converge";
    case ZK_EPARSE: return "malformed input";
    case ZK_ERANGE: return "value out of range";
    case ZK_ESIZE: return "size beyond maximum or inconsistent";
    case ZK_EMODEL: return "invalid kinematic model";
    case ZK_EEMPTY: return "empty interval";
    case ZK_ESEED: return "joint seed does not reproduce the start pose";
    case ZK_EINFEASIBLE: return "no feasible path found";
    case ZK_ETWOPIECE: return "pose interval is two pieces";
    case ZK_ENOFINITE: return "no finite loss found";
    }
    return "unknown status";
}

const char *zk_status_name(zk_status s)
{
    switch (s) {
    case ZK_OK: return "ok";
    case ZK_EINVAL: return "invalid";
    case ZK_ENONFINITE: return "nonfinite";
    case ZK_EQUAT: return "quaternion";
    case ZK_EUNREACHABLE: return "unreachable";
    case ZK_ENOADMISSIBLE: return "no_admissible";
    case ZK_ENOCONVERGE: return "no_convergence";
    case ZK_EPARSE: return "parse";
    case ZK_ERANGE: return "range";
    case ZK_ESIZE: return "size";
    case ZK_EMODEL: return "model";
    case ZK_EEMPTY: return "empty_interval";
    case ZK_ESEED: return "seed";
    case ZK_EINFEASIBLE: return "infeasible";
    case ZK_ETWOPIECE: return "two_piece_interval";
    case ZK_ENOFINITE: return "no_finite_loss";
    }
    return "unknown";
}

const char *zk_result_name(int status)
{
    if (status == ZK_RESULT_CONVERGED) return "converged";
    if (status == ZK_RESULT_BUDGET) return "budget";
    return zk_status_name((zk_status)status);
}
