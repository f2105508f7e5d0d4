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
static int zk__range(zk__jp_t *p, const char *path, const char *key, int idx, int range, double x)
{
    char v[32], where[96];
    if (idx >= 0) snprintf(where, sizeof where, "%s%s[%d]", path, key, idx);
    else snprintf(where, sizeof where, "%s%s", path, key);
    zk_fmt_double(v, sizeof v, x);
    if ((range & 3) == ZK__RANGE_GE0 && !(x >= 0)) return zk_fail_msg(p->msg, p->cap, "%s: %s must be >= 0", where, v);
    if ((range & 3) == ZK__RANGE_GT0 && !(x > 0)) return zk_fail_msg(p->msg, p->cap, "%s: %s must be > 0", where, v);
    if ((range & ZK__RANGE_M) && !(fabs(x) <= ZK_JOB_MAX_COORD))
        return zk_fail_msg(p->msg, p->cap, "%s: %s m is beyond %g m (the cell's size): want metres", where, v,
                           ZK_JOB_MAX_COORD);
    return 0;
}

/* A finite number (absent: *out keeps its default). */
static int zk__num(zk__jp_t *p, json_t *o, const char *key, const char *path, int range,
                   double *out)
{
    json_t *v = json_object_get(o, key);
    if (!v) return 0;
    if (!json_is_number(v) || !isfinite(json_number_value(v)))
        return zk_fail_msg(p->msg, p->cap, "%s%s: want a finite number", path, key);
    double x = json_number_value(v);
    if (zk__range(p, path, key, -1, range, x)) return -1;
    *out = x;
    return 0;
}

static int zk__int(zk__jp_t *p, json_t *o, const char *key, const char *path, int lo, int hi,
                   int *out)
{
    json_t *v = json_object_get(o, key);
    if (!v) return 0;
    if (!json_is_integer(v)) return zk_fail_msg(p->msg, p->cap, "%s%s: want an integer", path, key);
    json_int_t x = json_integer_value(v);
    if (x < lo || x > hi)
        return zk_fail_msg(p->msg, p->cap, "%s%s: %lld must be within [%d, %d]", path, key,
                           (long long)x, lo, hi);
    *out = (int)x;
    return 0;
}

/* An array of n finite numbers (nmax > n: n .. nmax entries, count in
 * *got), each in range. */
static int zk__nums(zk__jp_t *p, json_t *o, const char *key, const char *path, int n, int nmax,
                    int range, double *out, int *got)
{
    json_t *v = json_object_get(o, key);
    if (!v) return 0;
    size_t sz = json_is_array(v) ? json_array_size(v) : 0;
    if (!json_is_array(v) || sz < (size_t)n || sz > (size_t)nmax) {
        if (n == nmax) return zk_fail_msg(p->msg, p->cap, "%s%s: want an array of %d numbers", path, key, n);
        return zk_fail_msg(p->msg, p->cap, "%s%s: want an array of %d to %d numbers", path, key, n, nmax);
    }
    for (size_t i = 0; i < sz; i++) {
        json_t *e = json_array_get(v, i);
        if (!json_is_number(e) || !isfinite(json_number_value(e)))
            return zk_fail_msg(p->msg, p->cap, "%s%s[%zu]: want a finite number", path, key, i);
        double x = json_number_value(e);
        if (zk__range(p, path, key, (int)i, range, x)) return -1;
        out[i] = x;
    }
    if (got) *got = (int)sz;
    return 0;
}

/* An optional object member: NULL when absent, -1 (through *bad) when not
 * an object or with an unknown key. */
