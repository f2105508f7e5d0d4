/* src/loss.c - criteria and loss (SPEC 3), kept per group so that the
 * optimizer's seeding can recombine groups (optimize.c). */
#include "zednik/loss.h"
#include "zednik/fk.h"
#include "zk_math.h"
#include "zk_arm.h"

/* 1 / d of SPEC 3 criterion 4 for one joint (+inf on a limit). */
static double zk__inv_limit_d(const zk_joint_t *j, double q) { return 1.0 / zk__limit_dist(j, q); }

void zk_criteria_parts(const zk_model_t *m, const double q[][ZK_NJ],
                       const unsigned char *feasible, const short *group, int n,
                       const double speeds[ZK_NJ], zk_cond_mode mode,
                       zk_group_parts_t *parts, int n_groups)
{
    for (int g = 0; g < n_groups; g++) {
        for (int j = 0; j < ZK_NCRIT; j++) parts[g].c[j] = 0;
        parts[g].infeasible = 0;
    }
    const double *prev = q[0];
    for (int k = 1; k < n; k++) {
        zk_group_parts_t *p = &parts[group ? group[k] : 0];
        if (!feasible[k]) {
            p->infeasible++;
            continue;
        }
        double seg = 0;
        for (int i = 0; i < ZK_NJ; i++) seg = fmax(seg, fabs(q[k][i] - prev[i]) / speeds[i]);
        p->c[ZK_CRIT_TIME] += seg;
        prev = q[k];
        zk_fk_t fk;
        double ct = INFINITY, cr = INFINITY;
        if (zk_fk(m, q[k], &fk) == ZK_OK) zk_cond_from_fk(&fk, mode, &ct, &cr);
        p->c[ZK_CRIT_COND_T] = fmax(p->c[ZK_CRIT_COND_T], ct);
        p->c[ZK_CRIT_COND_R] = fmax(p->c[ZK_CRIT_COND_R], cr);
        for (int i = 1; i < ZK_NJ; i++)
            p->c[ZK_CRIT_LIMITS] = fmax(p->c[ZK_CRIT_LIMITS], zk__inv_limit_d(&m->joint[i], q[k][i]));
        p->c[ZK_CRIT_TRACK] = fmax(p->c[ZK_CRIT_TRACK], zk__inv_limit_d(&m->joint[0], q[k][0]));
    }
}

/* 0.1 m / c of SPEC 10.3 (+inf on or inside an obstacle). */
static double zk__inv_clearance(double c) { return c > 0 ? 0.1 / c : INFINITY; }

void zk_clearance_parts(const zk_path_plan_t *plan, const zk_point_clearance_t *clr,
                        zk_group_parts_t *parts)
{
    for (int k = 1; k < plan->n; k++) {
        zk_group_parts_t *p = &parts[plan->group[k]];
        const zk_point_clearance_t *c = &clr[k];
        p->infeasible += c->move_bad;
        /* an unchecked configuration (+inf) adds 0 */
        double v = fmax(zk__inv_clearance(c->at), zk__inv_clearance(c->move));
        p->c[ZK_CRIT_CLEARANCE] = fmax(p->c[ZK_CRIT_CLEARANCE], v);
    }
}

void zk_criteria_reduce(const zk_group_parts_t *parts, int n_groups, double crit[ZK_NCRIT])
{
    for (int j = 0; j < ZK_NCRIT; j++) crit[j] = 0;
    for (int g = 0; g < n_groups; g++) {
        crit[ZK_CRIT_TIME] += parts[g].c[ZK_CRIT_TIME];
        for (int j = 1; j < ZK_NCRIT; j++) crit[j] = fmax(crit[j], parts[g].c[j]);
    }
}

void zk_criteria(const zk_model_t *m, const double q[][ZK_NJ],
                 const unsigned char *feasible, int n, const double speeds[ZK_NJ],
                 zk_cond_mode mode, double crit[ZK_NCRIT])
{
    zk_group_parts_t p;
    zk_criteria_parts(m, q, feasible, NULL, n, speeds, mode, &p, 1);
    zk_criteria_reduce(&p, 1, crit);
}

double zk_loss_of(const double w[ZK_NCRIT], const double crit[ZK_NCRIT], int infeasible)
{
    if (infeasible > 0) return ZK_INFEASIBLE_LOSS + infeasible;
    double s = 0;
    for (int j = 0; j < ZK_NCRIT; j++)
        if (w[j] != 0) s += w[j] * crit[j];
    return s;
}
