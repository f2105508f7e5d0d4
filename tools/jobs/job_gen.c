/* tools/jobs/job_gen.c - the generator of SPEC 11.2: the plan (one cycle per
 * laid pair, its pallet pair), each cycle's request, its obstacles and the
 * baseline track values. The only place where a job's geometry becomes
 * poses. */
#include "jobs/job.h"
#include "common/fmt.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ZK__SQRT1_2 0.70710678118654752440
/* tool0 z = -z_W; x = -y_W at the pallets (+y_W at a "+y" pallet, the
 * mirror image: y = +x_W), +x_W at the nozzle */
static const double zk__q_pallet[4] = {0, ZK__SQRT1_2, -ZK__SQRT1_2, 0};
static const double zk__q_pallet_plus[4] = {0, ZK__SQRT1_2, ZK__SQRT1_2, 0};
static const double zk__q_nozzle[4] = {0, 1, 0, 0};
static const double zk__q_id[4] = {1, 0, 0, 0};

/* The staircase of a pallet with `layers` layers and `depth` depth rows:
 * positions (i = layer from the top, j = depth row) by the diagonal
 * d = i + j ascending, on a diagonal by i descending. Diagonal d holds
 * i = ihi(d) .. ilo(d). */
static int zk__ihi(int layers, int d) { return d < layers - 1 ? d : layers - 1; }
static int zk__ilo(int depth, int d) { return d - (depth - 1) > 0 ? d - (depth - 1) : 0; }

/* Position pos (0-based) -> (i, j). */
static void zk__stair(int layers, int depth, int pos, int *i_out, int *j_out)
{
    int n = 0;
    for (int d = 0; d <= layers - 1 + depth - 1; d++) {
        int ihi = zk__ihi(layers, d), len = ihi - zk__ilo(depth, d) + 1;
        if (pos < n + len) {
            *i_out = ihi - (pos - n);
            *j_out = d - *i_out;
            return;
        }
        n += len;
    }
    *i_out = *j_out = 0; /* not reached: pos < layers * depth */
}

/* (i, j) -> its position (0-based). */
static int zk__stair_pos(int layers, int depth, int i, int j)
{
    int n = 0, d = i + j;
    for (int e = 0; e < d; e++) n += zk__ihi(layers, e) - zk__ilo(depth, e) + 1;
    return n + zk__ihi(layers, d) - i;
}

static int zk__pallet_pairs(const zk_job_pallet_t *p)
{
    return 2 * p->depth_rows * p->layers;
}

/* Does pair k of row r of wall w overlap an opening's open interior? */
static int zk__in_opening(const zk_job_t *j, const zk_job_wall_t *w, double c, int r)
{
    double L = j->brick[0], H = j->brick[2];
    for (int o = 0; o < w->n_openings; o++) {
        const double *op = w->openings[o];
        if (c - L < op[1] && c + L > op[0] && (r - 1) * H < op[3] && r * H > op[2]) return 1;
    }
    return 0;
}

double zk_job_pair_c(const zk_job_t *j, const zk_job_wall_t *w, int r, int k)
{
    double L = j->brick[0];
    return L + 2 * L * k + (r % 2 == 0 ? w->even_row_shift : 0.0);
}

/* The extra pallets of pallet p toward the nozzle, in that order: those
 * on its side of the track (a pallet across the track is not passed). */
static int zk__extras(const zk_job_t *j, int p, int out[ZK_JOB_MAX_PALLETS])
{
    int n = 0;
    double x0 = j->pallets[p].centre_x;
    for (int q = 0; q < j->n_pallets; q++) {
        double x = j->pallets[q].centre_x;
        if (q == p || j->pallets[q].side != j->pallets[p].side || !(x > x0 && x < j->nozzle[0])) continue;
        int at = n++;
        while (at > 0 && j->pallets[out[at - 1]].centre_x > x) {
            out[at] = out[at - 1];
            at--;
        }
        out[at] = q;
    }
    return n;
}

