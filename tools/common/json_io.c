/* tools/common/json_io.c - JSON <-> zk_request_t / zk_response_t (see json_io.h). */
#include "common/json_io.h"
#include "common/json_util.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One request being read: where it goes and the message. */
typedef struct zk__rq_t {
    zk_request_t *req;
    char *msg;
    size_t cap;
} zk__rq_t;

/* The readers' fault (json_util.h) as the request's status. */
static zk_status zk__status(int rc)
{
    return rc == 0 ? ZK_OK : rc == -ZK_JF_SIZE ? ZK_ESIZE : rc == -ZK_JF_RANGE ? ZK_ERANGE : ZK_EPARSE;
}

static int zk__int(zk__rq_t *c, json_t *v, const char *name, int *out)
{
    return zk_jint(v, name, -ZK_JINT_LIM, ZK_JINT_LIM, out, c->msg, c->cap);
}

/* An array of at most max entries (what: "poses"), each read by elem
 * under its path key[i]; *count its size once all are read. */
typedef int (*zk__rq_elem)(zk__rq_t *c, json_t *e, const char *name, long i);
static int zk__rq_list(zk__rq_t *c, json_t *v, const char *key, long max, const char *what, zk__rq_elem elem,
                       int *count)
{
    long n;
    int rc = zk_jarray(v, key, max, what, &n, c->msg, c->cap);
    for (long i = 0; !rc && i < n; i++) {
        char name[48];
        snprintf(name, sizeof name, "%s[%ld]", key, i);
        rc = elem(c, json_array_get(v, (size_t)i), name, i);
    }
    if (!rc) *count = (int)n;
    return rc;
}

/* poses: [x, y, z, qw, qx, qy, qz] each; poses[0] null is the start as
 * joints (its pose is the model's FK of start_extaxis and joint_state_seed,
 * by validation). */
static int zk__rq_pose(zk__rq_t *c, json_t *e, const char *name, long i)
{
    double x[7];
    if (json_is_null(e) && i > 0)
        return zk_jwant(c->msg, c->cap, name, "an array of 7 numbers (only poses[0], the start, may be null)");
    if (json_is_null(e)) {
        memset(&c->req->poses[0], 0, sizeof c->req->poses[0]);
        c->req->start_from_joints = 1;
        return 0;
    }
    int rc = zk_jnums(e, name, x, 7, c->msg, c->cap);
    if (rc) return rc;
    memcpy(c->req->poses[i].p, x, sizeof c->req->poses[i].p);
    memcpy(c->req->poses[i].q, x + 3, sizeof c->req->poses[i].q);
    return 0;
}

static int zk__rq_poses(zk__rq_t *c, json_t *v, const char *key)
{
    return zk__rq_list(c, v, key, ZK_MAX_POSES, "poses", zk__rq_pose, &c->req->n_poses);
}

static int zk__rq_group(zk__rq_t *c, json_t *e, const char *name, long i)
{
    return zk__int(c, e, name, &c->req->group_sizes[i]);
}

static int zk__rq_groups(zk__rq_t *c, json_t *v, const char *key)
{
    return zk__rq_list(c, v, key, ZK_MAX_GROUPS, "groups", zk__rq_group, &c->req->n_groups);
}

static int zk__rq_lin1(zk__rq_t *c, json_t *e, const char *name, long i)
{
    return zk_jbool(e, name, &c->req->lin_interpolation[i], c->msg, c->cap);
}

static int zk__rq_lin(zk__rq_t *c, json_t *v, const char *key)
{
    return zk__rq_list(c, v, key, ZK_MAX_GROUPS, "entries", zk__rq_lin1, &c->req->n_lin);
}

/* configuration: one letter each (validation says which letters). */
static int zk__rq_letter(zk__rq_t *c, json_t *e, const char *name, long i)
{
    const char *s = json_string_value(e);
    if (!s || strlen(s) != 1) return zk_jwant(c->msg, c->cap, name, "\"U\", \"D\" or \"-\"");
    c->req->config[i] = s[0];
    return 0;
}

