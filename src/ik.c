/* src/ik.c - closed-form IK of any OPW arm (SPEC 2, SPEC 12): the target
 * in the canonical frame and the 8 branches (the 2 pi variants,
 * admissibility and the nearest-solution rule: ik_select.c).
 *
 * The closed form works on the model's canonical form (model.h prep, opw.c):
 * the GP180-120's rows with the arm's lengths, qc_k = sigma_k q_k + delta_k,
 * canonical frame 0 = frame 0 Rx(pi) when flip0. Its solutions map back
 * to q = sigma (qc - delta); for the GP180-120 (canon_identity) nothing is
 * mapped, so its doubles are today's.
 *
 * Geometry (frame B = canonical DH frame 0, after the track row; z along the
 * S axis): P = tool0 + d6 * z_tool0. The arm's offsets lie in the plane
 * spanned by the S axis and x1 = (cos th1, sin th1, 0), except the lateral
 * offset b along z1 = (-sin th1, cos th1, 0): P_xy = rho x1 + b z1,
 * rho = +-sqrt(|P_xy|^2 - b^2). In that plane (u along x1, h up)
 *   P - S = a2 (sin q2, cos q2) + l3 (sin(q2 + delta), cos(q2 + delta)),
 * S = (a1, d1), l3 = |(a3, d4)|, delta = gamma - q3, gamma = atan2(-d4, a3).
 * The wrist: R_3^6 Rx(pi) = Rz(q4) Ry(-q5) Rz(q6), a ZYZ decomposition. */
#include "zednik/ik.h"
#include "zednik/fk.h"
#include "zk_math.h"
#include "zk_trig.h"
#include "zk_trig_fast.h"
#include "zk_arm.h"
#include "zk_opw.h"
#include "ik_priv.h"

#include <assert.h>
#include <string.h>

#define ZK__SING_EPS 1e-12 /* |sin| below which an angle is free */
#define ZK__REACH_EPS 1e-12 /* |cos elbow| - 1 tolerated as round-off */
/* Seeds for Newton on a calibrated model: its reach differs from the
 * nominal one by millimetres, so a seed is made a little past the nominal
 * boundary too; Newton then decides. */
#define ZK__SEED_REACH_EPS 1e-2
/* ... and keeps the two elbow seeds apart near the stretched arm, where the
 * Jacobian is singular and both would converge to the same solution. */
#define ZK__SEED_MIN_ELBOW 0.03

/* The closed form's atan2: the GP180-120's (gen 0) keeps its doubles, every
 * other arm takes the one-division version (zk_trig_fast.h). */
static inline __attribute__((always_inline)) double zk__ik_atan2(const int gen, double y,
                                                                 double x)
{
    return gen ? zk__atan2_fast(y, x) : zk__atan2(y, x);
}

/* zk__wrap_near for the general path: the same doubles (a - 2 pi k, k in
 * {-1, 0, 1}), k's 2 pi as a masked constant (compare and and, no integer
 * round trip). */
static inline __attribute__((always_inline)) double zk__wrapg(double a)
{
    double up = a > M_PI ? ZK__2PI : 0.0, dn = a <= -M_PI ? ZK__2PI : 0.0;
    return a - (up - dn);
}


/* Canonical joints back to the robot's, q = sigma (qc - delta), folded into
 * the closed form's own constants: q = wrap(sigma raw + C) with raw the
 * canonical angle before its wrap and C = wrap(sigma (K - delta)), K the
 * constant the canonical formula adds (pi, -pi/2, gamma); every sum lies
 * in (-3 pi, 3 pi), so one wrap step suffices. Computed once per model
 * (prep.ikmap), not per call. */
typedef zk_model_ikmap_t zk__map_t;

