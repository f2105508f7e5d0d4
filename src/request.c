/* src/request.c - request defaults, validation with messages that name the
 * field, and the start joints (SPEC 5.1). */
#include "zednik/request.h"
#include "zednik/fk.h"
#include "zednik/ik.h"
#include "zednik/exec.h"
#include "zednik/loss.h"
#include "request_priv.h"
#include "strbuf.h"
#include "zk_math.h"

#include <assert.h>
#include <string.h>

/* The sizes request.h documents (in the source, so C++ including the
 * header is not affected). */
_Static_assert(sizeof(zk_request_t) <= 24 * 1024, "zk_request_t beyond 24 KiB: update request.h");
_Static_assert(sizeof(zk_response_t) <= 48 * 1024, "zk_response_t beyond 48 KiB: update request.h");

void zk_request_defaults(zk_request_t *req, const zk_model_t *m)
{
    if (!req) return;
    memset(req, 0, sizeof *req);
    for (int j = 0; j < ZK_NCRIT; j++) req->weights[j] = 1.0;
    /* without a model the speeds stay 0, which validation refuses */
    for (int i = 0; i < ZK_NJ && m; i++) req->speeds[i] = m->joint[i].vmax;
    req->max_feval = 50;
    req->interpolation_points = 5;
    req->time_limit_s = 15.0;
    req->cond_mode = ZK_COND_ROWS;
}

void zk_response_error(zk_response_t *resp, zk_status st, const char *msg)
{
    if (!resp) return;
    memset(resp, 0, sizeof *resp);
    resp->status = st;
    resp->loss = NAN;
    for (int j = 0; j < ZK_NCRIT; j++) resp->criteria[j] = NAN;
    resp->clearance = NAN;
    resp->clearance_point = resp->clearance_joint_move = -1;
    resp->clearance_link = resp->clearance_obstacle = -1;
    zk__sb_t sb;
    zk__sb_init(&sb, resp->message, sizeof resp->message);
    zk__sb_str(&sb, msg);
}

/* "field[idx]: " then the rule; idx < 0 leaves the index out. */
static zk_status zk__bad(zk__sb_t *sb, zk_status st, const char *field, int idx)
{
    zk__sb_str(sb, field);
    if (idx >= 0) {
        zk__sb_str(sb, "[");
        zk__sb_int(sb, idx);
        zk__sb_str(sb, "]");
    }
    zk__sb_str(sb, ": ");
    return st;
}

static void zk__range(zk__sb_t *sb, double lo, double hi)
{
    zk__sb_str(sb, "[");
    zk__sb_num(sb, lo);
    zk__sb_str(sb, ", ");
    zk__sb_num(sb, hi);
    zk__sb_str(sb, "]");
}

/* [lo, hi] of a request's own values, exact (the bounds they fail are
 * zk__range's). */
static void zk__range_exact(zk__sb_t *sb, double lo, double hi)
{
    zk__sb_str(sb, "[");
    zk__sb_exact(sb, lo);
    zk__sb_str(sb, ", ");
    zk__sb_exact(sb, hi);
    zk__sb_str(sb, "]");
}

/* The settings' field names, by zk_setting_field (in the rows, not
 * pointers: read-only data with no relocation, tests/check_core_symbols.sh). */
static const char zk__setting_name[ZK_SETTING_NFIELDS][24] = {
    "", "extaxis_bounds", "criteria_coefficients", "max_feval", "interpolation_points",
    "time_limit_s", "cond_mode", "exact_intervals", "clearance_margin", "time_model", "accel_factor"};

/* zk__bad for a setting, recording where it failed in *f (f may be NULL:
 * validation). The field names are ASCII, so a later cut of the message
 * never goes below f->rule. */
static zk_status zk__bad_setting(zk__sb_t *sb, zk_setting_fault_t *f, zk_status st, zk_setting_field field,
                                 int idx)
{
    assert(field > ZK_SETTING_NONE && field < ZK_SETTING_NFIELDS);
    zk__bad(sb, st, zk__setting_name[field], idx);
    if (f) *f = (zk_setting_fault_t){field, idx, sb->len};
    return st;
}

