/* tools/jobs/job.h - jobs as data (SPEC 11): the job file's contents, its
 * strict reader, the plan (one cycle per laid pair), the generator of each
 * cycle's request, its obstacles and the baseline rule, and the check
 * before a run. One implementation for every job; the wall study of SPEC 8
 * is the shipped job jobs/section8.json (embedded in the binary at build
 * time: zk_job_section8()).
 *
 * Tool code: the plan's cycles are allocated (zk_job_free releases them);
 * everything else is caller-owned. */
#ifndef ZK_TOOLS_JOBS_JOB_H
#define ZK_TOOLS_JOBS_JOB_H

#include "zednik/zednik.h"

#include <stddef.h>
#include <stdio.h>

#define ZK_JOB_FORMAT "zednik-job-1"
#define ZK_JOB_MAX_WALLS 16
#define ZK_JOB_MAX_OPENINGS 32  /* per wall */
#define ZK_JOB_MAX_PALLETS 12   /* pick + extras + foam + lay <= ZK_MAX_GROUPS */
#define ZK_JOB_MAX_WEIGHTS ZK_NCRIT /* criteria_coefficients: ZK_NCRIT_BASE .. ZK_NCRIT entries */
/* A wall the cell reaches is a few metres long and high; these bound the
 * plan (at most 16 x 100 x 100 cycles) and every loop over it. */
#define ZK_JOB_MAX_ROWS 100
#define ZK_JOB_MAX_PAIRS 100    /* per wall and row */
#define ZK_JOB_MAX_STACK 32     /* a pallet's depth_rows and layers */
/* Every length and coordinate of a job within 100 m and a brick's sizes
 * within 2 m: then every derived position and obstacle box stays inside
 * the request's 1000 m (SPEC 10.2), and a bad value is blamed on its key. */
#define ZK_JOB_MAX_COORD 100.0
#define ZK_JOB_MAX_BRICK 2.0
/* SPEC 11.4: a brick's sizes, the nozzle's height and (with obstacles) a
 * pallet's base at least 1 mm: every obstacle box they make has extents a
 * request takes, and a value in millimetres' place is caught. */
#define ZK_JOB_MIN_SIZE 0.001
#define ZK_JOB_MODEL_MAX 256   /* the `model` key's text */
#define ZK_JOB_PATH_MAX 4096   /* its resolved file */

typedef struct zk_job_wall_t {
    double start[2];          /* x, y of the centre line's start, on the floor */
    double direction_deg;     /* laying direction from the track axis (+x), within (-180, 180] */
    int pairs, rows;
    double even_row_shift;
    int n_openings;
    double openings[ZK_JOB_MAX_OPENINGS][4]; /* u0, u1, z0, z1 */
    /* SPEC 11.4: the face the robot works from, +1 the right of u (n =
     * z_W x u, section 8), -1 the left (n = -(z_W x u)); the key `face`,
     * else the face toward the track axis */
    int face;
    /* derived by the reader: u = (cos a, sin a, 0), n (above), the
     * place orientation (tool0 x = n, y = -z_W x n: u from the right face,
     * -u from the left, z = -z_W) and the turn by a about z_W (the wall
     * runs' boxes; zk_job_direction) */
    double u[3], n[3], q_place[4], turn[4];
} zk_job_wall_t;

typedef struct zk_job_pallet_t {
    double centre_x, near_edge_y;
    int depth_rows, layers;
    double base;
    int side;                 /* SPEC 11.4: -1 the -y side (11.2), +1 "+y" (its mirror image) */
} zk_job_pallet_t;

/* One cycle = one laid pair (SPEC 11.2). */
typedef struct zk_job_cycle_t {
    int cycle;               /* 1 .. n_cycles */
    int wall, row, pair;     /* wall index from 0, row 1 (bottom) .., pair k from 0 */
    double c;                /* the pair's centre along the wall */
    double place[3];         /* the place pose position (its orientation: the wall's q_place) */
    int pallet;              /* pallet index from 0 */
    int position;            /* staircase number 1 .. depth_rows * layers */
    int layer, depth;        /* layer 1 (bottom) .., depth row 1 (nearest the track) .. */
    int left_pair;           /* 0: the position's right pair (picked first) */
    int g_pick, g_extra, n_extra, g_foam, g_lay; /* group indices; g_extra = -1 when n_extra = 0 */
    int n_groups;
} zk_job_cycle_t;