void zk__ik_map_prep(zk_model_prep_t *g)
{
    zk__map_t *mp = &g->ikmap;
    /* the canonical form (opw.c) of a validated arm: an upper arm and a
     * forearm (the elbow's 1 / (2 a2 l3)), each joint turned by +-1 */
    assert(g->a2 > 0 && g->l3 > 0);
    for (int i = 0; i < ZK_NARM; i++) {
        assert(g->sigma[i + 1] == 1 || g->sigma[i + 1] == -1);
        mp->s[i] = g->sigma[i + 1];
        mp->c[i] = zk__wrap(-g->sigma[i + 1] * g->delta[i + 1]);
    }
    mp->c1[0] = zk__wrap_near(mp->c[0] - mp->s[0] * (M_PI / 2));
    mp->c1[1] = zk__wrap_near(mp->c[0] + mp->s[0] * (M_PI / 2));
    mp->g3 = zk__wrap_near(mp->s[2] * g->gamma + mp->c[2]);
    mp->c4[0] = zk__wrap_near(mp->s[3] * M_PI + mp->c[3]);
    mp->c4[1] = mp->c[3];
    mp->c6[0] = zk__wrap_near(mp->s[5] * M_PI + mp->c[5]);
    mp->c6[1] = mp->c[5];
    mp->cg = g->a3 / g->l3;
    mp->sg = -g->d4 / g->l3;
    mp->cc = g->a2 * g->a2 + g->l3 * g->l3;
    mp->ic = 1.0 / (2.0 * g->a2 * g->l3);
    for (int i = 0; i < 3; i++) mp->b4[i] = g->bulge4[i];
    for (int i = 0; i < ZK_NARM; i++) mp->id[i] = mp->s[i] == 1 && mp->c[i] == 0;
    mp->b4_x = g->bulge4[0] == 1 && g->bulge4[1] == 0 && g->bulge4[2] == 0;
    /* frame0 Rx(pi) negates columns 1, 2: exact, so the IK's target takes
     * the same doubles as negating its rows per call */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            mp->R0[i][j] = g->flip0 && j ? -g->frame0.R[i][j] : g->frame0.R[i][j];
    /* an axis-aligned base: each column of R0 one signed unit vector */
    mp->perm = 1;
    for (int i = 0; i < 3; i++) {
        int nz = 0;
        for (int k = 0; k < 3; k++) {
            double v = mp->R0[k][i];
            if (v == 1 || v == -1) { mp->pk[i] = k; mp->psg[i] = v; nz++; }
            else if (v != 0) nz = 9;
        }
        if (nz != 1) mp->perm = 0;
    }
}

/* Target tool frame in W -> tool0 in frame B. Every arm other than the
 * GP180-120's rows (gen) gets R6's columns 1 and 2 negated, [x6, -y6, -z6],
 * the matrix its wrist works on (the same doubles as negating later), and
 * an axis-aligned base takes R0's signed permutation instead of the
 * product (exact: the product's other terms are zeros). */
void zk__ik_target(const zk_model_t *m, const zk_tf_t *tool_w, double q0, zk__target_t *t)
{
    const zk_model_prep_t *g = &m->prep;
    zk_tf_t tool0_buf; /* the identity tool: tool_w itself, no copy */
    if (!g->tool_identity) zk__tool0_of(m, tool_w, &tool0_buf);
    const zk_tf_t *T0 = g->tool_identity ? tool_w : &tool0_buf;
    /* canonical frame 0 at q0: R = ikmap.R0 (flip0 folded in),
     * p = frame0.p + q0 * track_dir */
    const zk__map_t *mp = &g->ikmap;
    const double (*F)[3] = mp->R0;
    double d[3];
    for (int i = 0; i < 3; i++) d[i] = T0->p[i] - g->frame0.p[i] - q0 * g->track_dir[i];
    int gen = !g->canon_identity;
    if (gen && mp->perm) {
        for (int i = 0; i < 3; i++) {
            const double *r = T0->R[mp->pk[i]];
            double sg = mp->psg[i];
            t->R6[i][0] = sg * r[0];
            t->R6[i][1] = -sg * r[1];
            t->R6[i][2] = -sg * r[2];
            t->P[i] = sg * d[mp->pk[i]] + g->d6 * (sg * r[2]);
            t->wz[i] = F[2][i];
        }
        return;
    }
    /* F^T [tool0.R | d] in one pass (zk_rot_tmul and zk_rot_tapply would
     * add an alias-safe copy on the IK path) */
    const double (*R)[3] = T0->R;
    for (int i = 0; i < 3; i++) { /* the j loop unrolled */
        double f0 = F[0][i], f1 = F[1][i], f2 = F[2][i];
        t->R6[i][0] = f0 * R[0][0] + f1 * R[1][0] + f2 * R[2][0];
        t->R6[i][1] = f0 * R[0][1] + f1 * R[1][1] + f2 * R[2][1];
        t->R6[i][2] = f0 * R[0][2] + f1 * R[1][2] + f2 * R[2][2];
        /* tool0's origin, then the wrist centre */
        t->P[i] = (f0 * d[0] + f1 * d[1] + f2 * d[2]) + g->d6 * t->R6[i][2];
        t->wz[i] = f2; /* world z in B: row 2 of R_W^B */
        if (gen) { /* [x6, -y6, -z6] (negation is exact) */
            t->R6[i][1] = -t->R6[i][1];
            t->R6[i][2] = -t->R6[i][2];
        }
    }
}

