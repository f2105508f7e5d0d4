/* tools/calib/calib_plots.c - `zk calibrate --plots DIR`: the per-pose
 * residuals as a CSV and four gnuplot PNGs made from it (a script,
 * calib_plots.gp, that gnuplot runs in DIR and that can be run again;
 * calib_hist.csv and calib_normalized.csv hold the histograms):
 *   position_error.png  per pose and reflector, before and after, cal / val
 *   error_hist.png      the position errors' histograms before / after
 *   residuals.png       the residuals after stage 2 per axis of W, per reflector
 *   normalized.png      residual / tracker sigma against N(0, 1), with chi2 */
#include "calib/calib.h"
#include "common/fmt.h"

#include <errno.h>
#include <math.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

const char *const zk_cal_plot_names[] = {"position_error.png", "error_hist.png",
                                         "residuals.png", "normalized.png", NULL};

static void zk__cell(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, ",%.6f", v);
    else fputc(',', f);
}

/* One row per pose and reflector; millimetres; empty cells for a dropped
 * pose. */
static void zk__csv(FILE *f, const zk_cal_pose_t *ps, const zk_meas_list_t *l)
{
    fprintf(f, "pose,line,set,split,dropped,reflector,sigma_mm,error_before_mm,error_after_mm,"
               "before_x_mm,before_y_mm,before_z_mm,after_x_mm,after_y_mm,after_z_mm\n");
    static const char *const why[3] = {"", "missing", "distance"};
    for (int i = 0; i < l->n; i++) {
        const zk_cal_pose_t *p = &ps[i];
        for (int k = 0; k < ZK_CAL_NREFL; k++) {
            fprintf(f, "%d,%d,%s,%s,%s,%d", i + 1, p->line, l->set_name[p->set],
                    p->val ? "val" : "cal", why[p->dropped], k + 1);
            zk__cell(f, p->sigma[k] * 1e3);
            zk__cell(f, zk_vec3_norm(p->before[k]) * 1e3);
            zk__cell(f, zk_vec3_norm(p->after[k]) * 1e3);
            for (int c = 0; c < 3; c++) zk__cell(f, p->before[k][c] * 1e3);
            for (int c = 0; c < 3; c++) zk__cell(f, p->after[k][c] * 1e3);
            fputc('\n', f);
        }
    }
}

/* The largest finite error (mm) over kept poses, before or after. */
static double zk__max_mm(const zk_cal_pose_t *ps, int n, int after)
{
    double m = 0;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < ZK_CAL_NREFL && !ps[i].dropped; k++) {
            double e = zk_vec3_norm(after ? ps[i].after[k] : ps[i].before[k]) * 1e3;
            if (isfinite(e)) m = fmax(m, e);
        }
    return m > 0 ? m : 1;
}

#define ZK__NBIN 48
#define ZK__NBIN_W 0.25 /* bins of 0.25 from -6 to 6 */

/* The histogram (density) of residual / sigma over the coordinates of kept
 * calibration poses after stage 2; returns how many fell beyond +-6.
 * f: where to write it as CSV (NULL: only count). */
static int zk__norm_hist(const zk_cal_pose_t *ps, int n, FILE *f)
{
    int cnt[ZK__NBIN] = {0}, out = 0, all = 0;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < ZK_CAL_NREFL && !ps[i].dropped && !ps[i].val; k++)
            for (int c = 0; c < 3; c++) {
                double z = ps[i].after[k][c] / ps[i].sigma[k];
                if (!isfinite(z)) continue;
                all++;
                int b = (int)floor((z + 6) / ZK__NBIN_W);
                if (b < 0 || b >= ZK__NBIN) out++;
                else cnt[b]++;
            }
    if (f) {
        fprintf(f, "bin_centre,density\n");
        for (int b = 0; b < ZK__NBIN; b++)
            fprintf(f, "%g,%.6g\n", -6 + ZK__NBIN_W * (b + 0.5),
                    all ? cnt[b] / (all * ZK__NBIN_W) : 0.0);
    }
    return out;
}

#define ZK__HBINS 30

/* calib_hist.csv: per bin of the error before and after (ZK__HBINS up to
 * each's largest), the share of each split's reflector positions in it. */
static void zk__hist(FILE *f, const zk_cal_pose_t *ps, int n)
{
    double share[2][2][ZK__HBINS] = {{{0}}}, w[2];
    int cnt[2][2] = {{0}};
    for (int a = 0; a < 2; a++) {
        w[a] = zk__max_mm(ps, n, a) / ZK__HBINS;
        for (int i = 0; i < n; i++)
            for (int k = 0; k < ZK_CAL_NREFL && !ps[i].dropped; k++) {
                double e = zk_vec3_norm(a ? ps[i].after[k] : ps[i].before[k]) * 1e3;
                if (!isfinite(e)) continue;
                int b = (int)(e / w[a]);
                share[a][ps[i].val][b < ZK__HBINS ? b : ZK__HBINS - 1] += 1;
                cnt[a][ps[i].val]++;
            }
    }
    fprintf(f, "before_bin_mm,before_cal,before_val,after_bin_mm,after_cal,after_val\n");
    for (int b = 0; b < ZK__HBINS; b++) {
        for (int a = 0; a < 2; a++)
            fprintf(f, "%s%.6g,%.6g,%.6g", a ? "," : "", w[a] * (b + 0.5),
                    cnt[a][0] ? share[a][0][b] / cnt[a][0] : 0.0,
                    cnt[a][1] ? share[a][1][b] / cnt[a][1] : 0.0);
        fputc('\n', f);
    }
}

