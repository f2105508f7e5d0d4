/* tools/wall/wall_gen.h - the 80 chained brick-cycle requests of the wall study
 * (SPEC 8) and the cell's baseline rule. Used by the benchmarks and tests
 * now and by `zk wall` (SPEC 8). */
#ifndef ZK_TOOLS_WALL_GEN_H
#define ZK_TOOLS_WALL_GEN_H

#include "zednik/zednik.h"

#define ZK_WALL_CYCLES 80
#define ZK_WALL_ROWS 10
#define ZK_WALL_PAIRS_PER_ROW 8
_Static_assert(ZK_WALL_CYCLES == ZK_WALL_ROWS * ZK_WALL_PAIRS_PER_ROW,
               "one cycle per brick pair: the cycle, row and col ranges below");

typedef struct zk_wall_cycle_t {
    int cycle;       /* 1 .. 80 */
    int row;         /* wall row 1 (bottom) .. 10 */
    int col;         /* pair in the row, 0 (-x) .. 7 */
    double place[3]; /* the place pose position */
    int left_pallet; /* 0: the right pallet (emptied first), 1: the left one */
    int position;    /* staircase position 1 .. 20 */
    int layer;       /* pallet layer 1 (bottom) .. 5 */
    int depth;       /* depth row 1 (nearest the track) .. 4 */
    int left_pair;   /* 0: the right pair of the position (picked first) */
    int g_pick, g_extra, g_foam, g_lay; /* group indices; g_extra = -1 if none */
} zk_wall_cycle_t;

/* Which pair, where from, where to, for cycle 1 .. 80. */
void zk_wall_describe(int cycle, zk_wall_cycle_t *c);

/* The request of a cycle. prev_q7: the last path point (track, q1..q6) of
 * the previous cycle, NULL for cycle 1 (the start at q = 0). */
void zk_wall_request(const zk_model_t *m, int cycle, const double *prev_q7,
                     zk_request_t *req, zk_wall_cycle_t *info);

/* The cell's fixed rule of today: one t per group. */
void zk_wall_baseline(const zk_wall_cycle_t *c, double t[ZK_MAX_GROUPS]);

/* The tool orientations of the study (tool0 z down). */
extern const double zk_wall_q_wall[4], zk_wall_q_pallet[4], zk_wall_q_nozzle[4];

#endif