/* The GP180's M = (R_B^3)^T [x6, -y6, -z6] from frame 3's axes, row by
 * row, unrolled (a loop over the three axes keeps its counter and pointer
 * table at -O2); row 2 only at column 2, the one the wrist reads. */
static inline __attribute__((always_inline)) void
zk__wrist_m(const double x3[3], const double y3[3], const double z3[3], const double R[3][3],
            double Ml[3][3])
{
    Ml[0][0] = x3[0] * R[0][0] + x3[1] * R[1][0] + x3[2] * R[2][0];
    Ml[0][1] = -(x3[0] * R[0][1] + x3[1] * R[1][1] + x3[2] * R[2][1]);
    Ml[0][2] = -(x3[0] * R[0][2] + x3[1] * R[1][2] + x3[2] * R[2][2]);
    Ml[1][0] = y3[0] * R[0][0] + y3[1] * R[1][0] + y3[2] * R[2][0];
    Ml[1][1] = -(y3[0] * R[0][1] + y3[1] * R[1][1] + y3[2] * R[2][1]);
    Ml[1][2] = -(y3[0] * R[0][2] + y3[1] * R[1][2] + y3[2] * R[2][2]);
    Ml[2][2] = -(z3[0] * R[0][2] + z3[1] * R[1][2] + z3[2] * R[2][2]);
}

/* The ZYZ angles of M, before the map back to the robot's joints: b (q5),
 * a with and without the flip (q4; at the wrist singularity both at ref4,
 * the unflipped one pi away), (ca, sa) the cosine and sine of a_flip, and
 * c (q6) with and without the flip. */
typedef struct zk__zyz_t {
    double sb, b;
    double a_flip, a_noflip, ca, sa;
    double c_flip, c_noflip;
} zk__zyz_t;

/* b and a from column 2 of M. */
static inline __attribute__((always_inline)) void
zk__wrist_q4q5(const double (*M)[3], double ref4, double cr4, double sr4, zk__zyz_t *z,
               const int gen)
{
    z->sb = sqrt(M[0][2] * M[0][2] + M[1][2] * M[1][2]);
    z->b = zk__ik_atan2(gen, z->sb, M[2][2]);
    if (z->sb > ZK__SING_EPS) {
        z->a_flip = zk__ik_atan2(gen, M[1][2], M[0][2]);
        z->a_noflip = z->a_flip;
        if (gen) { /* one division (the GP180's doubles keep two) */
            double is = 1.0 / z->sb;
            z->ca = M[0][2] * is;
            z->sa = M[1][2] * is;
        } else {
            z->ca = M[0][2] / z->sb;
            z->sa = M[1][2] / z->sb;
        }
    } else {
        /* q4 free: keep it at the reference for both solutions. */
        z->a_flip = ref4;
        z->a_noflip = ref4 - M_PI;
        z->ca = cr4;
        z->sa = sr4;
    }
}

/* c from the accurate combination: a + c away from b = pi, a - c near it.
 * The side is random: chosen by indexing (no jump to mispredict), each
 * value the same expression as in its own branch. */
