/* tools/jobs/job_parse.c - the job file's strict reader (SPEC 11.1): every
 * key, its type, its range and the defaults; errors name the key path. */
#include "jobs/job.h"
#include "common/fmt.h"
#include "common/io.h"
#include "common/json_util.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ZK__SQRT1_2 0.70710678118654752440

void zk_job_defaults(zk_job_t *j)
{
    memset(j, 0, sizeof *j);
    j->brick[0] = 0.25;
    j->brick[1] = 0.30;
    j->brick[2] = 0.25;
    j->flange_above_top = 0.05;
    j->approach[0] = 0.35;
    j->approach[1] = 0.35;
    j->approach[2] = 0.20;
    j->depart = 0.35;
    j->helper_y = -1.0;
    j->helper_z = 1.9;
    j->helper_dx = 0.6;
    j->nozzle[0] = 2.2;
    j->nozzle[1] = 0.0;
    j->nozzle[2] = 1.0;
    j->pass_z = 1.35;
    j->pass_half = 0.4;
    j->nozzle_depart[0] = 1.6;
    j->nozzle_depart[1] = 1.0;
    j->nozzle_depart[2] = 1.8;
    j->n_weights = 6;
    for (int k = 0; k < ZK_JOB_MAX_WEIGHTS; k++) j->weights[k] = 1.0;
    j->max_feval = 50;
    j->interpolation_points = 5;
    j->time_limit_s = 15.0;
    j->bounds[0] = -1.0;
    j->bounds[1] = 1.0;
    j->obstacles = 1;
    j->clearance_margin = 0.0;
    j->base_track = 0.0;
    j->follow_from_row = 5;
    j->follow_offset = 0.7;
}

static void zk__wall_defaults(zk_job_wall_t *w)
{
    memset(w, 0, sizeof *w);
    w->start[0] = -2.0;
    w->start[1] = 2.0;
    w->pairs = 8;
    w->rows = 10;
    w->even_row_shift = -0.125;
}

static void zk__pallet_defaults(zk_job_pallet_t *p)
{
    p->centre_x = 0.7;
    p->near_edge_y = -1.0;
    p->depth_rows = 4;
    p->layers = 5;
    p->base = 0.15;
    p->side = -1;
}

/* The parse context: the message buffer. */
typedef struct zk__jp_t {
    char *msg;
    size_t cap;
} zk__jp_t;

#define ZK__RANGE_ANY 0
#define ZK__RANGE_GE0 1 /* >= 0 */
#define ZK__RANGE_GT0 2 /* > 0 */
#define ZK__RANGE_M 4   /* or'ed in: a length or coordinate in metres, |x| <= ZK_JOB_MAX_COORD */

/* A number out of its range class (value in its shortest round-trip
 * form, so a value just past a bound shows it); 0 when in range. */
static int zk__sign_bad(int range, double x)
{
    return ((range & 3) == ZK__RANGE_GE0 && !(x >= 0)) || ((range & 3) == ZK__RANGE_GT0 && !(x > 0));
}

static int zk__size_bad(int range, double x)
{
    return (range & ZK__RANGE_M) && !(fabs(x) <= ZK_JOB_MAX_COORD);
}

static int zk__range(zk__jp_t *p, const char *name, int range, double x)
{
    int sign_bad = zk__sign_bad(range, x);
    if (!sign_bad && !zk__size_bad(range, x)) return 0; /* the common case: no text made */
    char v[32], vm[40];
    zk_fmt_double(v, sizeof v, x);
    if (sign_bad) return zk_jrange(p->msg, p->cap, name, v, (range & 3) == ZK__RANGE_GE0 ? ">= 0" : "> 0");
    snprintf(vm, sizeof vm, "%s m", v);
    return zk_jrange(p->msg, p->cap, name, vm, "within [%g, %g] m (the cell's size): want metres",
                     -ZK_JOB_MAX_COORD, ZK_JOB_MAX_COORD);
}

/* An optional number (absent: *out keeps its default) in its range. */
static int zk__num(zk__jp_t *p, json_t *o, const char *key, const char *path, int range,
                   double *out)
{
    char name[96];
    double x;
    json_t *v = zk_jmember(o, path, key, name, sizeof name);
    if (!v) return 0;
    if (zk_jnumber(v, name, &x, p->msg, p->cap) || zk__range(p, name, range, x)) return -1;
    *out = x;
    return 0;
}

