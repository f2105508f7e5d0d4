/* tools/calib/zk_calib.c - `zk calibrate` and `zk simulate-measurements` (SPEC 9,
 * 6.3, 6.7): reading the inputs, the sign-off (warnings, --tolerance, exit
 * 4), the model file with its provenance lines and hash, report and plots. */
#include "calib/calib.h"
#include "common/cli.h"
#include "common/gnuplot.h"
#include "zk/commands.h"
#include "common/fmt.h"
#include "common/json_io.h"
#include "common/model_io.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* The whole file, or the one-line death. */
static char *zk__slurp(zk_cli_t *c, const char *path, size_t *len)
{
    char msg[512];
    char *text = zk_read_file(path, len, msg, sizeof msg);
    if (!text) zk_cli_die(c, "%s", msg);
    return text;
}

/* An input file as read: its name and SHA-256, for the provenance lines. */
typedef struct zk__input_t {
    const char *path;
    char sha[65];
} zk__input_t;

static void zk__setup(zk_cli_t *c, const char *path, zk_cal_setup_t *s, zk__input_t *in)
{
    if (!path) zk_cli_die(c, "--setup SETUP.json is required");
    char msg[512];
    size_t len;
    char *text = zk__slurp(c, path, &len);
    if (in) {
        in->path = path;
        zk_sha256_hex(text, len, in->sha);
    }
    int rc = zk_cal_setup_parse(text, len, s, msg, sizeof msg);
    free(text);
    if (rc) zk_cli_die(c, "setup %s: %s", path, msg);
}