static inline __attribute__((always_inline)) void zk__wrist_q6(const double (*M)[3], zk__zyz_t *z,
                                                               const int gen)
{
    int near = !(M[2][2] >= 0);
    double ys[2] = {M[1][0] - M[0][1], -(M[1][0] + M[0][1])};
    double xs[2] = {M[0][0] + M[1][1], M[1][1] - M[0][0]};
    double sd = zk__ik_atan2(gen, ys[near], xs[near]); /* a + c, or a - c */
    double cf[2] = {sd - z->a_flip, z->a_flip - sd}, cn[2] = {sd - z->a_noflip, z->a_noflip - sd};
    z->c_flip = cf[near];
    z->c_noflip = cn[near];
}

/* The GP180's joints: a in [-pi, pi] (or ref4 - pi); c may reach 3 pi at
 * the singularity. */
static inline __attribute__((always_inline)) void zk__wrist_joints_gp180(const zk__zyz_t *z,
                                                                         zk_ik_sol_t *out)
{
    zk_ik_sol_t *s = &out[0];
    s->q[3] = zk__wrap_near(z->a_noflip + M_PI); s->q[4] = z->b;
    s->q[5] = zk__wrap(z->c_noflip + M_PI);
    s = &out[1];
    s->q[3] = zk__wrap_near(z->a_flip); s->q[4] = -z->b; s->q[5] = zk__wrap(z->c_flip);
}

/* Any other arm's joints: canonical q4, q6 of the unflipped solution are
 * a + pi, c + pi, and the map's constants hold the pi (one wrap per joint);
 * q5 is b itself when sigma 1, delta 0 (b in [0, pi]). */
static inline __attribute__((always_inline)) void
zk__wrist_joints_gen(const zk__map_t *mp, const zk__zyz_t *z, zk_ik_sol_t *out)
{
    zk_ik_sol_t *s = &out[0];
    s->q[3] = zk__wrapg(mp->s[3] * z->a_noflip + mp->c4[0]);
    s->q[4] = mp->id[4] ? z->b : zk__wrapg(mp->s[4] * z->b + mp->c[4]);
    s->q[5] = zk__wrap(mp->s[5] * z->c_noflip + mp->c6[0]);
    s = &out[1];
    s->q[3] = zk__wrapg(mp->s[3] * z->a_flip + mp->c4[1]);
    s->q[4] = mp->id[4] ? -z->b : zk__wrapg(mp->c[4] - mp->s[4] * z->b);
    s->q[5] = zk__wrap(mp->s[5] * z->c_flip + mp->c6[1]);
}

/* The bulge of a bulge4 other than (1, 0, 0): bulge4 in frame 4, with
 * x4 = c x3 + s y3, y4 = z3, z4 = s x3 - c y3 for q4 = (c, s); the
 * unflipped solution's q4 is the flipped one's + pi away from the
 * singularity. (wx, wy) = world z along x3, y3; bz the bulge4 = x one. */
static inline __attribute__((always_inline)) void
zk__wrist_bulge4(const zk__map_t *mp, const zk__zyz_t *z, double wx, double wy, double bz,
                 const double wg[3], zk_ik_sol_t *out)
{
    const double *b4 = mp->b4;
    double turn = b4[0] * bz + b4[2] * (z->sa * wx - z->ca * wy), up = b4[1] * wg[2];
    out[1].bulge_z = turn + up;
    out[0].bulge_z = (z->sb > ZK__SING_EPS ? -turn : turn) + up;
}

/* Writes the two wrist solutions for one arm configuration: frame 3's axes
 * x3, y3, z3 (gen 0) or Mg, wg (gen 1: zk__wrist_in_gen). (cr4, sr4): cos
 * and sin of ref4, used only at the wrist singularity. */