/* An optional integer in [lo, hi]. */
static int zk__int(zk__jp_t *p, json_t *o, const char *key, const char *path, int lo, int hi,
                   int *out)
{
    char name[96];
    json_t *v = zk_jmember(o, path, key, name, sizeof name);
    return v && zk_jint(v, name, lo, hi, out, p->msg, p->cap) ? -1 : 0;
}

/* An optional array of n .. nmax numbers (count in *got), each in range. */
static int zk__nums(zk__jp_t *p, json_t *o, const char *key, const char *path, int n, int nmax,
                    int range, double *out, int *got)
{
    char name[96], sub[112];
    double x[ZK_JOB_MAX_WEIGHTS > 3 ? ZK_JOB_MAX_WEIGHTS : 3];
    int k = 0;
    json_t *v = zk_jmember(o, path, key, name, sizeof name);
    if (!v) return 0;
    if (zk_jnums_in(v, name, x, n, nmax, &k, p->msg, p->cap)) return -1;
    for (int i = 0; i < k; i++) {
        if (!zk__sign_bad(range, x[i]) && !zk__size_bad(range, x[i])) continue;
        snprintf(sub, sizeof sub, "%s[%d]", name, i);
        return zk__range(p, sub, range, x[i]);
    }
    memcpy(out, x, (size_t)k * sizeof *out);
    if (got) *got = k;
    return 0;
}

/* An optional object member: NULL when absent, -1 (through *bad) when not
 * an object or with an unknown key. */
static json_t *zk__obj(zk__jp_t *p, json_t *o, const char *key, const char *const *known, int *bad)
{
    json_t *v = json_object_get(o, key);
    if (v && zk_jobject(v, key, known, p->msg, p->cap)) *bad = -1;
    return *bad ? NULL : v;
}

static const char *const zk__top_keys[] = {"format", "brick", "flange_above_top", "walls", "approach",
                                           "depart", "pallets", "pallet_helpers", "nozzle", "request",
                                           "baseline", "model", NULL};
static const char *const zk__wall_keys[] = {"start", "direction_deg", "pairs", "rows",
                                            "even_row_shift", "openings", "face", NULL};
static const char *const zk__pallet_keys[] = {"centre_x", "near_edge_y", "depth_rows", "layers", "base",
                                              "side", NULL};
static const char *const zk__helper_keys[] = {"y", "z", "depart_dx", NULL};
static const char *const zk__nozzle_keys[] = {"position", "pass_z", "pass_half", "depart", NULL};
static const char *const zk__request_keys[] = {"criteria_coefficients", "max_feval", "interpolation_points",
                                               "time_limit_s", "extaxis_bounds", "obstacles",
                                               "clearance_margin", "time_model", "accel_factor", NULL};
static const char *const zk__baseline_keys[] = {"track", "follow_from_row", "follow_offset", NULL};

/* A wall's openings: [u0, u1, z0, z1] in metres, along the wall from its
 * start and up from the floor, inside the wall (SPEC 11.4: an opening
 * partly outside it is an error, not silently clipped). */
static int zk__openings(zk__jp_t *p, json_t *v, const char *path, const zk_job_t *j, zk_job_wall_t *w)
{
    char where[96];
    long n;
    json_t *op = zk_jmember(v, path, "openings", where, sizeof where);
    if (!op) return 0;
    if (zk_jarray(op, where, ZK_JOB_MAX_OPENINGS, "[u0, u1, z0, z1]", &n, p->msg, p->cap)) return -1;
    double len = 2 * j->brick[0] * w->pairs, top = j->brick[2] * w->rows;
    w->n_openings = (int)n;
    for (int k = 0; k < w->n_openings; k++) {
        json_t *e = json_array_get(op, (size_t)k);
        char name[96];
        snprintf(name, sizeof name, "%sopenings[%d]", path, k);
        if (zk_jnums(e, name, w->openings[k], 4, p->msg, p->cap)) return -1;
        const double *o = w->openings[k];
        char v[4][32], b[2][32]; /* shortest round-trip forms: 2.50000001 is not 2.5 */
        for (int i = 0; i < 4; i++) zk_fmt_double(v[i], sizeof v[i], o[i]);
        zk_fmt_double(b[0], sizeof b[0], len);
        zk_fmt_double(b[1], sizeof b[1], top);
        char u0[40], z0[40];
        snprintf(u0, sizeof u0, "u0 %s", v[0]);
        snprintf(z0, sizeof z0, "z0 %s", v[2]);
        if (!(o[0] < o[1])) return zk_jrange(p->msg, p->cap, name, u0, "< u1 %s", v[1]);
        if (!(o[2] < o[3])) return zk_jrange(p->msg, p->cap, name, z0, "< z1 %s", v[3]);
        if (!(o[0] >= 0 && o[1] <= len && o[2] >= 0 && o[3] <= top))
            return zk_fail_msg(p->msg, p->cap,
                               "%s: [%s, %s, %s, %s] lies outside the wall: want [u0, u1, z0, z1] in metres, u along "
                               "the wall from its start within [0, %s] (pairs x 2 L), z from the floor within "
                               "[0, %s] (rows x H)", name, v[0], v[1], v[2], v[3], b[0], b[1]);
    }
    return 0;
}

