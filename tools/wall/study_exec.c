/* tools/wall/study_exec.c - `zk wall --accel K`: the executed time of SPEC
 * 13 per cycle from the library's zk_exec_time, and its columns and JSON
 * members (see study_exec.h). */
#include "wall/study_exec.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int zk_exec_cycle(const zk_model_t *m, const zk_request_t *r, const double (*path)[ZK_NJ], int n_path,
                  double k, double *time, char *msg, size_t msglen)
{
    /* the plan is large (its obstacles): one per process */
    static zk_path_plan_t *plan;
    static unsigned char ok[ZK_MAX_PATH];
    if (!plan) {
        plan = malloc(sizeof *plan);
        if (!plan) {
            snprintf(msg, msglen, "out of memory");
            return -1;
        }
        memset(ok, 1, sizeof ok);
    }
    double acc[ZK_NJ];
    if (zk_exec_accel(m, r->speeds, k, acc, msg, msglen)) return -1;
    if (zk_path_plan(m, r, plan, msg, msglen)) return -1;
    if (plan->n != n_path) {
        snprintf(msg, msglen, "the path has %d points, its request's plan %d", n_path, plan->n);
        return -1;
    }
    if (zk_exec_time(path, ok, plan->pose, n_path, r->speeds, acc, time)) {
        snprintf(msg, msglen, "the executed time failed (speeds or accelerations)");
        return -1;
    }
    return 0;
}

void zk_exec_header(FILE *out) { fprintf(out, " %8s %8s %8s", "exec_b", "exec_o", "change"); }

void zk_exec_row(FILE *out, double b, double o)
{
    double d = 100 * (o - b) / b;
    if (isfinite(d)) fprintf(out, " %8.2f %8.2f %+7.1f%%", b, o, d);
    else fprintf(out, " %8.2f %8.2f %8s", b, o, "-");
}

static void zk__key(FILE *f, const char *key, double v)
{
    fprintf(f, ", \"%s\": ", key);
    if (isfinite(v)) fprintf(f, "%.17g", v);
    else fputs("null", f);
}

void zk_exec_json_cycle(FILE *f, double b, double o)
{
    zk__key(f, "exec_time_baseline", b);
    zk__key(f, "exec_time_optimized", o);
}

void zk_exec_json_total(FILE *f, double k, double b, double o)
{
    zk__key(f, "accel_factor", k);
    zk_exec_json_cycle(f, b, o);
}
