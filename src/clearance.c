/* src/clearance.c - the arm's capsules, oriented boxes and the exact
 * segment-to-solid-box distance (SPEC 10.1-10.2; see zednik/clearance.h).
 *
 * Distance. In the box's frame the squared distance of p(s) = a + s (b - a)
 * to the box is a sum over the axes of a convex piecewise quadratic (0
 * inside the slab |p_i| <= h_i, the squared excess outside). The <= 6
 * parameters where some p_i(s) crosses +-h_i split [0, 1] into pieces on
 * which the sum is one convex quadratic; each piece is minimized in closed
 * form and the least value taken. No sampling, no iteration. */
#include "zednik/clearance.h"
#include "zednik/fk.h"
#include "strbuf.h"
#include "zk_math.h"
#include "zk_trig.h"

#include <string.h>

const char *zk_link_name(int link)
{
    static const char names[ZK_NLINKS][10] = {"base", "lower_arm", "elbow", "forearm"};
    return link >= 0 && link < ZK_NLINKS ? names[link] : "?";
}

static zk_status zk__box_field(zk__sb_t *sb, zk_status st, const char *field, int i)
{
    zk__sb_str(sb, field);
    zk__sb_str(sb, "[");
    zk__sb_int(sb, i);
    zk__sb_str(sb, "]: ");
    return st;
}

zk_status zk_box_prepare(const zk_obstacle_t *o, zk_box_t *out, char *msg, size_t msglen)
{
    zk__sb_t sb;
    zk__sb_init(&sb, msg, msglen);
    if (!o || !out) {
        zk__sb_str(&sb, "obstacle: NULL");
        return ZK_EINVAL;
    }
    for (int i = 0; i < 3; i++)
        if (!isfinite(o->c[i])) {
            zk__box_field(&sb, ZK_ENONFINITE, "centre", i);
            zk__sb_str(&sb, "non-finite number");
            return ZK_ENONFINITE;
        }
    for (int i = 0; i < 3; i++) {
        if (!isfinite(o->h[i])) {
            zk__box_field(&sb, ZK_ENONFINITE, "half_extents", i);
            zk__sb_str(&sb, "non-finite number");
            return ZK_ENONFINITE;
        }
        if (!(o->h[i] > 0)) {
            zk__box_field(&sb, ZK_ERANGE, "half_extents", i);
            zk__sb_num(&sb, o->h[i]);
            zk__sb_str(&sb, " must be > 0");
            return ZK_ERANGE;
        }
    }
    for (int i = 0; i < 4; i++)
        if (!isfinite(o->q[i])) {
            zk__box_field(&sb, ZK_ENONFINITE, "orientation", i);
            zk__sb_str(&sb, "non-finite number");
            return ZK_ENONFINITE;
        }
    double n = sqrt(o->q[0] * o->q[0] + o->q[1] * o->q[1] + o->q[2] * o->q[2] +
                    o->q[3] * o->q[3]);
    if (!(fabs(n - 1.0) <= ZK_QUAT_NORM_TOL)) {
        zk__sb_str(&sb, "orientation: quaternion norm ");
        zk__sb_num(&sb, n);
        zk__sb_str(&sb, " is not within 0.001 of 1");
        return ZK_EQUAT;
    }
    zk_pose_t pose;
    memcpy(pose.p, o->c, sizeof pose.p);
    for (int i = 0; i < 4; i++) pose.q[i] = o->q[i] / n;
    zk_tf_t tf;
    zk_tf_from_pose(&pose, &tf);
    memcpy(out->c, o->c, sizeof out->c);
    memcpy(out->h, o->h, sizeof out->h);
    memcpy(out->R, tf.R, sizeof out->R);
    out->rb = sqrt(o->h[0] * o->h[0] + o->h[1] * o->h[1] + o->h[2] * o->h[2]);
    return ZK_OK;
}

/* Squared distance of point x (box frame) to the box of half extents h. */
static inline double zk__pt_box2(const double x[3], const double h[3])
{
    double s = 0;
    for (int i = 0; i < 3; i++) {
        double e = x[i] > h[i] ? x[i] - h[i] : x[i] < -h[i] ? x[i] + h[i] : 0;
        s += e * e;
    }
    return s;
}