static int zk__rq_config(zk__rq_t *c, json_t *v, const char *key)
{
    return zk__rq_list(c, v, key, ZK_MAX_POSES, "entries", zk__rq_letter, &c->req->n_config);
}

static int zk__rq_seed(zk__rq_t *c, json_t *v, const char *key)
{
    if (json_is_null(v)) return 0;
    int rc = zk_jnums(v, key, c->req->seed, ZK_NARM, c->msg, c->cap);
    if (!rc) c->req->has_seed = 1;
    return rc;
}

/* 5 or 6: without the sixth (clearance, SPEC 10.3) it stays 1 */
static int zk__rq_weights(zk__rq_t *c, json_t *v, const char *key)
{
    return zk_jnums_in(v, key, c->req->weights, ZK_NCRIT_BASE, ZK_NCRIT, NULL, c->msg, c->cap);
}

/* obstacles: [cx, cy, cz, hx, hy, hz, qw, qx, qy, qz] each */
static int zk__rq_obstacles(zk__rq_t *c, json_t *v, const char *key)
{
    long n;
    int rc = zk_jarray(v, key, ZK_MAX_OBSTACLES, "obstacles", &n, c->msg, c->cap);
    for (long i = 0; !rc && i < n; i++) {
        char name[48];
        double x[10];
        snprintf(name, sizeof name, "obstacles[%ld]", i);
        if ((rc = zk_jnums(json_array_get(v, (size_t)i), name, x, 10, c->msg, c->cap))) return rc;
        zk_obstacle_t *o = &c->req->obstacles[i];
        memcpy(o->c, x, sizeof o->c);
        memcpy(o->h, x + 3, sizeof o->h);
        memcpy(o->q, x + 6, sizeof o->q);
    }
    if (!rc) c->req->n_obstacles = (int)n;
    return rc;
}

static int zk__rq_speeds(zk__rq_t *c, json_t *v, const char *key)
{
    return zk_jnums(v, key, c->req->speeds, ZK_NJ, c->msg, c->cap);
}

static int zk__rq_bounds(zk__rq_t *c, json_t *v, const char *key)
{
    if (json_is_null(v)) return 0;
    int rc = zk_jnums(v, key, c->req->bounds, 2, c->msg, c->cap);
    if (!rc) c->req->has_bounds = 1;
    return rc;
}

static int zk__rq_scalar(zk__rq_t *c, json_t *v, const char *key)
{
    zk_request_t *r = c->req;
    if (!strcmp(key, "max_feval")) return zk__int(c, v, key, &r->max_feval);
    if (!strcmp(key, "interpolation_points")) return zk__int(c, v, key, &r->interpolation_points);
    if (!strcmp(key, "exact_intervals")) return zk_jbool(v, key, &r->exact_intervals, c->msg, c->cap);
    double *x = !strcmp(key, "start_extaxis")      ? &r->start_extaxis
                : !strcmp(key, "clearance_margin") ? &r->clearance_margin
                : !strcmp(key, "time_limit_s")     ? &r->time_limit_s
                                                   : &r->accel_factor;
    return zk_jnumber(v, key, x, c->msg, c->cap);
}

/* cond_mode and time_model (SPEC 13): one of two words each */
static int zk__rq_word(zk__rq_t *c, json_t *v, const char *key)
{
    int cond = strcmp(key, "cond_mode") == 0;
    const char *s = json_string_value(v), *w0 = cond ? "rows" : "velocity", *w1 = cond ? "wrist" : "accel";
    int which = s && !strcmp(s, w0) ? 0 : s && !strcmp(s, w1) ? 1 : -1;
    if (which < 0) return zk_jwant(c->msg, c->cap, key, "\"%s\" or \"%s\"", w0, w1);
    if (cond) c->req->cond_mode = which ? ZK_COND_WRIST : ZK_COND_ROWS;
    else c->req->time_model = which ? ZK_TIME_ACCEL : ZK_TIME_VELOCITY;
    return 0;
}

