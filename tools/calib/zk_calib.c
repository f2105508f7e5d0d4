/* tools/calib/zk_calib.c - `zk calibrate` and `zk simulate-measurements` (SPEC 9,
 * 6.3, 6.7). */
#include "calib/calib.h"
#include "common/cli.h"
#include "zk/commands.h"
#include "common/fmt.h"
#include "common/json_io.h"
#include "common/model_io.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The whole file, or the one-line death. */
static char *zk__slurp(zk_cli_t *c, const char *path, size_t *len)
{
    char msg[512];
    char *text = zk_read_file(path, len, msg, sizeof msg);
    if (!text) zk_cli_die(c, "%s", msg);
    return text;
}

static void zk__setup(zk_cli_t *c, const char *path, zk_cal_setup_t *s)
{
    if (!path) zk_cli_die(c, "--setup SETUP.json is required");
    char msg[512];
    size_t len;
    char *text = zk__slurp(c, path, &len);
    int rc = zk_cal_setup_parse(text, len, s, msg, sizeof msg);
    free(text);
    if (rc) zk_cli_die(c, "setup %s: %s", path, msg);
}

static void zk__measurements(zk_cli_t *c, const char *path, zk_meas_list_t *l)
{
    char msg[512];
    size_t len;
    char *text = zk__slurp(c, path, &len);
    int rc = zk_meas_parse(text, len, l, msg, sizeof msg);
    free(text);
    if (rc) zk_cli_die(c, "%s: %s", path, msg);
    if (l->n == 0) zk_cli_die(c, "%s: no poses", path);
}

static FILE *zk__open(zk_cli_t *c, const char *path)
{
    return path ? zk_open_or_die(c->name, path) : stdout;
}

static void zk__close(zk_cli_t *c, FILE *f, const char *path)
{
    zk_close_or_die(c->name, f, f == stdout ? "stdout" : path);
}

static void zk__progress(void *ctx, int stage, int iter, double rms, double lambda, int acc)
{
    if (*(int *)ctx) return;
    fprintf(stderr, "zk calibrate: stage %d iter %3d  rms %.6f mm  lambda %.1e  %s\n", stage,
            iter, rms * 1e3, lambda, acc ? "accepted" : "rejected");
}

int zk_cmd_calibrate(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "calibrate"};
    const char *setup = NULL, *out = "calibrated.model", *report = NULL;
    int quiet = 0;
    const zk_opt_t opts[] = {
        ZK_O_STR("--setup", &setup, "SETUP.json", "the cell setup (SPEC 9; - for stdin); required"),
        ZK_O_STR("--out", &out, "MODEL", "the calibrated model file (- for stdout); default calibrated.model"),
        ZK_O_STR("--report", &report, "FILE.json", "the fit report as JSON (- for stdout)"),
        ZK_O_FLAG("--quiet", &quiet, "no progress lines on stderr"),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "MEASUREMENTS.csv --setup SETUP.json",
                 "The two-stage calibration of SPEC 9 from tracker measurements (- for\n"
                 "stdin): the tables on stdout (on stderr when the model goes to stdout),\n"
                 "progress on stderr, the model file.\n", opts);
    if (c.npos != 1) zk_cli_die(&c, "usage: zk calibrate MEASUREMENTS.csv --setup SETUP.json "
                                    "[--out MODEL] [--report FILE.json] [--quiet]");
    zk_cli_model(&c);
    zk_cal_setup_t s;
    zk__setup(&c, setup, &s);
    zk_meas_list_t l;
    zk__measurements(&c, c.pos[0], &l);
    zk_cal_result_t *r = malloc(sizeof *r);
    if (!r) zk_cli_die(&c, "out of memory");
    char msg[512];
    if (zk_calibrate(&c.model, &s, &l, zk__progress, &quiet, r, msg, sizeof msg)) {
        zk_meas_free(&l);
        free(r);
        zk_cli_die(&c, "%s", msg);
    }
    /* warnings a commissioner should see before trusting the model */
    for (int st = 0; st < 2; st++)
        if (!r->converged[st])
            fprintf(stderr, "zk calibrate: warning: stage %d stopped at max_iterations (%d) "
                            "before converging\n", st + 1, s.max_iter);
    if (s.has_tracker) {
        double d = zk_vec3_dist(r->tracker_w_initial, s.tracker_w);
        if (d > 0.5)
            fprintf(stderr, "zk calibrate: warning: the fit puts the tracker at (%.3f, %.3f, "
                            "%.3f) in W, %.2f m from tracker_position_world_approx: check the "
                            "reflector order and the joint columns\n", r->tracker_w_initial[0],
                    r->tracker_w_initial[1], r->tracker_w_initial[2], d);
    }
    FILE *f = zk__open(&c, out);
    zk_tool_model_write(f, &r->model);
    zk__close(&c, f, out);
    if (report) {
        char *js = zk_cal_report_json(r);
        if (!js) zk_cli_die(&c, "%s: out of memory building the report", report);
        FILE *g = zk__open(&c, report);
        fprintf(g, "%s\n", js);
        free(js);
        if (g != stdout) zk__close(&c, g, report);
    }
    FILE *tab = f == stdout ? stderr : stdout; /* the model may own stdout */
    zk_cal_report_print(tab, r);
    fprintf(tab, "model written to %s\n", out);
    zk_meas_free(&l);
    free(r);
    zk_cli_done(&c);
    return 0;
}