static json_t *zk__obj(zk__jp_t *p, json_t *o, const char *key, const char *path,
                       const char *const *known, int *bad)
{
    json_t *v = json_object_get(o, key);
    if (!v) return NULL;
    char where[96];
    snprintf(where, sizeof where, "%s%s", path, key);
    if (!json_is_object(v)) {
        *bad = zk_fail_msg(p->msg, p->cap, "%s: want an object", where);
        return NULL;
    }
    if (zk_jknown(v, where, known, p->msg, p->cap)) {
        *bad = -1;
        return NULL;
    }
    return v;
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
    json_t *op = json_object_get(v, "openings");
    if (!op) return 0;
    if (!json_is_array(op) || json_array_size(op) > ZK_JOB_MAX_OPENINGS)
        return zk_fail_msg(p->msg, p->cap, "%sopenings: want an array of at most %d [u0, u1, z0, z1]", path,
                           ZK_JOB_MAX_OPENINGS);
    double len = 2 * j->brick[0] * w->pairs, top = j->brick[2] * w->rows;
    w->n_openings = (int)json_array_size(op);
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
        if (!(o[0] < o[1])) return zk_fail_msg(p->msg, p->cap, "%s: u0 %s must be < u1 %s", name, v[0], v[1]);
        if (!(o[2] < o[3])) return zk_fail_msg(p->msg, p->cap, "%s: z0 %s must be < z1 %s", name, v[2], v[3]);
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
    json_t *f = json_object_get(v, "face");
    if (f) {
        const char *t = json_is_string(f) ? json_string_value(f) : "";
        if (strcmp(t, "left") && strcmp(t, "right"))
            return zk_fail_msg(p->msg, p->cap, "%sface: want \"left\" or \"right\" (of the laying direction)", path);
        w->face = strcmp(t, "left") ? 1 : -1;
        return 0;
    }
    int toward = zk_job_face_toward(j, w);
    if (toward == 0)
        return zk_fail_msg(p->msg, p->cap,
                           "%sface: required: direction_deg %g is within 10 deg of perpendicular to the track, so "
                           "no face is toward its axis; say \"left\" or \"right\" of the laying direction (the face "
                           "the robot works from)", path, w->direction_deg);
    if (toward == 2)
        return zk_fail_msg(p->msg, p->cap,
                           "%sface: required: the wall's midpoint is on the track axis, so no face is toward it; "
                           "say \"left\" or \"right\" of the laying direction", path);
    w->face = toward;
    return 0;
}

