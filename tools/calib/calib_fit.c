/* tools/calib/calib_fit.c - the calibration itself (SPEC 9): parameter layout,
 * residuals and Jacobian, the rank check, Levenberg-Marquardt with column
 * scaling, covariance, error statistics. The linear algebra is SPQR's
 * (calib_spqr.c); the kinematics are the library's zk_fk.
 *
 * Every residual coordinate is weighted by 1 / the tracker's sigma of that
 * point (calib.h), so the sigmas are a priori and the reduced chi-square
 * says how well the model explains the data.
 *
 * Parameters, in this order (also the rank check's order, so a dependent
 * parameter is the later one of a confounded group):
 *   tracker.tx ty tz rx ry rz    W -> L; r* are small rotations about L's axes
 *                                applied on the left (R <- Exp(w) R)
 *   reflectorK.x y z             in tool0
 *   track_offset.SET             one per measurement set
 *   the arm terms                stage 2 only: the model's layout (calib_layout.c) */
#include "calib/calib.h"
#include "calib/calib_spqr.h"
#include "common/fmt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ZK__NMEAS (6 + 3 * ZK_CAL_NREFL)
#define ZK__FD_STEP 1e-5

/* R <- Exp(w) R. */
static void zk__rot_left(double R[3][3], const double w[3])
{
    double E[3][3];
    zk_rot_exp(w, E);
    zk_rot_mul(E, R, R);
}

/* tool0 in W where the pose really was: the track at q0 + its set's offset. */
static zk_status zk__tool0(const zk_model_t *m, const zk_cal_meas_params_t *p,
                           const zk_meas_t *me, zk_tf_t *T)
{
    double q[ZK_NJ];
    memcpy(q, me->q, sizeof q);
    q[0] += p->track_offset[me->set];
    zk_fk_t fk;
    zk_status st = zk_fk(m, q, &fk);
    if (!st) *T = fk.frame[ZK_NJ - 1];
    return st;
}

zk_status zk_cal_predict(const zk_model_t *m, const zk_cal_meas_params_t *p,
                         const zk_meas_t *me, double out[ZK_CAL_NREFL][3])
{
    zk_tf_t tool0, *T = &tool0;
    zk_status st = zk__tool0(m, p, me, T);
    if (st) return st;
    for (int k = 0; k < ZK_CAL_NREFL; k++) {
        double w[3];
        zk_tf_apply(T, p->refl[k], w);
        zk_rot_apply(p->R, w, out[k]);
        for (int c = 0; c < 3; c++) out[k][c] += p->t[c];
    }
    return ZK_OK;
}

/* The estimation problem. */
typedef struct zk__prob_t {
    const zk_meas_list_t *l;
    int *cal;               /* indices of kept calibration poses */
    int ncal;
    int np;                 /* parameters in the layout */
    int active[ZK_CAL_MAX_PARAMS]; /* estimated in this stage */
    zk_cal_meas_params_t mp;
    zk_model_t model;
    const zk_cal_layout_t *lay; /* the arm terms */
    zk_lsq_t *lsq;
    double *w;              /* per residual coordinate: 1 / sigma */
} zk__prob_t;

static int zk__off0(void) { return ZK__NMEAS; }
static int zk__arm0(const zk__prob_t *p) { return ZK__NMEAS + p->l->nsets; }

/* Residuals (prediction - measurement) of the calibration poses. */
static int zk__residuals(const zk_model_t *m, const zk_cal_meas_params_t *mp,
                         const zk__prob_t *p, double *r)
{
    for (int i = 0; i < p->ncal; i++) {
        const zk_meas_t *me = &p->l->m[p->cal[i]];
        double pr[ZK_CAL_NREFL][3];
        if (zk_cal_predict(m, mp, me, pr)) return -1;
        for (int k = 0; k < ZK_CAL_NREFL; k++)
            for (int c = 0; c < 3; c++) r[9 * i + 3 * k + c] = pr[k][c] - me->r[k][c];
    }
    return 0;
}

static double zk__half_ss(const double *r, int m)
{
    double s = 0;
    for (int i = 0; i < m; i++) s += r[i] * r[i];
    return 0.5 * s;
}

double zk_cal_sigma(double sigma_const, double sigma_per_m, double d)
{
    return sigma_const + sigma_per_m * d;
}

double zk_cal_chi2(const double *r, const double *sigma, int m)
{
    double s = 0;
    for (int i = 0; i < m; i++) s += (r[i] / sigma[i]) * (r[i] / sigma[i]);
    return s;
}

double zk_cal_chi2_reduced(double chi2, int m, int p)
{
    return m > p ? chi2 / (m - p) : NAN;
}

/* The weighted residuals rw = w r, half their sum of squares returned. */
static double zk__weigh(const zk__prob_t *p, const double *r, double *rw, int m)
{
    for (int i = 0; i < m; i++) rw[i] = p->w[i] * r[i];
    return zk__half_ss(rw, m);
}

/* Rows of the column-major m x n J times w. */
static void zk__weigh_rows(const zk__prob_t *p, double *J, int m, int n)
{
    for (int j = 0; j < n; j++)
        for (int i = 0; i < m; i++) J[(size_t)j * (size_t)m + (size_t)i] *= p->w[i];
}