static inline __attribute__((always_inline)) void
zk__wrist(const zk__map_t *mp, const double x3[3], const double y3[3], const double z3[3],
          const double Mg[3][3], const double wg[3], const zk__target_t *t, double ref4,
          double cr4, double sr4, double q1, double q2, double q3, unsigned branch,
          zk_ik_sol_t *out, const int gen)
{
    double Ml[3][3];
    if (!gen) zk__wrist_m(x3, y3, z3, t->R6, Ml);
    const double (*M)[3] = gen ? Mg : (const double (*)[3])Ml;
    zk__zyz_t z;
    zk__wrist_q4q5(M, ref4, cr4, sr4, &z, gen);
    zk__wrist_q6(M, &z, gen);
    /* bulge z = cos q4 (wz . x3) + sin q4 (wz . y3); the flip turns it over
     * (at the singularity both keep q4 = ref4) */
    double wx = gen ? wg[0] : zk_vec3_dot(t->wz, x3), wy = gen ? wg[1] : zk_vec3_dot(t->wz, y3);
    double bz = z.ca * wx + z.sa * wy;
    out[0].q[0] = q1; out[0].q[1] = q2; out[0].q[2] = q3;
    out[0].branch = branch;
    out[0].bulge_z = z.sb > ZK__SING_EPS ? -bz : bz;
    out[1].q[0] = q1; out[1].q[1] = q2; out[1].q[2] = q3;
    out[1].branch = branch | ZK_IK_FLIP;
    out[1].bulge_z = bz;
    if (!gen) {
        zk__wrist_joints_gp180(&z, out);
        return;
    }
    zk__wrist_joints_gen(mp, &z, out);
    if (!mp->b4_x) zk__wrist_bulge4(mp, &z, wx, wy, bz, wg, out);
}


/* The S axis' view of P: its direction in the floor plane and the in-plane
 * distance (b = 0: as the GP180 code always did, bit for bit). */
typedef struct zk__shoulder_t {
    double th, ux, uy;  /* b = 0: atan2 of P_xy and its unit vector */
    double r, cb, sb;   /* rho's size; b != 0: cos, sin of atan2(b, r) */
} zk__shoulder_t;

/* 0 when P lies inside the lateral offset's cylinder (|P_xy| < |b|). */
static inline __attribute__((always_inline)) int
zk__shoulder(const zk_model_prep_t *g, const zk__target_t *t, const double *refc,
             zk__shoulder_t *s, const int gen)
{
    const double off1 = M_PI / 2; /* theta offset of row 1 in the structure */
    double rxy = sqrt(t->P[0] * t->P[0] + t->P[1] * t->P[1]);
    if (!gen || g->b == 0) {
        if (rxy > ZK__SING_EPS) {
            s->th = zk__ik_atan2(gen, t->P[1], t->P[0]);
            if (gen) { /* one division (the GP180's doubles keep two) */
                double ir = 1.0 / rxy;
                s->ux = t->P[0] * ir;
                s->uy = t->P[1] * ir;
            } else {
                s->ux = t->P[0] / rxy;
                s->uy = t->P[1] / rxy;
            }
        } else { /* P on the S axis: q1 free, keep the reference */
            s->th = off1 + (refc ? refc[0] : 0.0);
            zk__sincos(s->th, &s->uy, &s->ux);
        }
        s->r = rxy;
        s->cb = 1;
        s->sb = 0;
        return 1;
    }
    double r2 = (rxy - g->b) * (rxy + g->b);
    double tol = g->closed_form ? ZK__REACH_EPS : ZK__SEED_REACH_EPS;
    if (r2 < 0) {
        if (r2 < -tol * fabs(g->b)) return 0;
        r2 = 0;
    }
    s->th = 0; /* unused: q1 comes from x1 */
    double ir = 1.0 / rxy; /* rxy >= |b| > 0 here */
    s->ux = t->P[0] * ir;
    s->uy = t->P[1] * ir;
    s->r = sqrt(r2);
    s->cb = s->r * ir;
    s->sb = g->b * ir;
    return 1;
}