/* SPEC 11.4: the face the robot works from, into w->face (+1 right of u,
 * -1 left): the key, else the face toward the track axis (the side of the
 * wall's line holding the axis point straight across from the wall's
 * midpoint); required within 10 deg of perpendicular to the track and for a
 * midpoint on the axis, where no face is toward it. */
int zk_job_face_toward(const zk_job_t *j, const zk_job_wall_t *w)
{
    if (fabs(w->u[1]) > cos(10 * (M_PI / 180.0))) return 0;
    double my = w->start[1] + j->brick[0] * w->pairs * w->u[1]; /* the midpoint's y */
    if (my == 0) return 2;
    /* the axis point (mx, 0) lies left of u when u x (0, -my) > 0 */
    return -w->u[0] * my > 0 ? -1 : 1;
}

static int zk__face(zk__jp_t *p, json_t *v, const char *path, const zk_job_t *j, zk_job_wall_t *w)
{
    char name[96];
    json_t *f = zk_jmember(v, path, "face", name, sizeof name);
    if (f) {
        const char *t = json_is_string(f) ? json_string_value(f) : "";
        if (strcmp(t, "left") && strcmp(t, "right"))
            return zk_jwant(p->msg, p->cap, name, "\"left\" or \"right\" (of the laying direction)");
        w->face = strcmp(t, "left") ? 1 : -1;
        return 0;
    }
    /* no face toward the axis: the key is required, and the want says why */
    int toward = zk_job_face_toward(j, w);
    char want[256];
    if (toward == 0)
        snprintf(want, sizeof want, "\"left\" or \"right\" of the laying direction, the face the robot works from; "
                                    "direction_deg %g is within 10 deg of perpendicular to the track, so no face is "
                                    "toward its axis", w->direction_deg);
    if (toward == 2)
        snprintf(want, sizeof want, "\"left\" or \"right\" of the laying direction; the wall's midpoint is on the "
                                    "track axis, so no face is toward it");
    if (toward == 0 || toward == 2) return zk_jmissing(p->msg, p->cap, name, want);
    w->face = toward;
    return 0;
}

