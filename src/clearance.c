/* src/clearance.c - the arm's capsules, oriented boxes and the exact
 * segment-to-solid-box distance (SPEC 10.1-10.2; see zednik/clearance.h).
 *
 * Distance. In the box's frame the squared distance of p(s) = a + s (b - a)
 * to the box is a sum over the axes of a convex piecewise quadratic (0
 * inside the slab |p_i| <= h_i, the squared excess outside). The <= 6
 * parameters where some p_i(s) crosses +-h_i split [0, 1] into pieces on
 * which the sum is one convex quadratic; each piece is minimized in closed
 * form, from s = 0 on, until a piece's minimum lies before its end (the sum
 * is convex: it only grows after that). No sampling, no iteration. */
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
    for (int i = 0; i < 3; i++)
        if (!(fabs(o->c[i]) <= ZK_MAX_OBSTACLE_EXTENT)) {
            zk__box_field(&sb, ZK_ERANGE, "centre", i);
            zk__sb_exact(&sb, o->c[i]);
            zk__sb_str(&sb, " m outside [-1000, 1000]");
            return ZK_ERANGE;
        }
    for (int i = 0; i < 3; i++) {
        if (!isfinite(o->h[i])) {
            zk__box_field(&sb, ZK_ENONFINITE, "half_extents", i);
            zk__sb_str(&sb, "non-finite number");
            return ZK_ENONFINITE;
        }
        if (!(o->h[i] > 0)) {
            zk__box_field(&sb, ZK_ERANGE, "half_extents", i);
            zk__sb_exact(&sb, o->h[i]);
            zk__sb_str(&sb, " must be > 0");
            return ZK_ERANGE;
        }
        if (!(o->h[i] <= ZK_MAX_OBSTACLE_EXTENT)) {
            zk__box_field(&sb, ZK_ERANGE, "half_extents", i);
            zk__sb_exact(&sb, o->h[i]);
            zk__sb_str(&sb, " m exceeds 1000");
            return ZK_ERANGE;
        }
    }
    for (int i = 0; i < 4; i++)
        if (!isfinite(o->q[i])) {
            zk__box_field(&sb, ZK_ENONFINITE, "orientation", i);
            zk__sb_str(&sb, "non-finite number");
            return ZK_ENONFINITE;
        }
    double n = zk_quat_norm(o->q);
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
    out->aligned = 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (tf.R[i][j] != (i == j)) out->aligned = 0;
    for (int i = 0; i < 3; i++) {
        double e = fabs(tf.R[i][0]) * o->h[0] + fabs(tf.R[i][1]) * o->h[1] + fabs(tf.R[i][2]) * o->h[2];
        out->lo[i] = o->c[i] - e;
        out->hi[i] = o->c[i] + e;
    }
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
        int rises = s < hi;     /* the sum grows after s: by convexity s is the minimum */
        if (!rises) s = hi;
        double x[3] = {p0[0] + s * d[0], p0[1] + s * d[1], p0[2] + s * d[2]};
        double v = zk__pt_box2(x, h);
        if (v < best) best = v;
        if (rises) break;
    }
    return sqrt(best);
}