/* Branch back's x1 direction (bux, buy), signed rho and canonical q1. */
static inline __attribute__((always_inline)) void
zk__arm_dir(const zk_model_prep_t *g, const zk__map_t *mp, const zk__shoulder_t *s, int back,
            double *bux, double *buy, double *rho, double *q1, const int gen)
{
    const double off1 = M_PI / 2;
    double sgn = back ? -1.0 : 1.0;
    if (!gen || g->b == 0) {
        *bux = sgn * s->ux;
        *buy = sgn * s->uy;
        *rho = sgn * s->r;
        if (gen) *q1 = zk__wrapg(mp->s[0] * s->th + mp->c1[back]);
        else *q1 = zk__wrap_near(s->th + (back ? M_PI : 0.0) - off1);
        return;
    }
    /* x1 = Rz(-atan2(b, rho)) P_xy / |P_xy| */
    double c = sgn * s->cb, sn = s->sb;
    *bux = c * s->ux + sn * s->uy;
    *buy = -sn * s->ux + c * s->uy;
    *rho = sgn * s->r;
    (void)off1;
    *q1 = zk__wrapg(mp->s[0] * zk__atan2_fast(*buy, *bux) + mp->c1[0]);
}

/* One shoulder side (front/back): its x1 direction, q1 and the elbow
 * angle acos(c); 0 when the wrist centre is out of reach on that side. */
typedef struct zk__side_t {
    double bux, buy, q1;  /* x1 direction, q1 (robot joint when gen) */
    double du, dh;        /* P - S in the arm plane */
    double c, sd, ac;     /* cos, sin and angle of the elbow */
    /* gen: R6's columns x6, -y6, -z6 and wz projected on x1 (U) and on
     * z1 = y3 (Y): frame 3 is sp x1 + cp z, z1, sp z - cp x1 (zk_arm.h),
     * so M and w of each elbow take 2 products per entry, not 3 */
    double U[4], Y[4];
    double in2;           /* gen: 1 / |(ys, xs)| of its elbows */
} zk__side_t;

/* The side's projections (gen; above; t->R6 holds [x6, -y6, -z6]). */
static inline __attribute__((always_inline)) void
zk__side_proj(const zk__target_t *t, zk__side_t *e)
{
    const double (*N)[3] = t->R6;
    double bx = e->bux, by = e->buy;
    e->U[0] = bx * N[0][0] + by * N[1][0];
    e->U[1] = bx * N[0][1] + by * N[1][1];
    e->U[2] = bx * N[0][2] + by * N[1][2];
    e->U[3] = bx * t->wz[0] + by * t->wz[1];
    e->Y[0] = bx * N[1][0] - by * N[0][0];
    e->Y[1] = bx * N[1][1] - by * N[0][1];
    e->Y[2] = bx * N[1][2] - by * N[0][2];
    e->Y[3] = bx * t->wz[1] - by * t->wz[0];
}

/* What the wrist reads of M = (R_B^3)^T [x6, -y6, -z6] and w = (R_B^3)^T wz
 * for an elbow (sp, cp: sin, cos of q2 - q3) of side e, from its
 * projections (gen): M's row 2 only at column 2, w[2] only for a bulge4
 * other than x. */
static inline __attribute__((always_inline)) void
zk__wrist_in_gen(const zk__side_t *e, const zk__target_t *t, double sp, double cp,
                 double M[3][3], double w[3])
{
    const double *z = t->R6[2];
    M[0][0] = sp * e->U[0] + cp * z[0];
    M[0][1] = sp * e->U[1] + cp * z[1];
    M[0][2] = sp * e->U[2] + cp * z[2];
    M[1][0] = e->Y[0];
    M[1][1] = e->Y[1];
    M[1][2] = e->Y[2];
    M[2][2] = sp * z[2] - cp * e->U[2];
    w[0] = sp * e->U[3] + cp * t->wz[2];
    w[1] = e->Y[3];
    w[2] = sp * t->wz[2] - cp * e->U[3];
}