/* A setting's non-finite value. */
static zk_status zk__set_nonfinite(zk__sb_t *sb, zk_setting_fault_t *f, zk_setting_field field, int idx)
{
    zk__bad_setting(sb, f, ZK_ENONFINITE, field, idx);
    zk__sb_str(sb, "non-finite number");
    return ZK_ENONFINITE;
}

/* A setting's finite value v in [lo, hi] ((lo, hi] when lo_open), else
 * "v<unit> outside [lo, hi]"; non-finite as zk__set_nonfinite. */
static zk_status zk__set_real(zk__sb_t *sb, zk_setting_fault_t *f, zk_setting_field field, int idx, double v,
                              double lo, double hi, int lo_open, const char *unit)
{
    if (!isfinite(v)) return zk__set_nonfinite(sb, f, field, idx);
    if ((lo_open ? v > lo : v >= lo) && v <= hi) return ZK_OK;
    zk__bad_setting(sb, f, ZK_ERANGE, field, idx);
    zk__sb_exact(sb, v);
    zk__sb_str(sb, unit);
    zk__sb_str(sb, " outside ");
    zk__sb_str(sb, lo_open ? "(" : "[");
    zk__sb_num(sb, lo);
    zk__sb_str(sb, ", ");
    zk__sb_num(sb, hi);
    zk__sb_str(sb, "]");
    return ZK_ERANGE;
}

/* A setting that is one of a few integers: "v" + is_not (which ones). */
static zk_status zk__set_choice(zk__sb_t *sb, zk_setting_fault_t *f, zk_setting_field field, int v,
                                const char *is_not)
{
    zk__bad_setting(sb, f, ZK_ERANGE, field, -1);
    zk__sb_int(sb, v);
    zk__sb_str(sb, is_not);
    return ZK_ERANGE;
}

/* extaxis_bounds; m NULL: without the track limits. */
static zk_status zk__check_bounds(zk__sb_t *sb, zk_setting_fault_t *f, const zk_request_t *r,
                                  const zk_model_t *m)
{
    zk_status st;
    if (!r->has_bounds) return ZK_OK;
    double lo = r->bounds[0], hi = r->bounds[1];
    if (!isfinite(lo) || !isfinite(hi)) return zk__set_nonfinite(sb, f, ZK_SETTING_BOUNDS, -1);
    if (!(lo < hi)) {
        st = zk__bad_setting(sb, f, ZK_ERANGE, ZK_SETTING_BOUNDS, -1);
        zk__range_exact(sb, lo, hi);
        zk__sb_str(sb, lo == hi ? " is empty" : " is inverted");
        return st;
    }
    const zk_joint_t *tr = m ? &m->joint[0] : NULL;
    if (tr && (lo < tr->min || hi > tr->max)) {
        st = zk__bad_setting(sb, f, ZK_ERANGE, ZK_SETTING_BOUNDS, -1);
        zk__range_exact(sb, lo, hi);
        zk__sb_str(sb, " outside the track limits ");
        zk__range(sb, tr->min, tr->max);
        return st;
    }
    return ZK_OK;
}

/* criteria_coefficients: each in [0, ZK_MAX_WEIGHT], not all zero (the
 * criteria table's obstacles-only ones, clearance, count with obstacles
 * only, SPEC 10.3). */