typedef struct zk_job_t {
    /* SPEC 12.3: the job's model, as written ("" none) and the file it names
     * (zk_job_load: a path relative to the job file, or a shipped model's
     * name; "" none). `--model` overrides it. */
    char model[ZK_JOB_MODEL_MAX];
    char model_path[ZK_JOB_PATH_MAX];
    double brick[3];         /* L, D, H */
    double flange_above_top;
    int n_walls;
    zk_job_wall_t walls[ZK_JOB_MAX_WALLS];
    double approach[3];      /* along the laying direction, toward the track, up */
    double depart;           /* toward the track */
    int n_pallets;
    zk_job_pallet_t pallets[ZK_JOB_MAX_PALLETS]; /* emptied in list order */
    double helper_y, helper_z, helper_dx;          /* pallet_helpers y, z, depart_dx */
    double nozzle[3], pass_z, pass_half, nozzle_depart[3];
    /* request */
    int n_weights;           /* 5 or 6 */
    double weights[ZK_JOB_MAX_WEIGHTS];
    int max_feval, interpolation_points;
    double time_limit_s;
    double bounds[2];        /* extaxis_bounds */
    int obstacles;           /* request.obstacles */
    double clearance_margin;
    int time_model;             /* request.time_model (SPEC 13): ZK_TIME_VELOCITY or ZK_TIME_ACCEL */
    double accel_factor;        /* request.accel_factor, 1/s (0: the model's amax only) */
    /* baseline */
    double base_track;
    int follow_from_row;
    double follow_offset;
    /* the plan (zk_job_plan) */
    int rows;                /* the highest row of any wall */
    int n_cycles;
    zk_job_cycle_t *cycles;  /* n_cycles, allocated; zk_job_free */
    int n_skipped;           /* pairs not laid: they overlap an opening */
} zk_job_t;

/* Every default of SPEC 11.1, no walls or pallets, no plan. */
void zk_job_defaults(zk_job_t *j);

/* Reads a job file's text: strict JSON (a syntax error as the requests
 * give it: "JSON line 3 column 7: ..."; unknown keys, wrong types, bad
 * values are errors naming the key path: "walls[1].direction_deg: 200
 * must be within (-180, 180]"), then plans it. 0, or -1 with msg (and
 * nothing allocated). */
int zk_job_parse(const char *text, size_t len, zk_job_t *j, char *msg, size_t cap);

/* zk_job_parse of a file (PATH, or - for stdin). msg names the path once:
 * "PATH: walls[0].start: ..." or zk_read_file's "cannot open PATH: ...".
 * Resolves the `model` key into j->model_path (zk_job_model_resolve). */
int zk_job_load(const char *path, zk_job_t *j, char *msg, size_t cap);

/* SPEC 12.3: the file the job's `model` names, into j->model_path: a file
 * of that path relative to the job file's folder (dir: "." for standard
 * input), else, for a bare name (letters, digits, . _ -), the shipped model
 * NAME.model in the source tree's models/ (a program in TREE/build/bin),
 * then PREFIX/share/zednik/models (a program in PREFIX/bin). 0, or -1 with
 * "model: ..." in msg. */
int zk_job_model_resolve(zk_job_t *j, const char *dir, char *msg, size_t cap);

/* SPEC 11.4: the job values that would make an invalid obstacle when the
 * cycles carry obstacles (a pallet base below ZK_JOB_MIN_SIZE), named by
 * the job key; the reader calls it when request.obstacles is on, the check
 * (zk_job_check_layout) for `zk wall --obstacles` too. 0, or -1 with msg. */
int zk_job_obstacle_values(const zk_job_t *j, char *msg, size_t cap);

/* SPEC 11.4: the face of wall w toward the track axis (the side of its line
 * holding the axis point straight across from its midpoint): +1 right of
 * u, -1 left; 0 when the wall is within 10 deg of perpendicular, 2 when its
 * midpoint is on the axis (no face is toward it). The reader's default for
 * `face`, and the check's hint when an explicit face is the other one. */
int zk_job_face_toward(const zk_job_t *j, const zk_job_wall_t *w);

/* What zk_job_check_sum found, by kind, so a tool says what failed (a wall
 * across the strip is no pose out of reach). Settings, obstacle values and
 * the layout are checked first: any of them and no pose is checked. */
