/* tools/calib/poses_gen.c - the calibration pose sets of SPEC 9 (see
 * poses_gen.h): the cell's keys of the setup JSON, the link shapes from
 * the library's FK, the checks, aiming the wrist, the three set kinds. */
#include "calib/poses_gen.h"
#include "common/json_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define ZK__DEG 0.017453292519943295
#define ZK__FACING_MAX (30 * ZK__DEG)
#define ZK__SIGHT_RADIUS 0.005 /* beam clearance */
#define ZK__SIGHT_STOP 0.02    /* the last 20 mm before a reflector belong to its holder */

static const char *const zk__drop_names[ZK_DROP_COUNT] = {
    "kept", "unreachable", "limits", "facing", "cage", "self", "sight"};

const char *zk_drop_name(int d) { return d >= 0 && d < ZK_DROP_COUNT ? zk__drop_names[d] : "?"; }

/* NULL-terminated: also the known keys of link_radii */
static const char *const zk__link_names[ZK_CELL_NLINKS + 1] = {"base", "lower_arm", "elbow",
                                                              "forearm", "wrist", NULL};

/* ---- parsing ------------------------------------------------------------ */

static int zk__values(json_t *o, const char *key, const char *set, double scale, double *out,
                      int *n, char *msg, size_t cap)
{
    char name[96];
    snprintf(name, sizeof name, "sets.%s.%s", set, key);
    if (zk_jnums_in(json_object_get(o, key), name, out, 1, ZK_GEN_MAX_VALUES, n, msg, cap)) return -1;
    for (int i = 0; i < *n; i++) out[i] *= scale;
    return 0;
}

static int zk__set(json_t *o, int idx, zk_gen_set_t *s, char *msg, size_t cap)
{
    static const char *const known[] = {"name", "kind", "track", "q1_deg", "q2_deg", "q3_deg",
                                        "q4_deg", "positions", "offset_toward_tracker",
                                        "y", "z", NULL};
    char where[64];
    snprintf(where, sizeof where, "sets[%d]", idx);
    if (zk_jobject(o, where, known, msg, cap)) return -1;
    json_t *v = json_object_get(o, "name");
    if (!json_is_string(v) || json_string_length(v) == 0 ||
        json_string_length(v) >= ZK_CAL_NAME_MAX || strchr(json_string_value(v), ',')) {
        snprintf(msg, cap, "%s.name: want a set name (no commas, < %d characters)", where,
                 ZK_CAL_NAME_MAX);
        return -1;
    }
    strcpy(s->name, json_string_value(v));
    snprintf(where, sizeof where, "sets.%s", s->name);
    char key[96];
    snprintf(key, sizeof key, "%s.track", where);
    if (zk_jreal(json_object_get(o, "track"), key, -10, 10, &s->track, msg, cap)) return -1;
    const char *kind = json_string_value(json_object_get(o, "kind"));
    if (!kind) kind = "";
    if (strcmp(kind, "grid") == 0) {
        s->kind = ZK_GEN_GRID;
        static const char *const qk[4] = {"q1_deg", "q2_deg", "q3_deg", "q4_deg"};
        for (int j = 0; j < 4; j++)
            if (zk__values(o, qk[j], s->name, ZK__DEG, s->q[j], &s->nq[j], msg, cap)) return -1;
    } else if (strcmp(kind, "tool_down") == 0) {
        s->kind = ZK_GEN_TOOL_DOWN;
        v = json_object_get(o, "positions");
        snprintf(key, sizeof key, "%s.positions", where);
        long n;
        if (zk_jlist(v, key, 1, ZK_GEN_MAX_POINTS, "rows [x, y, z]", &n, msg, cap)) return -1;
        s->npts = (int)json_array_size(v);
        if (zk_jrows(v, key, &s->pts[0][0], s->npts, 3, msg, cap)) return -1;
    } else if (strcmp(kind, "plane") == 0) {
        s->kind = ZK_GEN_PLANE;
        s->offset = 0.1;
        snprintf(key, sizeof key, "%s.offset_toward_tracker", where);
        if ((v = json_object_get(o, "offset_toward_tracker")) &&
            zk_jreal(v, key, 0, 2, &s->offset, msg, cap))
            return -1;
        if (zk__values(o, "y", s->name, 1, s->y, &s->ny, msg, cap) ||
            zk__values(o, "z", s->name, 1, s->z, &s->nz, msg, cap))
            return -1;
    } else {
        snprintf(key, sizeof key, "%s.kind", where);
        return zk_jwant(msg, cap, key, "grid, tool_down or plane, not '%s'", kind);
    }
    return 0;
}

