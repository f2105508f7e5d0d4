/* tools/calib/calib_report.c - the calibration report: text tables for people,
 * JSON (jansson) for programs (the shape of `zk calibrate --report`). */
#include "calib/calib.h"

#include <jansson.h>
#include <math.h>
#include <string.h>

static json_t *zk__num(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static json_t *zk__stats(const zk_cal_stats_t *s)
{
    json_t *o = json_object();
    json_object_set_new(o, "mean", zk__num(s->mean));
    json_object_set_new(o, "max", zk__num(s->max));
    json_object_set_new(o, "s34", zk__num(s->s34));
    json_object_set_new(o, "n", json_integer(s->n));
    return o;
}

char *zk_cal_report_json(const zk_cal_result_t *r)
{
    json_t *o = json_object(), *d = json_object(), *sp = json_object();
    json_object_set_new(o, "kept", json_integer(r->filter.kept));
    json_object_set_new(d, "missing", json_integer(r->filter.missing));
    json_object_set_new(d, "distance", json_integer(r->filter.distance));
    json_object_set_new(o, "dropped", d);
    static const char *const split[2] = {"cal", "val"};
    for (int i = 0; i < 2; i++) {
        json_t *s = json_object();
        json_object_set_new(s, "before", zk__stats(&r->before[i]));
        json_object_set_new(s, "after", zk__stats(&r->after[i]));
        json_object_set_new(sp, split[i], s);
    }
    json_object_set_new(o, "splits", sp);
    json_t *ps = json_array(), *un = json_array();
    for (int j = 0; j < r->nparams; j++) {
        const zk_cal_param_t *p = &r->param[j];
        json_t *e = json_object();
        json_object_set_new(e, "name", json_string(p->name));
        json_object_set_new(e, "value", zk__num(p->value));
        json_object_set_new(e, "sigma", p->identifiable && !p->fixed ? zk__num(p->sigma) : json_null());
        json_object_set_new(e, "identifiable", json_boolean(p->identifiable));
        json_object_set_new(e, "stage", json_integer(p->stage));
        if (!p->fixed) json_object_set_new(e, "independence", json_real(p->independence));
        if (p->fixed) json_object_set_new(e, "fixed", json_true());
        if (!p->identifiable) {
            json_object_set_new(e, "confounded_with", json_string(p->confounded));
            json_array_append_new(un, json_string(p->name));
        }
        json_array_append_new(ps, e);
    }
    json_object_set_new(o, "parameters", ps);
    json_object_set_new(o, "unidentifiable", un);
    json_t *it = json_array();
    json_array_append_new(it, json_integer(r->iterations[0]));
    json_array_append_new(it, json_integer(r->iterations[1]));
    json_object_set_new(o, "iterations", it);
    json_object_set_new(o, "converged", json_pack("[bb]", r->converged[0], r->converged[1]));
    json_object_set_new(o, "tracker_position_world", json_pack("[fff]", r->tracker_w_initial[0],
                        r->tracker_w_initial[1], r->tracker_w_initial[2]));
    json_object_set_new(o, "median_distances", json_pack("[fff]", r->filter.median[0],
                                                         r->filter.median[1], r->filter.median[2]));
    char *text = json_dumps(o, JSON_INDENT(1) | JSON_REAL_PRECISION(17));
    json_decref(o);
    return text;
}

/* mm with 3 decimals, or "-" */
static void zk__mm(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, " %9.3f", v * 1e3);
    else fprintf(f, " %9s", "-");
}

void zk_cal_report_print(FILE *f, const zk_cal_result_t *r)
{
    fprintf(f, "poses kept %d, dropped: missing reflector %d, distance %d\n", r->filter.kept,
            r->filter.missing, r->filter.distance);
    fprintf(f, "\nposition error (mm)     n      mean       max    3.4sig\n");
    static const char *const split[2] = {"cal", "val"};
    for (int i = 0; i < 2; i++)
        for (int a = 0; a < 2; a++) {
            const zk_cal_stats_t *s = a ? &r->after[i] : &r->before[i];
            fprintf(f, "%s %-6s (stage %d) %5d", split[i], a ? "after" : "before", a + 1, s->n);
            zk__mm(f, s->mean);
            zk__mm(f, s->max);
            zk__mm(f, s->s34);
            fputc('\n', f);
        }
    fprintf(f, "\n%-28s %16s %12s %7s  %s\n", "parameter", "value", "sigma", "indep", "note");
    for (int j = 0; j < r->nparams; j++) {
        const zk_cal_param_t *p = &r->param[j];
        int lin = strstr(p->name, "dtheta") == NULL && strstr(p->name, "alpha") == NULL &&
                  strstr(p->name, "beta") == NULL && strncmp(p->name, "tracker.r", 9) != 0;
        const char *unit = lin ? "mm" : "mrad";
        fprintf(f, "%-28s %13.6f %-2s", p->name, p->value * 1e3, unit);
        if (p->fixed) fprintf(f, " %12s %7s  reference (defines track zero)\n", "-", "-");
        else if (!p->identifiable)
            fprintf(f, " %12s %7.1e  UNIDENTIFIABLE, not estimated: confounded with %s\n", "-",
                    p->independence, p->confounded);
        else fprintf(f, " %12.6f %7.3f\n", p->sigma * 1e3, p->independence);
    }
    fprintf(f, "\n(values in mm or mrad; tracker.r* is the rotation vector of the tracker-world "
               "rotation; iterations %d + %d)\n", r->iterations[0], r->iterations[1]);
}