/* Jacobian columns of the parameters cols[0..n) (layout indices) at the
 * current estimate, column-major m x n. r: the residuals there. */
static int zk__jacobian(zk__prob_t *p, const int *cols, int n, const double *r, double *J)
{
    const int m = 9 * p->ncal;
    const double *track = p->model.prep.track_dir;
    double *rp = malloc(sizeof(double) * 2 * (size_t)m);
    if (!rp) return -1;
    double *rm = rp + m;
    double (*Rt)[3][3] = NULL; /* per pose: columns of R_LW R_W^tool0 */
    memset(J, 0, sizeof(double) * (size_t)m * (size_t)n);
    for (int jj = 0; jj < n; jj++) {
        int j = cols[jj];
        double *col = J + (size_t)jj * (size_t)m;
        if (j < 3) {
            for (int i = 0; i < p->ncal * ZK_CAL_NREFL; i++) col[3 * i + j] = 1;
        } else if (j < 6) {
            /* d/dw (Exp(w) v) = e_j x v with v = R p_W = prediction - t */
            int a = (j - 3 + 1) % 3, b = (j - 3 + 2) % 3;
            for (int i = 0; i < p->ncal * ZK_CAL_NREFL; i++) {
                const zk_meas_t *me = &p->l->m[p->cal[i / ZK_CAL_NREFL]];
                double v[3];
                for (int c = 0; c < 3; c++)
                    v[c] = r[3 * i + c] + me->r[i % ZK_CAL_NREFL][c] - p->mp.t[c];
                col[3 * i + b] = v[a];
                col[3 * i + a] = -v[b];
            }
        } else if (j < ZK__NMEAS) {
            /* column c of R_LW R_W^tool0, the same for the 9 reflector columns */
            if (!Rt) {
                Rt = malloc(sizeof *Rt * (size_t)p->ncal);
                if (!Rt) goto fail;
                for (int i = 0; i < p->ncal; i++) {
                    zk_tf_t T;
                    if (zk__tool0(&p->model, &p->mp, &p->l->m[p->cal[i]], &T)) goto fail;
                    for (int c = 0; c < 3; c++) {
                        double e[3];
                        zk_rot_col(T.R, c, e);
                        zk_rot_apply(p->mp.R, e, Rt[i][c]);
                    }
                }
            }
            int k = (j - 6) / 3, c = (j - 6) % 3;
            for (int i = 0; i < p->ncal; i++) memcpy(col + 9 * i + 3 * k, Rt[i][c], sizeof Rt[i][c]);
        } else if (j < zk__arm0(p)) {
            int s = j - zk__off0();
            double d[3];
            zk_rot_apply(p->mp.R, track, d);
            for (int i = 0; i < p->ncal; i++)
                if (p->l->m[p->cal[i]].set == s)
                    for (int k = 0; k < ZK_CAL_NREFL; k++)
                        memcpy(col + 9 * i + 3 * k, d, sizeof d);
        } else {
            int a = j - zk__arm0(p);
            zk_model_t mm = p->model;
            double *f = zk_cal_term_field(&mm, &p->lay->term[a]), f0 = *f;
            *f = f0 + ZK__FD_STEP;
            if (zk_model_validate(&mm, NULL, 0) || zk__residuals(&mm, &p->mp, p, rp)) goto fail;
            *f = f0 - ZK__FD_STEP;
            if (zk_model_validate(&mm, NULL, 0) || zk__residuals(&mm, &p->mp, p, rm)) goto fail;
            for (int i = 0; i < m; i++) col[i] = (rp[i] - rm[i]) / (2 * ZK__FD_STEP);
        }
    }
    free(rp);
    free(Rt);
    return 0;
fail:
    free(rp);
    free(Rt);
    return -1;
}

/* The estimate moved by delta over the columns cols. -1 when the model
 * leaves its validity box (the step is then refused). */
static int zk__apply(const zk__prob_t *p, const int *cols, int n, const double *delta,
                     zk_cal_meas_params_t *mp, zk_model_t *m)
{
    *mp = p->mp;
    *m = p->model;
    double w[3] = {0, 0, 0};
    for (int jj = 0; jj < n; jj++) {
        int j = cols[jj];
        double d = delta[jj];
        if (j < 3) mp->t[j] += d;
        else if (j < 6) w[j - 3] = d;
        else if (j < ZK__NMEAS) mp->refl[(j - 6) / 3][(j - 6) % 3] += d;
        else if (j < zk__arm0(p)) mp->track_offset[j - zk__off0()] += d;
        else *zk_cal_term_field(m, &p->lay->term[j - zk__arm0(p)]) += d;
    }
    zk__rot_left(mp->R, w); /* about L's origin, as linearized */
    return zk_model_validate(m, NULL, 0) ? -1 : 0;
}

static void zk__param_name(const zk__prob_t *p, int j, char *out, size_t cap)
{
    static const char *const meas[6] = {"tracker.tx", "tracker.ty", "tracker.tz",
                                        "tracker.rx", "tracker.ry", "tracker.rz"};
    if (j < 6) snprintf(out, cap, "%s", meas[j]);
    else if (j < ZK__NMEAS) snprintf(out, cap, "reflector%d.%c", (j - 6) / 3 + 1, "xyz"[(j - 6) % 3]);
    else if (j < zk__arm0(p)) snprintf(out, cap, "track_offset.%s", p->l->set_name[j - zk__off0()]);
    else snprintf(out, cap, "%s", p->lay->term[j - zk__arm0(p)].name);
}