/* The setup's tracker, reflectors and normals (genposes needs all three)
 * and the cell's default shapes and sight limits. */
static int zk__cell_defaults(const char *text, size_t len, zk_cell_t *c, char *msg, size_t cap)
{
    zk_cal_setup_t s;
    if (zk_cal_setup_parse(text, len, &s, msg, cap)) return -1;
    if (!s.has_tracker) {
        snprintf(msg, cap, "tracker_position_world_approx: missing (genposes aims at it)");
        return -1;
    }
    if (s.normal[0][0] == 0 && s.normal[0][1] == 0 && s.normal[0][2] == 0) {
        snprintf(msg, cap, "reflector_normals_tool0: missing (genposes checks the facing)");
        return -1;
    }
    memcpy(c->tracker_w, s.tracker_w, sizeof c->tracker_w);
    memcpy(c->refl, s.refl, sizeof c->refl);
    memcpy(c->normal, s.normal, sizeof c->normal);
    c->facing_max = ZK__FACING_MAX;
    c->sight_radius = ZK__SIGHT_RADIUS;
    c->sight_stop = ZK__SIGHT_STOP;
    static const double radius[ZK_CELL_NLINKS] = {0.30, 0.15, 0.15, 0.12, 0.10};
    memcpy(c->link_radius, radius, sizeof radius);
    static const double glo[3] = {-0.12, -0.14, 0.0}, ghi[3] = {0.12, 0.14, 0.36};
    memcpy(c->grip_lo, glo, sizeof glo);
    memcpy(c->grip_hi, ghi, sizeof ghi);
    return 0;
}

/* link_radii (optional): the capsules' radii by link name. */
static int zk__cell_links(json_t *root, zk_cell_t *c, char *msg, size_t cap)
{
    json_t *v = json_object_get(root, "link_radii");
    char key[96];
    if (!v) return 0;
    if (zk_jobject(v, "link_radii", zk__link_names, msg, cap)) return -1;
    for (int i = 0; i < ZK_CELL_NLINKS; i++) {
        json_t *e = json_object_get(v, zk__link_names[i]);
        snprintf(key, sizeof key, "link_radii.%s", zk__link_names[i]);
        if (e && zk_jreal(e, key, 0.01, 1.0, &c->link_radius[i], msg, cap)) return -1;
    }
    return 0;
}

/* gripper_box_tool0 (optional): min and max; the box (given or the
 * default) must not be empty. */
static int zk__cell_gripper(json_t *root, zk_cell_t *c, char *msg, size_t cap)
{
    json_t *v = json_object_get(root, "gripper_box_tool0");
    if (v) {
        /* unknown keys are errors at every level (SPEC 6.7): "mins" was ignored */
        static const char *const gk[] = {"min", "max", NULL};
        if (zk_jobject(v, "gripper_box_tool0", gk, msg, cap)) return -1;
        if (zk_jnums(json_object_get(v, "min"), "gripper_box_tool0.min", c->grip_lo, 3, msg, cap) ||
            zk_jnums(json_object_get(v, "max"), "gripper_box_tool0.max", c->grip_hi, 3, msg, cap))
            return -1;
    }
    for (int i = 0; i < 3; i++)
        if (!(c->grip_hi[i] > c->grip_lo[i])) {
            snprintf(msg, cap, "gripper_box_tool0: max[%d] must exceed min[%d]", i, i);
            return -1;
        }
    return 0;
}

