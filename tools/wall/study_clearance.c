/* tools/wall/study_clearance.c - the clearance report of `zk wall --obstacles`
 * (see study_clearance.h). */
#include "wall/study_clearance.h"

#include <math.h>
#include <string.h>

static const char *const zk__run_name[ZK_CLR_RUNS] = {"a", "b", "c"};

void zk_clr_track_spread(zk_workspace_t *ws, zk_response_t *scratch, double *spread, int *n_ok)
{
    int G = ws->plan.n_groups;
    double lo = INFINITY, hi = -INFINITY, t[ZK_MAX_GROUPS];
    *n_ok = 0;
    for (int d = 0; d < 2; d++)
        for (int j = 0; j < ZK_CLR_SPREAD_FRACTIONS; j++) {
            double f = (double)j / (ZK_CLR_SPREAD_FRACTIONS - 1);
            for (int g = 0; g < G; g++) {
                double fg = d && (g & 1) ? 1 - f : f;
                t[g] = ws->box[g].lo + fg * (ws->box[g].hi - ws->box[g].lo);
            }
            zk_response_at(ws, t, scratch);
            if (scratch->infeasible || !scratch->has_clearance || !isfinite(scratch->clearance)) continue;
            lo = fmin(lo, scratch->clearance);
            hi = fmax(hi, scratch->clearance);
            ++*n_ok;
        }
    *spread = *n_ok >= 2 ? hi - lo : NAN;
}

/* Per row (or the wall): the least clearances and the sums. */
typedef struct zk__agg_t {
    int n;
    double clr_b[ZK_CLR_RUNS], clr_o[ZK_CLR_RUNS], time_o[ZK_CLR_RUNS];
} zk__agg_t;

static double zk__min(int first, double acc, double v)
{
    return first ? v : fmin(acc, v); /* fmin skips a NaN */
}

static void zk__agg_add(zk__agg_t *a, const zk_clr_study_t *s, int k)
{
    for (int r = 0; r < ZK_CLR_RUNS; r++) {
        const zk_clr_cycle_t *c = &s->run[r][k];
        a->clr_b[r] = zk__min(!a->n, a->clr_b[r], c->clr_b);
        a->clr_o[r] = zk__min(!a->n, a->clr_o[r], c->clr_o);
        a->time_o[r] = (a->n ? a->time_o[r] : 0) + c->time_o;
    }
    a->n++;
}

static int zk__in_rows(const zk_clr_study_t *s, int k)
{
    return s->run[0][k].row >= s->row_lo && s->run[0][k].row <= s->row_hi;
}

/* " %8.4f" (a negative clearance as it is), or "-" where there is none
 * (no path in any cycle), never nan. */
static void zk__clr(FILE *out, double v)
{
    if (isfinite(v)) fprintf(out, " %8.4f", v);
    else fprintf(out, " %8s", "-");
}

static void zk__agg_line(FILE *out, const char *name, const zk__agg_t *a)
{
    fprintf(out, "%-6s", name);
    for (int r = 0; r < ZK_CLR_RUNS; r++) zk__clr(out, a->clr_b[r]), zk__clr(out, a->clr_o[r]);
    fprintf(out, " %9.2f %9.2f %+8.2f\n", a->time_o[1], a->time_o[2], a->time_o[1] - a->time_o[2]);
}

/* Cycle k's optimized chain has more clearance with the criterion (b)
 * than without it (c). */
static int zk__buys(const zk_clr_study_t *s, int k)
{
    return s->run[1][k].clr_o > s->run[2][k].clr_o + ZK_CLR_POSE_SET_TOL;
}

static int zk__pose_set(const zk_clr_cycle_t *c)
{
    return !isnan(c->spread) && c->spread < ZK_CLR_POSE_SET_TOL;
}