/* Columns of the active parameters. */
static int zk__columns(const zk__prob_t *p, int *cols)
{
    int n = 0;
    for (int j = 0; j < p->np; j++)
        if (p->active[j]) cols[n++] = j;
    return n;
}

/* Scales the columns of J to unit norm; scale[j] = the norm (1 for a zero
 * column). */
static void zk__scale(double *J, int m, int n, double *scale)
{
    for (int j = 0; j < n; j++) {
        double s = 0, *c = J + (size_t)j * (size_t)m;
        for (int i = 0; i < m; i++) s += c[i] * c[i];
        s = sqrt(s);
        scale[j] = s > 0 ? s : 1;
        for (int i = 0; i < m; i++) c[i] /= scale[j];
    }
}

/* The rank check: parameters whose scaled column lies (within tol) in the
 * span of the earlier ones are marked unidentifiable and leave the stage. */
static int zk__rank_check(zk__prob_t *p, int stage, double tol, zk_cal_result_t *res,
                          char *msg, size_t cap)
{
    int cols[ZK_CAL_MAX_PARAMS], n = zk__columns(p, cols), m = 9 * p->ncal;
    double *r = malloc(sizeof(double) * (size_t)m), *J = malloc(sizeof(double) * (size_t)m * (size_t)n);
    double *R = malloc(sizeof(double) * (size_t)n * (size_t)n), scale[ZK_CAL_MAX_PARAMS];
    int live[ZK_CAL_MAX_PARAMS], rc = -1;
    if (!r || !J || !R) {
        zk_fail_msg(msg, cap, "out of memory");
        goto out;
    }
    if (zk__residuals(&p->model, &p->mp, p, r) || zk__jacobian(p, cols, n, r, J)) {
        zk_fail_msg(msg, cap, "stage %d: rank check: forward kinematics failed", stage);
        goto out;
    }
    /* a non-finite column would pass SPQR's tolerance test unnoticed */
    for (size_t i = 0; i < (size_t)m * (size_t)n; i++)
        if (!isfinite(J[i])) {
            zk_fail_msg(msg, cap, "stage %d: non-finite Jacobian (a measurement out of reach?)",
                        stage);
            goto out;
        }
    zk__weigh_rows(p, J, m, n);
    zk__scale(J, m, n, scale);
    if (zk_lsq_qr(p->lsq, J, m, n, tol, live, R) < 0) {
        zk_fail_msg(msg, cap, "stage %d: rank check: SPQR factorization failed", stage);
        goto out;
    }
    int row = 0, lcol[ZK_CAL_MAX_PARAMS];
    for (int jj = 0, rr = 0; jj < n; jj++) /* the independent part of each live column */
        if (live[jj]) res->param[cols[jj]].independence = fabs(R[(size_t)jj * (size_t)n + (size_t)rr++]);
    for (int jj = 0; jj < n; jj++) {
        if (live[jj]) {
            lcol[row++] = jj;
            continue;
        }
        int j = cols[jj];
        zk_cal_param_t *pr = &res->param[j];
        pr->identifiable = 0;
        /* the unit column's part outside the live span: 1 - |its coordinates|^2 */
        double in = 1;
        for (int i = 0; i < row; i++) in -= R[(size_t)jj * (size_t)n + (size_t)i] * R[(size_t)jj * (size_t)n + (size_t)i];
        pr->independence = sqrt(fmax(0, in));
        p->active[j] = 0;
        /* coordinates of the dead column in the live ones before it:
         * solve R11 c = R(0:row, jj) (upper triangular) */
        double c[ZK_CAL_MAX_PARAMS], cmax = 0;
        for (int i = row - 1; i >= 0; i--) {
            double s = R[(size_t)jj * (size_t)n + (size_t)i];
            for (int k = i + 1; k < row; k++) s -= R[(size_t)lcol[k] * (size_t)n + (size_t)i] * c[k];
            c[i] = s / R[(size_t)lcol[i] * (size_t)n + (size_t)i];
            cmax = fmax(cmax, fabs(c[i]));
        }
        pr->confounded[0] = '\0';
        size_t len = 0;
        int listed = 0;
        for (int i = 0; i < row && cmax > 0; i++) {
            if (fabs(c[i]) < 0.1 * cmax) continue;
            char nm[ZK_CAL_NAME_MAX + 16];
            zk__param_name(p, cols[lcol[i]], nm, sizeof nm);
            if (len + strlen(nm) + 8 >= sizeof pr->confounded) {
                snprintf(pr->confounded + len, sizeof pr->confounded - len, "%s...",
                         listed ? ", " : "");
                break;
            }
            len += (size_t)snprintf(pr->confounded + len, sizeof pr->confounded - len, "%s%s",
                                    listed++ ? ", " : "", nm);
        }
        if (cmax == 0) snprintf(pr->confounded, sizeof pr->confounded, "no data moves it");
    }
    rc = 0;
out:
    free(r);
    free(J);
    free(R);
    return rc;
}