/* The distance of segment p0 + s d, s in [0, 1] (box frame), to the box. */
static double zk__seg_box_local(const double p0[3], const double d[3], const double h[3])
{
    double bp[8];
    int nb = 0;
    bp[nb++] = 0;
    for (int i = 0; i < 3; i++) {
        if (d[i] == 0) continue; /* parallel to the slab: one region */
        double s1 = (h[i] - p0[i]) / d[i], s2 = (-h[i] - p0[i]) / d[i];
        if (s1 > 0 && s1 < 1) bp[nb++] = s1;
        if (s2 > 0 && s2 < 1) bp[nb++] = s2;
    }
    bp[nb++] = 1;
    for (int i = 2; i < nb - 1; i++) { /* insertion sort of the inner breakpoints */
        double v = bp[i];
        int j = i - 1;
        while (j > 0 && bp[j] > v) { bp[j + 1] = bp[j]; j--; }
        bp[j + 1] = v;
    }
    double best = INFINITY;
    for (int j = 0; j + 1 < nb; j++) {
        double lo = bp[j], hi = bp[j + 1];
        if (hi < lo) continue;
        double mid = 0.5 * (lo + hi), A = 0, B = 0;
        int active = 0;
        for (int i = 0; i < 3; i++) {
            double x = p0[i] + mid * d[i], e;
            if (x > h[i]) e = p0[i] - h[i];
            else if (x < -h[i]) e = p0[i] + h[i];
            else continue;
            A += d[i] * d[i];
            B += e * d[i];
            active = 1;
        }
        if (!active) return 0.0; /* the piece runs inside the box */
        double s = A > 0 ? -B / A : lo;
        if (!(s >= lo)) s = lo; /* also catches a NaN */
        if (s > hi) s = hi;
        double x[3] = {p0[0] + s * d[0], p0[1] + s * d[1], p0[2] + s * d[2]};
        double v = zk__pt_box2(x, h);
        if (v < best) best = v;
    }
    return sqrt(best);
}

/* a and b in the box frame: R^T (a - c), R^T (b - a). */
static inline void zk__to_box(const zk_box_t *box, const double a[3], const double b[3],
                              double p0[3], double d[3])
{
    double ra[3] = {a[0] - box->c[0], a[1] - box->c[1], a[2] - box->c[2]};
    double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    for (int j = 0; j < 3; j++) {
        p0[j] = box->R[0][j] * ra[0] + box->R[1][j] * ra[1] + box->R[2][j] * ra[2];
        d[j] = box->R[0][j] * ab[0] + box->R[1][j] * ab[1] + box->R[2][j] * ab[2];
    }
}

double zk_segment_box_distance(const double a[3], const double b[3], const zk_box_t *box)
{
    if (!a || !b || !box) return NAN;
    double p0[3], d[3];
    zk__to_box(box, a, b, p0, d);
    return zk__seg_box_local(p0, d, box->h);
}

/* The five points from frames 0..4 of the closed-form structure
 * (zk_arm.h): in B the arm plane (u, z), then W through frame 0. */
static void zk__points_closed(const zk_model_t *m, const double q[ZK_NJ],
                              double pts[ZK_NLINKS + 1][3])
{
    const zk_model_prep_t *g = &m->prep;
    double s1, c1, s2, c2, sp, cp;
    zk__sincos(q[1], &s1, &c1);
    zk__sincos(q[2], &s2, &c2);
    zk__sincos(q[2] - q[3], &sp, &cp);
    double ux = -s1, uy = c1; /* th1 = pi/2 + q1 */
    /* in-plane (along u, along z) of the origins of frames 1..4 */
    double pu[4], pz[4];
    pu[0] = g->a1;
    pz[0] = g->d1;
    pu[1] = pu[0] + g->a2 * s2;
    pz[1] = pz[0] + g->a2 * c2;
    pu[2] = pu[1] + g->a3 * sp;
    pz[2] = pz[1] + g->a3 * cp;
    pu[3] = pu[2] - g->d4 * cp;
    pz[3] = pz[2] + g->d4 * sp;
    const zk_tf_t *F0 = &g->frame0;
    double o[3];
    for (int i = 0; i < 3; i++) o[i] = F0->p[i] + q[0] * g->track_dir[i];
    for (int i = 0; i < 3; i++) pts[0][i] = o[i];
    pts[0][2] += m->carriage_height;
    for (int k = 0; k < 4; k++) {
        double b0 = pu[k] * ux, b1 = pu[k] * uy, b2 = pz[k];
        for (int i = 0; i < 3; i++)
            pts[k + 1][i] = o[i] + F0->R[i][0] * b0 + F0->R[i][1] * b1 + F0->R[i][2] * b2;
    }
}