void zk_clr_report(FILE *out, const zk_clr_study_t *s)
{
    fprintf(out, "\nleast clearance [m] of the baseline (_b) and optimized (_o) chains against the same obstacles"
                 "\n(run a's paths measured afterwards), and run b's optimized time against run c's\n");
    fprintf(out, "%-6s %8s %8s %8s %8s %8s %8s %9s %9s %8s\n", "row", "a_clr_b", "a_clr_o", "b_clr_b", "b_clr_o",
            "c_clr_b", "c_clr_o", "b_time_o", "c_time_o", "b-c");
    zk__agg_t wall;
    memset(&wall, 0, sizeof wall);
    for (int row = s->row_lo; row <= s->row_hi; row++) {
        zk__agg_t a;
        memset(&a, 0, sizeof a);
        for (int k = 0; k < s->n; k++)
            if (s->run[0][k].row == row) zk__agg_add(&a, s, k);
        if (!a.n) continue;
        char name[8];
        snprintf(name, sizeof name, "%d", row);
        zk__agg_line(out, name, &a);
    }
    for (int k = 0; k < s->n; k++)
        if (zk__in_rows(s, k)) zk__agg_add(&wall, s, k);
    zk__agg_line(out, "wall", &wall);
    /* the per-row least is mostly one pose-set value: the mean says more */
    fprintf(out, "%-6s", "mean");
    for (int r = 0; r < ZK_CLR_RUNS; r++)
        for (int o = 0; o < 2; o++) {
            double sum = 0;
            int n = 0;
            for (int k = 0; k < s->n; k++) {
                double v = o ? s->run[r][k].clr_o : s->run[r][k].clr_b;
                if (zk__in_rows(s, k) && !isnan(v)) sum += v, n++;
            }
            zk__clr(out, n ? sum / n : NAN);
        }
    fprintf(out, "   (of the cycles' least clearance)\n");
    /* collisions: cycles whose least clearance is at or below 0 */
    for (int r = 0; r < ZK_CLR_RUNS; r++) {
        int nb = 0, no = 0;
        for (int k = 0; k < s->n; k++)
            if (zk__in_rows(s, k)) {
                nb += s->run[r][k].clr_b <= 0;
                no += s->run[r][k].clr_o <= 0;
            }
        fprintf(out, "run %s: %d baseline and %d optimized cycles at or below clearance 0 (touching or inside)\n",
                zk__run_name[r], nb, no);
    }
    /* pose-set cycles (run b's optimized requests), by link */
    int nps = 0, nmeas = 0, by_link[ZK_NLINKS + 1] = {0};
    for (int k = 0; k < s->n; k++) {
        const zk_clr_cycle_t *c = &s->run[1][k];
        if (!zk__in_rows(s, k) || isnan(c->spread)) continue;
        nmeas++;
        if (zk__pose_set(c)) {
            nps++;
            by_link[c->link_o >= 0 && c->link_o < ZK_NLINKS ? c->link_o : ZK_NLINKS]++;
        }
    }
    fprintf(out, "pose-set: %d of %d measured cycles' least clearance does not depend on the track (spread < 1e-9 m"
                 " over %d track vectors); at",
            nps, nmeas, 2 * ZK_CLR_SPREAD_FRACTIONS);
    for (int l = 0; l < ZK_NLINKS; l++) fprintf(out, " %s %d%s", zk_link_name(l), by_link[l], l + 1 < ZK_NLINKS ? "," : "\n");
    /* where the criterion buys clearance */
    int nbuy = 0;
    double gain = 0, dt = 0;
    for (int k = 0; k < s->n; k++)
        if (zk__in_rows(s, k) && zk__buys(s, k)) {
            nbuy++;
            gain += s->run[1][k].clr_o - s->run[2][k].clr_o;
            dt += s->run[1][k].time_o - s->run[2][k].time_o;
        }
    fprintf(out, "the criterion buys clearance in %d cycles (b's optimized least clearance above c's): %+.4f m in sum"
                 " (mean %+.4f m) for %+.2f s of time there\n",
            nbuy, gain, nbuy ? gain / nbuy : 0.0, dt);
    if (nbuy) {
        fprintf(out, "  cycle(row) gain_m time_s:");
        int shown = 0;
        for (int k = 0; k < s->n; k++)
            if (zk__in_rows(s, k) && zk__buys(s, k)) {
                if (shown && shown % 6 == 0) fprintf(out, "\n                           ");
                fprintf(out, " %d(%d) %+.4f %+.2f", s->run[1][k].cycle, s->run[1][k].row,
                        s->run[1][k].clr_o - s->run[2][k].clr_o, s->run[1][k].time_o - s->run[2][k].time_o);
                shown++;
            }
        fputc('\n', out);
    }
}