static zk_status zk__check_weights(zk__sb_t *sb, zk_setting_fault_t *f, const zk_request_t *r)
{
    zk_status st;
    double wsum = 0;
    for (int j = 0; j < ZK_NCRIT; j++) {
        double w = r->weights[j];
        if ((st = zk__set_real(sb, f, ZK_SETTING_WEIGHTS, j, w, 0, ZK_MAX_WEIGHT, 0, ""))) return st;
        if (!zk_crit_table[j].obstacles_only || r->n_obstacles > 0) wsum += w;
    }
    if (!(wsum > 0)) {
        st = zk__bad_setting(sb, f, ZK_ERANGE, ZK_SETTING_WEIGHTS, -1);
        zk__sb_str(sb, "all zero");
        /* an obstacles-only weight given alone: say why it is not enough */
        static const char nth[][8] = {"first", "second", "third", "fourth", "fifth", "sixth", "seventh", "eighth"};
        _Static_assert(ZK_NCRIT <= (int)(sizeof nth / sizeof nth[0]), "an ordinal per criterion");
        for (int j = 0; j < ZK_NCRIT && r->n_obstacles == 0; j++)
            if (zk_crit_table[j].obstacles_only && r->weights[j] > 0) {
                zk__sb_str(sb, " (the ");
                zk__sb_str(sb, nth[j]);
                zk__sb_str(sb, " counts only with obstacles)");
                break;
            }
        return st;
    }
    return ZK_OK;
}

/* max_feval, interpolation_points, time_limit_s, cond_mode,
 * exact_intervals. */
static zk_status zk__check_budgets(zk__sb_t *sb, zk_setting_fault_t *f, const zk_request_t *r)
{
    zk_status st;
    if (r->max_feval < 1 || r->max_feval > ZK_MAX_FEVAL) {
        st = zk__bad_setting(sb, f, ZK_ERANGE, ZK_SETTING_MAX_FEVAL, -1);
        zk__sb_int(sb, r->max_feval);
        zk__sb_str(sb, r->max_feval < 1 ? " must be >= 1" : " exceeds the maximum ");
        if (r->max_feval >= 1) zk__sb_int(sb, ZK_MAX_FEVAL);
        return st;
    }
    if (r->interpolation_points < 0 || r->interpolation_points > ZK_MAX_INTERP) {
        st = zk__bad_setting(sb, f, ZK_ERANGE, ZK_SETTING_INTERP, -1);
        zk__sb_int(sb, r->interpolation_points);
        zk__sb_str(sb, " outside [0, ");
        zk__sb_int(sb, ZK_MAX_INTERP);
        zk__sb_str(sb, "]");
        return st;
    }
    if ((st = zk__set_real(sb, f, ZK_SETTING_TIME_LIMIT, -1, r->time_limit_s, 0, ZK_MAX_TIME_S, 1, "")))
        return st;
    if (r->cond_mode != ZK_COND_ROWS && r->cond_mode != ZK_COND_WRIST)
        return zk__set_choice(sb, f, ZK_SETTING_COND_MODE, (int)r->cond_mode, " is not rows (0) or wrist (1)");
    if (r->exact_intervals != 0 && r->exact_intervals != 1)
        return zk__set_choice(sb, f, ZK_SETTING_EXACT, r->exact_intervals, " is not true (1) or false (0)");
    return ZK_OK;
}

static zk_status zk__check_margin(zk__sb_t *sb, zk_setting_fault_t *f, const zk_request_t *r)
{
    return zk__set_real(sb, f, ZK_SETTING_MARGIN, -1, r->clearance_margin, 0, ZK_MAX_CLEARANCE_MARGIN, 0, " m");
}

/* time_model and accel_factor (SPEC 13); with m, "accel" needs each
 * joint's amax or the factor. */