static json_t *zk__truth_json(const zk_meas_list_t *l, const zk_model_t *tm,
                              const zk_cal_meas_params_t *t, const int *outlier)
{
    json_t *o = json_object(), *p = json_object();
    static const char *const tr[6] = {"tracker.tx", "tracker.ty", "tracker.tz",
                                      "tracker.rx", "tracker.ry", "tracker.rz"};
    double w[3];
    zk_rot_log(t->R, w);
    for (int i = 0; i < 6; i++) json_object_set_new(p, tr[i], json_real(i < 3 ? t->t[i] : w[i - 3]));
    json_object_set_new(o, "tracker_rotation", json_pack("[[fff][fff][fff]]", t->R[0][0],
                        t->R[0][1], t->R[0][2], t->R[1][0], t->R[1][1], t->R[1][2], t->R[2][0],
                        t->R[2][1], t->R[2][2]));
    char nm[64];
    for (int k = 0; k < ZK_CAL_NREFL; k++)
        for (int c = 0; c < 3; c++) {
            snprintf(nm, sizeof nm, "reflector%d.%c", k + 1, "xyz"[c]);
            json_object_set_new(p, nm, json_real(t->refl[k][c]));
        }
    for (int s = 0; s < l->nsets; s++) {
        snprintf(nm, sizeof nm, "track_offset.%s", l->set_name[s]);
        json_object_set_new(p, nm, json_real(t->track_offset[s]));
    }
    for (int i = 0; i < ZK_CAL_ARM_PARAMS; i++)
        json_object_set_new(p, zk_cal_arm_name(i), json_real(zk_cal_arm_get(tm, i)));
    json_object_set_new(o, "parameters", p);
    json_t *ol = json_array();
    for (int i = 0; i < l->n; i++)
        if (outlier[i])
            json_array_append_new(ol, json_pack("{s:i,s:s}", "line", l->m[i].line, "kind",
                                                outlier[i] == 1 ? "missing" : "swapped"));
    json_object_set_new(o, "outliers", ol);
    return o;
}

int zk_cmd_simulate(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "simulate-measurements"};
    const char *setup = NULL, *out = NULL, *truth_json = NULL, *truth_model = NULL;
    zk_cal_sim_opts_t o;
    zk_cal_sim_defaults(&o);
    long long seed = 1;
    double ns = 1;
    o.outlier_fraction = 0;
    o.deflection = 0;
    const zk_opt_t opts[] = {
        ZK_O_STR("--setup", &setup, "SETUP.json", "the cell setup (SPEC 9; - for stdin); required"),
        ZK_O_STR("--out", &out, "FILE", "the measurement CSV; default stdout"),
        ZK_O_STR("--truth", &truth_json, "FILE.json", "the true parameters and the outliers as JSON"),
        ZK_O_STR("--truth-model", &truth_model, "FILE", "the true model as a model file"),
        ZK_O_I64("--seed", &seed, "N", "the random seed; default 1", 0, 1e15),
        ZK_O_DBL("--outliers", &o.outlier_fraction, "F", "the fraction of poses with a reflector missing or two swapped; default 0", 0, 1),
        ZK_O_DBL("--deflection", &o.deflection, "M", "joints 2, 3 sag under a wrist load: M metres at a 2.5 m lever; default 0", 0, 0.01),
        ZK_O_DBL("--noise-scale", &ns, "S", "the factor on the tracker noise (15 um + 6 um/m); default 1", 0, 100),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "POSES.csv --setup SETUP.json",
                 "Synthetic tracker measurements with a known truth for the poses of\n"
                 "POSES.csv (zk genposes; - for stdin).\n", opts);
    if (c.npos != 1)
        zk_cli_die(&c, "usage: zk simulate-measurements POSES.csv --setup SETUP.json [--out "
                       "FILE] [--truth FILE.json] [--truth-model FILE] [--seed N] "
                       "[--outliers FRACTION] [--deflection M] [--noise-scale S]");
    zk_cli_model(&c);
    zk_cal_setup_t s;
    zk__setup(&c, setup, &s);
    zk_meas_list_t l;
    zk__measurements(&c, c.pos[0], &l);
    o.seed = (unsigned long long)seed;
    o.noise_const *= ns;
    o.noise_per_m *= ns;
    int *outlier = calloc((size_t)l.n, sizeof *outlier);
    zk_model_t tm;
    zk_cal_meas_params_t truth;
    char msg[512];
    if (!outlier || zk_cal_simulate(&c.model, &s, &o, &l, outlier, &tm, &truth, msg, sizeof msg))
        zk_cli_die(&c, "%s", outlier ? msg : "out of memory");
    FILE *f = zk__open(&c, out);
    fprintf(f, "# simulated by zk simulate-measurements, seed %llu, outliers %g, deflection %g m\n",
            o.seed, o.outlier_fraction, o.deflection);
    zk_meas_write(f, &l);
    if (f != stdout) zk__close(&c, f, out);
    if (truth_json) {
        json_t *j = zk__truth_json(&l, &tm, &truth, outlier);
        FILE *g = zk__open(&c, truth_json);
        char *text = json_dumps(j, JSON_INDENT(1) | JSON_REAL_PRECISION(17));
        if (!text) zk_cli_die(&c, "%s: out of memory building the truth", truth_json);
        fprintf(g, "%s\n", text);
        free(text);
        json_decref(j);
        if (g != stdout) zk__close(&c, g, truth_json);
    }
    if (truth_model) {
        FILE *g = zk__open(&c, truth_model);
        zk_tool_model_write(g, &tm);
        if (g != stdout) zk__close(&c, g, truth_model);
    }
    free(outlier);
    zk_meas_free(&l);
    zk_cli_done(&c);
    return 0;
}