int zk_job_plan(zk_job_t *j, char *msg, size_t cap)
{
    free(j->cycles);
    j->cycles = NULL;
    j->n_cycles = j->n_skipped = 0;
    j->rows = 0;
    long total = 0;
    for (int w = 0; w < j->n_walls; w++) {
        if (j->walls[w].rows > j->rows) j->rows = j->walls[w].rows;
        total += (long)j->walls[w].pairs * j->walls[w].rows;
    }
    long avail = 0;
    for (int p = 0; p < j->n_pallets; p++) avail += zk__pallet_pairs(&j->pallets[p]);
    j->cycles = calloc((size_t)(total > 0 ? total : 1), sizeof *j->cycles);
    if (!j->cycles) return zk_fail_msg(msg, cap, "out of memory for %ld cycles", total);
    double H = j->brick[2];
    int n = 0;
    for (int r = 1; r <= j->rows; r++)
        for (int w = 0; w < j->n_walls; w++) {
            const zk_job_wall_t *wl = &j->walls[w];
            if (r > wl->rows) continue;
            for (int k = 0; k < wl->pairs; k++) {
                double c = zk_job_pair_c(j, wl, r, k);
                if (zk__in_opening(j, wl, c, r)) {
                    j->n_skipped++;
                    continue;
                }
                zk_job_cycle_t *cy = &j->cycles[n++];
                cy->cycle = n;
                cy->wall = w;
                cy->row = r;
                cy->pair = k;
                cy->c = c;
                cy->place[0] = wl->start[0] + c * wl->u[0];
                cy->place[1] = wl->start[1] + c * wl->u[1];
                cy->place[2] = H * r + j->flange_above_top;
            }
        }
    j->n_cycles = n;
    if (n == 0) {
        zk_job_free(j);
        return zk_fail_msg(msg, cap, "walls: every pair overlaps an opening: nothing to lay");
    }
    if (n > avail) {
        zk_job_free(j);
        return zk_fail_msg(msg, cap, "pallets: %ld pairs for the walls' %d laid pairs", avail, n);
    }
    /* the pallet pair of each cycle, and its groups */
    int p = 0, first = 0; /* the pallet in use and its first cycle index */
    for (int i = 0; i < n; i++) {
        zk_job_cycle_t *cy = &j->cycles[i];
        while (i - first >= zk__pallet_pairs(&j->pallets[p])) first += zk__pallet_pairs(&j->pallets[p++]);
        const zk_job_pallet_t *pl = &j->pallets[p];
        int jj = i - first, li, dj;
        cy->pallet = p;
        cy->position = jj / 2 + 1;
        cy->left_pair = jj % 2;
        zk__stair(pl->layers, pl->depth_rows, jj / 2, &li, &dj);
        cy->layer = pl->layers - li;
        cy->depth = dj + 1;
        int ex[ZK_JOB_MAX_PALLETS], ne = zk__extras(j, p, ex);
        cy->g_pick = 0;
        cy->n_extra = ne;
        cy->g_extra = ne ? 1 : -1;
        cy->g_foam = 1 + ne;
        cy->g_lay = cy->g_foam + 1;
        cy->n_groups = cy->g_lay + 1;
    }
    return 0;
}

/* Where a cycle's poses go: the request (its poses in W through the job's
 * frame f, its groups) and/or their labels (either NULL). One generator
 * writes both, so a label always belongs to the pose of its index. */
typedef struct zk__poses_t {
    zk_request_t *r;
    const zk_job_frame_t *f;
    zk_job_pose_label_t *lab;
    int n;
} zk__poses_t;

/* The labels of a pallet's pose (side 0 right, 1 left, -1 none), of a
 * cycle's pair on its wall, of a pose at the nozzle (wall: the
 * orientation's, or -1). */
static zk_job_pose_label_t zk__at_pallet(int kind, int p, int side)
{
    return (zk_job_pose_label_t){kind, -1, -1, -1, p, 0, 0, side};
}

static zk_job_pose_label_t zk__at_pair(int kind, const zk_job_cycle_t *c)
{
    return (zk_job_pose_label_t){kind, c->wall, c->row, c->pair, -1, 0, 0, -1};
}