static zk_status zk__check_time_model(zk__sb_t *sb, zk_setting_fault_t *f, const zk_request_t *r,
                                      const zk_model_t *m)
{
    zk_status st;
    if (r->time_model != ZK_TIME_VELOCITY && r->time_model != ZK_TIME_ACCEL)
        return zk__set_choice(sb, f, ZK_SETTING_TIME_MODEL, r->time_model, " is not velocity (0) or accel (1)");
    double k = r->accel_factor;
    if (!isfinite(k)) return zk__set_nonfinite(sb, f, ZK_SETTING_ACCEL_FACTOR, -1);
    if (!(k == 0 || (k >= ZK_ACCEL_K_MIN && k <= ZK_ACCEL_K_MAX))) {
        st = zk__bad_setting(sb, f, ZK_ERANGE, ZK_SETTING_ACCEL_FACTOR, -1);
        zk__sb_exact(sb, k);
        zk__sb_str(sb, " 1/s: want 0 (the model's amax only) or within [0.001, 1000]");
        return st;
    }
    for (int i = 0; m && r->time_model == ZK_TIME_ACCEL && i < ZK_NJ; i++)
        if (m->joint[i].amax == 0 && k == 0) {
            st = zk__bad_setting(sb, f, ZK_EMODEL, ZK_SETTING_TIME_MODEL, -1);
            zk__sb_str(sb, "\"accel\" needs acceleration limits: joint ");
            zk__sb_int(sb, i);
            zk__sb_str(sb, " has no amax in the model and the request no accel_factor");
            return st;
        }
    return ZK_OK;
}

zk_status zk_request_check_settings_at(const zk_request_t *r, const zk_model_t *m, zk_setting_fault_t *fault,
                                       char *msg, size_t msglen)
{
    zk__sb_t sb;
    zk__sb_init(&sb, msg, msglen);
    if (fault) *fault = (zk_setting_fault_t){ZK_SETTING_NONE, -1, 0};
    if (!r || (m && !zk_model_ready(m))) {
        zk__sb_str(&sb, "request: NULL or model not validated");
        return ZK_EINVAL;
    }
    zk_status st = zk__check_bounds(&sb, fault, r, m);
    if (!st) st = zk__check_weights(&sb, fault, r);
    if (!st) st = zk__check_budgets(&sb, fault, r);
    if (!st) st = zk__check_margin(&sb, fault, r);
    if (!st) st = zk__check_time_model(&sb, fault, r, m);
    return st;
}

zk_status zk_request_check_settings(const zk_request_t *r, const zk_model_t *m, char *msg, size_t msglen)
{
    return zk_request_check_settings_at(r, m, NULL, msg, msglen);
}

/* "field[idx]: non-finite number". */
static zk_status zk__nonfinite(zk__sb_t *sb, const char *field, int idx)
{
    zk__bad(sb, ZK_ENONFINITE, field, idx);
    zk__sb_str(sb, "non-finite number");
    return ZK_ENONFINITE;
}

/* A count n of things (noun) in [lo, hi]: below lo "n noun" + few (why
 * that is too few), above hi "n noun exceed the maximum hi". */
static zk_status zk__check_count(zk__sb_t *sb, const char *field, int n, int lo, int hi,
                                 const char *noun, const char *few)
{
    if (n >= lo && n <= hi) return ZK_OK;
    zk__bad(sb, ZK_ESIZE, field, -1);
    zk__sb_int(sb, n);
    zk__sb_str(sb, " ");
    zk__sb_str(sb, noun);
    if (n < lo) {
        zk__sb_str(sb, few);
    } else {
        zk__sb_str(sb, " exceed the maximum ");
        zk__sb_int(sb, hi);
    }
    return ZK_ESIZE;
}

/* A list with one entry per thing: "n entries for want noun". */
static zk_status zk__check_entries(zk__sb_t *sb, const char *field, int n, int want,
                                   const char *noun)
{
    if (n == want) return ZK_OK;
    zk__bad(sb, ZK_ESIZE, field, -1);
    zk__sb_int(sb, n);
    zk__sb_str(sb, " entries for ");
    zk__sb_int(sb, want);
    zk__sb_str(sb, " ");
    zk__sb_str(sb, noun);
    return ZK_ESIZE;
}

/* A 0/1 field. */
static zk_status zk__check_flag(zk__sb_t *sb, const char *field, int idx, int v)
{
    if (v == 0 || v == 1) return ZK_OK;
    zk__bad(sb, ZK_ERANGE, field, idx);
    zk__sb_int(sb, v);
    zk__sb_str(sb, " is not true (1) or false (0)");
    return ZK_ERANGE;
}

