/* tools/common/json_io.c - JSON <-> zk_request_t / zk_response_t (see json_io.h). */
#include "common/json_io.h"

#include <errno.h>
#include <stdarg.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static zk_status zk__err(char *msg, size_t cap, zk_status st, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static zk_status zk__err(char *msg, size_t cap, zk_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, cap, fmt, ap);
    va_end(ap);
    return st;
}

/* Reads a JSON array of exactly `want` numbers (want < 0: up to -want,
 * count in *got). */
static zk_status zk__numbers(json_t *v, const char *name, double *out, int want, int *got,
                             char *msg, size_t cap)
{
    if (!json_is_array(v))
        return zk__err(msg, cap, ZK_EPARSE, "%s: not an array", name);
    long n = (long)json_array_size(v);
    if (want >= 0 && n != want)
        return zk__err(msg, cap, ZK_ESIZE, "%s: %ld values, want %d", name, n, want);
    if (want < 0 && n > -want)
        return zk__err(msg, cap, ZK_ESIZE, "%s: %ld values exceed the maximum %d", name, n,
                       -want);
    for (long i = 0; i < n; i++) {
        json_t *e = json_array_get(v, (size_t)i);
        if (!json_is_number(e))
            return zk__err(msg, cap, ZK_EPARSE, "%s[%ld]: not a number", name, i);
        out[i] = json_number_value(e);
    }
    if (got) *got = (int)n;
    return ZK_OK;
}

/* v must be an array of at most max entries; *n gets its size. */
static zk_status zk__array(json_t *v, const char *name, long max, const char *what, long *n,
                           char *msg, size_t cap)
{
    if (!json_is_array(v)) return zk__err(msg, cap, ZK_EPARSE, "%s: not an array", name);
    *n = (long)json_array_size(v);
    if (*n > max)
        return zk__err(msg, cap, ZK_ESIZE, "%s: %ld %s exceed the maximum %ld", name, *n, what, max);
    return ZK_OK;
}

static zk_status zk__int(json_t *v, const char *name, int *out, char *msg, size_t cap)
{
    if (!json_is_integer(v))
        return zk__err(msg, cap, ZK_EPARSE, "%s: not an integer", name);
    json_int_t x = json_integer_value(v);
    if (x < -1000000000 || x > 1000000000)
        return zk__err(msg, cap, ZK_ERANGE, "%s: %ld is out of range", name, (long)x);
    *out = (int)x;
    return ZK_OK;
}

static zk_status zk__real(json_t *v, const char *name, double *out, char *msg, size_t cap)
{
    if (!json_is_number(v)) return zk__err(msg, cap, ZK_EPARSE, "%s: not a number", name);
    *out = json_number_value(v);
    return ZK_OK;
}