static int zk__wall(zk__jp_t *p, json_t *v, int i, const zk_job_t *j, zk_job_wall_t *w)
{
    char path[64];
    snprintf(path, sizeof path, "walls[%d]", i);
    if (zk_jobject(v, path, zk__wall_keys, p->msg, p->cap)) return -1;
    zk__wall_defaults(w);
    strcat(path, ".");
    if (zk__nums(p, v, "start", path, 2, 2, ZK__RANGE_M, w->start, NULL) ||
        zk__num(p, v, "direction_deg", path, ZK__RANGE_ANY, &w->direction_deg) ||
        zk__int(p, v, "pairs", path, 1, ZK_JOB_MAX_PAIRS, &w->pairs) ||
        zk__int(p, v, "rows", path, 1, ZK_JOB_MAX_ROWS, &w->rows) ||
        zk__num(p, v, "even_row_shift", path, ZK__RANGE_M, &w->even_row_shift))
        return -1;
    char name[96], val[32];
    snprintf(name, sizeof name, "%sdirection_deg", path);
    snprintf(val, sizeof val, "%g", w->direction_deg);
    if (!(w->direction_deg > -180 && w->direction_deg <= 180))
        return zk_jrange(p->msg, p->cap, name, val, "within (-180, 180]");
    if (zk__openings(p, v, path, j, w)) return -1;
    /* derived: the direction; the face, the normal n pointing away from it
     * and the place orientation (tool0 x = n, z = -z_W): from the right
     * face Rz(a) (0, 1/sqrt2, 1/sqrt2, 0) (y = u; a = 0 gives SPEC 8's
     * numbers exactly), from the left the same turned by 180 deg (y = -u) */
    zk_job_direction(w->direction_deg, w->u, w->turn);
    if (zk__face(p, v, path, j, w)) return -1;
    double c = w->turn[0], s = w->turn[3];
    if (w->face > 0) {
        w->n[0] = 0.0 - w->u[1];
        w->n[1] = w->u[0];
        w->q_place[1] = ZK__SQRT1_2 * c - ZK__SQRT1_2 * s;
        w->q_place[2] = ZK__SQRT1_2 * c + ZK__SQRT1_2 * s;
    } else { /* half-angle a/2 + 90 deg: cos -> -sin, sin -> cos */
        w->n[0] = w->u[1];
        w->n[1] = 0.0 - w->u[0];
        w->q_place[1] = 0.0 - ZK__SQRT1_2 * s - ZK__SQRT1_2 * c;
        w->q_place[2] = ZK__SQRT1_2 * c - ZK__SQRT1_2 * s;
    }
    w->q_place[0] = 0.0;
    w->q_place[3] = 0.0;
    return 0;
}

static int zk__pallet(zk__jp_t *p, json_t *v, int i, zk_job_pallet_t *q)
{
    char path[64];
    snprintf(path, sizeof path, "pallets[%d]", i);
    if (zk_jobject(v, path, zk__pallet_keys, p->msg, p->cap)) return -1;
    zk__pallet_defaults(q);
    strcat(path, ".");
    if (zk__num(p, v, "centre_x", path, ZK__RANGE_M, &q->centre_x) ||
        zk__num(p, v, "near_edge_y", path, ZK__RANGE_M, &q->near_edge_y) ||
        zk__int(p, v, "depth_rows", path, 1, ZK_JOB_MAX_STACK, &q->depth_rows) ||
        zk__int(p, v, "layers", path, 1, ZK_JOB_MAX_STACK, &q->layers) ||
        zk__num(p, v, "base", path, ZK__RANGE_GE0 | ZK__RANGE_M, &q->base))
        return -1;
    char name[96], val[32];
    json_t *sd = zk_jmember(v, path, "side", name, sizeof name);
    if (sd) {
        const char *t = json_is_string(sd) ? json_string_value(sd) : "";
        if (strcmp(t, "-y") && strcmp(t, "+y"))
            return zk_jwant(p->msg, p->cap, name, "\"-y\" or \"+y\" (of the track axis)");
        q->side = t[0] == '+' ? 1 : -1;
    }
    snprintf(name, sizeof name, "%snear_edge_y", path);
    snprintf(val, sizeof val, "%g", q->near_edge_y);
    if (q->side < 0 && !(q->near_edge_y < 0))
        return zk_jrange(p->msg, p->cap, name, val,
                         "< 0 (a pallet on the -y side; \"side\": \"+y\" stands it on the other)");
    if (q->side > 0 && !(q->near_edge_y > 0))
        return zk_jrange(p->msg, p->cap, name, val, "> 0 (a pallet on the +y side)");
    return 0;
}

/* format (required) and model. */
static int zk__read_head(zk__jp_t *p, json_t *root, zk_job_t *j)
{
    char want[64];
    snprintf(want, sizeof want, "\"%s\"", ZK_JOB_FORMAT);
    json_t *f = json_object_get(root, "format");
    if (!f) return zk_jmissing(p->msg, p->cap, "format", want);
    if (!json_is_string(f) || strcmp(json_string_value(f), ZK_JOB_FORMAT))
        return zk_jwant(p->msg, p->cap, "format", "%s", want);
    json_t *mo = json_object_get(root, "model");
    if (mo) {
        const char *v = json_is_string(mo) ? json_string_value(mo) : NULL;
        if (!v || !*v || strlen(v) >= sizeof j->model || strlen(v) != json_string_length(mo))
            return zk_jwant(p->msg, p->cap, "model",
                            "a shipped model's name or a path relative to the job file (a string of 1 to %d bytes)",
                            ZK_JOB_MODEL_MAX - 1);
        snprintf(j->model, sizeof j->model, "%s", v);
    }
    return 0;
}