static zk_job_pose_label_t zk__at_nozzle(int kind, int wall)
{
    return (zk_job_pose_label_t){kind, wall, -1, -1, -1, 0, 0, -1};
}

/* The label of the next pose (its pose is written by the caller). */
static void zk__label(zk__poses_t *s, zk_job_pose_label_t l)
{
    if (s->lab) s->lab[s->n] = l;
    s->n++;
}

/* Appends a pose given in the job's frame (in W: zk_job_frame) and its label. */
static void zk__pose(zk__poses_t *s, double x, double y, double z, const double q[4], zk_job_pose_label_t l)
{
    if (s->r) {
        zk_pose_t *p = &s->r->poses[s->r->n_poses++];
        const double in[3] = {x, y, z};
        zk_job_frame_point(s->f, in, p->p);
        zk_job_frame_quat(s->f, q, p->q);
    }
    zk__label(s, l);
}

static void zk__group(zk__poses_t *s, int size, int lin)
{
    zk_request_t *r = s->r;
    if (!r) return;
    r->group_sizes[r->n_groups++] = size;
    r->lin_interpolation[r->n_lin++] = lin;
}

/* poses[0], the start: q = 0 (track 0, seed zeros), or chained: the
 * previous cycle's wall depart, from its last path point prev_q7 (read
 * only for a request). */
static void zk__start(const zk_job_t *j, const zk_model_t *m, const zk_job_cycle_t *c, int chained,
                      const double *prev_q7, zk__poses_t *s)
{
    zk_request_t *r = s->r;
    if (!chained) {
        zk__label(s, (zk_job_pose_label_t){ZK_JOB_POSE_START, -1, -1, -1, -1, 0, 0, -1});
        if (!r) return;
        double q0[ZK_NJ] = {0};
        zk_tf_t t;
        zk_pose_t p;
        zk_fk_tool(m, q0, &t);
        zk_pose_from_tf(&t, &p);
        r->poses[r->n_poses++] = p;
        r->start_extaxis = 0;
        memset(r->seed, 0, sizeof r->seed);
        return;
    }
    const zk_job_cycle_t *pc = c - 1;
    const zk_job_wall_t *pw = &j->walls[pc->wall];
    zk__pose(s, pc->place[0] - j->depart * pw->n[0], pc->place[1] - j->depart * pw->n[1], pc->place[2], pw->q_place,
             zk__at_pair(ZK_JOB_POSE_START, pc));
    if (!r) return;
    r->start_extaxis = prev_q7[0];
    memcpy(r->seed, prev_q7 + 1, sizeof r->seed);
}

/* The y of a pallet's depth row d (1 nearest the track): its pairs and
 * its stack (a "+y" pallet: 11.2 mirrored, y -> -y). */
static double zk__depth_y(const zk_job_t *j, const zk_job_pallet_t *pl, int d)
{
    double D = j->brick[1], sy = pl->side;
    return pl->near_edge_y + sy * (D / 2) + sy * D * (d - 1);
}

/* A pallet's helper poses: their y (a "+y" pallet: 11.2 mirrored, y -> -y)
 * and orientation. */
static double zk__helper_y(const zk_job_t *j, const zk_job_pallet_t *pl)
{
    return pl->side < 0 ? j->helper_y : 0.0 - j->helper_y;
}

static const double *zk__q_at(const zk_job_pallet_t *pl)
{
    return pl->side < 0 ? zk__q_pallet : zk__q_pallet_plus;
}

/* pick: approach, the pair, its side's depart (a left pair: then the
 * right depart too) */
