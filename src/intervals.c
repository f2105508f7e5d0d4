/* src/intervals.c - track intervals of poses and groups (SPEC 4, 12.3, 12.4).
 *
 * Everything is in the track's frame T (origin: frame 0 at q0 = 0, where
 * the arm's base column stands; x along track_dir; z the canonical S axis,
 * up): P_T = (x, y, z), and P in R at track value t is (x - t, y, z -
 * carriage_height). For a pose, P's height z is fixed; the region is a
 * condition on P's distance r from the S axis only. Section 4's circles
 * give one interval [r_lo, r_hi] (intersection of the circle bands and the
 * inner boundary); the derived region (region_derived.c, prep.workspace)
 * a few. r(t) = sqrt((x - t)^2 + y^2) in [r_lo, r_hi] solves for t in
 * closed form: one piece, or two mirrored about x when r_lo > |y|. */
#include "zednik/intervals.h"
#include "zednik/ik.h"
#include "request_priv.h"
#include "strbuf.h"
#include "zk_math.h"
#include "zk_arm.h"
#include "region_derived.h"

#include <assert.h>

/* Pieces one pose's interval may have: two per slice interval of the
 * derived region (SPEC 12.4); the thesis region gives at most 2. */
#define ZK__MAX_PIECES (2 * ZK__REGION_MAX_U)

/* SPEC 4: the approximation of P's workspace (m, in R). */
#define ZK__UP_Z 0.37      /* outer upper circle: centre (r, z) = (0.0035, 0.37) */
#define ZK__UP_R 0.0035
#define ZK__UP_RR 9.18     /* radius squared */
#define ZK__LO_Z 0.9148    /* outer lower circle, bounds only z < 0.9148 */
#define ZK__LO_R 1.429
#define ZK__LO_RR 2.475
#define ZK__IN_Z 1.0       /* inner boundary: r >= -k (z - 1)^2 + 1 */
#define ZK__IN_R 1.0
#define ZK__IN_K_HI 0.379  /* z >= 1 */
#define ZK__IN_K_LO 0.173  /* z < 1 */

/* P of a tool pose in W (tool0 = pose * tool^-1, P = tool0 + d6 z). */
static void zk__wrist_of(const zk_model_t *m, const zk_pose_t *pose, double P[3])
{
    zk_tf_t t, t0;
    zk_tf_from_pose(pose, &t);
    zk__tool0_of(m, &t, &t0);
    for (int i = 0; i < 3; i++) P[i] = t0.p[i] + m->prep.d6 * t0.R[i][2];
}

