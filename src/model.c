/* src/model.c - the nominal GP180-120 model, model validation and the
 * derived data (prep) every kinematics function relies on. The OPW
 * structure rule and the canonical form are opw.c's (zk_opw.h). */
#include "zednik/model.h"
#include "model_priv.h"
#include "strbuf.h"
#include "zk_math.h"
#include "zk_opw.h"
#include "zk_arm.h"

#include <assert.h>
#include <string.h>

#define ZK__MODEL_MAGIC 0x7a6b6d31u /* "zkm1" */
#define ZK__DEG (M_PI / 180.0)

/* The GP180-120's rows (SPEC 1.1): the built-in model and the test that
 * tells a GP180 file (SPEC 12.4's default region); row 1's d is the
 * carriage's 0.456 plus the arm's 0.650. */
static const double zk__gp_d[ZK_NJ] = {0, 1.106, 0, 0, -1.590, 0, -0.225};
static const double zk__gp_a[ZK_NJ] = {0, 0.325, 1.150, 0.300, 0, 0, 0};
#define ZK__GP_CARRIAGE 0.456

#define ZK__ERR_ANGLE_MAX 0.1    /* rad, |error term| */
#define ZK__ERR_LEN_MAX 0.05     /* m, |error term| */
/* Plausibility beyond the structure: a cell fits in +-10 m, the robot's
 * base stands at most 5 m up, no axis is faster than 100 rad/s or m/s. */
#define ZK__LEN_MAX 10.0
#define ZK__HEIGHT_MAX 5.0
#define ZK__VMAX_MAX 100.0
/* no axis accelerates faster than 1000 rad/s^2 or m/s^2 (SPEC 13) */
#define ZK__AMAX_MAX 1000.0
/* A link's capsule is thinner than a metre (the GP180's are 0.12-0.30). */
#define ZK__RADIUS_MAX 1.0

/* How a range is written: "[lo, hi]" or "(lo, hi]" with names for pi.
 * Text in arrays, not pointers: a relocated pointer is writable data. */
typedef struct zk__range_t {
    double lo, hi;
    int open_lo;
    char text[16];
    char unit[20];
} zk__range_t;

static int zk__is_key(const char *a, const char *b)
{
    while (*a && *a == *b) { a++; b++; }
    return *a == *b;
}

/* The range of a field; 0 when the field has none. */
static int zk__field_range(int joint, const char *f, zk__range_t *r)
{
    static const zk__range_t len = {-ZK__LEN_MAX, ZK__LEN_MAX, 0, "[-10, 10]", " m"};
    static const zk__range_t ang = {-ZK__2PI, ZK__2PI, 0, "[-2 pi, 2 pi]", " rad"};
    static const zk__range_t err_a = {-ZK__ERR_ANGLE_MAX, ZK__ERR_ANGLE_MAX, 0, "[-0.1, 0.1]",
                                      " rad (error term)"};
    static const zk__range_t err_l = {-ZK__ERR_LEN_MAX, ZK__ERR_LEN_MAX, 0, "[-0.05, 0.05]",
                                      " m (error term)"};
    if (joint < 0) {
        if (zk__is_key(f, "carriage_height")) {
            static const zk__range_t h = {0, ZK__HEIGHT_MAX, 0, "[0, 5]", " m"};
            *r = h;
        } else if (zk__is_key(f, "cable_limit")) {
            /* 0: the arm has no cable limit */
            static const zk__range_t c = {0, 2 * ZK__2PI, 0, "[0, 4 pi]", " rad"};
            *r = c;
        } else if (zk__is_key(f, "world_base") || zk__is_key(f, "tool")) {
            *r = len;
        } else if (f[0] == 'r' && f[1] == 'a' && f[2] == 'd') { /* radius_* */
            static const zk__range_t rad = {0, ZK__RADIUS_MAX, 1, "(0, 1]", " m"};
            *r = rad;
        } else {
            return 0;
        }
        return 1;
    }
    if (zk__is_key(f, "theta") || zk__is_key(f, "alpha")) *r = ang;
    else if (zk__is_key(f, "d") || zk__is_key(f, "a")) *r = len;
    else if (zk__is_key(f, "dtheta") || zk__is_key(f, "dalpha") || zk__is_key(f, "beta")) *r = err_a;
    else if (zk__is_key(f, "dd") || zk__is_key(f, "da")) *r = err_l;
    else if (zk__is_key(f, "vmax")) {
        static const zk__range_t v = {0, ZK__VMAX_MAX, 1, "(0, 100]", " rad/s"};
        static const zk__range_t v0 = {0, ZK__VMAX_MAX, 1, "(0, 100]", " m/s"};
        *r = joint == 0 ? v0 : v;
    } else if (zk__is_key(f, "amax")) {
        static const zk__range_t a = {0, ZK__AMAX_MAX, 1, "(0, 1000]", " rad/s^2"};
        static const zk__range_t a0 = {0, ZK__AMAX_MAX, 1, "(0, 1000]", " m/s^2"};
        *r = joint == 0 ? a0 : a;
    } else if (zk__is_key(f, "min") || zk__is_key(f, "max") || zk__is_key(f, "min/max")) {
        /* Variants are generated for R and T only (SPEC 2): the other
         * joints may not reach past +-pi, R and T not past +-3 pi (the
         * variants k = -1..1 of a wrapped value cover that box). */
        static const zk__range_t pi = {-M_PI - 1e-12, M_PI + 1e-12, 0, "[-pi, pi]", " rad"};
        static const zk__range_t pi2 = {-3 * M_PI - 1e-12, 3 * M_PI + 1e-12, 0, "[-3 pi, 3 pi]",
                                        " rad"};
        *r = joint == 0 ? len : (joint == 4 || joint == 6) ? pi2 : pi;
    } else {
        return 0;
    }
    return 1;
}