static void zk__pick(const zk_job_t *j, const zk_job_cycle_t *c, zk__poses_t *s)
{
    const zk_job_pallet_t *pl = &j->pallets[c->pallet];
    int p = c->pallet, side = c->left_pair;
    double L = j->brick[0], H = j->brick[2];
    double xc = pl->centre_x;
    double px = xc + (side ? -L : L);
    double py = zk__depth_y(j, pl, c->depth);
    double pz = pl->base + H * c->layer + j->flange_above_top;
    double hy = zk__helper_y(j, pl);
    const double *qp = zk__q_at(pl);
    zk__pose(s, xc, hy, j->helper_z, qp, zk__at_pallet(ZK_JOB_POSE_PICK_APPROACH, p, -1));
    zk__pose(s, px, py, pz, qp, (zk_job_pose_label_t){ZK_JOB_POSE_PICK, -1, -1, -1, p, c->layer, c->depth, side});
    double right_depart = xc + j->helper_dx, left_depart = xc - j->helper_dx;
    zk__pose(s, side ? left_depart : right_depart, hy, j->helper_z, qp, zk__at_pallet(ZK_JOB_POSE_PICK_DEPART, p, side));
    if (side) zk__pose(s, right_depart, hy, j->helper_z, qp, zk__at_pallet(ZK_JOB_POSE_PICK_DEPART, p, 0));
    zk__group(s, side ? 4 : 3, 0);
}

/* extras: the right depart of every pallet between this one and the
 * nozzle, toward the nozzle, one group each */
static void zk__extra_groups(const zk_job_t *j, const zk_job_cycle_t *c, zk__poses_t *s)
{
    const zk_job_pallet_t *pl = &j->pallets[c->pallet];
    int ex[ZK_JOB_MAX_PALLETS];
    int ne = zk__extras(j, c->pallet, ex);
    for (int e = 0; e < ne; e++) {
        zk__pose(s, j->pallets[ex[e]].centre_x + j->helper_dx, zk__helper_y(j, pl), j->helper_z, zk__q_at(pl),
                 zk__at_pallet(ZK_JOB_POSE_EXTRA, ex[e], 0));
        zk__group(s, 1, 1);
    }
}

/* foam: over the nozzle along y twice, then away (in the wall's orientation) */
static void zk__foam(const zk_job_t *j, const zk_job_cycle_t *c, zk__poses_t *s)
{
    const double *nz = j->nozzle;
    for (int k = 0; k < 2; k++) {
        zk__pose(s, nz[0], nz[1] - j->pass_half, j->pass_z, zk__q_nozzle, zk__at_nozzle(ZK_JOB_POSE_NOZZLE_BEFORE, -1));
        zk__pose(s, nz[0], nz[1] + j->pass_half, j->pass_z, zk__q_nozzle, zk__at_nozzle(ZK_JOB_POSE_NOZZLE_BEHIND, -1));
    }
    zk__pose(s, j->nozzle_depart[0], j->nozzle_depart[1], j->nozzle_depart[2], j->walls[c->wall].q_place,
             zk__at_nozzle(ZK_JOB_POSE_NOZZLE_DEPART, c->wall));
    zk__group(s, 5, 1);
}

/* lay: approach, place, depart */
static void zk__lay(const zk_job_t *j, const zk_job_cycle_t *c, zk__poses_t *s)
{
    const zk_job_wall_t *w = &j->walls[c->wall];
    const double *pp = c->place, *u = w->u, *n = w->n, *a = j->approach;
    zk__pose(s, pp[0] + a[0] * u[0] - a[1] * n[0], pp[1] + a[0] * u[1] - a[1] * n[1], pp[2] + a[2], w->q_place,
             zk__at_pair(ZK_JOB_POSE_LAY_APPROACH, c));
    zk__pose(s, pp[0], pp[1], pp[2], w->q_place, zk__at_pair(ZK_JOB_POSE_PLACE, c));
    zk__pose(s, pp[0] - j->depart * n[0], pp[1] - j->depart * n[1], pp[2], w->q_place,
             zk__at_pair(ZK_JOB_POSE_LAY_DEPART, c));
    zk__group(s, 3, 1);
}

/* Every pose of cycle c in the request's order (SPEC 11.2): the start
 * (chained or from q = 0), groups pick, extras, foam, lay. */