/* A finite value within joint j's limits; which names them ("track",
 * "joint"). */
static zk_status zk__check_in_limits(zk__sb_t *sb, const char *field, int idx, double v,
                                     const zk_joint_t *j, const char *which)
{
    if (!isfinite(v)) return zk__nonfinite(sb, field, idx);
    if (!(v < j->min || v > j->max)) return ZK_OK;
    zk__bad(sb, ZK_ERANGE, field, idx);
    zk__sb_exact(sb, v);
    zk__sb_str(sb, " outside the ");
    zk__sb_str(sb, which);
    zk__sb_str(sb, " limits ");
    zk__range(sb, j->min, j->max);
    return ZK_ERANGE;
}

/* poses and start_from_joints; each pose's quaternion normalized in place
 * (a start given as joints has no pose yet: zk__start_from_seed sets it). */
static zk_status zk__check_poses(zk__sb_t *sb, zk_request_t *r)
{
    zk_status st = zk__check_count(sb, "poses", r->n_poses, 2, ZK_MAX_POSES, "poses",
                                   "; need the start pose and at least one more");
    if (!st) st = zk__check_flag(sb, "start_from_joints", -1, r->start_from_joints);
    if (st) return st;
    for (int i = r->start_from_joints; i < r->n_poses; i++) {
        zk_pose_t *p = &r->poses[i];
        if (!zk__all_finite(p->p, 3) || !zk__all_finite(p->q, 4))
            return zk__nonfinite(sb, "poses", i);
        st = zk_pose_normalize(p, p);
        if (st) {
            zk__bad(sb, st, "poses", i);
            zk__sb_str(sb, "quaternion norm ");
            zk__sb_num(sb, zk_quat_norm(p->q));
            zk__sb_str(sb, " is not within 0.001 of 1");
            return st;
        }
    }
    return ZK_OK;
}

/* group_sizes (every pose but the start in some group, at most all of them
 * in one) and lin_interpolation, one flag per group. */
static zk_status zk__check_groups(zk__sb_t *sb, const zk_request_t *r)
{
    zk_status st = zk__check_count(sb, "group_sizes", r->n_groups, 1, ZK_MAX_GROUPS, "groups",
                                   "; need at least one");
    if (st) return st;
    long sum = 0;
    for (int g = 0; g < r->n_groups; g++) {
        if (r->group_sizes[g] < 1 || r->group_sizes[g] > ZK_MAX_POSES - 1) {
            zk__bad(sb, ZK_ESIZE, "group_sizes", g);
            zk__sb_int(sb, r->group_sizes[g]);
            zk__sb_str(sb, " outside [1, ");
            zk__sb_int(sb, ZK_MAX_POSES - 1);
            zk__sb_str(sb, "]");
            return ZK_ESIZE;
        }
        sum += r->group_sizes[g];
    }
    if (sum != r->n_poses - 1) {
        zk__bad(sb, ZK_ESIZE, "group_sizes", -1);
        zk__sb_str(sb, "sum ");
        zk__sb_int(sb, sum);
        zk__sb_str(sb, " != len(poses) - 1 = ");
        zk__sb_int(sb, r->n_poses - 1);
        return ZK_ESIZE;
    }
    st = zk__check_entries(sb, "lin_interpolation", r->n_lin, r->n_groups, "groups");
    for (int g = 0; !st && g < r->n_groups; g++)
        st = zk__check_flag(sb, "lin_interpolation", g, r->lin_interpolation[g]);
    return st;
}

/* configuration: none, or U, D or - for every pose. */
static zk_status zk__check_config(zk__sb_t *sb, const zk_request_t *r)
{
    if (r->n_config != 0) {
        zk_status st = zk__check_entries(sb, "configuration", r->n_config, r->n_poses, "poses");
        if (st) return st;
    }
    for (int i = 0; i < r->n_config; i++) {
        char c = r->config[i];
        if (c != 'U' && c != 'D' && c != '-') {
            zk__bad(sb, ZK_ERANGE, "configuration", i);
            zk__sb_str(sb, "character code ");
            zk__sb_int(sb, (unsigned char)c);
            zk__sb_str(sb, " is not U, D or -");
            return ZK_ERANGE;
        }
    }
    return ZK_OK;
}