/* "joint J field: " (or "field: " for a top-level field). */
static void zk__field_prefix(zk__sb_t *sb, int joint, const char *field)
{
    assert(joint >= -1 && joint < ZK_NJ); /* -1: a top-level field */
    if (joint >= 0) {
        zk__sb_str(sb, "joint ");
        zk__sb_int(sb, joint);
        zk__sb_str(sb, " ");
    }
    zk__sb_str(sb, field);
    zk__sb_str(sb, ": ");
}

int zk__model_check(zk__sb_t *sb, int joint, const char *field, double v)
{
    zk__range_t r;
    if (!zk__field_range(joint, field, &r)) return 0;
    if ((r.open_lo ? v > r.lo : v >= r.lo) && v <= r.hi) return 0;
    zk__field_prefix(sb, joint, field);
    zk__sb_num(sb, v);
    zk__sb_str(sb, " outside ");
    zk__sb_str(sb, r.text);
    zk__sb_str(sb, r.unit);
    return 1;
}

void zk_model_nominal(zk_model_t *m)
{
    const double *d = zk__gp_d, *a = zk__gp_a;
    static const double mn[ZK_NJ] = {-1.132, -180, -60, -86, -360, -130, -360};
    static const double mx[ZK_NJ] = {1.203, 180, 76, 90, 360, 130, 360};
    static const double v[ZK_NJ] = {0.422, 125, 115, 125, 182, 175, 265};
    if (!m) return;
    memset(m, 0, sizeof *m);
    strcpy(m->name, "GP180-120 nominal");
    for (int k = 0; k < ZK_NJ; k++) {
        zk_joint_t *j = &m->joint[k];
        double s = k == 0 ? 1.0 : ZK__DEG; /* track limits and speed in m */
        j->type = k == 0 ? ZK_PRISMATIC : ZK_REVOLUTE;
        /* Structural angles are the exact pattern doubles, so the nominal
         * model takes the closed-form IK path. */
        j->theta = zk__pat_theta[k];
        j->alpha = zk__pat_alpha[k];
        j->d = d[k];
        j->a = a[k];
        j->min = mn[k] * s;
        j->max = mx[k] * s;
        j->vmax = v[k] * s;
    }
    m->joint[4].min = -ZK__2PI; m->joint[4].max = ZK__2PI;
    m->joint[6].min = -ZK__2PI; m->joint[6].max = ZK__2PI;
    m->joint[1].min = -M_PI; m->joint[1].max = M_PI;
    /* T_W^0 = [[0,0,1],[-1,0,0],[0,-1,0]]: track along +x_W. */
    zk_tf_identity(&m->world_base);
    memset(m->world_base.R, 0, sizeof m->world_base.R);
    m->world_base.R[0][2] = 1;
    m->world_base.R[1][0] = -1;
    m->world_base.R[2][1] = -1;
    zk_tf_identity(&m->tool);
    m->carriage_height = ZK__GP_CARRIAGE;
    m->cable_limit = 0.75 * M_PI;
    zk__model_default_radii(m);
    zk_model_validate(m, NULL, 0);
}