static void zk__script(FILE *f, const zk_cal_result_t *r, const zk_cal_signoff_t *so,
                       const zk_cal_pose_t *ps, const zk_meas_list_t *l)
{
    int kept = r->filter.kept, total = l->n;
    fprintf(f, "# written by zk calibrate --plots: gnuplot calib_plots.gp in this folder\n"
               "set terminal pngcairo size 1100,460 font \",11\" noenhanced\n"
               "set datafile separator \",\"\n"
               "D = \"calib_residuals.csv\"\n"
               "cal(x) = strcol(4) eq \"cal\" && strcol(5) eq \"\" ? x : NaN\n"
               "val(x) = strcol(4) eq \"val\" && strcol(5) eq \"\" ? x : NaN\n"
               "kept(x) = strcol(5) eq \"\" ? x : NaN\n"
               "set grid ytics mytics lc rgb \"#dddddd\"\n");
    /* 1: per pose, before and after */
    fprintf(f, "set output \"position_error.png\"\n"
               "set multiplot layout 1,2 title \"Position error per pose and reflector: "
               "before (stage 1: tracker, reflectors, track offsets) and after (stage 2: "
               "plus the arm); %d of %d poses kept\"\n"
               "set logscale y; set format y \"%%g\"; set xlabel \"pose (input order)\"\n"
               "set ylabel \"position error [mm] (log scale)\"; set key bottom right opaque\n"
               "set xrange [0:%d]\n", kept, total, total + 1);
    for (int s = 0; s < 2; s++) {
        const zk_cal_stats_t *a = &r->after[s], *b = &r->before[s];
        const char *fn = s ? "val" : "cal";
        fprintf(f, "set title \"%s split: mean %.3f -> %.3f mm, max %.3f -> %.3f mm\"\n",
                s ? "validation" : "calibration", b->mean * 1e3, a->mean * 1e3, b->max * 1e3,
                a->max * 1e3);
        fprintf(f, "plot D skip 1 using (%s($1)):8 with points pt 7 ps 0.35 lc rgb \"#c04040\" "
                   "title \"before\", \\\n"
                   "     D skip 1 using (%s($1)):9 with points pt 7 ps 0.35 lc rgb \"#3060a0\" "
                   "title \"after\"", fn, fn);
        if (isfinite(so->tolerance))
            fprintf(f, ", \\\n     %.6f with lines dt 2 lw 2 lc rgb \"#208020\" title "
                       "\"tolerance %.3f mm\"", so->tolerance * 1e3, so->tolerance * 1e3);
        fputc('\n', f);
    }
    fprintf(f, "unset multiplot; unset logscale y; set format y \"%%g\"; set xrange [*:*]\n");
    /* 2: histograms (calib_hist.csv), as the share of reflector positions per bin */
    fprintf(f, "set output \"error_hist.png\"\n"
               "set multiplot layout 1,2 title \"Histograms of the position error per "
               "reflector (share of the split's reflector positions per bin)\"\n"
               "set style fill transparent solid 0.45 border -1; set key top right\n"
               "set ylabel \"share per bin\"; set yrange [0:*]; set xrange [0:*]\n");
    static const char *const stage[2] = {"before (stage 1)", "after (stage 2)"};
    for (int a = 0; a < 2; a++) {
        double w = zk__max_mm(ps, l->n, a) / ZK__HBINS;
        int n0 = a ? r->after[0].n : r->before[0].n, n1 = a ? r->after[1].n : r->before[1].n;
        fprintf(f, "set title \"%s\"; set xlabel \"position error [mm] (bins of %.4g mm)\"\n"
                   "set boxwidth %.6g\n"
                   "plot \"calib_hist.csv\" skip 1 using %d:%d with boxes lc rgb \"#3060a0\" "
                   "title \"calibration (%d)\", \\\n"
                   "     \"\" skip 1 using %d:%d with boxes lc rgb \"#d08020\" title "
                   "\"validation (%d)\"\n", stage[a], w, w, 1 + 3 * a, 2 + 3 * a, n0,
                1 + 3 * a, 3 + 3 * a, n1);
    }
    fprintf(f, "unset multiplot; set yrange [*:*]; set xrange [*:*]\n");
    /* 3: residuals per axis */
    fprintf(f, "set output \"residuals.png\"\n"
               "set terminal pngcairo size 1400,460 font \",11\" noenhanced\n"
               "set multiplot layout 1,3 title \"Residuals after stage 2 (predicted - "
               "measured) per axis of W (x along the track, z up), per reflector; kept poses "
               "of both splits\"\n"
               "set xlabel \"pose (input order)\"; set xrange [0:%d]; set key top right opaque box\n",
               total + 1);
    static const char *const col3 = "#c04040\0#3060a0\0#208020";
    for (int c = 0; c < 3; c++) {
        fprintf(f, "set title \"%c_W\"; set ylabel \"%c residual [mm]\"\n", 'x' + c, 'x' + c);
        fprintf(f, "plot ");
        for (int k = 0; k < ZK_CAL_NREFL; k++)
            fprintf(f, "%sD skip 1 using (kept($6 == %d ? $1 : NaN)):%d with points pt 7 ps 0.4 "
                       "lc rgb \"%s\" title \"reflector %d\"", k ? ", \\\n     " : "", k + 1,
                    13 + c, col3 + 8 * k, k + 1);
        fputc('\n', f);
    }
    fprintf(f, "unset multiplot; set xrange [*:*]\n");
    /* 4: standardized residuals of the calibration split against N(0, 1);
     * the histogram is calib_normalized.csv */
    int ncoord = 3 * r->after[0].n;
    fprintf(f, "set output \"normalized.png\"\n"
               "set terminal pngcairo size 860,560 font \",11\" noenhanced\n"
               "set title \"Residual / tracker sigma after stage 2: calibration split, %d "
               "coordinates (%d beyond +-6)\\nreduced chi-square %.3f (%d residuals, %d "
               "parameters),\\nabout 1 when the model explains the data to the tracker's "
               "%.0f um + %.0f um/m\"\n"
               "set xlabel \"residual / sigma (no unit)\"; set ylabel \"density (1 / unit)\"\n"
               "set style fill transparent solid 0.45 border -1; set boxwidth %g\n"
               "set xrange [-6:6]; set yrange [0:*]; set samples 400; set key top right\n"
               "nd(x) = exp(-x * x / 2) / sqrt(2 * pi)\n"
               "plot \"calib_normalized.csv\" skip 1 using 1:2 with boxes lc rgb \"#3060a0\" "
               "title \"residual / sigma\", \\\n"
               "     nd(x) with lines lw 2 lc rgb \"#c04040\" title \"N(0, 1)\"\n",
            ncoord, zk__norm_hist(ps, l->n, NULL), r->chi2_red[1], r->m[1], r->p[1],
            r->sigma_const * 1e6, r->sigma_per_m * 1e6, ZK__NBIN_W);
}