/* 1 when every estimated quantity is a finite number. */
static int zk__finite_estimate(const zk__prob_t *p)
{
    const zk_cal_meas_params_t *mp = &p->mp;
    int ok = 1;
    for (int i = 0; i < 3; i++) {
        ok &= isfinite(mp->t[i]);
        for (int j = 0; j < 3; j++) ok &= isfinite(mp->R[i][j]);
    }
    for (int k = 0; k < ZK_CAL_NREFL; k++)
        for (int c = 0; c < 3; c++) ok &= isfinite(mp->refl[k][c]);
    for (int s = 0; s < p->l->nsets; s++) ok &= isfinite(mp->track_offset[s]);
    for (int a = 0; a < p->lay->n; a++) ok &= isfinite(zk_cal_term_get(&p->model, &p->lay->term[a]));
    return ok;
}

/* One LM stage's state: the columns it estimates (n of them, m residual
 * coordinates), the residuals at the estimate (r; weighted rw) and at a
 * trial step (rt), b (the step's right-hand side, then the trial's weighted
 * residuals), the weighted and scaled Jacobian J with More's column scaling
 * D, the QR's R; the cost F (half the weighted sum of squares) and the
 * damping mu2 with its growth nu. */
typedef struct zk__lm_t {
    int stage, n, m, cols[ZK_CAL_MAX_PARAMS];
    double *r, *rt, *J, *b, *R, *rw;
    double D[ZK_CAL_MAX_PARAMS], scale[ZK_CAL_MAX_PARAMS];
    double F, mu2, nu;
} zk__lm_t;

enum { ZK__LM_ACCEPTED = 1, ZK__LM_CONVERGED = 2 }; /* zk__lm_step's bits */

static void zk__lm_free(zk__lm_t *w)
{
    free(w->r);
    free(w->rt);
    free(w->J);
    free(w->b);
    free(w->R);
    free(w->rw);
}

/* The stage's columns, buffers and the cost at the start (finite, or no
 * step could be compared with it and the stage would never converge). */
static int zk__lm_start(const zk__prob_t *p, int stage, zk__lm_t *w, char *msg, size_t cap)
{
    *w = (zk__lm_t){.stage = stage, .mu2 = -1, .nu = 2};
    w->n = zk__columns(p, w->cols);
    w->m = 9 * p->ncal;
    size_t m = (size_t)w->m, n = (size_t)w->n;
    w->r = malloc(sizeof(double) * m);
    w->rt = malloc(sizeof(double) * m);
    w->J = malloc(sizeof(double) * m * n);
    w->b = malloc(sizeof(double) * m);
    w->R = malloc(sizeof(double) * n * n);
    w->rw = malloc(sizeof(double) * m);
    if (!w->r || !w->rt || !w->J || !w->b || !w->R || !w->rw)
        return zk_fail_msg(msg, cap, "out of memory");
    if (w->m <= w->n)
        return zk_fail_msg(msg, cap, "stage %d: %d residuals for %d parameters", stage, w->m, w->n);
    if (zk__residuals(&p->model, &p->mp, p, w->r))
        return zk_fail_msg(msg, cap, "stage %d: forward kinematics failed", stage);
    w->F = zk__weigh(p, w->r, w->rw, w->m);
    if (!isfinite(w->F))
        return zk_fail_msg(msg, cap, "stage %d: non-finite residual at the start", stage);
    return 0;
}

/* The Jacobian at the estimate, weighted, its columns scaled to unit norm
 * and then by More's scaling (the largest column norm seen so far). */
static int zk__lm_jacobian(zk__prob_t *p, zk__lm_t *w, char *msg, size_t cap)
{
    int m = w->m, n = w->n;
    if (zk__jacobian(p, w->cols, n, w->r, w->J))
        return zk_fail_msg(msg, cap, "stage %d: Jacobian failed", w->stage);
    zk__weigh_rows(p, w->J, m, n);
    zk__scale(w->J, m, n, w->scale);
    for (int j = 0; j < n; j++) {
        double s = fmax(w->D[j], w->scale[j]);
        for (int i = 0; i < m; i++) w->J[(size_t)j * (size_t)m + (size_t)i] *= w->scale[j] / s;
        w->D[j] = s;
    }
    if (w->mu2 < 0) w->mu2 = 1e-3;
    return 0;
}

/* A step u's predicted decrease L(0) - L(u) = -u.J^T r - |J u|^2 / 2; delta:
 * the step in the parameters (u undone of More's scaling); *un: |u|^2. */
static double zk__lm_predicted(const zk__lm_t *w, const double *u, double *delta, double *un)
{
    int m = w->m, n = w->n;
    double jtr_u = 0, ju2 = 0, uu = 0;
    for (int i = 0; i < m; i++) {
        double ju = 0;
        for (int j = 0; j < n; j++) ju += w->J[(size_t)j * (size_t)m + (size_t)i] * u[j];
        jtr_u += ju * w->rw[i];
        ju2 += ju * ju;
    }
    for (int j = 0; j < n; j++) {
        delta[j] = u[j] / w->D[j];
        uu += u[j] * u[j];
    }
    *un = uu;
    return -jtr_u - 0.5 * ju2;
}