static zk_status zk__fail(zk__sb_t *sb, zk_status st, int joint, const char *field,
                          const char *rule)
{
    zk__field_prefix(sb, joint, field);
    zk__sb_str(sb, rule);
    return st;
}


static int zk__rot_ok(const double R[3][3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double d = R[0][i] * R[0][j] + R[1][i] * R[1][j] + R[2][i] * R[2][j];
            if (!(fabs(d - (i == j)) <= 1e-9)) return 0;
        }
    double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                 R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                 R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    return det > 0;
}

/* The fields outside the joint rows: name, world_base, tool,
 * carriage_height, cable_limit and the link radii. */
static zk_status zk__check_frames(zk__sb_t *sb, const zk_model_t *m)
{
    if (!memchr(m->name, '\0', sizeof m->name))
        return zk__fail(sb, ZK_ERANGE, -1, "name", "longer than 63 bytes");
    if (!zk__tf_finite(&m->world_base))
        return zk__fail(sb, ZK_ENONFINITE, -1, "world_base", "non-finite number");
    if (!zk__rot_ok(m->world_base.R))
        return zk__fail(sb, ZK_EMODEL, -1, "world_base", "rotation is not orthonormal");
    if (!zk__tf_finite(&m->tool))
        return zk__fail(sb, ZK_ENONFINITE, -1, "tool", "non-finite number");
    if (!zk__rot_ok(m->tool.R))
        return zk__fail(sb, ZK_EMODEL, -1, "tool", "rotation is not orthonormal");
    if (!isfinite(m->carriage_height))
        return zk__fail(sb, ZK_ENONFINITE, -1, "carriage_height", "non-finite number");
    if (!isfinite(m->cable_limit))
        return zk__fail(sb, ZK_ENONFINITE, -1, "cable_limit", "non-finite number");
    if (!(m->cable_limit >= 0))
        return zk__fail(sb, ZK_ERANGE, -1, "cable_limit", "must be >= 0 (0: no cable limit)");
    if (zk__model_check(sb, -1, "carriage_height", m->carriage_height) ||
        zk__model_check(sb, -1, "cable_limit", m->cable_limit))
        return ZK_ERANGE;
    for (int l = 0; l < ZK_NLINKS; l++) {
        if (!isfinite(m->link_radius[l]))
            return zk__fail(sb, ZK_ENONFINITE, -1, zk__radius_key[l], "non-finite number");
        if (zk__model_check(sb, -1, zk__radius_key[l], m->link_radius[l])) return ZK_ERANGE;
    }
    for (int i = 0; i < 3; i++)
        if (zk__model_check(sb, -1, "world_base", m->world_base.p[i]) ||
            zk__model_check(sb, -1, "tool", m->tool.p[i]))
            return ZK_ERANGE;
    return ZK_OK;
}

/* Joint row k: finite, its type, min < max, vmax > 0, amax, the
 * plausibility box and (row 0) the S axis square to the track. */
static zk_status zk__check_joint(zk__sb_t *sb, const zk_model_t *m, int k)
{
    const zk_joint_t *j = &m->joint[k];
    const double vals[] = {j->theta, j->d, j->a, j->alpha, j->dtheta, j->dd,
                           j->da, j->dalpha, j->beta, j->min, j->max, j->vmax};
    static const char names[][8] = {"theta", "d", "a", "alpha", "dtheta", "dd",
                                  "da", "dalpha", "beta", "min", "max", "vmax"};
    for (int i = 0; i < 12; i++)
        if (!isfinite(vals[i]))
            return zk__fail(sb, ZK_ENONFINITE, k, names[i], "non-finite number");
    zk_joint_type want = k == 0 ? ZK_PRISMATIC : ZK_REVOLUTE;
    if (j->type != want)
        return zk__fail(sb, ZK_EMODEL, k, "type", k == 0 ? "must be prismatic" : "must be revolute");
    if (!(j->min < j->max)) return zk__fail(sb, ZK_ERANGE, k, "min", "must be < max");
    if (!(j->vmax > 0)) return zk__fail(sb, ZK_ERANGE, k, "vmax", "must be > 0");
    /* amax (SPEC 13): 0 is "none given", else within its box */
    if (!isfinite(j->amax)) return zk__fail(sb, ZK_ENONFINITE, k, "amax", "non-finite number");
    if (j->amax != 0 && zk__model_check(sb, k, "amax", j->amax)) return ZK_ERANGE;
    /* the plausibility box, in the order of the file's keys */
    for (int i = 0; i < 12; i++) {
        const char *f = (i == 9 || i == 10) ? "min/max" : names[i];
        if (zk__model_check(sb, k, f, vals[i])) return ZK_ERANGE;
    }
    /* row 0 enters the IK exactly, any values, but SPEC 4's intervals
     * need the S axis square to the track (its lean by row 0's error
     * terms aside) */
    if (k == 0 && !(fabs(cos(j->alpha)) <= 1e-9))
        return zk__fail(sb, ZK_EMODEL, 0, "alpha",
                        "must be +-pi/2 (the S axis perpendicular to the track, SPEC 4)");
    return ZK_OK;
}

