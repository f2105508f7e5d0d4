/* tools/wall/wall_gen.c - the wall study's requests (SPEC 8; see wall_gen.h). */
#include "wall/wall_gen.h"

#include <math.h>
#include <string.h>

#define ZK_SQRT1_2 0.70710678118654752440
/* tool0 z = -z_W and tool0 x = +y_W (wall), -y_W (pallets), +x_W (nozzle) */
const double zk_wall_q_wall[4] = {0, ZK_SQRT1_2, ZK_SQRT1_2, 0};
const double zk_wall_q_pallet[4] = {0, ZK_SQRT1_2, -ZK_SQRT1_2, 0};
const double zk_wall_q_nozzle[4] = {0, 1, 0, 0};

/* SPEC 8 staircase: position number at (layer from the top, depth row). */
static const int zk__stairs[5][4] = {
    {1, 3, 6, 10}, {2, 5, 9, 14}, {4, 8, 13, 17}, {7, 12, 16, 19}, {11, 15, 18, 20}};

#define ZK_PALLET_RIGHT_X 0.7
#define ZK_PALLET_LEFT_X -0.7
#define ZK_PALLET_BASE 0.15
#define ZK_BRICK_H 0.25
#define ZK_FLANGE_ABOVE 0.05
#define ZK_HELPER_Y -1.0
#define ZK_HELPER_Z 1.9
#define ZK_HELPER_DX 0.6
#define ZK_WALL_Y 2.0

void zk_wall_describe(int cycle, zk_wall_cycle_t *c)
{
    memset(c, 0, sizeof *c);
    c->cycle = cycle;
    int k = cycle - 1;
    c->row = k / ZK_WALL_PAIRS_PER_ROW + 1;
    c->col = k % ZK_WALL_PAIRS_PER_ROW;
    double x = -1.75 + 0.5 * c->col - (c->row % 2 == 0 ? 0.125 : 0.0);
    c->place[0] = x;
    c->place[1] = ZK_WALL_Y;
    c->place[2] = ZK_BRICK_H * c->row + ZK_FLANGE_ABOVE;
    c->left_pallet = k >= 40;
    int j = k % 40;
    c->position = j / 2 + 1;
    c->left_pair = j % 2;
    for (int r = 0; r < 5; r++)
        for (int d = 0; d < 4; d++)
            if (zk__stairs[r][d] == c->position) {
                c->layer = 5 - r;
                c->depth = d + 1;
            }
    c->g_pick = 0;
    c->g_extra = c->left_pallet ? 1 : -1;
    c->g_foam = c->left_pallet ? 2 : 1;
    c->g_lay = c->g_foam + 1;
}

static void zk__pose(zk_request_t *r, double x, double y, double z, const double q[4])
{
    zk_pose_t *p = &r->poses[r->n_poses++];
    p->p[0] = x; p->p[1] = y; p->p[2] = z;
    memcpy(p->q, q, sizeof p->q);
}

static void zk__group(zk_request_t *r, int size, int lin)
{
    r->group_sizes[r->n_groups++] = size;
    r->lin_interpolation[r->n_lin++] = lin;
}

void zk_wall_request(const zk_model_t *m, int cycle, const double *prev_q7, zk_request_t *r,
                     zk_wall_cycle_t *c)
{
    zk_wall_describe(cycle, c);
    zk_request_defaults(r, m);
    r->has_bounds = 1;
    r->bounds[0] = -1.0;
    r->bounds[1] = 1.0;
    r->has_seed = 1;
    /* the start */
    if (!prev_q7) {
        double q0[ZK_NJ] = {0};
        zk_tf_t t;
        zk_pose_t p;
        zk_fk_tool(m, q0, &t);
        zk_pose_from_tf(&t, &p);
        r->poses[r->n_poses++] = p;
        r->start_extaxis = 0;
        memset(r->seed, 0, sizeof r->seed);
    } else {
        zk_wall_cycle_t pc;
        zk_wall_describe(cycle - 1, &pc);
        zk__pose(r, pc.place[0], pc.place[1] - 0.35, pc.place[2], zk_wall_q_wall);
        r->start_extaxis = prev_q7[0];
        memcpy(r->seed, prev_q7 + 1, sizeof r->seed);
    }
    /* pick */
    double xc = c->left_pallet ? ZK_PALLET_LEFT_X : ZK_PALLET_RIGHT_X;
    double px = xc + (c->left_pair ? -0.25 : 0.25);
    double py = -1.15 - 0.30 * (c->depth - 1);
    double pz = ZK_PALLET_BASE + ZK_BRICK_H * c->layer + ZK_FLANGE_ABOVE;
    zk__pose(r, xc, ZK_HELPER_Y, ZK_HELPER_Z, zk_wall_q_pallet);
    zk__pose(r, px, py, pz, zk_wall_q_pallet);
    double right_depart = xc + ZK_HELPER_DX, left_depart = xc - ZK_HELPER_DX;
    zk__pose(r, c->left_pair ? left_depart : right_depart, ZK_HELPER_Y, ZK_HELPER_Z,
             zk_wall_q_pallet);
    if (c->left_pair) zk__pose(r, right_depart, ZK_HELPER_Y, ZK_HELPER_Z, zk_wall_q_pallet);
    zk__group(r, c->left_pair ? 4 : 3, 0);
    /* the left pallet's extra group: the right pallet's right depart */
    if (c->left_pallet) {
        zk__pose(r, ZK_PALLET_RIGHT_X + ZK_HELPER_DX, ZK_HELPER_Y, ZK_HELPER_Z, zk_wall_q_pallet);
        zk__group(r, 1, 1);
    }
    /* foam: over the nozzle along y twice, then away */
    for (int k = 0; k < 2; k++) {
        zk__pose(r, 2.2, -0.4, 1.35, zk_wall_q_nozzle);
        zk__pose(r, 2.2, 0.4, 1.35, zk_wall_q_nozzle);
    }
    zk__pose(r, 1.6, 1.0, 1.8, zk_wall_q_wall);
    zk__group(r, 5, 1);
    /* lay */
    const double *pl = c->place;
    zk__pose(r, pl[0] + 0.35, pl[1] - 0.35, pl[2] + 0.20, zk_wall_q_wall);
    zk__pose(r, pl[0], pl[1], pl[2], zk_wall_q_wall);
    zk__pose(r, pl[0], pl[1] - 0.35, pl[2], zk_wall_q_wall);
    zk__group(r, 3, 1);
}

void zk_wall_baseline(const zk_wall_cycle_t *c, double t[ZK_MAX_GROUPS])
{
    for (int g = 0; g < ZK_MAX_GROUPS; g++) t[g] = 0;
    if (c->row >= 5) {
        double x = c->place[0];
        double v = x - 0.7 * (x >= 0 ? 1.0 : -1.0);
        t[c->g_lay] = v < -1 ? -1 : (v > 1 ? 1 : v);
    }
}