/* Takes a trial estimate (its residuals in rt, weighted in b, cost Ft) and
 * relaxes the damping by the gain ratio rho (Nielsen). Converged when the
 * cost or the step is negligible. */
static int zk__lm_accept(zk__prob_t *p, zk__lm_t *w, const zk_cal_meas_params_t *mp,
                         const zk_model_t *mm, double Ft, double rho, double un)
{
    double dF = w->F - Ft;
    p->mp = *mp;
    p->model = *mm;
    memcpy(w->r, w->rt, sizeof(double) * (size_t)w->m);
    memcpy(w->rw, w->b, sizeof(double) * (size_t)w->m);
    w->F = Ft;
    double x = 2 * rho - 1;
    w->mu2 *= fmax(1.0 / 3, 1 - x * x * x);
    w->nu = 2;
    return ZK__LM_ACCEPTED | (dF <= 1e-12 * w->F || sqrt(un) < 1e-12 ? ZK__LM_CONVERGED : 0);
}

/* One damped step from the estimate: solved, tried, reported to progress,
 * accepted (zk__lm_accept) or refused with more damping, converged when
 * there is nowhere left to go. Returns ZK__LM_* bits or -1. */
static int zk__lm_step(zk__prob_t *p, zk__lm_t *w, int it, zk_cal_progress_fn progress,
                       void *ctx, char *msg, size_t cap)
{
    int m = w->m, n = w->n;
    double u[ZK_CAL_MAX_PARAMS], delta[ZK_CAL_MAX_PARAMS], un;
    for (int i = 0; i < m; i++) w->b[i] = -w->rw[i];
    if (zk_lsq_damped(p->lsq, w->J, m, n, w->b, sqrt(w->mu2), u))
        return zk_fail_msg(msg, cap, "stage %d: SPQR solve failed", w->stage);
    double pred = zk__lm_predicted(w, u, delta, &un);
    zk_cal_meas_params_t mp;
    zk_model_t mm;
    int ok = zk__apply(p, w->cols, n, delta, &mp, &mm) == 0 &&
             zk__residuals(&mm, &mp, p, w->rt) == 0;
    double Ft = ok ? zk__weigh(p, w->rt, w->b, m) : INFINITY; /* b: scratch until the next step */
    double rho = pred > 0 ? (w->F - Ft) / pred : -1;
    int accepted = ok && Ft < w->F && rho > 0;
    if (progress)
        progress(ctx, w->stage, it + 1, sqrt(2 * zk__half_ss(accepted ? w->rt : w->r, m) / m),
                 w->mu2, accepted);
    if (accepted) return zk__lm_accept(p, w, &mp, &mm, Ft, rho, un);
    w->mu2 *= w->nu;
    w->nu *= 2;
    return w->nu > 1e12 || pred <= 1e-18 * w->F ? ZK__LM_CONVERGED : 0;
}

/* The sigmas of a full-rank stage from the QR's R of the scaled Jacobian:
 * diag((R^T R)^-1) = row sums of squares of R^-1, undone of the scaling. */
static int zk__lm_sigmas(const zk__lm_t *w, double scaled, zk_cal_result_t *res, char *msg,
                         size_t cap)
{
    int n = w->n;
    const double *R = w->R;
    double *Ri = calloc((size_t)n * (size_t)n, sizeof(double));
    if (!Ri) return zk_fail_msg(msg, cap, "out of memory");
    for (int j = n - 1; j >= 0; j--) { /* column j of R^-1 (upper triangular) */
        Ri[(size_t)j * (size_t)n + (size_t)j] = 1 / R[(size_t)j * (size_t)n + (size_t)j];
        for (int i = j - 1; i >= 0; i--) {
            double s = 0;
            for (int k = i + 1; k <= j; k++)
                s += R[(size_t)k * (size_t)n + (size_t)i] * Ri[(size_t)j * (size_t)n + (size_t)k];
            Ri[(size_t)j * (size_t)n + (size_t)i] = -s / R[(size_t)i * (size_t)n + (size_t)i];
        }
    }
    for (int i = 0; i < n; i++) {
        double v = 0;
        for (int j = i; j < n; j++) v += Ri[(size_t)j * (size_t)n + (size_t)i] * Ri[(size_t)j * (size_t)n + (size_t)i];
        res->param[w->cols[i]].sigma = sqrt(v) / w->scale[i];
        res->param[w->cols[i]].sigma_scaled = res->param[w->cols[i]].sigma * scaled;
    }
    free(Ri);
    return 0;
}

/* The stage's figures after it iterations (a non-finite estimate fails
 * it) and the covariance from the QR of the scaled Jacobian at the
 * solution: sigmas a priori (unit weights are the tracker's sigmas) and
 * scaled by the reduced chi-square (what the residuals say the noise was). */