/* brick, flange_above_top, approach, depart; the brick sizes every
 * position and box of the plan: bounded, so none is blamed on a wall or an
 * obstacle it derives. */
static int zk__read_brick(zk__jp_t *p, json_t *root, zk_job_t *j)
{
    if (zk__nums(p, root, "brick", "", 3, 3, ZK__RANGE_GT0, j->brick, NULL) ||
        zk__num(p, root, "flange_above_top", "", ZK__RANGE_GE0 | ZK__RANGE_M, &j->flange_above_top) ||
        zk__nums(p, root, "approach", "", 3, 3, ZK__RANGE_M, j->approach, NULL) ||
        zk__num(p, root, "depart", "", ZK__RANGE_GE0 | ZK__RANGE_M, &j->depart))
        return -1;
    for (int k = 0; k < 3; k++) {
        char v[40], name[16];
        zk_fmt_double(v, sizeof v, j->brick[k]);
        strcat(v, " m");
        snprintf(name, sizeof name, "brick[%d]", k);
        if (!(j->brick[k] <= ZK_JOB_MAX_BRICK))
            return zk_jrange(p->msg, p->cap, name, v, "<= %g m: want metres", ZK_JOB_MAX_BRICK);
        if (!(j->brick[k] >= ZK_JOB_MIN_SIZE)) /* SPEC 11.4: a degenerate brick makes degenerate boxes */
            return zk_jrange(p->msg, p->cap, name, v, ">= %g m (1 mm): want metres", ZK_JOB_MIN_SIZE);
    }
    return 0;
}

/* pallet_helpers and nozzle; the nozzle's stand (an obstacle) reaches from
 * the floor to it. */
static int zk__read_helpers(zk__jp_t *p, json_t *root, zk_job_t *j)
{
    int bad = 0;
    json_t *ph = zk__obj(p, root, "pallet_helpers", zk__helper_keys, &bad);
    if (bad || (ph && (zk__num(p, ph, "y", "pallet_helpers.", ZK__RANGE_M, &j->helper_y) ||
                       zk__num(p, ph, "z", "pallet_helpers.", ZK__RANGE_M, &j->helper_z) ||
                       zk__num(p, ph, "depart_dx", "pallet_helpers.", ZK__RANGE_GE0 | ZK__RANGE_M, &j->helper_dx))))
        return -1;
    json_t *nz = zk__obj(p, root, "nozzle", zk__nozzle_keys, &bad);
    if (bad || (nz && (zk__nums(p, nz, "position", "nozzle.", 3, 3, ZK__RANGE_M, j->nozzle, NULL) ||
                       zk__num(p, nz, "pass_z", "nozzle.", ZK__RANGE_M, &j->pass_z) ||
                       zk__num(p, nz, "pass_half", "nozzle.", ZK__RANGE_GE0 | ZK__RANGE_M, &j->pass_half) ||
                       zk__nums(p, nz, "depart", "nozzle.", 3, 3, ZK__RANGE_M, j->nozzle_depart, NULL))))
        return -1;
    char v[40];
    zk_fmt_double(v, sizeof v, j->nozzle[2]);
    if (!(j->nozzle[2] > 0)) return zk_jrange(p->msg, p->cap, "nozzle.position[2]", v, "> 0 (above the floor)");
    strcat(v, " m");
    if (!(j->nozzle[2] >= ZK_JOB_MIN_SIZE))
        return zk_jrange(p->msg, p->cap, "nozzle.position[2]", v, ">= %g m (1 mm; its stand is an obstacle)",
                         ZK_JOB_MIN_SIZE);
    return 0;
}

/* request: the reader takes each key's type; the limits are the library's
 * (zk_request_check_settings_at, the track limits waiting for a model:
 * zk_job_check), said here once in the job's keys, not once per cycle by
 * validation. */