static inline __attribute__((always_inline)) int
zk__side(const zk_model_prep_t *g, const zk__map_t *mp, const zk__shoulder_t *sh,
         const zk__target_t *t, int back, zk__side_t *e, const int gen)
{
    double tol = g->closed_form ? ZK__REACH_EPS : ZK__SEED_REACH_EPS, rho;
    zk__arm_dir(g, mp, sh, back, &e->bux, &e->buy, &rho, &e->q1, gen);
    double du = rho - g->a1, dh = t->P[2] - g->d1;
    double dd = du * du + dh * dh;
    double c = gen ? (dd - mp->cc) * mp->ic
                   : (dd - g->a2 * g->a2 - g->l3 * g->l3) / (2.0 * g->a2 * g->l3);
    if (c > 1.0 + tol || c < -1.0 - tol) return 0;
    if (c > 1.0) c = 1.0;
    if (c < -1.0) c = -1.0;
    double sd = sqrt((1.0 - c) * (1.0 + c)), ac = zk__ik_atan2(gen, sd, c); /* acos(c) */
    if (!g->closed_form && ac < ZK__SEED_MIN_ELBOW) {
        ac = ZK__SEED_MIN_ELBOW;
        zk__sincos(ac, &sd, &c);
    }
    e->du = du; e->dh = dh; e->c = c; e->sd = sd; e->ac = ac;
    if (gen) { /* |(ys, xs)| of zk__conf = |(du, dh)| |(k1, k2)|: one per side */
        double k1 = g->a2 + g->l3 * c, k2 = g->l3 * sd;
        e->in2 = 1.0 / sqrt(dd * (k1 * k1 + k2 * k2));
    }
    return 1;
}

/* One arm configuration (side e, elbow down or up): q2, q3 and frame 3. */
typedef struct zk__conf_t {
    double q1, q2, q3;
    double x3[3], y3[3], z3[3]; /* !gen */
    double sp, cp;        /* gen: sin, cos of q2 - q3 */
    int side;             /* its zk__side_t */
    unsigned branch;
    int at;               /* index of its first solution in out[] */
} zk__conf_t;

static inline __attribute__((always_inline)) void
zk__conf(const zk_model_prep_t *g, const zk__map_t *mp, const zk__side_t *e, int back,
         int down, zk__conf_t *k, const int gen)
{
    double cg = gen ? mp->cg : g->a3 / g->l3, sg = gen ? mp->sg : -g->d4 / g->l3; /* gamma */
    double du = e->du, dh = e->dh, c = e->c, ac = e->ac;
    double k1 = g->a2 + g->l3 * c;
    /* delta = gamma - q3 = +-ac */
    double sdel = down ? -e->sd : e->sd;
    double k2 = g->l3 * sdel;
    /* q2 = atan2(du, dh) - atan2(k2, k1) in one atan2 */
    double ys = du * k1 - dh * k2, xs = dh * k1 + du * k2;
    double q2 = zk__ik_atan2(gen, ys, xs);
    double s2, c2;
    if (gen) { /* the side's norm (the GP180's doubles keep this one's) */
        s2 = ys * e->in2;
        c2 = xs * e->in2;
    } else {
        double n2 = sqrt(ys * ys + xs * xs);
        s2 = ys / n2;
        c2 = xs / n2;
    }
    double q3 = gen ? zk__wrapg(mp->g3 - mp->s[2] * (down ? -ac : ac))
                    : zk__wrap_near(g->gamma - (down ? -ac : ac));
    /* q2: atan2's own value when sigma 1, delta 0 (as the GP180's) */
    if (gen && !mp->id[1]) q2 = zk__wrapg(mp->s[1] * q2 + mp->c[1]);
    /* q3 = gamma - delta: cos, sin by angle difference */
    double c3 = cg * c + sg * sdel, s3 = sg * c - cg * sdel;
    double sp = s2 * c3 - c2 * s3, cp = c2 * c3 + s2 * s3; /* phi = q2 - q3 */
    if (gen) { k->sp = sp; k->cp = cp; }
    else zk__arm_frame3(e->bux, e->buy, sp, cp, k->x3, k->y3, k->z3);
    if (gen) k->side = back;
    k->q1 = e->q1; k->q2 = q2; k->q3 = q3;
    k->branch = (back ? ZK_IK_BACK : 0u) | (down ? ZK_IK_ELBOW_DOWN : 0u);
}