/* cage[i]: a box {name, min, max} added to the cell. */
static int zk__cell_box(json_t *b, size_t i, zk_cell_t *c, char *msg, size_t cap)
{
    static const char *const bk[] = {"name", "min", "max", NULL};
    char key[96], k2[112];
    snprintf(key, sizeof key, "cage[%zu]", i);
    if (zk_jobject(b, key, bk, msg, cap)) return -1;
    double lo[3], hi[3];
    snprintf(k2, sizeof k2, "%s.min", key);
    if (zk_jnums(json_object_get(b, "min"), k2, lo, 3, msg, cap)) return -1;
    snprintf(k2, sizeof k2, "%s.max", key);
    if (zk_jnums(json_object_get(b, "max"), k2, hi, 3, msg, cap)) return -1;
    for (int d = 0; d < 3; d++)
        if (!(hi[d] > lo[d])) {
            snprintf(msg, cap, "%s: max[%d] must exceed min[%d]", key, d, d);
            return -1;
        }
    const char *nm = json_string_value(json_object_get(b, "name"));
    if (nm && strlen(nm) >= ZK_CAL_NAME_MAX) {
        snprintf(msg, cap, "%s.name: longer than %d characters", key, ZK_CAL_NAME_MAX - 1);
        return -1;
    }
    if (nm) strcpy(c->box_name[c->nboxes], nm);
    else snprintf(c->box_name[c->nboxes], ZK_CAL_NAME_MAX, "box %zu", i);
    zk_shape_box_aabb(&c->box[c->nboxes++], lo, hi);
    return 0;
}

/* cage (optional): at most ZK_CELL_MAX_BOXES boxes. */
static int zk__cell_cage(json_t *root, zk_cell_t *c, char *msg, size_t cap)
{
    json_t *v = json_object_get(root, "cage");
    if (!v) return 0;
    long n;
    if (zk_jarray(v, "cage", ZK_CELL_MAX_BOXES, "boxes", &n, msg, cap)) return -1;
    for (size_t i = 0; i < json_array_size(v); i++)
        if (zk__cell_box(json_array_get(v, i), i, c, msg, cap)) return -1;
    return 0;
}

/* sets (optional): the pose sets, names unique, at most
 * ZK_GEN_MAX_CANDIDATES candidate poses in all. */
static int zk__cell_sets(json_t *root, zk_cell_t *c, char *msg, size_t cap)
{
    json_t *v = json_object_get(root, "sets");
    long cand = 0;
    if (!v) return 0;
    long n;
    if (zk_jarray(v, "sets", ZK_GEN_MAX_SETS, "sets", &n, msg, cap)) return -1;
    for (size_t i = 0; i < json_array_size(v); i++) {
        if (zk__set(json_array_get(v, i), (int)i, &c->set[i], msg, cap)) return -1;
        for (size_t k = 0; k < i; k++)
            if (strcmp(c->set[k].name, c->set[i].name) == 0) {
                snprintf(msg, cap, "sets[%zu].name: '%s' is used twice", i, c->set[i].name);
                return -1;
            }
        const zk_gen_set_t *st = &c->set[i];
        cand += st->kind == ZK_GEN_GRID ? (long)st->nq[0] * st->nq[1] * st->nq[2] * st->nq[3]
              : st->kind == ZK_GEN_TOOL_DOWN ? st->npts : 2L * st->ny * st->nz;
        if (cand > ZK_GEN_MAX_CANDIDATES) {
            snprintf(msg, cap, "sets[%zu]: more than %d candidate poses in all", i,
                     ZK_GEN_MAX_CANDIDATES);
            return -1;
        }
        c->nsets++;
    }
    return 0;
}

int zk_cell_parse(const char *text, size_t len, zk_cell_t *c, char *msg, size_t cap)
{
    memset(c, 0, sizeof *c);
    if (zk__cell_defaults(text, len, c, msg, cap)) return -1;
    json_t *root = zk_jload(text, len, msg, cap);
    if (!root) return -1;
    int rc = zk__cell_links(root, c, msg, cap) || zk__cell_gripper(root, c, msg, cap) ||
                     zk__cell_cage(root, c, msg, cap) || zk__cell_sets(root, c, msg, cap)
                 ? -1
                 : 0;
    json_decref(root);
    return rc;
}

/* ---- geometry ----------------------------------------------------------- */