static int zk__wall(zk__jp_t *p, json_t *v, int i, const zk_job_t *j, zk_job_wall_t *w)
{
    char path[64];
    snprintf(path, sizeof path, "walls[%d]", i);
    if (!json_is_object(v)) return zk_fail_msg(p->msg, p->cap, "%s: want an object", path);
    if (zk_jknown(v, path, zk__wall_keys, p->msg, p->cap)) return -1;
    zk__wall_defaults(w);
    strcat(path, ".");
    if (zk__nums(p, v, "start", path, 2, 2, ZK__RANGE_M, w->start, NULL) ||
        zk__num(p, v, "direction_deg", path, ZK__RANGE_ANY, &w->direction_deg) ||
        zk__int(p, v, "pairs", path, 1, ZK_JOB_MAX_PAIRS, &w->pairs) ||
        zk__int(p, v, "rows", path, 1, ZK_JOB_MAX_ROWS, &w->rows) ||
        zk__num(p, v, "even_row_shift", path, ZK__RANGE_M, &w->even_row_shift))
        return -1;
    if (!(w->direction_deg > -180 && w->direction_deg <= 180))
        return zk_fail_msg(p->msg, p->cap, "%sdirection_deg: %g must be within (-180, 180]", path, w->direction_deg);
    if (zk__openings(p, v, path, j, w)) return -1;
    /* derived: the direction; the face, the normal n pointing away from it
     * and the place orientation (tool0 x = n, z = -z_W): from the right
     * face Rz(a) (0, 1/sqrt2, 1/sqrt2, 0) (y = u; a = 0 gives SPEC 8's
     * numbers exactly), from the left the same turned by 180 deg (y = -u) */
    double turn[4];
    zk_job_direction(w->direction_deg, w->u, turn);
    if (zk__face(p, v, path, j, w)) return -1;
    double c = turn[0], s = turn[3];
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
    if (!json_is_object(v)) return zk_fail_msg(p->msg, p->cap, "%s: want an object", path);
    if (zk_jknown(v, path, zk__pallet_keys, p->msg, p->cap)) return -1;
    zk__pallet_defaults(q);
    strcat(path, ".");
    if (zk__num(p, v, "centre_x", path, ZK__RANGE_M, &q->centre_x) ||
        zk__num(p, v, "near_edge_y", path, ZK__RANGE_M, &q->near_edge_y) ||
        zk__int(p, v, "depth_rows", path, 1, ZK_JOB_MAX_STACK, &q->depth_rows) ||
        zk__int(p, v, "layers", path, 1, ZK_JOB_MAX_STACK, &q->layers) ||
        zk__num(p, v, "base", path, ZK__RANGE_GE0 | ZK__RANGE_M, &q->base))
        return -1;
    json_t *sd = json_object_get(v, "side");
    if (sd) {
        const char *t = json_is_string(sd) ? json_string_value(sd) : "";
        if (strcmp(t, "-y") && strcmp(t, "+y"))
            return zk_fail_msg(p->msg, p->cap, "%sside: want \"-y\" or \"+y\" (of the track axis)", path);
        q->side = t[0] == '+' ? 1 : -1;
    }
    if (q->side < 0 && !(q->near_edge_y < 0))
        return zk_fail_msg(p->msg, p->cap,
                           "%snear_edge_y: %g must be < 0 (a pallet on the -y side; \"side\": \"+y\" stands it on "
                           "the other)", path, q->near_edge_y);
    if (q->side > 0 && !(q->near_edge_y > 0))
        return zk_fail_msg(p->msg, p->cap, "%snear_edge_y: %g must be > 0 (a pallet on the +y side)", path,
                           q->near_edge_y);
    return 0;
}