/* a and b in the box frame: R^T (a - c), R^T (b - a). */
static inline void zk__to_box(const zk_box_t *box, const double a[3], const double b[3],
                              double p0[3], double d[3])
{
    double ra[3] = {a[0] - box->c[0], a[1] - box->c[1], a[2] - box->c[2]};
    double ab[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    if (box->aligned) { /* the same numbers as the product with the identity */
        for (int j = 0; j < 3; j++) {
            p0[j] = ra[j];
            d[j] = ab[j];
        }
        return;
    }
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

/* The origins of frames 1..4 in the arm plane (along u, along z) of the
 * canonical rows, from the sines and cosines of q2 and phi = q2 - q3. */
static void zk__plane(const zk_model_prep_t *g, double s2, double c2, double sp, double cp,
                      double pu[4], double pz[4])
{
    pu[0] = g->a1;
    pz[0] = g->d1;
    pu[1] = pu[0] + g->a2 * s2;
    pz[1] = pz[0] + g->a2 * c2;
    pu[2] = pu[1] + g->a3 * sp;
    pz[2] = pz[1] + g->a3 * cp;
    pu[3] = pu[2] - g->d4 * cp;
    pz[3] = pz[2] + g->d4 * sp;
}

/* The five points from frames 0..4 of the closed-form structure
 * (zk_arm.h): in B the arm plane (u, z), then W through frame 0. For the
 * GP180 pattern (canon_identity, row 2's d 0) exactly as always; any other
 * OPW arm through its canonical form (zk__points_canon). */
static void zk__points_closed(const zk_model_t *m, const double q[ZK_NJ],
                              double pts[ZK_NLINKS + 1][3])
{
    const zk_model_prep_t *g = &m->prep;
    double s1, c1, s2, c2, sp, cp;
    zk__sincos(q[1], &s1, &c1);
    zk__sincos(q[2], &s2, &c2);
    zk__sincos(q[2] - q[3], &sp, &cp);
    double ux = -s1, uy = c1; /* th1 = pi/2 + q1 */
    double pu[4], pz[4];
    zk__plane(g, s2, c2, sp, cp, pu, pz);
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

/* The same points for any OPW arm (SPEC 12.5): the canonical joints qc =
 * sigma q + delta in canonical frame 0 (frame 0 Rx(pi) when flip0); the
 * lateral offset lies along z1 = (-u_y, u_x, 0): canonical row 2's d at
 * frame 2 (the elbow's start), b = d2 - d3 at frames 3 and 4. Flipping an
 * axis turns a frame about its x, never moves its origin, so these are the
 * DH frames' origins (test_clearance checks them against zk_fk). */
static void zk__points_canon(const zk_model_t *m, const double q[ZK_NJ],
                             double pts[ZK_NLINKS + 1][3])
{
    const zk_model_prep_t *g = &m->prep;
    double qc[4];
    for (int k = 1; k <= 3; k++) qc[k] = g->sigma[k] * q[k] + g->delta[k];
    double s1, c1, s2, c2, sp, cp;
    zk__sincos(qc[1], &s1, &c1);
    zk__sincos(qc[2], &s2, &c2);
    zk__sincos(qc[2] - qc[3], &sp, &cp);
    double ux = -s1, uy = c1;
    double pu[4], pz[4], lat[4] = {0, g->sigma[2] * m->joint[2].d, g->b, g->b};
    zk__plane(g, s2, c2, sp, cp, pu, pz);
    const zk_tf_t *F0 = &g->frame0;
    double fy = g->flip0 ? -1.0 : 1.0, o[3];
    for (int i = 0; i < 3; i++) o[i] = F0->p[i] + q[0] * g->track_dir[i];
    for (int i = 0; i < 3; i++) pts[0][i] = o[i];
    pts[0][2] += m->carriage_height;
    for (int k = 0; k < 4; k++) {
        double b0 = pu[k] * ux - lat[k] * uy, b1 = pu[k] * uy + lat[k] * ux, b2 = pz[k];
        for (int i = 0; i < 3; i++)
            pts[k + 1][i] = o[i] + F0->R[i][0] * b0 + fy * (F0->R[i][1] * b1 + F0->R[i][2] * b2);
    }
}

static zk_status zk__points(const zk_model_t *m, const double q[ZK_NJ],
                            double pts[ZK_NLINKS + 1][3])
{
    if (m->prep.closed_form) {
        /* b = d2 - d3 = 0 may still leave the elbow's start off the plane */
        if (m->prep.canon_identity && m->joint[2].d == 0) zk__points_closed(m, q, pts);
        else zk__points_canon(m, q, pts);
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

/* Slack of the cull: a pair is skipped only when its lower bound beats
 * the current least by more than the bound's rounding. */
#define ZK__CULL_SLACK 1e-9

/* The squared gap between the world-axis bounding boxes of segment
 * [a, b] and of box bx: a lower bound of their distance, squared. */
static inline double zk__gap2(const double a[3], const double b[3], const zk_box_t *bx)
{
    /* branch-free: the signs are unpredictable */
    double g2 = 0;
    for (int i = 0; i < 3; i++) {
        double lo = a[i] < b[i] ? a[i] : b[i], hi = a[i] < b[i] ? b[i] : a[i];
        double g = lo - bx->hi[i], g_ = bx->lo[i] - hi;
        g = g_ > g ? g_ : g;
        g = g > 0 ? g : 0;
        g2 += g * g;
    }
    return g2;
}

/* One link's capsule: its segment, centre, half length and radius. */
typedef struct zk__cap_t {
    const double *a, *b;
    double mc[3], half, r;
} zk__cap_t;

/* Whether the pair can reach below bound: the bounding-box gap first,
 * then the bounding spheres (both squared: no root on the way). */
static inline int zk__may_beat(const zk__cap_t *cp, const zk_box_t *bx, double g2, double bound)
{
    double thr = bound + cp->r + ZK__CULL_SLACK; /* distance below thr could beat bound */
    if (thr < 0) return 0;
    if (g2 > thr * thr) return 0;
    double dx = cp->mc[0] - bx->c[0], dy = cp->mc[1] - bx->c[1], dz = cp->mc[2] - bx->c[2];
    double s = thr + cp->half + bx->rb;
    return dx * dx + dy * dy + dz * dz <= s * s;
}

static void zk__caps(const zk_model_t *m, const double pts[ZK_NLINKS + 1][3],
                     zk__cap_t cap[ZK_NLINKS])
{
    for (int l = 0; l < ZK_NLINKS; l++) {
        zk__cap_t *cp = &cap[l];
        cp->a = pts[l];
        cp->b = pts[l + 1];
        double h2 = 0;
        for (int i = 0; i < 3; i++) {
            cp->mc[i] = 0.5 * (cp->a[i] + cp->b[i]);
            double e = 0.5 * (cp->b[i] - cp->a[i]);
            h2 += e * e;
        }
        cp->half = sqrt(h2);
        cp->r = m->link_radius[l];
    }
}

/* The least alone (no per-link answers): the whole arm's bounding box
 * against each box first, so a box far from the arm costs one test; the
 * box nearest the arm sets a first least; then every pair in order (link,
 * then box) that may beat it is measured, so ties resolve as a plain scan
 * would. */
static void zk__least(const zk_model_t *m, const double pts[ZK_NLINKS + 1][3],
                      const zk_box_t *boxes, int n, zk_clearance_t *least)
{
    zk__cap_t cap[ZK_NLINKS];
    zk__caps(m, pts, cap);
    double alo[3], ahi[3], rmax = 0;
    for (int i = 0; i < 3; i++) {
        alo[i] = ahi[i] = pts[0][i];
        for (int k = 1; k <= ZK_NLINKS; k++) {
            if (pts[k][i] < alo[i]) alo[i] = pts[k][i];
            if (pts[k][i] > ahi[i]) ahi[i] = pts[k][i];
        }
    }
    for (int l = 0; l < ZK_NLINKS; l++)
        if (cap[l].r > rmax) rmax = cap[l].r;
    double ag2[ZK_MAX_OBSTACLES], best = INFINITY;
    int kb = 0;
    for (int k = 0; k < n; k++) {
        ag2[k] = zk__gap2(alo, ahi, &boxes[k]);
        if (ag2[k] < best) { best = ag2[k]; kb = k; }
    }
    /* a first least: the nearest box against the link nearest it */
    int lb = 0;
    double lg = INFINITY, g2b[ZK_NLINKS];
    for (int l = 0; l < ZK_NLINKS; l++) {
        g2b[l] = zk__gap2(cap[l].a, cap[l].b, &boxes[kb]);
        double v = sqrt(g2b[l]) - cap[l].r;
        if (v < lg) { lg = v; lb = l; }
    }
    double pre = zk_segment_box_distance(cap[lb].a, cap[lb].b, &boxes[kb]) - cap[lb].r;
    double glob = pre;
    for (int l = 0; l < ZK_NLINKS; l++) {
        const zk__cap_t *cp = &cap[l];
        for (int k = 0; k < n; k++) {
            double bound = glob;
            double thr = bound + rmax + ZK__CULL_SLACK;
            if (thr < 0 || ag2[k] > thr * thr) continue; /* the whole arm is too far */
            double g2 = k == kb ? g2b[l] : zk__gap2(cp->a, cp->b, &boxes[k]);
            if (!zk__may_beat(cp, &boxes[k], g2, bound)) continue;
            double c = (l == lb && k == kb) ? pre
                                            : zk_segment_box_distance(cp->a, cp->b, &boxes[k]) - cp->r;
            if (c < least->clearance) {
                least->clearance = c;
                least->link = l;
                least->obstacle = k;
            }
            if (c < glob) glob = c;
        }
    }
}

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
    double lc[ZK_NLINKS];
    int lo[ZK_NLINKS];
    for (int l = 0; l < ZK_NLINKS; l++) {
        lc[l] = INFINITY;
        lo[l] = -1;
    }
    if (n == 0 && !per_link && !per_obstacle) return ZK_OK;
    double pts[ZK_NLINKS + 1][3];
    if (n > 0) zk__points(m, q, pts);
    if (n > 0 && !per_link && !per_obstacle) {
        zk__least(m, pts, boxes, n, least);
        return ZK_OK;
    }
    /* per-link answers: each link's least exact, each link culls against
     * its own least, its nearest box by the bounding boxes first */
    if (n > 0) {
        zk__cap_t cap[ZK_NLINKS];
        zk__caps(m, pts, cap);
        double g2[ZK_NLINKS][ZK_MAX_OBSTACLES];
        int first[ZK_NLINKS];
        for (int l = 0; l < ZK_NLINKS; l++) {
            const zk__cap_t *cp = &cap[l];
            double best = INFINITY;
            first[l] = 0;
            for (int k = 0; k < n; k++) {
                g2[l][k] = zk__gap2(cp->a, cp->b, &boxes[k]);
                if (g2[l][k] < best) { best = g2[l][k]; first[l] = k; }
            }
        }
        for (int l = 0; l < ZK_NLINKS; l++) {
            const zk__cap_t *cp = &cap[l];
            /* the link's nearest box first, then the others in order */
            int k0 = first[l], ck = k0;
            double cur = zk_segment_box_distance(cp->a, cp->b, &boxes[k0]) - cp->r;
            for (int k = 0; k < n; k++) {
                if (k == k0 || !zk__may_beat(cp, &boxes[k], g2[l][k], cur)) continue;
                double c = zk_segment_box_distance(cp->a, cp->b, &boxes[k]) - cp->r;
                /* ties keep the lower index, as a plain scan would */
                if (c < cur || (c == cur && k < ck)) { cur = c; ck = k; }
            }
            lc[l] = cur;
            lo[l] = ck;
        }
    }
    for (int l = 0; l < ZK_NLINKS; l++) {
        if (per_link) per_link[l] = lc[l];
        if (per_obstacle) per_obstacle[l] = lo[l];
        if (lc[l] < least->clearance) {
            least->clearance = lc[l];
            least->link = l;
            least->obstacle = lo[l];
        }
    }
    return ZK_OK;
}