/* The robot's shapes at q: links 0..4 as capsules, the gripper as a box. */
static void zk__shapes(const zk_cell_t *c, const zk_model_t *m, const zk_fk_t *fk,
                       zk_shape_t link[ZK_CELL_NLINKS], zk_shape_t *grip)
{
    const zk_tf_t *F = fk->frame;
    double up[3], a[3], b[3];
    /* up: z0, or -z0 when the S axis's frame is turned over (SPEC 12) */
    const double sg = m->prep.flip0 ? -1.0 : 1.0;
    zk_rot_col(F[0].R, 2, up);
    for (int i = 0; i < 3; i++) {
        up[i] *= sg;
        a[i] = F[0].p[i] + up[i] * (m->carriage_height + c->link_radius[0]);
        b[i] = F[0].p[i] + up[i] * (sg * m->joint[1].d);
    }
    zk_shape_capsule(&link[0], a, b, c->link_radius[0]);
    zk_shape_capsule(&link[1], F[1].p, F[2].p, c->link_radius[1]);
    zk_shape_capsule(&link[2], F[2].p, F[3].p, c->link_radius[2]);
    zk_shape_capsule(&link[3], F[3].p, F[4].p, c->link_radius[3]);
    zk_shape_capsule(&link[4], F[4].p, F[6].p, c->link_radius[4]);
    memset(grip, 0, sizeof *grip);
    grip->kind = ZK_SHAPE_BOX;
    double mid[3];
    for (int i = 0; i < 3; i++) {
        mid[i] = 0.5 * (c->grip_lo[i] + c->grip_hi[i]);
        grip->h[i] = 0.5 * (c->grip_hi[i] - c->grip_lo[i]);
    }
    zk_tf_apply(&F[6], mid, grip->c);
    memcpy(grip->R, F[6].R, sizeof grip->R);
}

/* Least cosine between a reflector's normal and its direction to the
 * tracker; *worst gets that reflector. */
static double zk__facing(const zk_cell_t *c, const zk_tf_t *T, int *worst)
{
    double least = 2;
    for (int k = 0; k < ZK_CAL_NREFL; k++) {
        double p[3], n[3], d[3];
        zk_tf_apply(T, c->refl[k], p);
        zk_rot_apply(T->R, c->normal[k], n);
        zk_vec3_sub(c->tracker_w, p, d);
        double dn = zk_vec3_norm(d);
        double cs = dn > 0 ? zk_vec3_dot(n, d) / dn : -1;
        if (cs < least) {
            least = cs;
            if (worst) *worst = k;
        }
    }
    return least;
}

static int zk__joints_ok(const zk_model_t *m, const double q[ZK_NJ], int *bad)
{
    for (int j = 0; j < ZK_NJ; j++)
        if (!(q[j] > m->joint[j].min + 1e-9 && q[j] < m->joint[j].max - 1e-9)) {
            *bad = j;
            return 0;
        }
    *bad = -1;
    return zk_model_cable_ok(m, q[4], q[6]);
}