static int zk__read_request(zk__jp_t *p, json_t *root, zk_job_t *j)
{
    int bad = 0;
    json_t *rq = zk__obj(p, root, "request", zk__request_keys, &bad);
    if (bad) return -1;
    const char *P = "request.";
    if (rq && (zk__nums(p, rq, "criteria_coefficients", P, 5, 6, ZK__RANGE_ANY, j->weights, &j->n_weights) ||
               zk__int(p, rq, "max_feval", P, -ZK_JINT_LIM, ZK_JINT_LIM, &j->max_feval) ||
               zk__int(p, rq, "interpolation_points", P, -ZK_JINT_LIM, ZK_JINT_LIM, &j->interpolation_points) ||
               zk__num(p, rq, "time_limit_s", P, ZK__RANGE_ANY, &j->time_limit_s) ||
               zk__nums(p, rq, "extaxis_bounds", P, 2, 2, ZK__RANGE_ANY, j->bounds, NULL) ||
               zk__num(p, rq, "clearance_margin", P, ZK__RANGE_ANY, &j->clearance_margin) ||
               zk__num(p, rq, "accel_factor", P, ZK__RANGE_ANY, &j->accel_factor)))
        return -1;
    json_t *tm = rq ? json_object_get(rq, "time_model") : NULL; /* SPEC 13 */
    if (tm) {
        const char *s = json_string_value(tm);
        if (!s || (strcmp(s, "velocity") && strcmp(s, "accel")))
            return zk_jwant(p->msg, p->cap, "request.time_model", "\"velocity\" or \"accel\"");
        j->time_model = strcmp(s, "accel") == 0 ? ZK_TIME_ACCEL : ZK_TIME_VELOCITY;
    }
    json_t *ob = rq ? json_object_get(rq, "obstacles") : NULL;
    if (ob && zk_jbool(ob, "request.obstacles", &j->obstacles, p->msg, p->cap)) return -1;
    if (zk_job_check_settings(j, NULL, j->obstacles, NULL, p->msg, p->cap)) {
        char why[ZK_MSG_MAX];
        snprintf(why, sizeof why, "%s", p->msg);
        return zk_fail_msg(p->msg, p->cap, "request.%s", why);
    }
    return 0;
}

static int zk__read_baseline(zk__jp_t *p, json_t *root, zk_job_t *j)
{
    int bad = 0;
    json_t *bl = zk__obj(p, root, "baseline", zk__baseline_keys, &bad);
    if (bad || (bl && (zk__num(p, bl, "track", "baseline.", ZK__RANGE_ANY, &j->base_track) ||
                       zk__int(p, bl, "follow_from_row", "baseline.", 1, ZK_JOB_MAX_ROWS + 1, &j->follow_from_row) ||
                       zk__num(p, bl, "follow_offset", "baseline.", ZK__RANGE_GE0 | ZK__RANGE_M, &j->follow_offset))))
        return -1;
    return 0;
}

/* A required array of 1 .. max objects (what: "walls"); *n its size. */
static json_t *zk__list(zk__jp_t *p, json_t *root, const char *key, int max, int *n)
{
    json_t *v = json_object_get(root, key);
    long got;
    if (zk_jlist(v, key, 1, max, key, &got, p->msg, p->cap)) return NULL;
    *n = (int)got;
    return v;
}

/* walls and pallets (required); the walls' checks need the brick */
static int zk__read_walls_pallets(zk__jp_t *p, json_t *root, zk_job_t *j)
{
    json_t *ws = zk__list(p, root, "walls", ZK_JOB_MAX_WALLS, &j->n_walls);
    if (!ws) return -1;
    for (int i = 0; i < j->n_walls; i++)
        if (zk__wall(p, json_array_get(ws, (size_t)i), i, j, &j->walls[i])) return -1;
    json_t *ps = zk__list(p, root, "pallets", ZK_JOB_MAX_PALLETS, &j->n_pallets);
    if (!ps) return -1;
    for (int i = 0; i < j->n_pallets; i++) {
        if (zk__pallet(p, json_array_get(ps, (size_t)i), i, &j->pallets[i])) return -1;
        double edge = j->pallets[i].centre_x + 2 * j->brick[0];
        char val[32];
        snprintf(val, sizeof val, "%g", j->nozzle[0]);
        if (!(j->nozzle[0] > edge))
            return zk_jrange(p->msg, p->cap, "nozzle.position[0]", val,
                             "larger than pallets[%d].centre_x + 2 L = %g", i, edge);
    }
    return 0;
}