typedef struct zk_job_check_sum_t {
    int values;   /* job values refused: request settings, obstacle values */
    int strip;    /* walls across the track's strip */
    int cross;    /* pairs of walls laid through each other */
    int stand;    /* walls standing on a pallet or the nozzle's stand */
    int other;    /* could not check: the model's frame, out of memory */
    int overflow; /* 1: more obstacle boxes in a cycle than a request holds */
    int reach;    /* poses or groups out of reach (11.3) */
} zk_job_check_sum_t;

/* SPEC 11.4 (tools/jobs/job_strip.c): what needs the model's track: a wall
 * whose footprint (its centre line over the pairs' extent, D deep) crosses
 * the track's strip (the carriage's path from the track's min to max, 0.5 m
 * either side of the axis), walls laid through each other (a row's pairs
 * overlapping), a wall standing on a pallet or the nozzle's stand, and with
 * j->obstacles the obstacle values. One line per
 * failure on out (NULL: silent) naming the wall or the key; returns their
 * number, added by kind into *sum (may be NULL: values, strip, cross).
 * zk_job_check calls it first. */
int zk_job_check_layout(const zk_job_t *j, const zk_model_t *m, FILE *out, zk_job_check_sum_t *sum);
#define ZK_JOB_STRIP_HALF 0.5  /* the track's strip: 0.5 m either side of the axis */

/* The shipped section-8 job (jobs/section8.json, embedded at build time). */
extern const char zk_job_section8_json[];
int zk_job_section8(zk_job_t *j, char *msg, size_t cap);

/* Builds j->cycles from the walls, openings and pallets (called by
 * zk_job_parse). -1 with msg when the pallets hold too few pairs. */
int zk_job_plan(zk_job_t *j, char *msg, size_t cap);

/* The job's request settings (weights as the requests take them, budget,
 * interpolation points, time limit, bounds, margin) into r. */
void zk_job_settings(const zk_job_t *j, zk_request_t *r);

/* Those settings checked by the library's rule (zk_request_check_settings_at;
 * m NULL: the bounds not against the track limits; with_obstacles: the
 * sixth weight counts). 0, or -1 with msg naming the request's field
 * ("criteria_coefficients: all zero") and *fault (may be NULL) saying
 * which field and entry, for a caller that names its own option. */
int zk_job_check_settings(const zk_job_t *j, const zk_model_t *m, int with_obstacles, zk_setting_fault_t *fault,
                          char *msg, size_t cap);

/* Releases the plan; j may be parsed again. */
void zk_job_free(zk_job_t *j);

/* The request of cycle 1 .. n_cycles (SPEC 11.2): start, groups pick,
 * extras, foam, lay; the job's request settings. prev_q7: the last path
 * point (track, q1..q6) of the previous cycle; cycle 1, or NULL, starts
 * at q = 0 (track 0, seed zeros). with_obstacles: the cycle's obstacles go into the
 * request (the job's request.obstacles or `zk wall --obstacles`). -1 with
 * msg when they exceed ZK_MAX_OBSTACLES. */
int zk_job_request(const zk_job_t *j, const zk_model_t *m, int cycle, const double *prev_q7,
                   int with_obstacles, zk_request_t *r, char *msg, size_t cap);

/* The cycle's obstacles (SPEC 11.2, = SPEC 10.4 for section 8), in the
 * job's frame (zk_job_obstacles_at: in W): the wall's
 * runs of laid pairs per wall and row, each pallet's base and its stacks
 * per depth row and side, the nozzle stand. Writes at most max; returns
 * how many there are, or max + 1 when there are more than max. */
int zk_job_obstacles(const zk_job_t *j, int cycle, zk_obstacle_t *out, int max);

/* What a box of zk_job_obstacles is, in the job's words (SPEC 11.4: a
 * collision names its obstacle so). */
enum { ZK_JOB_BOX_WALL, ZK_JOB_BOX_PALLET_BASE, ZK_JOB_BOX_STACK, ZK_JOB_BOX_NOZZLE };
typedef struct zk_job_box_label_t {
    int kind;             /* ZK_JOB_BOX_* */
    int index;            /* the wall's or pallet's index from 0 (walls[w], pallets[p]) */
    int row;              /* a wall run's row (1 = bottom); a stack's depth row (1 = nearest the track) */
    int side;             /* a stack's side: 0 right, 1 left; else -1 */
    int pair_lo, pair_hi; /* a wall run's pairs k (from 0) */
} zk_job_box_label_t;

/* The names of zk_job_obstacles' boxes, index for index (the same
 * generator writes both); the same count and max rule; out NULL: only
 * counts (a max above every count: the full count). */