zk_drop zk_pose_check(const zk_cell_t *c, const zk_model_t *m, const double q[ZK_NJ],
                      char *what, size_t wl)
{
    char dummy[8];
    if (!what) {
        what = dummy;
        wl = sizeof dummy;
    }
    what[0] = '\0';
    int bad;
    if (!zk__joints_ok(m, q, &bad)) {
        if (bad >= 0) snprintf(what, wl, "joint %d", bad);
        else snprintf(what, wl, "cable |q4 + q6|");
        return ZK_DROP_LIMITS;
    }
    zk_fk_t fk;
    if (zk_fk(m, q, &fk)) {
        snprintf(what, wl, "non-finite joints");
        return ZK_DROP_LIMITS;
    }
    int worst = 0;
    if (zk__facing(c, &fk.frame[6], &worst) < cos(c->facing_max)) {
        snprintf(what, wl, "reflector %d", worst + 1);
        return ZK_DROP_FACING;
    }
    zk_shape_t link[ZK_CELL_NLINKS], grip;
    zk__shapes(c, m, &fk, link, &grip);
    /* the base stands on the carriage and the track: it is placed, not posed */
    for (int b = 0; b < c->nboxes; b++) {
        for (int l = 1; l < ZK_CELL_NLINKS; l++)
            if (zk_collide(&link[l], &c->box[b])) {
                snprintf(what, wl, "%s and cage box '%s'", zk__link_names[l], c->box_name[b]);
                return ZK_DROP_CAGE;
            }
        if (zk_collide(&grip, &c->box[b])) {
            snprintf(what, wl, "gripper and cage box '%s'", c->box_name[b]);
            return ZK_DROP_CAGE;
        }
    }
    /* non-adjacent pairs of the chain base, lower arm, elbow, forearm, wrist, gripper */
    for (int i = 0; i < ZK_CELL_NLINKS + 1; i++)
        for (int j = i + 2; j < ZK_CELL_NLINKS + 1; j++) {
            const zk_shape_t *y = j == ZK_CELL_NLINKS ? &grip : &link[j];
            /* two links joined by one shorter than their radii always touch
             * at the joint (an arm with a short a2: the lower arm and the
             * forearm): adjacent in effect, not a collision */
            const zk_shape_t *mid = &link[i + 1];
            double ml[3];
            zk_vec3_sub(mid->b, mid->a, ml);
            if (j == i + 2 && j < ZK_CELL_NLINKS && zk_vec3_norm(ml) < link[i].r + y->r) continue;
            if (zk_collide(&link[i], y)) {
                snprintf(what, wl, "%s and %s", zk__link_names[i],
                         j == ZK_CELL_NLINKS ? "gripper" : zk__link_names[j]);
                return ZK_DROP_SELF;
            }
        }
    for (int k = 0; k < ZK_CAL_NREFL; k++) {
        double p[3], d[3];
        zk_tf_apply(&fk.frame[6], c->refl[k], p);
        zk_vec3_sub(c->tracker_w, p, d);
        double dn = zk_vec3_norm(d);
        if (dn <= c->sight_stop) continue;
        for (int i = 0; i < 3; i++) p[i] += d[i] / dn * c->sight_stop;
        zk_shape_t ray;
        zk_shape_capsule(&ray, c->tracker_w, p, c->sight_radius);
        const char *hit = NULL;
        for (int b = 0; b < c->nboxes && !hit; b++)
            if (zk_collide(&ray, &c->box[b])) hit = c->box_name[b];
        for (int l = 0; l < ZK_CELL_NLINKS && !hit; l++)
            if (zk_collide(&ray, &link[l])) hit = zk__link_names[l];
        if (!hit && zk_collide(&ray, &grip)) hit = "gripper";
        if (hit) {
            snprintf(what, wl, "reflector %d behind %s", k + 1, hit);
            return ZK_DROP_SIGHT;
        }
    }
    return ZK_DROP_NONE;
}

/* ---- aiming ------------------------------------------------------------- */

static double zk__aim_score(const zk_cell_t *c, const zk_model_t *m, const double q[ZK_NJ])
{
    zk_fk_t fk;
    if (zk_fk(m, q, &fk)) return -2;
    return zk__facing(c, &fk.frame[6], NULL);
}