typedef int (*zk__rq_fn)(zk__rq_t *c, json_t *v, const char *key);

/* Every field of SPEC 6.2 and its reader. */
static const struct {
    const char *key;
    zk__rq_fn read;
} zk__rq_fields[] = {
    {"poses", zk__rq_poses},
    {"group_sizes", zk__rq_groups},
    {"lin_interpolation", zk__rq_lin},
    {"configuration", zk__rq_config},
    {"start_extaxis", zk__rq_scalar},
    {"joint_state_seed", zk__rq_seed},
    {"criteria_coefficients", zk__rq_weights},
    {"obstacles", zk__rq_obstacles},
    {"clearance_margin", zk__rq_scalar},
    {"max_joint_speeds", zk__rq_speeds},
    {"max_feval", zk__rq_scalar},
    {"interpolation_points", zk__rq_scalar},
    {"time_limit_s", zk__rq_scalar},
    {"extaxis_bounds", zk__rq_bounds},
    {"cond_mode", zk__rq_word},
    {"exact_intervals", zk__rq_scalar},
    {"time_model", zk__rq_word},
    {"accel_factor", zk__rq_scalar},
};

/* Each member by its field's reader, in the file's order. */
static int zk__rq_members(zk__rq_t *c, json_t *root)
{
    const char *key;
    json_t *v;
    json_object_foreach(root, key, v) {
        size_t k = 0, nf = sizeof zk__rq_fields / sizeof zk__rq_fields[0];
        while (k < nf && strcmp(key, zk__rq_fields[k].key)) k++;
        if (k == nf) {
            snprintf(c->msg, c->cap, "request: unknown key '%s'", key);
            return -ZK_JF_UNKNOWN;
        }
        int rc = zk__rq_fields[k].read(c, v, key);
        if (rc) return rc;
    }
    return 0;
}

/* poses and group_sizes are required; lin_interpolation defaults to true
 * for every group when absent. */
static int zk__rq_finish(zk__rq_t *c, json_t *root)
{
    char want[64];
    snprintf(want, sizeof want, "an array of at most %d poses", ZK_MAX_POSES);
    if (!json_object_get(root, "poses")) return zk_jmissing(c->msg, c->cap, "poses", want);
    snprintf(want, sizeof want, "an array of at most %d groups", ZK_MAX_GROUPS);
    if (!json_object_get(root, "group_sizes")) return zk_jmissing(c->msg, c->cap, "group_sizes", want);
    zk_request_t *r = c->req;
    if (r->n_lin == 0 && !json_object_get(root, "lin_interpolation")) {
        r->n_lin = r->n_groups;
        for (int g = 0; g < r->n_groups; g++) r->lin_interpolation[g] = 1;
    }
    return 0;
}

zk_status zk_json_read_request(const char *text, size_t len, const zk_model_t *m,
                               zk_request_t *req, char *msg, size_t cap)
{
    zk_request_defaults(req, m);
    json_t *root = zk_jload(text, len, msg, cap);
    if (!root) return ZK_EPARSE;
    zk__rq_t c = {req, msg, cap};
    int rc = zk__rq_members(&c, root);
    if (!rc) rc = zk__rq_finish(&c, root);
    json_decref(root);
    return zk__status(rc);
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
    /* the weights after ZK_NCRIT_BASE only when they count or differ
     * from their default 1 (criteria.h) */
    int nw = r->n_obstacles > 0 ? ZK_NCRIT : ZK_NCRIT_BASE;
    for (int k = ZK_NCRIT_BASE; k < ZK_NCRIT; k++)
        if (r->weights[k] != 1) nw = ZK_NCRIT;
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