/* joint_state_seed: required for a start given as joints, within the
 * joint limits; such a start's pose is then this model's FK of them (the
 * controller reports joints, so a calibrated model never misses its own
 * start). */
static zk_status zk__check_seed(zk__sb_t *sb, zk_request_t *r, const zk_model_t *m)
{
    if (r->start_from_joints && !r->has_seed) {
        zk__bad(sb, ZK_ESEED, "joint_state_seed", -1);
        zk__sb_str(sb, "missing; the start given as joints (poses[0] null, start_from_joints) needs it");
        return ZK_ESEED;
    }
    if (!r->has_seed) return ZK_OK;
    for (int i = 0; i < ZK_NARM; i++) {
        zk_status st = zk__check_in_limits(sb, "joint_state_seed", i, r->seed[i], &m->joint[i + 1],
                                           "joint");
        if (st) return st;
    }
    if (!r->start_from_joints) return ZK_OK;
    double q7[ZK_NJ] = {r->start_extaxis};
    memcpy(q7 + 1, r->seed, sizeof r->seed);
    zk_tf_t t;
    zk_status st = zk_fk_tool(m, q7, &t);
    if (st) return zk__bad(sb, st, "joint_state_seed", -1);
    zk_pose_from_tf(&t, &r->poses[0]);
    return ZK_OK;
}

/* max_joint_speeds, each finite and at least ZK_MIN_SPEED. */
static zk_status zk__check_speeds(zk__sb_t *sb, const zk_request_t *r)
{
    for (int i = 0; i < ZK_NJ; i++) {
        if (!isfinite(r->speeds[i])) return zk__nonfinite(sb, "max_joint_speeds", i);
        if (!(r->speeds[i] >= ZK_MIN_SPEED)) {
            zk__bad(sb, ZK_ERANGE, "max_joint_speeds", i);
            zk__sb_exact(sb, r->speeds[i]);
            zk__sb_str(sb, " is below the minimum ");
            zk__sb_num(sb, ZK_MIN_SPEED);
            return ZK_ERANGE;
        }
    }
    return ZK_OK;
}

/* obstacles (SPEC 10.2), each box's quaternion normalized in place as the
 * poses' are. */
static zk_status zk__check_obstacles(zk__sb_t *sb, zk_request_t *r)
{
    zk_status st = zk__check_count(sb, "obstacles", r->n_obstacles, 0, ZK_MAX_OBSTACLES,
                                   "obstacles", "");
    for (int b = 0; !st && b < r->n_obstacles; b++) {
        zk_box_t box;
        char inner[ZK_MSG_MAX];
        st = zk_box_prepare(&r->obstacles[b], &box, inner, sizeof inner);
        if (st) {
            zk__bad(sb, st, "obstacles", b);
            zk__sb_str(sb, inner);
            return st;
        }
        double *q = r->obstacles[b].q;
        double n = zk_quat_norm(q);
        for (int i = 0; i < 4; i++) q[i] /= n;
    }
    return st;
}