double zk_aim_wrist(const zk_cell_t *c, const zk_model_t *m, double q[ZK_NJ])
{
    const double margin = 2 * ZK__DEG;
    double lo5 = m->joint[5].min + margin, hi5 = m->joint[5].max - margin;
    /* T within its limits and, where the model has one, the cable's */
    double lo6 = m->joint[6].min + margin, hi6 = m->joint[6].max - margin;
    if (m->cable_limit > 0) {
        lo6 = fmax(m->joint[6].min, -m->cable_limit - q[4]) + margin;
        hi6 = fmin(m->joint[6].max, m->cable_limit - q[4]) - margin;
    }
    double best = -3, b5 = 0, b6 = 0, t[ZK_NJ];
    memcpy(t, q, sizeof t);
    if (lo6 > hi6) return best;
    const double step = 10 * ZK__DEG;
    for (double a = lo5; a <= hi5; a += step)
        for (double b = lo6; b <= hi6; b += step) {
            t[5] = a;
            t[6] = b;
            double s = zk__aim_score(c, m, t);
            if (s > best) {
                best = s;
                b5 = a;
                b6 = b;
            }
        }
    /* pattern search around the best grid point */
    for (double h = step / 2; h > 0.05 * ZK__DEG; h /= 2) {
        int moved = 1;
        while (moved) {
            moved = 0;
            static const int dir[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
            for (int d = 0; d < 4; d++) {
                t[5] = b5 + h * dir[d][0];
                t[6] = b6 + h * dir[d][1];
                if (t[5] < lo5 || t[5] > hi5 || t[6] < lo6 || t[6] > hi6) continue;
                double s = zk__aim_score(c, m, t);
                if (s > best + 1e-12) {
                    best = s;
                    b5 = t[5];
                    b6 = t[6];
                    moved = 1;
                }
            }
        }
    }
    q[5] = b5;
    q[6] = b6;
    return best;
}

/* ---- the sets ----------------------------------------------------------- */

typedef struct zk__gen_t {
    const zk_cell_t *c;
    const zk_model_t *m;
    zk_meas_list_t *out;
    int (*drops)[ZK_DROP_COUNT];
    int set, kept_in_set, val_every;
    FILE *explain;
} zk__gen_t;

static int zk__emit(zk__gen_t *g, const double q[ZK_NJ], zk_drop pre)
{
    zk_drop d = pre;
    char what[96] = "";
    if (d == ZK_DROP_NONE) d = zk_pose_check(g->c, g->m, q, what, sizeof what);
    g->drops[g->set][d]++;
    if (g->explain && d != ZK_DROP_NONE) {
        fprintf(g->explain, "%s", g->c->set[g->set].name);
        for (int j = 0; j < ZK_NJ; j++) fprintf(g->explain, " %.4f", q[j]);
        fprintf(g->explain, ": %s%s%s\n", zk_drop_name(d), what[0] ? ": " : "", what);
    }
    if (d != ZK_DROP_NONE) return 0;
    zk_meas_t me;
    memset(&me, 0, sizeof me);
    me.set = zk_meas_set_index(g->out, g->c->set[g->set].name);
    if (me.set < 0) return -1;
    memcpy(me.q, q, sizeof me.q);
    g->kept_in_set++;
    me.val = g->val_every > 0 && g->kept_in_set % g->val_every == 0;
    return zk_meas_add(g->out, &me);
}

static void zk__frame(const double x[3], const double z[3], const double p[3], zk_tf_t *T)
{
    double y[3];
    zk_vec3_cross(z, x, y);
    for (int i = 0; i < 3; i++) {
        T->R[i][0] = x[i];
        T->R[i][1] = y[i];
        T->R[i][2] = z[i];
        T->p[i] = p[i];
    }
}

static int zk__grid(zk__gen_t *g, const zk_gen_set_t *s)
{
    double q[ZK_NJ] = {s->track};
    for (int a = 0; a < s->nq[0]; a++)
        for (int b = 0; b < s->nq[1]; b++)
            for (int c = 0; c < s->nq[2]; c++)
                for (int d = 0; d < s->nq[3]; d++) {
                    q[1] = s->q[0][a];
                    q[2] = s->q[1][b];
                    q[3] = s->q[2][c];
                    q[4] = s->q[3][d];
                    zk_aim_wrist(g->c, g->m, q);
                    if (zk__emit(g, q, ZK_DROP_NONE)) return -1;
                }
    return 0;
}

static int zk__tool_down(zk__gen_t *g, const zk_gen_set_t *s)
{
    for (int i = 0; i < s->npts; i++) {
        double best = -3, bq[ZK_NJ] = {0};
        for (int k = 0; k < 72; k++) { /* yaw in 5 deg steps */
            double yaw = k * 5 * ZK__DEG, x[3] = {cos(yaw), sin(yaw), 0}, z[3] = {0, 0, -1};
            zk_tf_t T;
            zk__frame(x, z, s->pts[i], &T);
            double q[ZK_NJ] = {s->track};
            if (zk_ik_nearest(g->m, &T, s->track, ZK_CONFIG_ANY, NULL, NULL, q + 1)) continue;
            double sc = zk__aim_score(g->c, g->m, q);
            if (sc > best) {
                best = sc;
                memcpy(bq, q, sizeof bq);
            }
        }
        if (zk__emit(g, bq, best < -2 ? ZK_DROP_UNREACHABLE : ZK_DROP_NONE)) return -1;
    }
    return 0;
}

static int zk__plane(zk__gen_t *g, const zk_gen_set_t *s)
{
    /* the plane across the track through the S axis, moved along the track
     * toward the tracker off the singular axis; its y runs across the track
     * (z_W x the track's direction), its z is z_W (SPEC 12.3: any track) */
    double q0[ZK_NJ] = {s->track};
    zk_fk_t fk;
    if (zk_fk(g->m, q0, &fk)) return -1;
    const double *dir = g->m->prep.track_dir, *o = fk.frame[0].p;
    double lat[3] = {-dir[1], dir[0], 0}, tw = 0;
    for (int i = 0; i < 3; i++) tw += (g->c->tracker_w[i] - o[i]) * dir[i];
    double t = tw >= 0 ? s->offset : -s->offset;
    /* where P sits in tool0: the same for every pose */
    double d[3], off[3];
    zk_vec3_sub(fk.frame[4].p, fk.frame[6].p, d);
    zk_rot_tapply(fk.frame[6].R, d, off);
    for (int a = 0; a < s->ny; a++)
        for (int b = 0; b < s->nz; b++) {
            double P[3] = {o[0] + t * dir[0] + s->y[a] * lat[0], o[1] + t * dir[1] + s->y[a] * lat[1],
                           s->z[b]};
            /* tool z horizontal, away from the S axis; tool x up */
            double z[3] = {P[0] - fk.frame[0].p[0], P[1] - fk.frame[0].p[1], 0};
            double n = sqrt(z[0] * z[0] + z[1] * z[1]);
            if (n < 1e-9) {
                z[0] = 1;
                n = 1;
            }
            z[0] /= n;
            z[1] /= n;
            double up[3] = {0, 0, 1};
            zk_tf_t T;
            zk__frame(up, z, P, &T);
            double Roff[3]; /* tool0 = P - R off */
            zk_rot_apply(T.R, off, Roff);
            for (int i = 0; i < 3; i++) T.p[i] = P[i] - Roff[i];
            /* q1..q3 from the wrist centre; then q4 and q4 + pi give the two
             * bulge configurations (the bulge turns with R); q5, q6 aimed */
            double q[ZK_NJ] = {s->track};
            if (zk_ik_nearest(g->m, &T, s->track, ZK_CONFIG_ANY, NULL, NULL, q + 1)) {
                if (zk__emit(g, q, ZK_DROP_UNREACHABLE) || zk__emit(g, q, ZK_DROP_UNREACHABLE))
                    return -1;
                continue;
            }
            double q4 = q[4];
            for (int k = 0; k < 2; k++) {
                q[4] = q4 + k * M_PI;
                if (q[4] > M_PI) q[4] -= 2 * M_PI;
                zk_aim_wrist(g->c, g->m, q);
                if (zk__emit(g, q, ZK_DROP_NONE)) return -1;
            }
        }
    return 0;
}

int zk_genposes(const zk_cell_t *c, const zk_model_t *m, int val_every, FILE *explain,
                zk_meas_list_t *out, int drops[ZK_GEN_MAX_SETS][ZK_DROP_COUNT], char *msg,
                size_t cap)
{
    memset(out, 0, sizeof *out);
    memset(drops, 0, sizeof(int) * ZK_GEN_MAX_SETS * ZK_DROP_COUNT);
    zk__gen_t g = {c, m, out, drops, 0, 0, val_every, explain};
    for (int s = 0; s < c->nsets; s++) {
        g.set = s;
        g.kept_in_set = 0;
        const zk_gen_set_t *st = &c->set[s];
        int rc = st->kind == ZK_GEN_GRID ? zk__grid(&g, st)
               : st->kind == ZK_GEN_TOOL_DOWN ? zk__tool_down(&g, st) : zk__plane(&g, st);
        if (rc) {
            snprintf(msg, cap, "set '%s': out of memory", st->name);
            zk_meas_free(out);
            return -1;
        }
    }
    return 0;
}