zk_status zk_json_read_request(const char *text, size_t len, const zk_model_t *m,
                               zk_request_t *req, char *msg, size_t cap)
{
    json_error_t je;
    zk_request_defaults(req, m);
    json_t *root = json_loadb(text, len, JSON_REJECT_DUPLICATES, &je);
    if (!root) {
        snprintf(msg, cap, "JSON line %d column %d: %s", je.line, je.column, je.text);
        return ZK_EPARSE;
    }
    zk_status st = ZK_OK;
    if (!json_is_object(root)) {
        st = zk__err(msg, cap, ZK_EPARSE, "request: not a JSON object");
        goto done;
    }
    const char *key;
    json_t *v;
    int have_poses = 0, have_groups = 0;
    json_object_foreach(root, key, v)
    {
        if (strcmp(key, "poses") == 0) {
            have_poses = 1;
            long n;
            if ((st = zk__array(v, key, ZK_MAX_POSES, "poses", &n, msg, cap))) goto done;
            for (long i = 0; i < n; i++) {
                char name[48];
                double x[7];
                snprintf(name, sizeof name, "poses[%ld]", i);
                json_t *e = json_array_get(v, (size_t)i);
                if (json_is_null(e)) {
                    /* the start as joints: its pose is the model's FK of
                     * start_extaxis and joint_state_seed (validation) */
                    if (i > 0) {
                        st = zk__err(msg, cap, ZK_EPARSE, "%s: null (only poses[0], the start, may be null)", name);
                        goto done;
                    }
                    memset(&req->poses[0], 0, sizeof req->poses[0]);
                    req->start_from_joints = 1;
                    continue;
                }
                if ((st = zk__numbers(e, name, x, 7, NULL, msg, cap))) goto done;
                memcpy(req->poses[i].p, x, sizeof req->poses[i].p);
                memcpy(req->poses[i].q, x + 3, sizeof req->poses[i].q);
            }
            req->n_poses = (int)n;
        } else if (strcmp(key, "group_sizes") == 0) {
            have_groups = 1;
            long n;
            if ((st = zk__array(v, key, ZK_MAX_GROUPS, "groups", &n, msg, cap))) goto done;
            for (long i = 0; i < n; i++) {
                char name[48];
                snprintf(name, sizeof name, "group_sizes[%ld]", i);
                if ((st = zk__int(json_array_get(v, (size_t)i), name, &req->group_sizes[i], msg, cap))) goto done;
            }
            req->n_groups = (int)n;
        } else if (strcmp(key, "lin_interpolation") == 0) {
            long n;
            if ((st = zk__array(v, key, ZK_MAX_GROUPS, "entries", &n, msg, cap))) goto done;
            for (long i = 0; i < n; i++) {
                json_t *e = json_array_get(v, (size_t)i);
                if (!json_is_boolean(e)) {
                    st = zk__err(msg, cap, ZK_EPARSE, "lin_interpolation[%ld]: not true or false", i);
                    goto done;
                }
                req->lin_interpolation[i] = json_is_true(e);
            }
            req->n_lin = (int)n;
        } else if (strcmp(key, "configuration") == 0) {
            long n;
            if ((st = zk__array(v, key, ZK_MAX_POSES, "entries", &n, msg, cap))) goto done;
            for (long i = 0; i < n; i++) {
                json_t *e = json_array_get(v, (size_t)i);
                const char *s = json_string_value(e);
                if (!s || strlen(s) != 1) {
                    snprintf(msg, cap, "configuration[%ld]: not \"U\", \"D\" or \"-\"", i);
                    st = ZK_EPARSE;
                    goto done;
                }
                req->config[i] = s[0];
            }
            req->n_config = (int)n;
        } else if (strcmp(key, "start_extaxis") == 0) {
            if ((st = zk__real(v, key, &req->start_extaxis, msg, cap))) goto done;
        } else if (strcmp(key, "joint_state_seed") == 0) {
            if (json_is_null(v)) continue;
            if ((st = zk__numbers(v, key, req->seed, ZK_NARM, NULL, msg, cap))) goto done;
            req->has_seed = 1;
        } else if (strcmp(key, "criteria_coefficients") == 0) {
            /* 5 or 6: without the sixth (clearance, SPEC 10.3) it stays 1 */
            long n = json_is_array(v) ? (long)json_array_size(v) : 0;
            if (json_is_array(v) && n != ZK_NCRIT_BASE && n != ZK_NCRIT) {
                st = zk__err(msg, cap, ZK_ESIZE, "%s: %ld values, want %d or %d", key, n, ZK_NCRIT_BASE, ZK_NCRIT);
                goto done;
            }
            if ((st = zk__numbers(v, key, req->weights, (int)n, NULL, msg, cap))) goto done;
        } else if (strcmp(key, "obstacles") == 0) {
            long n;
            if ((st = zk__array(v, key, ZK_MAX_OBSTACLES, "obstacles", &n, msg, cap))) goto done;
            for (long i = 0; i < n; i++) {
                char name[48];
                double x[10];
                snprintf(name, sizeof name, "obstacles[%ld]", i);
                if ((st = zk__numbers(json_array_get(v, (size_t)i), name, x, 10, NULL, msg, cap))) goto done;
                zk_obstacle_t *o = &req->obstacles[i];
                memcpy(o->c, x, sizeof o->c);
                memcpy(o->h, x + 3, sizeof o->h);
                memcpy(o->q, x + 6, sizeof o->q);
            }
            req->n_obstacles = (int)n;
        } else if (strcmp(key, "clearance_margin") == 0) {
            if ((st = zk__real(v, key, &req->clearance_margin, msg, cap))) goto done;
        } else if (strcmp(key, "max_joint_speeds") == 0) {
            if ((st = zk__numbers(v, key, req->speeds, ZK_NJ, NULL, msg, cap))) goto done;
        } else if (strcmp(key, "max_feval") == 0) {
            if ((st = zk__int(v, key, &req->max_feval, msg, cap))) goto done;
        } else if (strcmp(key, "interpolation_points") == 0) {
            if ((st = zk__int(v, key, &req->interpolation_points, msg, cap))) goto done;
        } else if (strcmp(key, "time_limit_s") == 0) {
            if ((st = zk__real(v, key, &req->time_limit_s, msg, cap))) goto done;
        } else if (strcmp(key, "extaxis_bounds") == 0) {
            if (json_is_null(v)) continue;
            if ((st = zk__numbers(v, key, req->bounds, 2, NULL, msg, cap))) goto done;
            req->has_bounds = 1;
        } else if (strcmp(key, "cond_mode") == 0) {
            const char *s = json_string_value(v);
            if (s && strcmp(s, "rows") == 0) req->cond_mode = ZK_COND_ROWS;
            else if (s && strcmp(s, "wrist") == 0) req->cond_mode = ZK_COND_WRIST;
            else { st = zk__err(msg, cap, ZK_EPARSE, "cond_mode: not \"rows\" or \"wrist\""); goto done; }
        } else if (strcmp(key, "exact_intervals") == 0) {
            if (!json_is_boolean(v)) { st = zk__err(msg, cap, ZK_EPARSE, "exact_intervals: not true or false"); goto done; }
            req->exact_intervals = json_is_true(v);
        } else if (strcmp(key, "time_model") == 0) { /* SPEC 13 */
            const char *s = json_string_value(v);
            if (s && strcmp(s, "velocity") == 0) req->time_model = ZK_TIME_VELOCITY;
            else if (s && strcmp(s, "accel") == 0) req->time_model = ZK_TIME_ACCEL;
            else { st = zk__err(msg, cap, ZK_EPARSE, "time_model: not \"velocity\" or \"accel\""); goto done; }
        } else if (strcmp(key, "accel_factor") == 0) {
            if ((st = zk__real(v, key, &req->accel_factor, msg, cap))) goto done;
        } else {
            snprintf(msg, cap, "unknown field '%s'", key);
            st = ZK_EPARSE;
            goto done;
        }
    }
    if (!have_poses) { st = zk__err(msg, cap, ZK_EPARSE, "poses: missing"); goto done; }
    if (!have_groups) { st = zk__err(msg, cap, ZK_EPARSE, "group_sizes: missing"); goto done; }
    /* lin_interpolation defaults to true for every group when absent */
    if (req->n_lin == 0 && !json_object_get(root, "lin_interpolation")) {
        req->n_lin = req->n_groups;
        for (int g = 0; g < req->n_groups; g++) req->lin_interpolation[g] = 1;
    }
done:
    json_decref(root);
    return st;
}