/* The arm: shoulder (front/back) x elbow (up/down), then the wrist of each.
 * Angles come from atan2 once each; their sines and cosines are formed
 * algebraically from the same quantities (no further trig calls). Stage
 * by stage over the configurations (both sides, then the four arms, then
 * the four wrists) so that their independent atan2, sqrt and division
 * chains sit next to each other for the out-of-order core; each value is
 * the same expression as one configuration at a time. gen 0: the
 * canonical rows themselves (the GP180-120), compiled without the
 * mapping; gen 1: any OPW arm. */
static inline __attribute__((always_inline)) int
zk__branches_of(const zk_model_t *m, const zk__target_t *t, const double *ref, unsigned only,
                zk_ik_sol_t *out, const int gen)
{
    const zk_model_prep_t *g = &m->prep;
    double refc[ZK_NARM];
    const zk__map_t *mp = &g->ikmap;
    if (gen && ref) { /* the reference in canonical joints */
        for (int i = 0; i < ZK_NARM; i++) refc[i] = g->sigma[i + 1] * ref[i] + g->delta[i + 1];
        ref = refc;
    }
    zk__shoulder_t sh;
    if (!zk__shoulder(g, t, ref, &sh, gen)) return 0;
    double ref4 = ref ? zk__wrap(ref[3]) : 0.0, cr4 = 1, sr4 = 0;
    if (ref4 != 0) zk__sincos(ref4, &sr4, &cr4);
    int nside = (only & ZK__ONLY_FRONT) ? 1 : 2, nelb = (only & ZK__ONLY_UP) ? 1 : 2;
    zk__side_t e[2];
    int ok[2] = {0, 0};
    for (int back = 0; back < nside; back++) {
        ok[back] = zk__side(g, mp, &sh, t, back, &e[back], gen);
        if (gen && ok[back]) zk__side_proj(t, &e[back]);
    }
    zk__conf_t k[4];
    int nk = 0;
    for (int back = 0; back < nside; back++) {
        if (!ok[back]) continue;
        for (int down = 0; down < nelb; down++, nk++) {
            zk__conf(g, mp, &e[back], back, down, &k[nk], gen);
            k[nk].at = 2 * nk;
        }
    }
    for (int i = 0; i < nk; i++) {
        double M[3][3], w[3];
        if (gen) zk__wrist_in_gen(&e[k[i].side], t, k[i].sp, k[i].cp, M, w);
        zk__wrist(mp, k[i].x3, k[i].y3, k[i].z3, M, w, t, ref4, cr4, sr4, k[i].q1, k[i].q2,
                  k[i].q3, k[i].branch, &out[k[i].at], gen);
    }
    return 2 * nk;
}

int zk__ik_branches(const zk_model_t *m, const zk__target_t *t, const double *ref, unsigned only,
                    zk_ik_sol_t *out)
{
    if (m->prep.canon_identity) return zk__branches_of(m, t, ref, only, out, 0);
    return zk__branches_of(m, t, ref, only, out, 1);
}

zk_status zk__ik_check_in(const zk_model_t *m, const zk_tf_t *tool_w, double q0)
{
    if (!zk_model_ready(m) || !tool_w) return ZK_EINVAL;
    if (!isfinite(q0) || !zk__tf_finite(tool_w)) return ZK_ENONFINITE;
    return ZK_OK;
}

zk_status zk_ik_branches(const zk_model_t *m, const zk_tf_t *tool_w, double q0,
                         const double *ref, zk_ik_sol_t out[ZK_IK_MAX_BRANCHES], int *n)
{
    zk_status st = zk__ik_check_in(m, tool_w, q0);
    if (st) return st;
    if (!out || !n) return ZK_EINVAL;
    if (ref && !zk__all_finite(ref, ZK_NARM)) return ZK_ENONFINITE;
    zk__target_t t;
    zk__ik_target(m, tool_w, q0, &t);
    *n = zk__ik_branches(m, &t, ref, 0, out);
    return *n ? ZK_OK : ZK_EUNREACHABLE;
}