static double zk__dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* The track's frame T in W. Its z is frame 0's z (the S axis) less its
 * lean along the track (row 0's error terms; zk_model_validate keeps row
 * 0's alpha at +-90 deg, so the lean is within the 0.1 rad box), which the
 * closed form cannot follow; y = z x track_dir. For the nominal model T is
 * W (`same`: P_T is P, bit for bit, and costs nothing). Computed once per
 * zk_intervals call. */
typedef struct zk__track_t {
    double o[3], x[3], y[3], z[3];
    int same;
    int derived;        /* prep.workspace is ZK_WORKSPACE_DERIVED */
    zk__region_t reg;   /* its geometry, when derived */
} zk__track_t;

static void zk__track_frame(const zk_model_t *m, zk__track_t *T)
{
    const zk_model_prep_t *g = &m->prep;
    const double *u = g->track_dir, *o = g->frame0.p;
    /* the canonical S axis: frame 0's z, or its opposite when the joint 1
     * axis is flipped (canonical frame 0 = frame0 * Rx(pi), SPEC 12) */
    double sz = g->flip0 ? -1.0 : 1.0;
    double f[3] = {sz * g->frame0.R[0][2], sz * g->frame0.R[1][2], sz * g->frame0.R[2][2]};
    T->derived = g->workspace == ZK_WORKSPACE_DERIVED;
    if (T->derived) zk__region_init(m, &T->reg);
    T->same = o[0] == 0 && o[1] == 0 && o[2] == 0 && u[0] == 1 && u[1] == 0 && u[2] == 0 &&
              f[0] == 0 && f[1] == 0 && f[2] == 1;
    if (T->same) return;
    double lean = zk__dot3(f, u);
    for (int i = 0; i < 3; i++) f[i] -= lean * u[i];
    double n = sqrt(zk__dot3(f, f));
    for (int i = 0; i < 3; i++) {
        T->o[i] = o[i];
        T->x[i] = u[i];
        T->z[i] = f[i] / n;
    }
    T->y[0] = T->z[1] * u[2] - T->z[2] * u[1];
    T->y[1] = T->z[2] * u[0] - T->z[0] * u[2];
    T->y[2] = T->z[0] * u[1] - T->z[1] * u[0];
}

static void zk__in_track(const zk__track_t *T, const double P[3], double out[3])
{
    double d[3] = {P[0] - T->o[0], P[1] - T->o[1], P[2] - T->o[2]};
    out[0] = zk__dot3(T->x, d);
    out[1] = zk__dot3(T->y, d);
    out[2] = zk__dot3(T->z, d);
}

/* SPEC 4's circles: P at height z above R, P_T's (x, y); at most 2 pieces. */
static int zk__thesis_set(const zk_model_t *m, const double P[3], double lo, double hi,
                          zk_interval_t out[2])
{
    double z = P[2] - m->carriage_height;
    /* r band from the circles */
    double du = z - ZK__UP_Z, ru2 = ZK__UP_RR - du * du;
    if (ru2 < 0) return 0;
    double ru = sqrt(ru2);
    double rlo = fmax(0.0, ZK__UP_R - ru), rhi = ZK__UP_R + ru;
    if (z < ZK__LO_Z) {
        double dl = z - ZK__LO_Z, rl2 = ZK__LO_RR - dl * dl;
        if (rl2 < 0) return 0;
        double rl = sqrt(rl2);
        rlo = fmax(rlo, ZK__LO_R - rl);
        rhi = fmin(rhi, ZK__LO_R + rl);
    }
    double dz = z - ZK__IN_Z;
    double rin = ZK__IN_R - (z >= ZK__IN_Z ? ZK__IN_K_HI : ZK__IN_K_LO) * dz * dz;
    rlo = fmax(rlo, rin);
    if (!(rlo <= rhi)) return 0;
    /* (x - t)^2 in [rlo^2 - y^2, rhi^2 - y^2] */
    double py2 = P[1] * P[1];
    double A = rhi * rhi - py2;
    if (A < 0) return 0;
    double B = rlo * rlo - py2;
    double outer = sqrt(A), inner = B > 0 ? sqrt(B) : 0.0;
    zk_interval_t cand[2];
    int nc = 0;
    if (inner == 0) {
        cand[nc++] = (zk_interval_t){P[0] - outer, P[0] + outer};
    } else {
        cand[nc++] = (zk_interval_t){P[0] - outer, P[0] - inner};
        cand[nc++] = (zk_interval_t){P[0] + inner, P[0] + outer};
    }
    int n = 0;
    for (int k = 0; k < nc; k++) {
        double a = fmax(cand[k].lo, lo), b = fmin(cand[k].hi, hi);
        if (a <= b) out[n++] = (zk_interval_t){a, b};
    }
    return n;
}

/* SPEC 12.4's derived region: the slice at P's height gives intervals of
 * rho; rho^2 = (x - t)^2 + y^2 - b^2 turns each into |x - t| in [wa, wb],
 * one piece about x (wa = 0) or two mirrored ones. Ascending, clipped. */
static int zk__derived_set(const zk__region_t *g, const double P[3], double lo, double hi,
                           zk_interval_t out[ZK__MAX_PIECES])
{
    double u[ZK__REGION_MAX_U][2];
    int nu = zk__region_slice(g, P[2] - g->d1, u);
    double c = g->b * g->b - P[1] * P[1]; /* w^2 = rho^2 + c */
    zk_interval_t left[ZK__REGION_MAX_U], right[ZK__REGION_MAX_U];
    int nl = 0, nr = 0;
    for (int k = 0; k < nu; k++) {
        double ra = fmax(0.0, u[k][0] + g->a1), rb = u[k][1] + g->a1;
        double wa2 = ra * ra + c, wb2 = rb * rb + c;
        if (!(wb2 >= 0)) continue;
        double wa = wa2 > 0 ? sqrt(wa2) : 0.0, wb = sqrt(wb2);
        if (wa == 0) { /* spans t = x: the only piece so far on either side */
            left[nl++] = (zk_interval_t){P[0] - wb, P[0] + wb};
            continue;
        }
        left[nl++] = (zk_interval_t){P[0] - wb, P[0] - wa};
        right[nr++] = (zk_interval_t){P[0] + wa, P[0] + wb};
    }
    /* left pieces descend in t, right ones ascend */
    int n = 0;
    for (int k = nl + nr - 1; k >= 0; k--) {
        zk_interval_t s = k >= nr ? left[k - nr] : right[nr - 1 - k];
        double a = fmax(s.lo, lo), b = fmin(s.hi, hi);
        if (a <= b) out[n++] = (zk_interval_t){a, b};
    }
    return n;
}

/* The pose's pieces in the model's region (count; all written). */
static int zk__track_set(const zk_model_t *m, const zk__track_t *T, const zk_pose_t *pose,
                         double lo, double hi, zk_interval_t out[ZK__MAX_PIECES])
{
    double W[3], PT[3];
    zk__wrist_of(m, pose, W);
    const double *P = W;
    if (!T->same) {
        zk__in_track(T, W, PT);
        P = PT;
    }
    if (T->derived) return zk__derived_set(&T->reg, P, lo, hi, out);
    return zk__thesis_set(m, P, lo, hi, out);
}

int zk_pose_track_set(const zk_model_t *m, const zk_pose_t *pose, double lo, double hi,
                      zk_interval_t out[2])
{
    zk__track_t T;
    zk__track_frame(m, &T);
    zk_interval_t all[ZK__MAX_PIECES];
    int n = zk__track_set(m, &T, pose, lo, hi, all);
    assert(n >= 0 && n <= ZK__MAX_PIECES);
    for (int k = 0; k < n && k < 2; k++) out[k] = all[k];
    return n;
}

static int zk__admissible_at(const zk_model_t *m, const zk_tf_t *t, zk_config cfg, double x)
{
    double q[ZK_NARM];
    return zk_ik_nearest(m, t, x, cfg, NULL, NULL, q) == ZK_OK;
}

/* Bisects the boundary between a (admissible == want) and b (not). */
static double zk__bisect(const zk_model_t *m, const zk_tf_t *t, zk_config cfg, double a,
                         double b)
{
    int ya = zk__admissible_at(m, t, cfg, a);
    while (fabs(b - a) > 1e-9) {
        double c = 0.5 * (a + b);
        if (zk__admissible_at(m, t, cfg, c) == ya) a = c;
        else b = c;
    }
    return a;
}

int zk_pose_track_exact(const zk_model_t *m, const zk_pose_t *pose, zk_config cfg,
                        zk_interval_t in, zk_interval_t *out)
{
    zk_tf_t t;
    zk_tf_from_pose(pose, &t);
    const double step = 2e-3;
    int n = (int)ceil((in.hi - in.lo) / step);
    if (n < 1) n = 1;
    double best_len = -1, run_lo = 0, prev_x = in.lo;
    int in_run = 0, found = 0;
    for (int k = 0; k <= n; k++) {
        double x = k == n ? in.hi : in.lo + k * step;
        int ok = zk__admissible_at(m, &t, cfg, x);
        double run_hi = 0;
        int close = 0;
        if (ok && !in_run) {
            run_lo = k > 0 ? zk__bisect(m, &t, cfg, x, prev_x) : x;
            in_run = 1;
        }
        if (in_run && !ok) { run_hi = zk__bisect(m, &t, cfg, prev_x, x); close = 1; }
        else if (in_run && k == n) { run_hi = x; close = 1; }
        if (close) {
            assert(run_lo <= run_hi); /* both bisected around x_k's side of the run */
            if (run_hi - run_lo > best_len) {
                best_len = run_hi - run_lo;
                *out = (zk_interval_t){run_lo, run_hi};
                found = 1;
            }
            in_run = 0;
        }
        prev_x = x;
    }
    return found;
}

/* "poses[i]: WHAT[lo, hi]" */
static void zk__pose_msg(zk__sb_t *sb, int i, const char *what, double lo, double hi)
{
    zk__sb_str(sb, "poses[");
    zk__sb_int(sb, i);
    zk__sb_str(sb, "]: ");
    zk__sb_str(sb, what);
    zk__sb_str(sb, "[");
    zk__sb_num(sb, lo);
    zk__sb_str(sb, ", ");
    zk__sb_num(sb, hi);
    zk__sb_str(sb, "]");
}

/* Pose i's wrist is outside the SPEC 4 region at every t in [lo, hi]: out
 * of reach from the whole track, or only from the request's bounds (then
 * the message says where on the track it is reachable). */
static zk_status zk__unreachable(const zk_model_t *m, const zk__track_t *T,
                                 const zk_request_t *r, int i, double lo, double hi,
                                 zk__sb_t *sb)
{
    const zk_joint_t *tr = &m->joint[0];
    zk_interval_t all[ZK__MAX_PIECES];
    int n = r->has_bounds ? zk__track_set(m, T, &r->poses[i], tr->min, tr->max, all) : 0;
    if (n == 0) {
        zk__pose_msg(sb, i, "out of reach from every track position ", tr->min, tr->max);
        zk__sb_str(sb, " (SPEC 4)");
        return ZK_EUNREACHABLE;
    }
    zk__pose_msg(sb, i, "out of reach from every track position in extaxis_bounds ", lo, hi);
    zk__sb_str(sb, "; reachable from [");
    zk__sb_num(sb, all[0].lo);
    zk__sb_str(sb, ", ");
    zk__sb_num(sb, all[n - 1].hi);
    zk__sb_str(sb, "]");
    return ZK_EUNREACHABLE;
}

/* "poses[i]: its track interval is two pieces (...)" or "N pieces". */
static zk_status zk__pieces(zk__sb_t *sb, int i, int np)
{
    zk__sb_str(sb, "poses[");
    zk__sb_int(sb, i);
    zk__sb_str(sb, "]: its track interval is ");
    if (np == 2) {
        zk__sb_str(sb, "two pieces ");
    } else {
        zk__sb_int(sb, np);
        zk__sb_str(sb, " pieces ");
    }
    zk__sb_str(sb, "(the wrist passes too near the track axis)");
    return ZK_ETWOPIECE;
}

zk_status zk_intervals(const zk_model_t *m, const zk_request_t *r,
                       zk_interval_t out[ZK_MAX_GROUPS], char *msg, size_t msglen)
{
    zk__sb_t sb;
    zk__sb_init(&sb, msg, msglen);
    if (!r || !out || !zk_model_ready(m)) {
        zk__sb_str(&sb, "intervals: NULL or model not validated");
        return ZK_EINVAL;
    }
    double lo = r->has_bounds ? r->bounds[0] : m->joint[0].min;
    double hi = r->has_bounds ? r->bounds[1] : m->joint[0].max;
    zk__track_t T;
    zk__track_frame(m, &T);
    int i = 1;
    for (int g = 0; g < r->n_groups; g++) {
        zk_interval_t acc = {lo, hi};
        int empty_at = -1;
        for (int k = 0; k < r->group_sizes[g]; k++, i++) {
            assert(i < r->n_poses); /* validated: the groups cover poses[1..] */
            zk_interval_t piece[ZK__MAX_PIECES];
            int np = zk__track_set(m, &T, &r->poses[i], lo, hi, piece);
            assert(np >= 0 && np <= ZK__MAX_PIECES);
            /* SPEC 4: a pose with two pieces is an error naming it; the
             * derived region's more pieces (a hole in the slice) likewise */
            if (np >= 2) return zk__pieces(&sb, i, np);
            /* a pose no track position serves is the pose's fault, not its
             * group's: named as unreachable (SPEC 4) */
            if (np == 0) return zk__unreachable(m, &T, r, i, lo, hi, &sb);
            if (r->exact_intervals &&
                !zk_pose_track_exact(m, &r->poses[i], zk__config_at(r, i), piece[0], &piece[0])) {
                zk__pose_msg(&sb, i, "no admissible IK solution at any track position in ", lo, hi);
                zk__sb_str(&sb, " (exact_intervals)");
                return ZK_ENOADMISSIBLE;
            }
            acc.lo = fmax(acc.lo, piece[0].lo);
            acc.hi = fmin(acc.hi, piece[0].hi);
            if (!(acc.lo <= acc.hi) && empty_at < 0) empty_at = i;
        }
        if (!(acc.lo <= acc.hi)) {
            zk__sb_str(&sb, "group_sizes[");
            zk__sb_int(&sb, g);
            zk__sb_str(&sb, "]: the group can stand nowhere on the track [");
            zk__sb_num(&sb, lo);
            zk__sb_str(&sb, ", ");
            zk__sb_num(&sb, hi);
            zk__sb_str(&sb, "] (empty from poses[");
            zk__sb_int(&sb, empty_at);
            zk__sb_str(&sb, "] on)");
            return ZK_EEMPTY;
        }
        assert(acc.lo <= acc.hi && acc.lo >= lo && acc.hi <= hi);
        out[g] = acc;
    }
    return ZK_OK;
}

int zk__group_exact(const zk_model_t *m, const zk_request_t *r, int g, double *lo, double *hi)
{
    double blo = r->has_bounds ? r->bounds[0] : m->joint[0].min;
    double bhi = r->has_bounds ? r->bounds[1] : m->joint[0].max;
    int i = 1;
    for (int h = 0; h < g; h++) i += r->group_sizes[h];
    zk__track_t T;
    zk__track_frame(m, &T);
    zk_interval_t acc = {blo, bhi};
    for (int k = 0; k < r->group_sizes[g]; k++, i++) {
        zk_interval_t piece[ZK__MAX_PIECES];
        if (zk__track_set(m, &T, &r->poses[i], blo, bhi, piece) != 1 ||
            !zk_pose_track_exact(m, &r->poses[i], zk__config_at(r, i), piece[0], &piece[0]))
            return 0;
        acc.lo = fmax(acc.lo, piece[0].lo);
        acc.hi = fmin(acc.hi, piece[0].hi);
        if (!(acc.lo <= acc.hi)) return 0;
    }
    *lo = acc.lo;
    *hi = acc.hi;
    return 1;
}
