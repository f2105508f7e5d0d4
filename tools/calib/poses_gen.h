/* tools/calib/poses_gen.h - measurable calibration poses (SPEC 9, `zk genposes`):
 * the cell (tracker, reflectors, cage boxes, link capsules, gripper box),
 * the pose-set definitions, the per-pose checks and the generator.
 *
 * A pose is kept when its joints are admissible, every reflector faces the
 * tracker within facing_max_deg, no link or the gripper touches a cage box,
 * no two non-adjacent links touch, and every sight line from the tracker
 * to a reflector is clear. The first failing check names the drop. */
#ifndef ZK_TOOLS_POSES_GEN_H
#define ZK_TOOLS_POSES_GEN_H

#include "calib/calib.h"
#include "calib/collide.h"

#define ZK_CELL_MAX_BOXES 64
#define ZK_GEN_MAX_SETS 32
#define ZK_GEN_MAX_VALUES 32    /* per joint list, per plane axis */
#define ZK_GEN_MAX_POINTS 128   /* tool_down positions */
#define ZK_CELL_NLINKS 5        /* base, lower arm, elbow, forearm, wrist */
#define ZK_GEN_MAX_CANDIDATES 50000 /* over all sets: about a minute of checks */

typedef enum zk_gen_kind {
    ZK_GEN_GRID = 0,      /* Cartesian product of q1..q4, q5-q6 aimed */
    ZK_GEN_TOOL_DOWN = 1, /* tool0 positions, tool pointing down, yaw aimed */
    ZK_GEN_PLANE = 2      /* wrist centres on a plane across the track, both bulges */
} zk_gen_kind;

typedef struct zk_gen_set_t {
    char name[ZK_CAL_NAME_MAX];
    zk_gen_kind kind;
    double track;
    double q[4][ZK_GEN_MAX_VALUES]; /* grid: q1..q4 (rad) */
    int nq[4];
    double pts[ZK_GEN_MAX_POINTS][3]; /* tool_down: tool0 positions in W */
    int npts;
    double offset;                    /* plane: shift toward the tracker (m) */
    double y[ZK_GEN_MAX_VALUES], z[ZK_GEN_MAX_VALUES];
    int ny, nz;
} zk_gen_set_t;

typedef struct zk_cell_t {
    double tracker_w[3];
    double refl[ZK_CAL_NREFL][3], normal[ZK_CAL_NREFL][3]; /* in tool0 */
    zk_shape_t box[ZK_CELL_MAX_BOXES];
    char box_name[ZK_CELL_MAX_BOXES][ZK_CAL_NAME_MAX];
    int nboxes;
    double link_radius[ZK_CELL_NLINKS];
    double grip_lo[3], grip_hi[3];    /* gripper box in tool0 */
    double facing_max;                /* rad (30 deg) */
    double sight_radius;              /* beam clearance (m) */
    double sight_stop;                /* sight line ends this short of the reflector */
    zk_gen_set_t set[ZK_GEN_MAX_SETS];
    int nsets;
} zk_cell_t;

typedef enum zk_drop {
    ZK_DROP_NONE = 0,
    ZK_DROP_UNREACHABLE, /* no admissible IK / aim for the set's target */
    ZK_DROP_LIMITS,      /* a joint outside its limits or the cable rule */
    ZK_DROP_FACING,      /* a reflector turned more than facing_max away */
    ZK_DROP_CAGE,        /* a link or the gripper touches a cage box */
    ZK_DROP_SELF,        /* two non-adjacent links touch */
    ZK_DROP_SIGHT,       /* a sight line is blocked */
    ZK_DROP_COUNT
} zk_drop;

const char *zk_drop_name(int d);

/* Parses the setup JSON's cell and set keys (SPEC 6.7). The
 * cell is large: allocate it. 0, or -1 with msg naming the key. */
int zk_cell_parse(const char *text, size_t len, zk_cell_t *c, char *msg, size_t msglen);

/* Checks one pose (q0..q6) on model m. *what (may be NULL) gets a short
 * description of the culprit ("cage box 'fence_east'", "reflector 2"). */
zk_drop zk_pose_check(const zk_cell_t *c, const zk_model_t *m, const double q[ZK_NJ],
                      char *what, size_t whatlen);

/* Chooses q5, q6 (in place) turning the reflectors toward the tracker:
 * the largest least cosine over the reflectors, inside limits and the cable
 * rule. Returns that cosine. */
double zk_aim_wrist(const zk_cell_t *c, const zk_model_t *m, double q[ZK_NJ]);

/* Every set's candidates, checked. Kept poses go to out (reflector fields
 * empty; every val_every-th kept pose of a set is "val", 0 = none).
 * drops[set][reason] counts (index ZK_DROP_NONE = kept). explain (may be
 * NULL) gets one line per dropped candidate: set, q0..q6, reason, culprit.
 * 0, or -1. */
int zk_genposes(const zk_cell_t *c, const zk_model_t *m, int val_every, FILE *explain,
                zk_meas_list_t *out, int drops[ZK_GEN_MAX_SETS][ZK_DROP_COUNT], char *msg,
                size_t msglen);

#endif