static int zk__read(zk__jp_t *p, json_t *root, zk_job_t *j)
{
    if (zk_jknown(root, "job", zk__top_keys, p->msg, p->cap) || zk__read_head(p, root, j) ||
        zk__read_brick(p, root, j) || zk__read_helpers(p, root, j) || zk__read_request(p, root, j) ||
        zk__read_baseline(p, root, j) || zk__read_walls_pallets(p, root, j))
        return -1;
    return j->obstacles ? zk_job_obstacle_values(j, p->msg, p->cap) : 0;
}

int zk_job_obstacle_values(const zk_job_t *j, char *msg, size_t cap)
{
    for (int i = 0; i < j->n_pallets; i++)
        if (!(j->pallets[i].base >= ZK_JOB_MIN_SIZE)) {
            char v[40], name[32];
            zk_fmt_double(v, sizeof v, j->pallets[i].base);
            strcat(v, " m");
            snprintf(name, sizeof name, "pallets[%d].base", i);
            return zk_jrange(msg, cap, name, v, ">= %g m (1 mm) with obstacles on: the pallet's base is an obstacle box",
                             ZK_JOB_MIN_SIZE) ? -1 : 0;
        }
    return 0;
}

void zk_job_settings(const zk_job_t *j, zk_request_t *r)
{
    for (int k = 0; k < ZK_NCRIT; k++) r->weights[k] = k < j->n_weights ? j->weights[k] : 1.0;
    r->max_feval = j->max_feval;
    r->interpolation_points = j->interpolation_points;
    r->time_limit_s = j->time_limit_s;
    r->has_bounds = 1;
    r->bounds[0] = j->bounds[0];
    r->bounds[1] = j->bounds[1];
    r->clearance_margin = j->clearance_margin;
    r->time_model = j->time_model;
    r->accel_factor = j->accel_factor;
}

int zk_job_check_settings(const zk_job_t *j, const zk_model_t *m, int with_obstacles, zk_setting_fault_t *fault,
                          char *msg, size_t cap)
{
    if (fault) *fault = (zk_setting_fault_t){ZK_SETTING_NONE, -1, 0};
    zk_request_t *r = malloc(sizeof *r);
    if (!r) return zk_fail_msg(msg, cap, "out of memory");
    zk_request_defaults(r, m);
    zk_job_settings(j, r);
    r->n_obstacles = with_obstacles != 0; /* only whether there are any counts */
    zk_status st = zk_request_check_settings_at(r, m, fault, msg, cap);
    free(r);
    return st == ZK_OK ? 0 : -1;
}

int zk_job_parse(const char *text, size_t len, zk_job_t *j, char *msg, size_t cap)
{
    zk_job_defaults(j);
    json_t *root = zk_jload(text, len, msg, cap);
    if (!root) return -1;
    zk__jp_t p = {msg, cap};
    int rc = zk__read(&p, root, j);
    json_decref(root);
    if (rc) return -1;
    return zk_job_plan(j, msg, cap);
}

int zk_job_load(const char *path, zk_job_t *j, char *msg, size_t cap)
{
    size_t len;
    char *text = zk_read_file(path, &len, msg, cap);
    if (!text) {
        zk_job_defaults(j);
        return -1;
    }
    char inner[1024];
    int rc = zk_job_parse(text, len, j, inner, sizeof inner);
    free(text);
    if (!rc && j->model[0]) {
        /* the job file's folder: its path up to the last '/' */
        char dir[ZK_JOB_PATH_MAX];
        const char *slash = strcmp(path, "-") ? strrchr(path, '/') : NULL;
        if (slash) snprintf(dir, sizeof dir, "%.*s", (int)(slash - path > 0 ? slash - path : 1), path);
        else snprintf(dir, sizeof dir, ".");
        rc = zk_job_model_resolve(j, dir, inner, sizeof inner);
        if (rc) zk_job_free(j);
    }
    if (rc) snprintf(msg, cap, "%s: %s", path, inner); /* the read errors name it already */
    return rc;
}

int zk_job_section8(zk_job_t *j, char *msg, size_t cap)
{
    return zk_job_parse(zk_job_section8_json, strlen(zk_job_section8_json), j, msg, cap);
}

void zk_job_free(zk_job_t *j)
{
    free(j->cycles);
    j->cycles = NULL;
    j->n_cycles = 0;
}