static int zk__lm_finish(zk__prob_t *p, zk__lm_t *w, int it, zk_cal_result_t *res, char *msg,
                         size_t cap)
{
    int s = w->stage - 1, m = w->m, n = w->n, live[ZK_CAL_MAX_PARAMS];
    res->iterations[s] = it;
    res->rms_residual[s] = sqrt(2 * zk__half_ss(w->r, m) / m);
    if (!isfinite(w->F) || !zk__finite_estimate(p)) {
        res->converged[s] = 0;
        return zk_fail_msg(msg, cap, "stage %d: non-finite parameter or residual after %d iterations",
                           w->stage, it);
    }
    if (zk__jacobian(p, w->cols, n, w->r, w->J))
        return zk_fail_msg(msg, cap, "stage %d: Jacobian failed", w->stage);
    zk__weigh_rows(p, w->J, m, n);
    zk__scale(w->J, m, n, w->scale);
    res->chi2[s] = 2 * w->F;
    res->m[s] = m;
    res->p[s] = n;
    res->chi2_red[s] = zk_cal_chi2_reduced(2 * w->F, m, n);
    double scaled = sqrt(res->chi2_red[s]);
    int rank = zk_lsq_qr(p->lsq, w->J, m, n, 0, live, w->R);
    for (int jj = 0; jj < n; jj++) res->param[w->cols[jj]].sigma = res->param[w->cols[jj]].sigma_scaled = NAN;
    return rank == n ? zk__lm_sigmas(w, scaled, res, msg, cap) : 0;
}

/* LM over the active parameters; fills sigmas of the active parameters. */
static int zk__lm(zk__prob_t *p, int stage, int max_iter, zk_cal_progress_fn progress, void *ctx,
                  zk_cal_result_t *res, char *msg, size_t cap)
{
    zk__lm_t w;
    int rc = zk__lm_start(p, stage, &w, msg, cap), it = 0, fresh = 1;
    for (; rc == 0 && it < max_iter; it++) {
        int step = fresh && zk__lm_jacobian(p, &w, msg, cap)
                       ? -1
                       : zk__lm_step(p, &w, it, progress, ctx, msg, cap);
        if (step < 0) {
            rc = -1;
            break;
        }
        fresh = step & ZK__LM_ACCEPTED;
        if (step & ZK__LM_CONVERGED) {
            it++;
            res->converged[stage - 1] = 1;
            break;
        }
    }
    if (rc == 0) rc = zk__lm_finish(p, &w, it, res, msg, cap);
    zk__lm_free(&w);
    return rc;
}

/* Position-error statistics of one split at the current estimate. */
static void zk__stats(const zk__prob_t *p, const int *keep, int val, zk_cal_stats_t *s)
{
    double sum = 0, ss = 0, mx = 0;
    int n = 0;
    for (int i = 0; i < p->l->n; i++) {
        const zk_meas_t *me = &p->l->m[i];
        if (!keep[i] || me->val != val) continue;
        double pr[ZK_CAL_NREFL][3];
        if (zk_cal_predict(&p->model, &p->mp, me, pr)) continue;
        for (int k = 0; k < ZK_CAL_NREFL; k++) {
            double d[3];
            zk_vec3_sub(pr[k], me->r[k], d);
            double e2 = zk_vec3_dot(d, d);
            sum += sqrt(e2);
            ss += e2;
            mx = fmax(mx, sqrt(e2));
            n++;
        }
    }
    s->n = n;
    s->mean = n ? sum / n : NAN;
    s->max = n ? mx : NAN;
    s->s34 = n ? 3.4 * sqrt(ss / (3.0 * n)) : NAN;
}

/* Reports the estimate into the parameter table. */
static void zk__table(const zk__prob_t *p, zk_cal_result_t *res)
{
    double w[3];
    zk_rot_log(p->mp.R, w);
    for (int j = 0; j < p->np; j++) {
        double v;
        if (j < 3) v = p->mp.t[j];
        else if (j < 6) v = w[j - 3];
        else if (j < ZK__NMEAS) v = p->mp.refl[(j - 6) / 3][(j - 6) % 3];
        else if (j < zk__arm0(p)) v = p->mp.track_offset[j - zk__off0()];
        else {
            v = zk_cal_term_get(&p->model, &p->lay->term[j - zk__arm0(p)]);
        }
        res->param[j].value = v;
    }
}

/* The problem on the model m with its arm terms zeroed (the layout's
 * nominal rows only: any model validate accepts), checked against the
 * measurements' joints, and the parameter table's names and stages. */
static int zk__setup_params(zk__prob_t *p, const zk_model_t *m, const zk_meas_list_t *l,
                            zk_cal_result_t *res, char *msg, size_t cap)
{
    p->l = l;
    p->model = *m;
    zk_cal_layout(m, &res->layout);
    p->lay = &res->layout;
    for (int i = 0; i < p->lay->n; i++) *zk_cal_term_field(&p->model, &p->lay->term[i]) = 0;
    if (zk_model_validate(&p->model, msg, cap) || zk_meas_check_joints(&p->model, l, msg, cap))
        return -1;
    p->np = zk__arm0(p) + p->lay->n;
    res->nparams = p->np;
    for (int j = 0; j < p->np; j++) {
        zk_cal_param_t *pr = &res->param[j];
        zk__param_name(p, j, pr->name, sizeof pr->name);
        pr->stage = j < zk__arm0(p) ? 1 : 2;
        pr->identifiable = 1;
        pr->sigma = pr->sigma_scaled = NAN;
    }
    return 0;
}

/* The set named track_reference_set, -1 when there is none of that name. */
static int zk__ref_set(const zk_cal_setup_t *s, const zk_meas_list_t *l)
{
    int k = 0;
    while (k < l->nsets && strcmp(l->set_name[k], s->ref_set)) k++;
    return k < l->nsets ? k : -1;
}