static void zk__num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "%.17g", v);
    else fprintf(f, "null");
}

void zk_clr_json(FILE *f, const zk_clr_study_t *s)
{
    fprintf(f, "\"clearance_cycles\": [");
    int first = 1;
    for (int k = 0; k < s->n; k++) {
        if (!zk__in_rows(s, k)) continue;
        fprintf(f, "%s\n  {\"cycle\": %d, \"row\": %d", first ? "" : ",", s->run[0][k].cycle, s->run[0][k].row);
        first = 0;
        for (int r = 0; r < ZK_CLR_RUNS; r++) {
            const zk_clr_cycle_t *c = &s->run[r][k];
            fprintf(f, ", \"%s\": {\"clearance_baseline\": ", zk__run_name[r]);
            zk__num(f, c->clr_b);
            fprintf(f, ", \"clearance_optimized\": ");
            zk__num(f, c->clr_o);
            fprintf(f, ", \"time_optimized\": %.17g, \"loss_optimized\": %.17g}", c->time_o, c->loss_o);
        }
        fprintf(f, ", \"track_spread\": ");
        zk__num(f, s->run[1][k].spread);
        fprintf(f, ", \"pose_set\": %s, \"criterion_buys\": %s}", zk__pose_set(&s->run[1][k]) ? "true" : "false",
                zk__buys(s, k) ? "true" : "false");
    }
    zk__agg_t wall;
    memset(&wall, 0, sizeof wall);
    int nps = 0, nbuy = 0;
    double dt = 0, gain = 0;
    for (int k = 0; k < s->n; k++)
        if (zk__in_rows(s, k)) {
            zk__agg_add(&wall, s, k);
            nps += zk__pose_set(&s->run[1][k]);
            if (zk__buys(s, k)) {
                nbuy++;
                gain += s->run[1][k].clr_o - s->run[2][k].clr_o;
                dt += s->run[1][k].time_o - s->run[2][k].time_o;
            }
        }
    fprintf(f, "],\n \"clearance_total\": {");
    for (int r = 0; r < ZK_CLR_RUNS; r++) {
        fprintf(f, "%s\"%s\": {\"clearance_baseline\": ", r ? ", " : "", zk__run_name[r]);
        zk__num(f, wall.clr_b[r]);
        fprintf(f, ", \"clearance_optimized\": ");
        zk__num(f, wall.clr_o[r]);
        fprintf(f, ", \"time_optimized\": %.17g}", wall.time_o[r]);
    }
    fprintf(f, ", \"pose_set_cycles\": %d, \"criterion_buys_cycles\": %d, \"criterion_buys_m\": %.17g, "
               "\"criterion_buys_time_s\": %.17g}",
            nps, nbuy, gain, dt);
}

void zk_clr_csv(FILE *f, const zk_clr_study_t *s)
{
    fprintf(f, "cycle,row,run,clearance_baseline,clearance_optimized,time_baseline,time_optimized,link,obstacle,"
               "track_spread\n");
    for (int r = 0; r < ZK_CLR_RUNS; r++)
        for (int k = 0; k < s->n; k++) {
            const zk_clr_cycle_t *c = &s->run[r][k];
            fprintf(f, "%d,%d,%s,%.9f,%.9f,%.6f,%.6f,%s,%d,%.3g\n", c->cycle, c->row, zk__run_name[r], c->clr_b,
                    c->clr_o, c->time_b, c->time_o, c->link_o >= 0 ? zk_link_name(c->link_o) : "-", c->obstacle_o,
                    c->spread);
        }
}