static int zk__read(zk__jp_t *p, json_t *root, zk_job_t *j)
{
    int bad = 0;
    if (zk_jknown(root, "job", zk__top_keys, p->msg, p->cap)) return -1;
    json_t *f = json_object_get(root, "format");
    if (!f) return zk_fail_msg(p->msg, p->cap, "format: missing (want \"%s\")", ZK_JOB_FORMAT);
    if (!json_is_string(f) || strcmp(json_string_value(f), ZK_JOB_FORMAT))
        return zk_fail_msg(p->msg, p->cap, "format: want \"%s\"", ZK_JOB_FORMAT);
    json_t *mo = json_object_get(root, "model");
    if (mo) {
        const char *v = json_is_string(mo) ? json_string_value(mo) : NULL;
        if (!v || !*v || strlen(v) >= sizeof j->model || strlen(v) != json_string_length(mo))
            return zk_fail_msg(p->msg, p->cap, "model: want a shipped model's name or a path relative to the job "
                                               "file (a string of 1 to %d bytes)", ZK_JOB_MODEL_MAX - 1);
        snprintf(j->model, sizeof j->model, "%s", v);
    }
    if (zk__nums(p, root, "brick", "", 3, 3, ZK__RANGE_GT0, j->brick, NULL) ||
        zk__num(p, root, "flange_above_top", "", ZK__RANGE_GE0 | ZK__RANGE_M, &j->flange_above_top) ||
        zk__nums(p, root, "approach", "", 3, 3, ZK__RANGE_M, j->approach, NULL) ||
        zk__num(p, root, "depart", "", ZK__RANGE_GE0 | ZK__RANGE_M, &j->depart))
        return -1;
    /* the brick sizes every position and box of the plan: bounded, so none
     * is blamed on a wall or an obstacle it derives */
    for (int k = 0; k < 3; k++) {
        char v[32];
        zk_fmt_double(v, sizeof v, j->brick[k]);
        if (!(j->brick[k] <= ZK_JOB_MAX_BRICK))
            return zk_fail_msg(p->msg, p->cap, "brick[%d]: %s m is beyond %g m: want metres", k, v, ZK_JOB_MAX_BRICK);
        if (!(j->brick[k] >= ZK_JOB_MIN_SIZE)) /* SPEC 11.4: a degenerate brick makes degenerate boxes */
            return zk_fail_msg(p->msg, p->cap, "brick[%d]: %s m is below %g m (1 mm): want metres", k, v,
                               ZK_JOB_MIN_SIZE);
    }
    json_t *ph = zk__obj(p, root, "pallet_helpers", "", zk__helper_keys, &bad);
    if (bad) return -1;
    if (ph && (zk__num(p, ph, "y", "pallet_helpers.", ZK__RANGE_M, &j->helper_y) ||
               zk__num(p, ph, "z", "pallet_helpers.", ZK__RANGE_M, &j->helper_z) ||
               zk__num(p, ph, "depart_dx", "pallet_helpers.", ZK__RANGE_GE0 | ZK__RANGE_M, &j->helper_dx)))
        return -1;
    json_t *nz = zk__obj(p, root, "nozzle", "", zk__nozzle_keys, &bad);
    if (bad) return -1;
    if (nz && (zk__nums(p, nz, "position", "nozzle.", 3, 3, ZK__RANGE_M, j->nozzle, NULL) ||
               zk__num(p, nz, "pass_z", "nozzle.", ZK__RANGE_M, &j->pass_z) ||
               zk__num(p, nz, "pass_half", "nozzle.", ZK__RANGE_GE0 | ZK__RANGE_M, &j->pass_half) ||
               zk__nums(p, nz, "depart", "nozzle.", 3, 3, ZK__RANGE_M, j->nozzle_depart, NULL)))
        return -1;
    if (!(j->nozzle[2] >= ZK_JOB_MIN_SIZE)) { /* its stand (an obstacle) reaches from the floor to it */
        char v[32];
        zk_fmt_double(v, sizeof v, j->nozzle[2]);
        if (!(j->nozzle[2] > 0))
            return zk_fail_msg(p->msg, p->cap, "nozzle.position[2]: %s must be > 0 (above the floor)", v);
        return zk_fail_msg(p->msg, p->cap, "nozzle.position[2]: %s m is below %g m (1 mm; its stand is an obstacle)",
                           v, ZK_JOB_MIN_SIZE);
    }
    json_t *rq = zk__obj(p, root, "request", "", zk__request_keys, &bad);
    if (bad) return -1;
    if (rq) {
        const char *P = "request.";
        if (zk__nums(p, rq, "criteria_coefficients", P, 5, 6, ZK__RANGE_GE0, j->weights, &j->n_weights) ||
            zk__int(p, rq, "max_feval", P, 1, ZK_MAX_FEVAL, &j->max_feval) ||
            zk__int(p, rq, "interpolation_points", P, 0, ZK_MAX_INTERP, &j->interpolation_points) ||
            zk__num(p, rq, "time_limit_s", P, ZK__RANGE_GT0, &j->time_limit_s) ||
            zk__nums(p, rq, "extaxis_bounds", P, 2, 2, ZK__RANGE_ANY, j->bounds, NULL) ||
            zk__num(p, rq, "clearance_margin", P, ZK__RANGE_GE0, &j->clearance_margin) ||
            zk__num(p, rq, "accel_factor", P, ZK__RANGE_GE0, &j->accel_factor))
            return -1;
        json_t *tm = json_object_get(rq, "time_model"); /* SPEC 13 */
        if (tm) {
            const char *s = json_string_value(tm);
            if (!s || (strcmp(s, "velocity") && strcmp(s, "accel")))
                return zk_fail_msg(p->msg, p->cap, "request.time_model: want \"velocity\" or \"accel\"");
            j->time_model = strcmp(s, "accel") == 0 ? ZK_TIME_ACCEL : ZK_TIME_VELOCITY;
        }
        json_t *ob = json_object_get(rq, "obstacles");
        if (ob) {
            if (!json_is_boolean(ob)) return zk_fail_msg(p->msg, p->cap, "request.obstacles: want true or false");
            j->obstacles = json_is_true(ob);
        }
    }
    /* the request settings by the library's rule (the track limits wait
     * for a model: zk_job_check), refused here naming the key, not once
     * per cycle by validation */
    if (zk_job_check_settings(j, NULL, j->obstacles, NULL, p->msg, p->cap)) {
        char why[ZK_MSG_MAX];
        snprintf(why, sizeof why, "%s", p->msg);
        return zk_fail_msg(p->msg, p->cap, "request.%s", why);
    }
    json_t *bl = zk__obj(p, root, "baseline", "", zk__baseline_keys, &bad);
    if (bad) return -1;
    if (bl && (zk__num(p, bl, "track", "baseline.", ZK__RANGE_ANY, &j->base_track) ||
               zk__int(p, bl, "follow_from_row", "baseline.", 1, ZK_JOB_MAX_ROWS + 1, &j->follow_from_row) ||
               zk__num(p, bl, "follow_offset", "baseline.", ZK__RANGE_GE0 | ZK__RANGE_M, &j->follow_offset)))
        return -1;
    /* walls and pallets (required); the walls' checks need the brick */
    json_t *ws = json_object_get(root, "walls");
    if (!ws) return zk_fail_msg(p->msg, p->cap, "walls: missing (want an array of 1 to %d walls)", ZK_JOB_MAX_WALLS);
    if (!json_is_array(ws) || json_array_size(ws) < 1 || json_array_size(ws) > ZK_JOB_MAX_WALLS)
        return zk_fail_msg(p->msg, p->cap, "walls: want an array of 1 to %d walls", ZK_JOB_MAX_WALLS);
    j->n_walls = (int)json_array_size(ws);
    for (int i = 0; i < j->n_walls; i++)
        if (zk__wall(p, json_array_get(ws, (size_t)i), i, j, &j->walls[i])) return -1;
    json_t *ps = json_object_get(root, "pallets");
    if (!ps)
        return zk_fail_msg(p->msg, p->cap, "pallets: missing (want an array of 1 to %d pallets)", ZK_JOB_MAX_PALLETS);
    if (!json_is_array(ps) || json_array_size(ps) < 1 || json_array_size(ps) > ZK_JOB_MAX_PALLETS)
        return zk_fail_msg(p->msg, p->cap, "pallets: want an array of 1 to %d pallets", ZK_JOB_MAX_PALLETS);
    j->n_pallets = (int)json_array_size(ps);
    for (int i = 0; i < j->n_pallets; i++) {
        if (zk__pallet(p, json_array_get(ps, (size_t)i), i, &j->pallets[i])) return -1;
        double edge = j->pallets[i].centre_x + 2 * j->brick[0];
        if (!(j->nozzle[0] > edge))
            return zk_fail_msg(p->msg, p->cap,
                               "nozzle.position[0]: %g must be larger than pallets[%d].centre_x + 2 L = %g", j->nozzle[0],
                               i, edge);
    }
    return j->obstacles ? zk_job_obstacle_values(j, p->msg, p->cap) : 0;
}

int zk_job_obstacle_values(const zk_job_t *j, char *msg, size_t cap)
{
    for (int i = 0; i < j->n_pallets; i++)
        if (!(j->pallets[i].base >= ZK_JOB_MIN_SIZE)) {
            char v[32];
            zk_fmt_double(v, sizeof v, j->pallets[i].base);
            return zk_fail_msg(msg, cap,
                               "pallets[%d].base: %s m is below %g m (1 mm) with obstacles on: the pallet's base is "
                               "an obstacle box", i, v, ZK_JOB_MIN_SIZE);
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