/* The filter (keep[]) and the calibration poses it leaves (at least 10). */
static int zk__select_poses(zk__prob_t *p, const zk_cal_setup_t *s, int *keep,
                            zk_cal_result_t *res, char *msg, size_t cap)
{
    const zk_meas_list_t *l = p->l;
    if (zk_cal_filter(l, s->threshold, keep, &res->filter))
        return zk_fail_msg(msg, cap, "out of memory");
    p->cal = malloc(sizeof(int) * (size_t)(l->n ? l->n : 1));
    if (!p->cal) return zk_fail_msg(msg, cap, "out of memory");
    for (int i = 0; i < l->n; i++)
        if (keep[i] && !l->m[i].val) p->cal[p->ncal++] = i;
    if (p->ncal < 10)
        return zk_fail_msg(msg, cap, "%d calibration poses left after filtering (need at least 10; "
                           "kept %d, dropped %d missing, %d distance)", p->ncal, res->filter.kept,
                           res->filter.missing, res->filter.distance);
    return 0;
}

/* Each residual coordinate's weight: 1 / the tracker's sigma at the
 * reflector's distance (the tracker stands at L's origin). */
static int zk__weights(zk__prob_t *p, const zk_cal_setup_t *s, zk_cal_result_t *res, char *msg,
                       size_t cap)
{
    res->sigma_const = s->sigma_const;
    res->sigma_per_m = s->sigma_per_m;
    p->w = malloc(sizeof(double) * 9 * (size_t)p->ncal);
    if (!p->w) return zk_fail_msg(msg, cap, "out of memory");
    for (int i = 0; i < p->ncal; i++)
        for (int k = 0; k < ZK_CAL_NREFL; k++) {
            double sg = zk_cal_sigma(s->sigma_const, s->sigma_per_m,
                                     zk_vec3_norm(p->l->m[p->cal[i]].r[k]));
            for (int c = 0; c < 3; c++) p->w[9 * i + 3 * k + c] = 1 / sg;
        }
    return 0;
}

/* The initial tracker-world (R, t): a rigid fit of the nominal reflectors
 * in W to the measured ones in L. */
static int zk__initial_tracker(zk__prob_t *p, const zk_cal_setup_t *s, char *msg, size_t cap)
{
    memcpy(p->mp.refl, s->refl, sizeof p->mp.refl);
    for (int i = 0; i < 3; i++) p->mp.R[i][i] = 1;
    int npt = p->ncal * ZK_CAL_NREFL;
    double (*a)[3] = malloc(sizeof *a * (size_t)npt), (*bq)[3] = malloc(sizeof *bq * (size_t)npt);
    zk_cal_meas_params_t id = p->mp; /* identity: predictions are in W */
    if (!a || !bq) {
        free(a);
        free(bq);
        return zk_fail_msg(msg, cap, "out of memory");
    }
    int bad = 0;
    for (int i = 0; i < p->ncal && !bad; i++) {
        const zk_meas_t *me = &p->l->m[p->cal[i]];
        bad = zk_cal_predict(&p->model, &id, me, (double (*)[3])a[3 * i]) != ZK_OK;
        memcpy(bq[3 * i], me->r, sizeof me->r);
    }
    bad = bad || zk_rigid_fit((const double (*)[3])a, (const double (*)[3])bq, npt,
                              p->mp.R, p->mp.t);
    free(a);
    free(bq);
    if (bad) return zk_fail_msg(msg, cap, "initial tracker-world fit failed (degenerate poses)");
    return 0;
}

/* Stage 1 (the measurement parameters) or 2 (plus the arm): the active
 * parameters, the rank check, LM, the errors of both splits into errs. */
static int zk__stage(zk__prob_t *p, int stage, const zk_cal_setup_t *s, const int *keep,
                     zk_cal_progress_fn progress, void *ctx, zk_cal_result_t *res,
                     zk_cal_stats_t errs[2], char *msg, size_t cap)
{
    int nact = stage == 1 ? zk__arm0(p) : p->np;
    for (int j = 0; j < nact; j++) p->active[j] = !res->param[j].fixed;
    if (stage == 2)
        for (int j = 0; j < p->np; j++) res->param[j].identifiable = 1;
    if (zk__rank_check(p, stage, s->rank_tol, res, msg, cap) ||
        zk__lm(p, stage, s->max_iter, progress, ctx, res, msg, cap))
        return -1;
    zk__stats(p, keep, 0, &errs[0]);
    zk__stats(p, keep, 1, &errs[1]);
    return 0;
}

/* The estimate into the result: the table (finite, or no model file is
 * written), the errors finite, the calibrated model named and valid. */
static int zk__result(const zk__prob_t *p, const zk_model_t *m, zk_cal_result_t *res, char *msg,
                      size_t cap)
{
    zk__table(p, res);
    for (int j = 0; j < p->np; j++)
        if (!isfinite(res->param[j].value))
            return zk_fail_msg(msg, cap, "%s: non-finite estimate", res->param[j].name);
    if (!(isfinite(res->after[0].mean) && isfinite(res->after[0].max)))
        return zk_fail_msg(msg, cap, "non-finite position errors after stage 2");
    res->meas = p->mp;
    res->model = p->model;
    snprintf(res->model.name, sizeof res->model.name, "%.40s calibrated", m->name);
    return zk_model_validate(&res->model, msg, cap) ? -1 : 0;
}