static void zk__cycle_poses(const zk_job_t *j, const zk_model_t *m, const zk_job_cycle_t *c, int chained,
                            const double *prev_q7, zk__poses_t *s)
{
    zk__start(j, m, c, chained, prev_q7, s);
    zk__pick(j, c, s);
    zk__extra_groups(j, c, s);
    zk__foam(j, c, s);
    zk__lay(j, c, s);
}

int zk_job_request(const zk_job_t *j, const zk_model_t *m, int cycle, const double *prev_q7,
                   int with_obstacles, zk_request_t *r, char *msg, size_t cap)
{
    if (cycle < 1 || cycle > j->n_cycles)
        return zk_fail_msg(msg, cap, "cycle %d: the job has cycles 1 .. %d", cycle, j->n_cycles);
    zk_job_frame_t frame;
    if (zk_job_frame(m, &frame, msg, cap)) return -1;
    zk_request_defaults(r, m);
    zk_job_settings(j, r); /* the request section's settings, as the settings check sees them */
    r->has_seed = 1;
    zk__poses_t s = {r, &frame, NULL, 0};
    zk__cycle_poses(j, m, &j->cycles[cycle - 1], prev_q7 && cycle != 1, prev_q7, &s);
    if (with_obstacles) {
        int nb = zk_job_obstacles(j, cycle, r->obstacles, ZK_MAX_OBSTACLES);
        if (nb > ZK_MAX_OBSTACLES)
            return zk_fail_msg(msg, cap, "cycle %d: more than %d obstacles (the request's maximum)", cycle,
                               ZK_MAX_OBSTACLES);
        zk_job_frame_obstacles(&frame, r->obstacles, nb);
        r->n_obstacles = nb;
    }
    return 0;
}

int zk_job_pose_labels(const zk_job_t *j, int cycle, zk_job_pose_label_t out[ZK_MAX_POSES])
{
    if (cycle < 1 || cycle > j->n_cycles) return -1;
    /* chained as the study runs it: cycle 1 from q = 0, the others from
     * the previous cycle's depart. Only poses[0], the start, depends on
     * it: zk job check runs every cycle from q = 0 and names poses from
     * index 1 on, which are the same either way. */
    zk__poses_t s = {NULL, NULL, out, 0};
    zk__cycle_poses(j, NULL, &j->cycles[cycle - 1], cycle != 1, NULL, &s);
    return s.n;
}

static const char *const zk__side[] = {"right", "left"};

void zk_job_pose_name(const zk_job_pose_label_t *l, char *buf, size_t cap)
{
    static const char *const lay[] = {"approach", "place", "depart"};
    switch (l->kind) {
    case ZK_JOB_POSE_START:
        if (l->wall < 0) snprintf(buf, cap, "the start (q = 0)");
        else snprintf(buf, cap, "the start (walls[%d] row %d pair %d depart)", l->wall, l->row, l->pair);
        break;
    case ZK_JOB_POSE_PICK_APPROACH: snprintf(buf, cap, "pallets[%d] approach helper", l->pallet); break;
    case ZK_JOB_POSE_PICK:
        snprintf(buf, cap, "pallets[%d] layer %d depth row %d %s pair", l->pallet, l->layer, l->depth,
                 zk__side[l->side != 0]);
        break;
    case ZK_JOB_POSE_PICK_DEPART:
        snprintf(buf, cap, "pallets[%d] %s depart helper", l->pallet, zk__side[l->side != 0]);
        break;
    case ZK_JOB_POSE_EXTRA: snprintf(buf, cap, "pallets[%d] right depart helper (extra group)", l->pallet); break;
    case ZK_JOB_POSE_NOZZLE_BEFORE: snprintf(buf, cap, "nozzle before"); break;
    case ZK_JOB_POSE_NOZZLE_BEHIND: snprintf(buf, cap, "nozzle behind"); break;
    case ZK_JOB_POSE_NOZZLE_DEPART: snprintf(buf, cap, "nozzle depart (walls[%d] orientation)", l->wall); break;
    default:
        snprintf(buf, cap, "walls[%d] row %d pair %d %s", l->wall, l->row, l->pair,
                 lay[l->kind - ZK_JOB_POSE_LAY_APPROACH]);
        break;
    }
}