static json_t *zk__num(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static json_t *zk__arr(const double *v, int n)
{
    json_t *a = json_array();
    for (int i = 0; i < n; i++) json_array_append_new(a, zk__num(v[i]));
    return a;
}

/* The message as valid UTF-8 (jansson refuses anything else, and the key
 * would silently go missing). The library cuts its messages between
 * characters, but the tools' own (snprintf into ZK_MSG_MAX, e.g. a JSON
 * decoding error quoting the request) may split one. Such a tail is
 * dropped; if the text is still not UTF-8, every non-ASCII byte becomes
 * '?'. */
static json_t *zk__utf8_string(const char *s)
{
    json_t *j = json_string(s);
    if (j) return j;
    char buf[ZK_MSG_MAX];
    snprintf(buf, sizeof buf, "%s", s);
    size_t n = strlen(buf);
    while (n > 0 && ((unsigned char)buf[n - 1] & 0xC0) == 0x80) n--; /* continuation bytes */
    if (n > 0 && (unsigned char)buf[n - 1] >= 0xC0) n--;              /* and their lead byte */
    buf[n] = '\0';
    if ((j = json_string(buf))) return j;
    for (size_t i = 0; i < n; i++)
        if ((unsigned char)buf[i] >= 0x80) buf[i] = '?';
    return json_string(buf);
}

char *zk_json_response(const zk_response_t *r)
{
    json_t *o = json_object();
    json_object_set_new(o, "minimization_status", json_boolean(r->converged));
    json_object_set_new(o, "status", json_string(zk_result_name(r->status)));
    json_object_set_new(o, "status_message", zk__utf8_string(r->message));
    json_object_set_new(o, "solutions", zk__arr(r->solutions, r->status < 0 && !r->n_path ? 0 : r->n_groups));
    json_object_set_new(o, "loss", zk__num(r->loss));
    /* six criteria with obstacles, the five of SPEC 3 without (SPEC 10.3) */
    json_object_set_new(o, "criteria", zk__arr(r->criteria, r->has_clearance ? ZK_NCRIT : ZK_NCRIT_BASE));
    json_object_set_new(o, "fevals", json_integer(r->fevals));
    json_object_set_new(o, "elapsed_s", zk__num(r->elapsed_s));
    json_t *iv = json_array();
    for (int g = 0; g < r->n_groups; g++) json_array_append_new(iv, zk__arr(r->intervals[g], 2));
    json_object_set_new(o, "intervals", iv);
    json_object_set_new(o, "infeasible", json_integer(r->infeasible));
    json_t *jp = json_array();
    for (int k = 0; k < r->n_path; k++) json_array_append_new(jp, zk__arr(r->path[k], ZK_NJ));
    json_object_set_new(o, "joint_path", jp);
    /* one [kind, group, index] per path point: ["start", -1, 0],
     * ["entry", g, j] (entry point j = 1..n of group g), ["pose", g, i] */
    json_t *pl = json_array();
    for (int k = 0; k < r->n_path; k++) {
        int g = r->path_group[k], i = r->path_pose[k];
        const char *kind = g < 0 ? "start" : i < 0 ? "entry" : "pose";
        json_array_append_new(pl, json_pack("[sii]", kind, g, i < 0 ? -i : i));
    }
    json_object_set_new(o, "path_labels", pl);
    /* last, so that an answer without obstacles reads as before up to them;
     * clearance_at null also when no configuration was checked (no link) */
    json_object_set_new(o, "clearance", r->has_clearance ? zk__num(r->clearance) : json_null());
    json_t *at = json_null();
    if (r->has_clearance && r->clearance_link >= 0)
        at = json_pack("{sisisssi}", "point", r->clearance_point, "joint_move", r->clearance_joint_move,
                       "link", zk_link_name(r->clearance_link), "obstacle", r->clearance_obstacle);
    json_object_set_new(o, "clearance_at", at);
    char *s = json_dumps(o, JSON_COMPACT | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
    json_decref(o);
    return s;
}

char *zk_json_request(const zk_request_t *r)
{
    json_t *o = json_object();
    json_t *ps = json_array();
    for (int i = 0; i < r->n_poses; i++) {
        if (i == 0 && r->start_from_joints) { /* the start as joints */
            json_array_append_new(ps, json_null());
            continue;
        }
        double x[7];
        memcpy(x, r->poses[i].p, sizeof r->poses[i].p);
        memcpy(x + 3, r->poses[i].q, sizeof r->poses[i].q);
        json_array_append_new(ps, zk__arr(x, 7));
    }
    json_object_set_new(o, "poses", ps);
    json_t *gs = json_array(), *li = json_array(), *cf = json_array();
    for (int g = 0; g < r->n_groups; g++) json_array_append_new(gs, json_integer(r->group_sizes[g]));
    for (int g = 0; g < r->n_lin; g++) json_array_append_new(li, json_boolean(r->lin_interpolation[g]));
    for (int i = 0; i < r->n_config; i++) {
        char s[2] = {r->config[i], 0};
        json_array_append_new(cf, json_string(s));
    }
    json_object_set_new(o, "group_sizes", gs);
    json_object_set_new(o, "lin_interpolation", li);
    json_object_set_new(o, "start_extaxis", json_real(r->start_extaxis));
    if (r->n_config) json_object_set_new(o, "configuration", cf);
    else json_decref(cf);
    if (r->has_seed) json_object_set_new(o, "joint_state_seed", zk__arr(r->seed, ZK_NARM));
    int nw = r->n_obstacles > 0 || r->weights[ZK_CRIT_CLEARANCE] != 1 ? ZK_NCRIT : ZK_NCRIT_BASE;
    json_object_set_new(o, "criteria_coefficients", zk__arr(r->weights, nw));
    json_object_set_new(o, "max_joint_speeds", zk__arr(r->speeds, ZK_NJ));
    json_object_set_new(o, "max_feval", json_integer(r->max_feval));
    json_object_set_new(o, "interpolation_points", json_integer(r->interpolation_points));
    json_object_set_new(o, "time_limit_s", json_real(r->time_limit_s));
    if (r->has_bounds) json_object_set_new(o, "extaxis_bounds", zk__arr(r->bounds, 2));
    if (r->cond_mode == ZK_COND_WRIST) json_object_set_new(o, "cond_mode", json_string("wrist"));
    if (r->exact_intervals) json_object_set_new(o, "exact_intervals", json_true());
    if (r->n_obstacles) {
        json_t *ob = json_array();
        for (int i = 0; i < r->n_obstacles; i++) {
            const zk_obstacle_t *b = &r->obstacles[i];
            double x[10] = {b->c[0], b->c[1], b->c[2], b->h[0], b->h[1], b->h[2],
                            b->q[0], b->q[1], b->q[2], b->q[3]};
            json_array_append_new(ob, zk__arr(x, 10));
        }
        json_object_set_new(o, "obstacles", ob);
    }
    if (r->clearance_margin != 0) json_object_set_new(o, "clearance_margin", json_real(r->clearance_margin));
    /* SPEC 13's keys only when not the default: every earlier file stays */
    if (r->time_model == ZK_TIME_ACCEL) json_object_set_new(o, "time_model", json_string("accel"));
    if (r->accel_factor != 0) json_object_set_new(o, "accel_factor", json_real(r->accel_factor));
    char *s = json_dumps(o, JSON_INDENT(1) | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
    json_decref(o);
    return s;
}