/* Each row's fixed transform Rx(alpha) Ry(beta) with its offsets, theta's
 * constant and the row's kind (an exact +-pi/2, pi or 0 twist). */
static void zk__prep_rows(zk_model_t *m)
{
    zk_model_prep_t *p = &m->prep;
    for (int k = 0; k < ZK_NJ; k++) {
        const zk_joint_t *j = &m->joint[k];
        double ca, sa, cb, sb_;
        zk__cs_exact(j->alpha + j->dalpha, &ca, &sa);
        zk__cs_exact(j->beta, &cb, &sb_);
        /* Rx(alpha) Ry(beta) */
        double R[3][3] = {{cb, 0, sb_}, {sa * sb_, ca, -sa * cb}, {-ca * sb_, sa, ca * cb}};
        memcpy(p->row[k].R, R, sizeof R);
        p->row[k].p[0] = j->a + j->da;
        p->row[k].p[1] = 0;
        p->row[k].p[2] = j->d + j->dd;
        p->theta0[k] = j->theta + j->dtheta;
        double al = j->alpha + j->dalpha;
        p->kind[k] = 0;
        if (j->beta == 0) {
            if (al == M_PI / 2) p->kind[k] = 1;
            else if (al == -M_PI / 2) p->kind[k] = 2;
            else if (al == M_PI || al == -M_PI) p->kind[k] = 3;
            else if (al == 0) p->kind[k] = 4;
        }
    }
}

/* frame 0 = world_base * Tz(q0) * Rz(theta0) * row0; Tz(q0) commutes with
 * Rz, so q0 only shifts it along world_base's z (track_dir). Then the
 * tool's inverse and whether it is the identity. */
static void zk__prep_frames(zk_model_t *m)
{
    zk_model_prep_t *p = &m->prep;
    double c, s;
    zk__cs_exact(p->theta0[0], &c, &s);
    zk_tf_t rz;
    zk_tf_identity(&rz);
    rz.R[0][0] = c; rz.R[0][1] = -s; rz.R[1][0] = s; rz.R[1][1] = c;
    zk_tf_mul(&m->world_base, &rz, &p->frame0);
    zk_tf_mul(&p->frame0, &p->row[0], &p->frame0);
    for (int i = 0; i < 3; i++) p->track_dir[i] = m->world_base.R[i][2];
    zk_tf_inv(&m->tool, &p->tool_inv);
    zk_tf_t id;
    zk_tf_identity(&id);
    p->tool_identity = memcmp(&id, &m->tool, sizeof id) == 0;
}

/* Whether the arm's rows are the GP180-120's (row 1's d less the
 * carriage: the arm's own 0.650 on any carriage). */
static int zk__is_gp180(const zk_model_t *m)
{
    for (int k = 1; k < ZK_NJ; k++) {
        double gd = k == 1 ? zk__gp_d[1] - ZK__GP_CARRIAGE + m->carriage_height : zk__gp_d[k];
        const double *ga = zk__gp_a;
        const zk_joint_t *j = &m->joint[k];
        if (!(fabs(j->d - gd) <= 1e-9 && fabs(j->a - ga[k]) <= 1e-9 &&
              fabs(zk__wrap(j->theta - zk__pat_theta[k])) <= 1e-9 &&
              fabs(zk__wrap(j->alpha - zk__pat_alpha[k])) <= 1e-9))
            return 0;
    }
    return 1;
}