/* DIR/NAME, or -1 when it does not fit. */
static int zk__path(char *out, size_t cap, const char *dir, const char *name)
{
    int n = snprintf(out, cap, "%s/%s", dir, name);
    return n < 0 || (size_t)n >= cap ? -1 : 0;
}

int zk_cal_plots(const char *dir, const char *gnuplot, const zk_cal_result_t *r,
                 const zk_cal_signoff_t *so, const zk_cal_pose_t *poses,
                 const zk_meas_list_t *l, char *msg, size_t cap)
{
    char path[4096];
    static const char *const files[4] = {"calib_residuals.csv", "calib_hist.csv",
                                         "calib_normalized.csv", "calib_plots.gp"};
    for (int i = 0; i < 4; i++) {
        if (zk__path(path, sizeof path, dir, files[i]))
            return zk_fail_msg(msg, cap, "--plots %s: path too long", dir);
        FILE *f = fopen(path, "w");
        if (!f)
            return zk_fail_msg(msg, cap, "--plots: %s: %s", path, strerror(errno));
        if (i == 0) zk__csv(f, poses, l);
        else if (i == 1) zk__hist(f, poses, l->n);
        else if (i == 2) zk__norm_hist(poses, l->n, f);
        else zk__script(f, r, so, poses, l);
        int bad = ferror(f);
        if (fclose(f) || bad)
            return zk_fail_msg(msg, cap, "--plots: %s: write failed", path);
    }
    fflush(NULL); /* nothing buffered twice in the child */
    pid_t pid = fork();
    if (pid < 0)
        return zk_fail_msg(msg, cap, "--plots: fork: %s", strerror(errno));
    if (pid == 0) {
        if (chdir(dir) == 0) execlp(gnuplot, gnuplot, files[3], (char *)NULL);
        _exit(127);
    }
    int st;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return zk_fail_msg(msg, cap, "--plots: waitpid: %s", strerror(errno));
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        return zk_fail_msg(msg, cap, "--plots: %s %s/%s failed (exit %d)", gnuplot, dir, files[3],
                           WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    for (int i = 0; zk_cal_plot_names[i]; i++) {
        FILE *f = zk__path(path, sizeof path, dir, zk_cal_plot_names[i]) ? NULL : fopen(path, "rb");
        long sz = -1;
        if (f && fseek(f, 0, SEEK_END) == 0) sz = ftell(f);
        if (f) fclose(f);
        if (sz <= 0)
            return zk_fail_msg(msg, cap, "--plots: gnuplot left no %s/%s", dir, zk_cal_plot_names[i]);
    }
    return 0;
}