/* Where the boxes go: the boxes themselves and/or their names (either
 * NULL), at most max; n counts on past max. One generator writes both, so
 * a name always belongs to the box of its index. */
typedef struct zk__boxes_t {
    zk_obstacle_t *out;
    zk_job_box_label_t *lab;
    int max, n;
} zk__boxes_t;

/* Appends box b and its name (written only while n < max). */
static void zk__box(zk__boxes_t *b, const double c[3], const double h[3], const double q[4],
                    zk_job_box_label_t l)
{
    if (b->n < b->max) {
        if (b->out) {
            zk_obstacle_t *o = &b->out[b->n];
            memcpy(o->c, c, sizeof o->c);
            memcpy(o->h, h, sizeof o->h);
            memcpy(o->q, q, sizeof o->q);
        }
        if (b->lab) b->lab[b->n] = l;
    }
    b->n++;
}

static void zk__aabb(zk__boxes_t *b, const double lo[3], const double hi[3], zk_job_box_label_t l)
{
    double c[3], h[3];
    for (int i = 0; i < 3; i++) {
        c[i] = (lo[i] + hi[i]) / 2;
        h[i] = (hi[i] - lo[i]) / 2;
    }
    zk__box(b, c, h, zk__q_id, l);
}

/* A run of laid pairs (along-wall [a, b], row r) of wall w as one box,
 * oriented with the wall: x along u, y along n, z up. */
static void zk__run(const zk_job_t *j, int w, int r, double a, double b, int k0, int k1, zk__boxes_t *bx)
{
    const zk_job_wall_t *wl = &j->walls[w];
    double D = j->brick[1], H = j->brick[2];
    double m = (a + b) / 2, zm = ((r - 1) * H + r * H) / 2;
    double c[3] = {wl->start[0] + m * wl->u[0], wl->start[1] + m * wl->u[1], zm};
    double h[3] = {(b - a) / 2, D / 2, H / 2};
    zk__box(bx, c, h, wl->turn, (zk_job_box_label_t){ZK_JOB_BOX_WALL, w, r, -1, k0, k1});
}

static int zk__obstacles(const zk_job_t *j, int cycle, zk__boxes_t *bx)
{
    int max = bx->max;
    double L = j->brick[0], D = j->brick[1], H = j->brick[2];
    /* the walls: the cycles before this one are in row, wall, pair order,
     * so a run is a stretch of them with one wall and row and k + 1 */
    int s = 0;
    for (int i = 1; i <= cycle - 1; i++) {
        const zk_job_cycle_t *a = &j->cycles[i - 1], *b = i < cycle - 1 ? &j->cycles[i] : NULL;
        if (b && b->wall == a->wall && b->row == a->row && b->pair == a->pair + 1) continue;
        const zk_job_cycle_t *f = &j->cycles[s];
        zk__run(j, a->wall, a->row, f->c - L, a->c + L, f->pair, a->pair, bx);
        if (bx->n > max) return max + 1; /* too many: no need to count them all */
        s = i;
    }
    /* the pallets: base, then stacks per depth row (from the track) and
     * side (right, left) up to the highest pair not taken before this
     * cycle nor by it */
    int first = 0;
    for (int p = 0; p < j->n_pallets; p++) {
        const zk_job_pallet_t *pl = &j->pallets[p];
        double sy = pl->side; /* SPEC 11.4: a "+y" pallet is 11.2's mirrored */
        double lo[3] = {pl->centre_x - 2 * L, fmin(pl->near_edge_y, pl->near_edge_y + sy * (D * pl->depth_rows)), 0};
        double hi[3] = {pl->centre_x + 2 * L, fmax(pl->near_edge_y, pl->near_edge_y + sy * (D * pl->depth_rows)),
                        pl->base};
        zk__aabb(bx, lo, hi, (zk_job_box_label_t){ZK_JOB_BOX_PALLET_BASE, p, 0, -1, 0, 0});
        for (int d = 1; d <= pl->depth_rows; d++)
            for (int side = 0; side < 2; side++) {
                /* a depth row is taken from the top down (its positions
                 * ascend with i), so its highest remaining layer is that
                 * of its first pair not taken before this cycle nor by
                 * it (job pair index >= cycle) */
                int top = 0;
                for (int i = 0; i < pl->layers && !top; i++) {
                    int g = first + 2 * zk__stair_pos(pl->layers, pl->depth_rows, i, d - 1) + side;
                    if (g >= cycle) top = pl->layers - i;
                }
                if (!top) continue;
                double yd = zk__depth_y(j, pl, d);
                double blo[3] = {side ? pl->centre_x - 2 * L : pl->centre_x, yd - D / 2, pl->base};
                double bhi[3] = {side ? pl->centre_x : pl->centre_x + 2 * L, yd + D / 2, pl->base + H * top};
                zk__aabb(bx, blo, bhi, (zk_job_box_label_t){ZK_JOB_BOX_STACK, p, d, side, 0, 0});
            }
        if (bx->n > max) return max + 1;
        first += zk__pallet_pairs(pl);
    }
    /* the nozzle's stand */
    double lo[3] = {j->nozzle[0] - 0.05, j->nozzle[1] - 0.05, 0};
    double hi[3] = {j->nozzle[0] + 0.05, j->nozzle[1] + 0.05, j->nozzle[2]};
    zk__aabb(bx, lo, hi, (zk_job_box_label_t){ZK_JOB_BOX_NOZZLE, 0, 0, -1, 0, 0});
    return bx->n > max ? max + 1 : bx->n;
}