int zk_job_obstacle_labels(const zk_job_t *j, int cycle, zk_job_box_label_t *out, int max);

/* "walls[0] row 3 pairs 0-7", "pallets[1] base", "pallets[0] depth row 2
 * left stack", "the nozzle stand". */
void zk_job_box_name(const zk_job_box_label_t *l, char *buf, size_t cap);

/* SPEC 12.3: job coordinates are in the track's frame (x along the track,
 * z up, origin at t = 0 on the floor: the model's frame 0 at q0 = 0 and its
 * track direction, both put on the floor plane). identity: the frame is W
 * (the GP180-120 on its nominal track): nothing is transformed. */
typedef struct zk_job_frame_t {
    double o[3];       /* the origin in W (z = 0) */
    double c, s;       /* cos, sin of the track's direction from +x_W */
    double qw, qz;     /* the same turn as a quaternion about z_W */
    int identity;
} zk_job_frame_t;

/* The model's job frame; -1 with msg when its track is vertical. */
int zk_job_frame(const zk_model_t *m, zk_job_frame_t *f, char *msg, size_t cap);
/* A point, an orientation (w, x, y, z), boxes: job frame -> W. */
void zk_job_frame_point(const zk_job_frame_t *f, const double in[3], double out[3]);
/* A point W -> job frame (the inverse of zk_job_frame_point). */
void zk_job_frame_point_inv(const zk_job_frame_t *f, const double in[3], double out[3]);
void zk_job_frame_quat(const zk_job_frame_t *f, const double in[4], double out[4]);
void zk_job_frame_obstacles(const zk_job_frame_t *f, zk_obstacle_t *ob, int n);
/* zk_job_obstacles in W through m's track frame (the requests' boxes);
 * -1 when the frame cannot be made (zk_job_request says why). */
int zk_job_obstacles_at(const zk_job_t *j, const zk_model_t *m, int cycle, zk_obstacle_t *out, int max);

/* The baseline track values of a cycle (SPEC 11.2): base_track for pick,
 * extras, foam and the lay groups of rows below follow_from_row; from it
 * on x - follow_offset sign(x), clamped to the bounds; then each value
 * clamped into its group's interval box[g] (box NULL: the bounds only).
 * Returns how many values the intervals moved. */
int zk_job_baseline(const zk_job_t *j, int cycle, const zk_interval_t *box,
                    double t[ZK_MAX_GROUPS]);

/* SPEC 11.3: every pose of every cycle (the same poses once) for a track
 * interval within the bounds (SPEC 4) and an admissible IK solution in it
 * (zk_pose_track_exact: IK every 2 mm along the interval, ends bisected),
 * and every group for a common interval. One line per failure on out
 * (NULL: silent) naming the wall, row, pair (or pallet, layer, depth row,
 * side; helper and nozzle poses by name) and why; with j->obstacles also
 * more obstacles in a cycle than a request takes (zk_job_obstacle_overflow:
 * one failure, said once; the poses are then checked without the boxes).
 * Returns the number of failures (0: all reachable). */
int zk_job_check(const zk_job_t *j, const zk_model_t *m, FILE *out);

/* zk_job_check, its failures by kind into *sum (may be NULL). */
int zk_job_check_sum(const zk_job_t *j, const zk_model_t *m, FILE *out, zk_job_check_sum_t *sum);

/* One phrase for what *s counts ("1 wall crosses the track's strip; 2
 * poses or groups out of reach"), kinds joined by "; "; "" when nothing. */
void zk_job_check_what(const zk_job_check_sum_t *s, char *buf, size_t cap);

/* What a pose of zk_job_request is, in the job's words (SPEC 11.3: a pose
 * out of reach is named so), written by the generator that makes the pose
 * (as zk_job_box_label_t for the boxes). */