zk_status zk_request_validate(zk_request_t *r, const zk_model_t *m, char *msg,
                              size_t msglen)
{
    zk__sb_t sb;
    zk__sb_init(&sb, msg, msglen);
    if (!r || !zk_model_ready(m)) {
        zk__sb_str(&sb, "request: NULL or model not validated");
        return ZK_EINVAL;
    }
    zk_status st = zk__check_poses(&sb, r);
    if (!st) st = zk__check_groups(&sb, r);
    if (!st) st = zk__check_config(&sb, r);
    if (!st)
        st = zk__check_in_limits(&sb, "start_extaxis", -1, r->start_extaxis, &m->joint[0], "track");
    if (!st) st = zk__check_bounds(&sb, NULL, r, m);
    if (!st) st = zk__check_seed(&sb, r, m);
    if (!st) st = zk__check_weights(&sb, NULL, r);
    if (!st) st = zk__check_speeds(&sb, r);
    if (!st) st = zk__check_budgets(&sb, NULL, r);
    if (!st) st = zk__check_obstacles(&sb, r);
    /* the margin (SPEC 10.3) and the time model (SPEC 13) */
    if (!st) st = zk__check_margin(&sb, NULL, r);
    if (!st) st = zk__check_time_model(&sb, NULL, r, m);
    if (st) return st;
    /* the start must have joints (checks the seed's reproduction) */
    double q7[ZK_NJ];
    return zk_request_start(r, m, q7, msg, msglen);
}

/* What to do when a start pose does not fit the model (a pose computed
 * with another model, typically the nominal one for a calibrated arm). */
#define ZK__START_HINT "; give the start as joints (poses[0] null, joint_state_seed, start_extaxis)"

zk_config zk__config_at(const zk_request_t *r, int i)
{
    assert(i >= 0 && i < ZK_MAX_POSES); /* a pose of a validated request */
    if (i >= r->n_config) return ZK_CONFIG_ANY;
    return r->config[i] == 'U' ? ZK_CONFIG_UP : r->config[i] == 'D' ? ZK_CONFIG_DOWN
                                                                    : ZK_CONFIG_ANY;
}

zk_status zk_request_start(const zk_request_t *r, const zk_model_t *m, double q7[ZK_NJ],
                           char *msg, size_t msglen)
{
    zk__sb_t sb;
    zk__sb_init(&sb, msg, msglen);
    if (!r || !q7 || !zk_model_ready(m)) {
        zk__sb_str(&sb, "request: NULL or model not validated");
        return ZK_EINVAL;
    }
    q7[0] = r->start_extaxis;
    if (r->start_from_joints) {
        if (!r->has_seed) {
            zk__bad(&sb, ZK_ESEED, "joint_state_seed", -1);
            zk__sb_str(&sb, "missing; the start given as joints needs it");
            return ZK_ESEED;
        }
        for (int i = 0; i < ZK_NARM; i++) q7[i + 1] = r->seed[i];
        return ZK_OK; /* poses[0] is their FK (zk_request_validate) */
    }
    zk_tf_t target;
    zk_tf_from_pose(&r->poses[0], &target);
    if (r->has_seed) {
        for (int i = 0; i < ZK_NARM; i++) q7[i + 1] = r->seed[i];
        zk_tf_t t;
        zk_status st = zk_fk_tool(m, q7, &t);
        if (st) return zk__bad(&sb, st, "joint_state_seed", -1);
        double dp, dr;
        zk_tf_distance(&t, &target, &dp, &dr);
        if (!(dp <= 1e-3 && dr <= 1e-3)) {
            zk__bad(&sb, ZK_ESEED, "joint_state_seed", -1);
            zk__sb_str(&sb, "reaches poses[0] only to ");
            zk__sb_num(&sb, dp);
            zk__sb_str(&sb, " m / ");
            zk__sb_num(&sb, dr);
            zk__sb_str(&sb, " rad (needs 0.001 / 0.001)");
            zk__sb_str(&sb, ZK__START_HINT " or recompute poses[0] with `zk fk --model`");
            return ZK_ESEED;
        }
        return ZK_OK;
    }
    zk_status st = zk_ik_nearest(m, &target, r->start_extaxis, zk__config_at(r, 0), NULL,
                                 r->speeds + 1, q7 + 1);
    if (st) {
        zk__bad(&sb, st, "poses", 0);
        zk__sb_str(&sb, "start pose: ");
        zk__sb_str(&sb, zk_strerror(st));
        zk__sb_str(&sb, " at start_extaxis (give joint_state_seed)" ZK__START_HINT);
    }
    return st;
}