zk_status zk_model_validate(zk_model_t *m, char *msg, size_t msglen)
{
    zk__sb_t sb;
    zk__sb_init(&sb, msg, msglen);
    if (!m) return zk__fail(&sb, ZK_EINVAL, -1, "model", "NULL");
    m->prep.magic = 0;
    zk_status st = zk__check_frames(&sb, m);
    for (int k = 0; !st && k < ZK_NJ; k++) st = zk__check_joint(&sb, m, k);
    if (st) return st;
    zk__canon_t canon;
    st = (zk_status)zk__opw_canon(m, &sb, &canon);
    if (st) return st;
    zk_model_prep_t *p = &m->prep;
    zk__prep_rows(m);
    zk__prep_frames(m);
    /* SPEC 12: the canonical form of the OPW rows */
    zk__opw_prep(m, &canon);
    p->gp180 = zk__is_gp180(m);
    if (m->workspace == ZK_WORKSPACE_THESIS || m->workspace == ZK_WORKSPACE_DERIVED)
        p->workspace = m->workspace;
    else if (m->workspace == ZK_WORKSPACE_AUTO)
        p->workspace = p->gp180 ? ZK_WORKSPACE_THESIS : ZK_WORKSPACE_DERIVED;
    else
        return zk__fail(&sb, ZK_EMODEL, -1, "workspace", "must be thesis or derived");
    p->magic = ZK__MODEL_MAGIC;
    return ZK_OK;
}

int zk_model_cable_ok(const zk_model_t *m, double q4, double q6)
{
    if (!m || !(m->cable_limit >= 0) || isnan(q4 + q6)) return 0;
    return zk__cable_ok(m->cable_limit, q4, q6);
}

int zk_model_ready(const zk_model_t *m)
{
    return m && m->prep.magic == ZK__MODEL_MAGIC;
}

static uint64_t zk__fnv(uint64_t h, const void *data, size_t n)
{
    const unsigned char *b = data;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 1099511628211ull;
    }
    return h;
}

static uint64_t zk__fnv_d(uint64_t h, double v)
{
    uint64_t bits;
    if (v == 0) v = 0; /* -0 and +0 hash alike */
    memcpy(&bits, &v, sizeof bits);
    unsigned char b[8];
    for (int i = 0; i < 8; i++) b[i] = (unsigned char)(bits >> (8 * i));
    return zk__fnv(h, b, 8);
}

static uint64_t zk__fnv_tf(uint64_t h, const zk_tf_t *t)
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) h = zk__fnv_d(h, t->R[i][j]);
        h = zk__fnv_d(h, t->p[i]);
    }
    return h;
}

uint64_t zk_model_hash(const zk_model_t *m)
{
    uint64_t h = 14695981039346656037ull;
    if (!m) return h; /* the empty hash */
    h = zk__fnv(h, m->name, strnlen(m->name, sizeof m->name));
    for (int k = 0; k < ZK_NJ; k++) {
        const zk_joint_t *j = &m->joint[k];
        unsigned char t = (unsigned char)j->type;
        h = zk__fnv(h, &t, 1);
        const double v[] = {j->theta, j->d, j->a, j->alpha, j->dtheta, j->dd, j->da,
                            j->dalpha, j->beta, j->min, j->max, j->vmax};
        for (int i = 0; i < 12; i++) h = zk__fnv_d(h, v[i]);
    }
    h = zk__fnv_tf(h, &m->world_base);
    h = zk__fnv_tf(h, &m->tool);
    h = zk__fnv_d(h, m->carriage_height);
    h = zk__fnv_d(h, m->cable_limit);
    /* the radii join the identity only when they are not the defaults, so
     * every model (and log) from before the radii keeps its hash */
    int dflt = 1;
    for (int l = 0; l < ZK_NLINKS; l++)
        if (m->link_radius[l] != zk__default_radius[l]) dflt = 0;
    if (!dflt)
        for (int l = 0; l < ZK_NLINKS; l++) h = zk__fnv_d(h, m->link_radius[l]);
    /* the acceleration limits (SPEC 13) only when some joint has one */
    int accel = 0;
    for (int k = 0; k < ZK_NJ; k++) accel |= m->joint[k].amax != 0;
    if (accel) {
        h = zk__fnv(h, "amax", 4);
        for (int k = 0; k < ZK_NJ; k++) h = zk__fnv_d(h, m->joint[k].amax);
    }
    /* likewise the workspace key (SPEC 12.4) only when a file states it */
    if (m->workspace != ZK_WORKSPACE_AUTO) {
        unsigned char w = (unsigned char)m->workspace;
        h = zk__fnv(h, "workspace", 9);
        h = zk__fnv(h, &w, 1);
    }
    return h;
}