static zk_status zk__points(const zk_model_t *m, const double q[ZK_NJ],
                            double pts[ZK_NLINKS + 1][3])
{
    if (m->prep.closed_form) {
        zk__points_closed(m, q, pts);
        return ZK_OK;
    }
    zk_fk_t fk;
    zk_status st = zk_fk(m, q, &fk);
    if (st) return st;
    for (int i = 0; i < 3; i++) pts[0][i] = fk.frame[0].p[i];
    pts[0][2] += m->carriage_height;
    for (int k = 1; k <= ZK_NLINKS; k++) memcpy(pts[k], fk.frame[k].p, sizeof pts[k]);
    return ZK_OK;
}

zk_status zk_arm_segments(const zk_model_t *m, const double q[ZK_NJ],
                          double pts[ZK_NLINKS + 1][3])
{
    if (!zk_model_ready(m) || !q || !pts) return ZK_EINVAL;
    if (!zk__all_finite(q, ZK_NJ)) return ZK_ENONFINITE;
    return zk__points(m, q, pts);
}

/* Slack of the bounding-sphere cull: a box is skipped only when its lower
 * bound beats the current least by more than the rounding of the bound. */
#define ZK__CULL_SLACK 1e-9

zk_status zk_clearance(const zk_model_t *m, const double q[ZK_NJ], const zk_box_t *boxes,
                       int n, double per_link[ZK_NLINKS], int per_obstacle[ZK_NLINKS],
                       zk_clearance_t *least)
{
    if (!zk_model_ready(m) || !q || !least || n < 0 || n > ZK_MAX_OBSTACLES ||
        (n > 0 && !boxes))
        return ZK_EINVAL;
    if (!zk__all_finite(q, ZK_NJ)) return ZK_ENONFINITE;
    least->clearance = INFINITY;
    least->link = -1;
    least->obstacle = -1;
    double pts[ZK_NLINKS + 1][3];
    if (n > 0) zk__points(m, q, pts);
    /* with per-link answers each link's least must be exact, so a link
     * culls against its own least; else against the overall least */
    int own = per_link || per_obstacle;
    for (int l = 0; l < ZK_NLINKS; l++) {
        double lc = INFINITY;
        int lo = -1;
        if (n > 0) {
            const double *a = pts[l], *b = pts[l + 1];
            double mc[3], half = 0;
            for (int i = 0; i < 3; i++) {
                mc[i] = 0.5 * (a[i] + b[i]);
                double e = 0.5 * (b[i] - a[i]);
                half += e * e;
            }
            half = sqrt(half);
            double r = m->link_radius[l];
            for (int k = 0; k < n; k++) {
                const zk_box_t *bx = &boxes[k];
                double cur = own ? lc : fmin(lc, least->clearance);
                double dx = mc[0] - bx->c[0], dy = mc[1] - bx->c[1], dz = mc[2] - bx->c[2];
                double lb = sqrt(dx * dx + dy * dy + dz * dz) - half - bx->rb - r;
                if (lb - ZK__CULL_SLACK > cur) continue;
                double c = zk_segment_box_distance(a, b, bx) - r;
                if (c < lc) { lc = c; lo = k; }
            }
        }
        if (per_link) per_link[l] = lc;
        if (per_obstacle) per_obstacle[l] = lo;
        if (lc < least->clearance) {
            least->clearance = lc;
            least->link = l;
            least->obstacle = lo;
        }
    }
    return ZK_OK;
}