static void zk__measurements(zk_cli_t *c, const char *path, zk_meas_list_t *l, zk__input_t *in)
{
    char msg[512];
    size_t len;
    char *text = zk__slurp(c, path, &len);
    if (in) {
        in->path = path;
        zk_sha256_hex(text, len, in->sha);
    }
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

/* The gnuplot to run (ZK_GNUPLOT, else gnuplot), found before the
 * calibration runs: a path is checked as it is, a name on PATH. */
static const char *zk__gnuplot(zk_cli_t *c)
{
    const char *g = zk_gnuplot_find(), *name = zk_gnuplot_name();
    if (g) return g;
    if (strchr(name, '/')) zk_cli_die(c, "--plots: %s (ZK_GNUPLOT) is not an executable", name);
    zk_cli_die(c, "--plots: %s is not on PATH (Debian: apt-get install gnuplot-nox)", name);
}

/* The time of the calibration, UTC (SOURCE_DATE_EPOCH when set: reproducible). */
static void zk__utc(char *out, size_t cap)
{
    const char *e = getenv("SOURCE_DATE_EPOCH");
    time_t t = e && *e ? (time_t)strtoll(e, NULL, 10) : time(NULL);
    struct tm tm;
    if (!gmtime_r(&t, &tm) || !strftime(out, cap, "%Y-%m-%dT%H:%M:%SZ", &tm))
        snprintf(out, cap, "unknown");
}

/* Where the model came from, as comment lines at its top (the parser skips
 * them): software, date, inputs and their SHA-256, the figures a
 * commissioner signs, the hash zkd's heartbeat will show. */
static void zk__provenance(FILE *f, const zk_cli_t *c, const zk__input_t *in, int nin,
                           const zk_cal_result_t *r, const zk_cal_signoff_t *so,
                           unsigned long long hash)
{
    char when[40];
    zk__utc(when, sizeof when);
    fprintf(f, "# calibrated by zk calibrate %s (zednik), %s\n", ZK_VERSION, when);
    static const char *const what[3] = {"measurements", "setup", "input model"};
    for (int i = 0; i < nin; i++)
        fprintf(f, "# %s: %s sha256 %s\n", what[i], in[i].path, in[i].sha);
    if (nin < 3)
        fprintf(f, "# input model: the built-in nominal (%s), hash %016llx\n", c->model.name,
                (unsigned long long)zk_model_hash(&c->model));
    fprintf(f, "# poses: %d in, %d kept, dropped %d missing a reflector, %d by distance\n",
            so->total, r->filter.kept, r->filter.missing, r->filter.distance);
    static const char *const split[2] = {"cal", "val"};
    for (int i = 0; i < 2; i++)
        fprintf(f, "# %s position error mm (n, mean, max, 3.4 sigma): before %d %.3f %.3f %.3f, "
                   "after %d %.3f %.3f %.3f\n", split[i], r->before[i].n, r->before[i].mean * 1e3,
                r->before[i].max * 1e3, r->before[i].s34 * 1e3, r->after[i].n,
                r->after[i].mean * 1e3, r->after[i].max * 1e3, r->after[i].s34 * 1e3);
    fprintf(f, "# fit: reduced chi-square %.4g (stage 1 %.4g), %d residuals, %d parameters, "
               "tracker sigma %.4g um + %.4g um/m\n", r->chi2_red[1], r->chi2_red[0], r->m[1],
            r->p[1], r->sigma_const * 1e6, r->sigma_per_m * 1e6);
    if (isfinite(so->tolerance))
        fprintf(f, "# validation against tolerance %.3f mm: %s\n", so->tolerance * 1e3,
                so->pass ? "PASS" : "FAIL");
    for (int i = 0; i < so->nwarn; i++) fprintf(f, "# warning: %s\n", so->warning[i]);
    fprintf(f, "# model hash %016llx (zk_model_hash: zkd's heartbeat shows it)\n", hash);
}

/* The inputs as read, with their SHA-256 for the provenance lines: the
 * setup (in[1]), the measurements (in[0]) and a --model file (in[2]).
 * Returns how many in[] holds. */
static int zk__inputs(zk_cli_t *c, const char *setup, zk_cal_setup_t *s, zk_meas_list_t *l,
                      zk__input_t in[3])
{
    zk__setup(c, setup, s, &in[1]);
    zk__measurements(c, c->pos[0], l, &in[0]);
    if (!c->model_path || strcmp(c->model_path, "-") == 0) return 2;
    size_t len;
    char *text = zk__slurp(c, c->model_path, &len);
    in[2].path = c->model_path;
    zk_sha256_hex(text, len, in[2].sha);
    free(text);
    return 3;
}

/* The model file as zkd will load it: written, parsed back, hashed (hex),
 * then replaced atomically at out (zkd may reload it at any time: never a
 * part of it) under its provenance lines. Returns 1 when it went to stdout. */
static int zk__write_model(zk_cli_t *c, const char *out, const zk_cal_result_t *r,
                           const zk__input_t *in, int nin, const zk_cal_signoff_t *so,
                           char hex[17])
{
    char *mtext = NULL;
    size_t mlen = 0;
    FILE *mem = open_memstream(&mtext, &mlen);
    if (!mem || zk_tool_model_write(mem, &r->model) || fclose(mem))
        zk_cli_die(c, "out of memory writing the model");
    zk_model_t back;
    char inner[ZK_MSG_MAX];
    if (zk_model_parse(mtext, mlen, &back, inner, sizeof inner))
        zk_cli_die(c, "the calibrated model does not parse back: %s", inner);
    unsigned long long hash = (unsigned long long)zk_model_hash(&back);
    snprintf(hex, 17, "%016llx", hash);
    zk_atomic_t at;
    FILE *f = zk_open_atomic(c->name, out, &at);
    int to_stdout = f == stdout;
    zk__provenance(f, c, in, nin, r, so, hash);
    fwrite(mtext, 1, mlen, f);
    free(mtext);
    zk_commit_atomic(c->name, f, &at);
    return to_stdout;
}

/* --report: the fit report as JSON. */
static void zk__write_report(zk_cli_t *c, const char *report, const zk_cal_result_t *r,
                             const zk_cal_signoff_t *so, const zk_cal_pose_t *poses,
                             const zk_meas_list_t *l, const char *hex)
{
    char *js = zk_cal_report_json_full(r, so, poses, l, hex);
    if (!js) zk_cli_die(c, "%s: out of memory building the report", report);
    FILE *g = zk__open(c, report);
    fprintf(g, "%s\n", js);
    free(js);
    if (g != stdout) zk__close(c, g, report);
}

/* The tables, where the model went and the plots' names. */
static void zk__print_tables(FILE *tab, const zk_cal_result_t *r, const zk_cal_signoff_t *so,
                             const char *out, const char *hex, const char *plots)
{
    zk_cal_report_print_full(tab, r, so);
    fprintf(tab, "model written to %s, model hash %s (zkd's heartbeat shows it)\n", out, hex);
    if (plots) {
        fprintf(tab, "plots in %s:", plots);
        for (int i = 0; zk_cal_plot_names[i]; i++) fprintf(tab, " %s", zk_cal_plot_names[i]);
        fprintf(tab, " (data: calib_residuals.csv, calib_hist.csv, calib_normalized.csv; script: calib_plots.gp)\n");
    }
}

/* The sign-off's exit status: 4 when the validation split fails
 * --tolerance or (--strict) a warning was given, else 0. */
static int zk__signoff_exit(const zk_cal_result_t *r, const zk_cal_signoff_t *so, double tol_mm,
                            int strict)
{
    if (isfinite(so->tolerance) && !so->pass) {
        fprintf(stderr, "zk calibrate: validation fails the tolerance %.3f mm: mean %.3f mm, "
                        "max %.3f mm (exit 4)\n", tol_mm, r->after[1].mean * 1e3,
                r->after[1].max * 1e3);
        return ZK_EXIT_SIGNOFF;
    }
    if (strict && so->nwarn) {
        fprintf(stderr, "zk calibrate: %d warning%s with --strict (exit 4)\n", so->nwarn,
                so->nwarn > 1 ? "s" : "");
        return ZK_EXIT_SIGNOFF;
    }
    return ZK_EXIT_OK;
}

int zk_cmd_calibrate(int argc, char **argv)
{
    zk_cli_t c = {.cmd = "calibrate"};
    const char *setup = NULL, *out = "calibrated.model", *report = NULL, *plots = NULL;
    int quiet = 0, strict = 0;
    zk_cal_signoff_t so = {.max_drop_share = ZK_CAL_DEFAULT_MAX_DROP_SHARE,
                           .min_poses = ZK_CAL_DEFAULT_MIN_POSES};
    double tol_mm = NAN;
    const zk_opt_t opts[] = {
        ZK_O_STR("--setup", &setup, "SETUP.json", "the cell setup (SPEC 9; - for stdin); required"),
        ZK_O_STR("--out", &out, "MODEL", "the calibrated model file (- for stdout); default calibrated.model"),
        ZK_O_STR("--report", &report, "FILE.json", "the fit report as JSON (- for stdout)"),
        ZK_O_STR("--plots", &plots, "DIR", "PNG plots (gnuplot) and their CSV data into DIR (made if missing)"),
        ZK_O_DBL("--tolerance", &tol_mm, "MM", "pass/fail of the validation split's mean and max position error; exit 4 on fail", 1e-4, 1000),
        ZK_O_DBL("--max-drop-share", &so.max_drop_share, "F", "warn when the filter drops more than this share of the poses; default 0.1", 0, 1),
        ZK_O_INT("--min-poses", &so.min_poses, "N", "warn when fewer poses are kept; default 30", 0, 20000),
        ZK_O_FLAG("--strict", &strict, "exit 4 on any warning too"),
        ZK_O_FLAG("--quiet", &quiet, "no progress lines on stderr"),
        ZK_O_END};
    zk_cli_parse(&c, argc, argv, "MEASUREMENTS.csv --setup SETUP.json",
                 "The two-stage calibration of SPEC 9 from tracker measurements (- for\n"
                 "stdin): the tables on stdout (on stderr when the model goes to stdout),\n"
                 "progress and warnings on stderr, the model file. Exit 4: the validation\n"
                 "split fails --tolerance, or (--strict) a warning was given.\n", opts);
    if (c.npos != 1) zk_cli_die(&c, "usage: zk calibrate MEASUREMENTS.csv --setup SETUP.json "
                                    "[--out MODEL] [--report FILE.json] [--plots DIR] "
                                    "[--tolerance MM] [--max-drop-share F] [--min-poses N] "
                                    "[--strict] [--quiet]");
    so.tolerance = tol_mm * 1e-3;
    const char *gnuplot = plots ? zk__gnuplot(&c) : NULL;
    if (plots && mkdir(plots, 0777) && errno != EEXIST)
        zk_cli_die(&c, "--plots %s: %s", plots, strerror(errno));
    zk_cli_model(&c);
    zk__input_t in[3];
    zk_cal_setup_t s;
    zk_meas_list_t l;
    int nin = zk__inputs(&c, setup, &s, &l, in);
    zk_cal_result_t *r = malloc(sizeof *r);
    zk_cal_pose_t *poses = malloc(sizeof *poses * (size_t)l.n);
    if (!r || !poses) zk_cli_die(&c, "out of memory");
    char msg[512], hex[17];
    if (zk_calibrate(&c.model, &s, &l, zk__progress, &quiet, r, msg, sizeof msg)) {
        zk_meas_free(&l);
        free(r);
        free(poses);
        zk_cli_die(&c, "%s", msg);
    }
    if (zk_cal_poses(r, &s, &l, poses)) zk_cli_die(&c, "out of memory");
    zk_cal_signoff(r, &s, l.n, &so);
    for (int i = 0; i < so.nwarn; i++) fprintf(stderr, "zk calibrate: warning: %s\n", so.warning[i]);
    /* before the model file: a failed plot leaves no model (exit 2) */
    if (plots && zk_cal_plots(plots, gnuplot, r, &so, poses, &l, msg, sizeof msg))
        zk_cli_die(&c, "%s", msg);
    int model_on_stdout = zk__write_model(&c, out, r, in, nin, &so, hex);
    if (report) zk__write_report(&c, report, r, &so, poses, &l, hex);
    zk__print_tables(model_on_stdout ? stderr : stdout, r, &so, out, hex, plots);
    int rc = zk__signoff_exit(r, &so, tol_mm, strict);
    zk_meas_free(&l);
    free(r);
    free(poses);
    zk_cli_done(&c);
    return rc;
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
    zk_cal_layout_t lay;
    zk_cal_layout(tm, &lay);
    for (int i = 0; i < lay.n; i++)
        json_object_set_new(p, lay.term[i].name, json_real(zk_cal_term_get(tm, &lay.term[i])));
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
    zk__setup(&c, setup, &s, NULL);
    zk_meas_list_t l;
    zk__measurements(&c, c.pos[0], &l, NULL);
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
    if (truth_model) zk_tool_model_save(c.name, truth_model, &tm);
    free(outlier);
    zk_meas_free(&l);
    zk_cli_done(&c);
    return 0;
}