int zk_job_obstacles(const zk_job_t *j, int cycle, zk_obstacle_t *out, int max)
{
    zk__boxes_t bx = {out, NULL, max, 0};
    return zk__obstacles(j, cycle, &bx);
}

int zk_job_obstacle_labels(const zk_job_t *j, int cycle, zk_job_box_label_t *out, int max)
{
    zk__boxes_t bx = {NULL, out, max, 0}; /* out may be NULL: zk__box writes only what it has */
    return zk__obstacles(j, cycle, &bx);
}

void zk_job_box_name(const zk_job_box_label_t *l, char *buf, size_t cap)
{
    const char *const *side = zk__side;
    switch (l->kind) {
    case ZK_JOB_BOX_WALL:
        if (l->pair_lo == l->pair_hi) snprintf(buf, cap, "walls[%d] row %d pair %d", l->index, l->row, l->pair_lo);
        else snprintf(buf, cap, "walls[%d] row %d pairs %d-%d", l->index, l->row, l->pair_lo, l->pair_hi);
        break;
    case ZK_JOB_BOX_PALLET_BASE: snprintf(buf, cap, "pallets[%d] base", l->index); break;
    case ZK_JOB_BOX_STACK:
        snprintf(buf, cap, "pallets[%d] depth row %d %s stack", l->index, l->row, side[l->side != 0]);
        break;
    default: snprintf(buf, cap, "the nozzle stand"); break;
    }
}

int zk_job_baseline(const zk_job_t *j, int cycle, const zk_interval_t *box, double t[ZK_MAX_GROUPS])
{
    const zk_job_cycle_t *c = &j->cycles[cycle - 1];
    for (int g = 0; g < ZK_MAX_GROUPS; g++) t[g] = j->base_track;
    if (c->row >= j->follow_from_row) {
        double x = c->place[0];
        t[c->g_lay] = x - j->follow_offset * (x >= 0 ? 1.0 : -1.0);
    }
    int moved = 0;
    for (int g = 0; g < c->n_groups; g++) {
        t[g] = fmin(fmax(t[g], j->bounds[0]), j->bounds[1]);
        if (!box) continue;
        double v = fmin(fmax(t[g], box[g].lo), box[g].hi);
        moved += v != t[g];
        t[g] = v;
    }
    return moved;
}
