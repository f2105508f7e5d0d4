/* tools/calib/calib_sim.c - synthetic laser-tracker measurements for the tests
 * and the demo: a drawn ground truth (arm error terms, track offsets,
 * reflector positions, tracker placement), tracker noise growing with
 * distance, outliers and an unmodelled gravity sag of joints 2-3. The
 * predictions are the calibrator's own (zk_cal_predict on the true model),
 * so a clean run differs from the model only by the noise. */
#include "calib/calib.h"
#include "common/fmt.h"

#include <math.h>
#include <string.h>

typedef struct zk__rng_t { unsigned long long s; } zk__rng_t;

static double zk__uniform(zk__rng_t *r) /* (0, 1), splitmix64 */
{
    unsigned long long z = (r->s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}

static double zk__gauss(zk__rng_t *r)
{
    double u = zk__uniform(r), v = zk__uniform(r);
    return sqrt(-2 * log(u)) * cos(6.283185307179586 * v);
}

void zk_cal_sim_defaults(zk_cal_sim_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->seed = 1;
    o->joint_offset = 2e-3;
    o->twist = 1e-3;
    o->length = 1e-3;
    o->track_offset = 1e-3;
    o->reflector = 5e-4;
    o->noise_const = 15e-6;
    o->noise_per_m = 6e-6;
    o->tracker_yaw = 2.0;
}

/* Gravity sag: joints 2 and 3 give way in proportion to the gravity moment
 * of the arm beyond them (the wrist centre as its mass point). kappa is
 * chosen so that a 2.5 m lever gives `deflection` at the tool. */
static void zk__sag(const zk_model_t *m, double deflection, double q[ZK_NJ])
{
    if (deflection <= 0) return;
    zk_fk_t fk;
    if (zk_fk(m, q, &fk)) return;
    const double kappa = deflection / (2.5 * 2.5);
    double d[2];
    for (int j = 0; j < 2; j++) { /* joint 2 turns about frame[1] z, joint 3 about frame[2] z */
        const zk_tf_t *F = &fk.frame[1 + j];
        double v[3], axis[3];
        zk_vec3_sub(fk.frame[5].p, F->p, v);
        zk_rot_col(F->R, 2, axis);
        /* moment of a unit downward force at P about the joint axis */
        double mom[3] = {-v[1], v[0], 0}; /* v x (0, 0, -1) */
        d[j] = kappa * zk_vec3_dot(mom, axis);
    }
    q[2] += d[0];
    q[3] += d[1];
}

int zk_cal_simulate(const zk_model_t *nominal, const zk_cal_setup_t *s,
                    const zk_cal_sim_opts_t *o, zk_meas_list_t *l, int *outlier,
                    zk_model_t *truth_model, zk_cal_meas_params_t *truth, char *msg,
                    size_t cap)
{
    if (zk_meas_check_joints(nominal, l, msg, cap)) return -1; /* FK of 1e308 is NaN */
    zk__rng_t rng = {o->seed * 0x2545f4914f6cdd1dull + 1};
    *truth_model = *nominal;
    zk_cal_layout_t lay; /* the terms the calibrator estimates: the model's */
    zk_cal_layout(nominal, &lay);
    for (int i = 0; i < lay.n; i++) {
        int f = lay.term[i].field;
        double sd = f == 0 ? o->joint_offset : f >= 3 ? o->twist : o->length;
        *zk_cal_term_field(truth_model, &lay.term[i]) = sd * zk__gauss(&rng);
    }
    snprintf(truth_model->name, sizeof truth_model->name, "simulated truth, seed %llu",
             o->seed);
    if (zk_model_validate(truth_model, msg, cap)) return -1;

    memset(truth, 0, sizeof *truth);
    for (int k = 0; k < ZK_CAL_NREFL; k++)
        for (int c = 0; c < 3; c++) truth->refl[k][c] = s->refl[k][c] + o->reflector * zk__gauss(&rng);
    for (int i = 1; i < l->nsets; i++) truth->track_offset[i] = o->track_offset * zk__gauss(&rng);
    /* L: the tracker stands at tracker_w, turned by the yaw and tilted a little */
    double cy = cos(o->tracker_yaw), sy = sin(o->tracker_yaw);
    double Rz[3][3] = {{cy, -sy, 0}, {sy, cy, 0}, {0, 0, 1}};
    double tilt[3] = {2e-3 * zk__gauss(&rng), 2e-3 * zk__gauss(&rng), 0}, E[3][3];
    zk_rot_exp(tilt, E); /* a small tilt about a horizontal axis, after the yaw */
    zk_rot_mul(E, Rz, truth->R);
    double tw[3] = {6.0, -3.0, 1.0};
    if (s->has_tracker) memcpy(tw, s->tracker_w, sizeof tw);
    zk_rot_apply(truth->R, tw, truth->t); /* t = -R tw */
    for (int i = 0; i < 3; i++) truth->t[i] = -truth->t[i];

    for (int i = 0; i < l->n; i++) {
        zk_meas_t me = l->m[i];
        zk__sag(truth_model, o->deflection, me.q); /* joints 2-3 give way */
        double pr[ZK_CAL_NREFL][3];
        if (zk_cal_predict(truth_model, truth, &me, pr))
            return zk_fail_msg(msg, cap, "pose %d (line %d): forward kinematics failed", i + 1,
                               l->m[i].line);
        zk_meas_t *out = &l->m[i];
        for (int k = 0; k < ZK_CAL_NREFL; k++) {
            double d = zk_vec3_norm(pr[k]);
            double sd = o->noise_const + o->noise_per_m * d;
            for (int c = 0; c < 3; c++) out->r[k][c] = pr[k][c] + sd * zk__gauss(&rng);
        }
        out->have = (1u << ZK_CAL_NREFL) - 1;
        outlier[i] = 0;
        if (o->outlier_fraction > 0 && zk__uniform(&rng) < o->outlier_fraction) {
            int a = (int)(zk__uniform(&rng) * ZK_CAL_NREFL) % ZK_CAL_NREFL;
            if (zk__uniform(&rng) < 0.5) {
                out->have &= ~(1u << a);
                memset(out->r[a], 0, sizeof out->r[a]);
                outlier[i] = 1;
            } else {
                int b = (a + 1) % ZK_CAL_NREFL;
                double t[3];
                memcpy(t, out->r[a], sizeof t);
                memcpy(out->r[a], out->r[b], sizeof t);
                memcpy(out->r[b], t, sizeof t);
                outlier[i] = 2;
            }
        }
    }
    return 0;
}