/* Everything before stage 1: the parameters, the reference set, the poses,
 * the weights, the fixed offset, the solver, the initial tracker. */
static int zk__prepare(zk__prob_t *p, const zk_model_t *m, const zk_cal_setup_t *s,
                       const zk_meas_list_t *l, int *keep, zk_cal_result_t *res, char *msg,
                       size_t cap)
{
    if (zk__setup_params(p, m, l, res, msg, cap)) return -1;
    int has_ref = s->ref_set[0] && !s->free_all_track_offsets;
    if (has_ref && zk__ref_set(s, l) < 0)
        return zk_fail_msg(msg, cap, "track_reference_set: no set '%s' in the measurements",
                           s->ref_set);
    if (zk__select_poses(p, s, keep, res, msg, cap) || zk__weights(p, s, res, msg, cap))
        return -1;
    /* the reference set holds its offset at 0: it defines track zero. By
     * default the first set with calibration poses (an empty one defines
     * nothing). */
    if (!s->free_all_track_offsets) {
        int ref = s->ref_set[0] ? zk__ref_set(s, l) : l->m[p->cal[0]].set;
        res->param[zk__off0() + ref].fixed = 1;
    }
    p->lsq = zk_lsq_start();
    if (!p->lsq) return zk_fail_msg(msg, cap, "SuiteSparse did not start");
    if (zk__initial_tracker(p, s, msg, cap)) return -1;
    zk_rot_tapply(p->mp.R, p->mp.t, res->tracker_w_initial); /* the tracker in W: -R^T t */
    for (int i = 0; i < 3; i++) res->tracker_w_initial[i] = -res->tracker_w_initial[i];
    return 0;
}

int zk_calibrate(const zk_model_t *m, const zk_cal_setup_t *s, const zk_meas_list_t *l,
                 zk_cal_progress_fn progress, void *ctx, zk_cal_result_t *res, char *msg,
                 size_t cap)
{
    memset(res, 0, sizeof *res);
    zk__prob_t *p = calloc(1, sizeof *p);
    int *keep = calloc((size_t)(l->n ? l->n : 1), sizeof(int));
    int rc = -1;
    if (!p || !keep)
        zk_fail_msg(msg, cap, "out of memory");
    else if (zk__prepare(p, m, s, l, keep, res, msg, cap) == 0 &&
             zk__stage(p, 1, s, keep, progress, ctx, res, res->before, msg, cap) == 0) {
        res->meas_before = p->mp;
        res->model_before = p->model;
        rc = zk__stage(p, 2, s, keep, progress, ctx, res, res->after, msg, cap) ||
             zk__result(p, m, res, msg, cap) ? -1 : 0;
    }
    if (p) {
        zk_lsq_finish(p->lsq);
        free(p->cal);
        free(p->w);
    }
    free(p);
    free(keep);
    return rc;
}

/* predicted - measured of a pose's reflectors at one estimate, in W */
static int zk__pose_resid(const zk_model_t *m, const zk_cal_meas_params_t *mp,
                          const zk_meas_t *me, double out[ZK_CAL_NREFL][3])
{
    double pr[ZK_CAL_NREFL][3];
    if (zk_cal_predict(m, mp, me, pr)) return -1;
    for (int k = 0; k < ZK_CAL_NREFL; k++) {
        double d[3];
        zk_vec3_sub(pr[k], me->r[k], d);
        zk_rot_tapply(mp->R, d, out[k]); /* L -> W: R^T */
    }
    return 0;
}

int zk_cal_poses(const zk_cal_result_t *r, const zk_cal_setup_t *s, const zk_meas_list_t *l,
                 zk_cal_pose_t *out)
{
    int *keep = calloc((size_t)(l->n ? l->n : 1), sizeof(int));
    zk_cal_filter_t f;
    if (!keep || zk_cal_filter(l, s->threshold, keep, &f)) {
        free(keep);
        return -1;
    }
    const unsigned all = (1u << ZK_CAL_NREFL) - 1;
    for (int i = 0; i < l->n; i++) {
        const zk_meas_t *me = &l->m[i];
        zk_cal_pose_t *o = &out[i];
        o->line = me->line;
        o->set = me->set;
        o->val = me->val;
        o->dropped = keep[i] ? 0 : me->have != all ? 1 : 2;
        for (int k = 0; k < ZK_CAL_NREFL; k++) {
            o->sigma[k] = me->have & (1u << k)
                              ? zk_cal_sigma(s->sigma_const, s->sigma_per_m, zk_vec3_norm(me->r[k]))
                              : NAN;
            for (int c = 0; c < 3; c++) o->before[k][c] = o->after[k][c] = NAN;
        }
        if (o->dropped) continue;
        if (zk__pose_resid(&r->model_before, &r->meas_before, me, o->before) ||
            zk__pose_resid(&r->model, &r->meas, me, o->after))
            for (int k = 0; k < ZK_CAL_NREFL; k++)
                for (int c = 0; c < 3; c++) o->before[k][c] = o->after[k][c] = NAN;
    }
    free(keep);
    return 0;
}