enum {
    ZK_JOB_POSE_START,          /* poses[0]: q = 0 (cycle 1), else the previous cycle's wall depart */
    ZK_JOB_POSE_PICK_APPROACH,  /* the pallet's approach helper */
    ZK_JOB_POSE_PICK,           /* the pair on the pallet */
    ZK_JOB_POSE_PICK_DEPART,    /* a depart helper of the pallet (its side's, then the right one) */
    ZK_JOB_POSE_EXTRA,          /* an extra group: the right depart helper of a pallet passed */
    ZK_JOB_POSE_NOZZLE_BEFORE,  /* the foam pass: before the nozzle (-y) */
    ZK_JOB_POSE_NOZZLE_BEHIND,  /* behind it (+y) */
    ZK_JOB_POSE_NOZZLE_DEPART,  /* away from the nozzle, in the wall's orientation */
    ZK_JOB_POSE_LAY_APPROACH,
    ZK_JOB_POSE_PLACE,
    ZK_JOB_POSE_LAY_DEPART
};
typedef struct zk_job_pose_label_t {
    int kind;                   /* ZK_JOB_POSE_* */
    int wall, row, pair;        /* the lay poses' pair (the start: the previous cycle's; -1 at q = 0); the
                                 * nozzle depart's wall (row, pair -1); else -1 */
    int pallet;                 /* pick and extra poses: the pallet's index from 0; else -1 */
    int layer, depth;           /* the pick pose: layer 1 (bottom) .., depth row 1 (nearest the track) ..; else 0 */
    int side;                   /* the pick pose and a depart helper: 0 right, 1 left; else -1 */
} zk_job_pose_label_t;

/* The labels of cycle `cycle`'s request poses, index for index with
 * zk_job_request's poses (the same generator writes both, poses[0] the
 * start included): their number, or -1 for a cycle out of range. */
int zk_job_pose_labels(const zk_job_t *j, int cycle, zk_job_pose_label_t out[ZK_MAX_POSES]);

/* "walls[0] row 1 pair 0 place", "pallets[1] approach helper",
 * "pallets[0] layer 5 depth row 1 left pair", "nozzle before", "the start
 * (walls[0] row 1 pair 2 depart)". */
void zk_job_pose_name(const zk_job_pose_label_t *l, char *buf, size_t cap);

/* SPEC 11.2: the centre along wall w of pair k of row r (laid or skipped):
 * pairs 2 L apart from L, the even rows shifted. */
double zk_job_pair_c(const zk_job_t *j, const zk_job_wall_t *w, int r, int k);

/* SPEC 11.1: a wall's direction_deg as its unit direction u (x, y; exact
 * along the axes) and the turn by it about z_W as a quaternion (w, x, y, z;
 * the obstacle runs' orientation, the place orientation's half angle). */
void zk_job_direction(double deg, double u[2], double q[4]);
/* The turn by angle a (rad) about z_W: (cos a/2, 0, 0, sin a/2). */
void zk_job_turn_z(double a, double q[4]);

/* SPEC 11.4: does any cycle need more obstacle boxes than a request holds
 * (ZK_MAX_OBSTACLES)? Then one line on out (NULL: silent) naming the
 * cycles, the worst one's count and the pallets' boxes, and 1; else 0.
 * The job is refused: boxes are never merged (reference 11.4). */
int zk_job_obstacle_overflow(const zk_job_t *j, FILE *out);

/* SPEC 11.5: the baseline chain evaluated as the study runs it (nothing
 * optimized; tools/jobs/job_check_base.c): each cycle's zk_job_request
 * with j->obstacles from the previous baseline path's end (from its own
 * start after a cycle without a feasible path), zk_job_baseline clamped
 * into the intervals, zk_response_at. Every cycle without a feasible path
 * is one line on out (NULL: silent) with its reason: a collision (clearance
 * at or below request.clearance_margin, 10.3: the link, the obstacle by its
 * job name, the path point), path points without an admissible IK
 * solution (named as the check names poses), or a request that cannot be
 * prepared (the library's message). */
typedef struct zk_job_base_sum_t {
    int infeasible; /* cycles without a feasible baseline path: the three below */
    int collide;    /* a clearance at or below the margin (maybe points without IK too) */
    int no_ik;      /* path points without an admissible IK solution, no collision */
    int unprepared; /* a request that cannot be made or prepared */
    double least;   /* the least clearance over the evaluated cycles (NaN: none, or no obstacles) */
} zk_job_base_sum_t;

/* Returns sum->infeasible (sum may be NULL), or -1 (out of memory, said). */
int zk_job_check_baseline(const zk_job_t *j, const zk_model_t *m, FILE *out, zk_job_base_sum_t *sum);

/* One phrase for what *s counts of n cycles ("3 of 20 baseline cycles
 * without a feasible path: 1 collides (...), 2 with path points without
 * an admissible IK solution"), or "every baseline cycle has a feasible
 * path (least clearance X m)". */
void zk_job_baseline_what(const zk_job_t *j, const zk_job_base_sum_t *s, char *buf, size_t cap);

#endif
