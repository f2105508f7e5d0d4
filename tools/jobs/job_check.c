/* tools/jobs/job_check.c - SPEC 11.3: is every pose of every cycle in reach
 * somewhere on the track, with an admissible IK solution, and can every
 * group stand somewhere? Each failure named by what the pose is, and
 * counted by kind (settings, layout, reach). SPEC 11.4: do the cycles'
 * obstacles fit a request? (The baseline chain: job_check_base.c.) */
#include "jobs/job.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct zk__seen_t {
    zk_pose_t pose;
    int bad;
} zk__seen_t;

/* The poses checked so far, found by their bytes (FNV-1a, open
 * addressing): the same pose recurs in many cycles and is checked once. */
typedef struct zk__set_t {
    zk__seen_t *v;
    size_t n, cap;   /* entries, their room */
    size_t *slot;    /* 2 * cap slots: index + 1, 0 empty */
} zk__set_t;

static size_t zk__hash(const zk_pose_t *p)
{
    const unsigned char *b = (const unsigned char *)p;
    uint64_t h = 1469598103934665603u;
    for (size_t i = 0; i < sizeof *p; i++) h = (h ^ b[i]) * 1099511628211u;
    return (size_t)h;
}

/* The slot of pose p: its entry's, or the empty one where it goes. */
static size_t *zk__find(zk__set_t *s, const zk_pose_t *p)
{
    size_t m = 2 * s->cap - 1, k = zk__hash(p) & m;
    while (s->slot[k] && memcmp(&s->v[s->slot[k] - 1].pose, p, sizeof *p)) k = (k + 1) & m;
    return &s->slot[k];
}

/* Room for one more entry (the slots rebuilt at twice the size). */
static int zk__grow(zk__set_t *s)
{
    if (s->n < s->cap) return 0;
    size_t cap = s->cap ? 2 * s->cap : 256;
    zk__seen_t *v = realloc(s->v, cap * sizeof *v);
    if (!v) return -1;
    s->v = v;
    size_t *slot = calloc(2 * cap, sizeof *slot);
    if (!slot) return -1;
    free(s->slot);
    s->slot = slot;
    s->cap = cap;
    for (size_t i = 0; i < s->n; i++) *zk__find(s, &s->v[i].pose) = i + 1;
    return 0;
}

/* Which of SPEC 2's rules keep a pose's shoulder-front, elbow-up solutions
 * out, at 9 track values across its interval: a user's cue (a joint limit,
 * or the cable limit of another arm's gripper). */
static void zk__blockers(const zk_model_t *m, const zk_pose_t *p, zk_interval_t in, char *buf, size_t cap)
{
    zk_tf_t tf;
    zk_tf_from_pose(p, &tf);
    int n = 0, lim = 0, cab = 0;
    for (int k = 0; k <= 8; k++) {
        zk_ik_sol_t s[ZK_IK_MAX_SOLUTIONS];
        int ns;
        if (zk_ik_solve(m, &tf, in.lo + (in.hi - in.lo) * k / 8.0, NULL, s, &ns)) continue;
        for (int i = 0; i < ns; i++) {
            unsigned w = zk_ik_check(m, &s[i], ZK_CONFIG_ANY);
            if (w & (ZK_IK_NOT_FRONT | ZK_IK_NOT_UP)) continue;
            n++;
            lim += (w & ZK_IK_LIMIT) != 0;
            cab += (w & ZK_IK_CABLE) != 0;
        }
    }
    if (!n) snprintf(buf, cap, "it has no shoulder-front, elbow-up solution (SPEC 2)");
    else if (m->cable_limit > 0)
        snprintf(buf, cap, "of %d shoulder-front, elbow-up solutions at 9 track values, %d break a joint limit, "
                           "%d the cable limit |q4 + q6| <= %.4g rad", n, lim, cab, m->cable_limit);
    else
        snprintf(buf, cap, "of %d shoulder-front, elbow-up solutions at 9 track values, %d break a joint limit",
                 n, lim);
}

/* 0: the pose is in reach with an admissible solution; else why not in why. */
static int zk__pose_ok(const zk_model_t *m, const zk_pose_t *p, double lo, double hi, char *why, size_t cap)
{
    zk_interval_t set[2];
    int n = zk_pose_track_set(m, p, lo, hi, set);
    if (n == 0) {
        snprintf(why, cap, "no track position in [%g, %g] puts its wrist centre in reach (SPEC 4)", lo, hi);
        return 1;
    }
    if (n >= 2) {
        if (n == 2) snprintf(why, cap, "too near the track axis: its track interval is two pieces (SPEC 4)");
        else snprintf(why, cap, "too near the track axis: its track interval is %d pieces (SPEC 4)", n);
        return 1;
    }
    zk_interval_t ex;
    if (zk_pose_track_exact(m, p, ZK_CONFIG_ANY, set[0], &ex)) return 0;
    char rules[160];
    zk__blockers(m, p, set[0], rules, sizeof rules);
    snprintf(why, cap, "in reach for t in [%.4f, %.4f] (SPEC 4) but no admissible IK solution there: %s",
             set[0].lo, set[0].hi, rules);
    return 1;
}

int zk_job_check(const zk_job_t *j, const zk_model_t *m, FILE *out) { return zk_job_check_sum(j, m, out, NULL); }

/* Counts n of a kind into buf at *at: "N singular|plural", "; " between. */
static void zk__what(char *buf, size_t cap, size_t *at, int n, const char *one, const char *many)
{
    if (n <= 0 || *at >= cap) return;
    int w = snprintf(buf + *at, cap - *at, "%s%d %s", *at ? "; " : "", n, n == 1 ? one : many);
    if (w > 0) *at += (size_t)w;
}

void zk_job_check_what(const zk_job_check_sum_t *s, char *buf, size_t cap)
{
    size_t at = 0;
    buf[0] = 0;
    zk__what(buf, cap, &at, s->values, "job value refused", "job values refused");
    zk__what(buf, cap, &at, s->strip, "wall crosses the track's strip", "walls cross the track's strip");
    zk__what(buf, cap, &at, s->cross, "pair of walls laid through each other",
             "pairs of walls laid through each other");
    zk__what(buf, cap, &at, s->stand, "wall on a pallet or the nozzle's stand",
             "walls on pallets or the nozzle's stand");
    zk__what(buf, cap, &at, s->reach, "pose or group out of reach", "poses or groups out of reach");
    if (s->overflow && at < cap)
        at += (size_t)snprintf(buf + at, cap - at, "%smore obstacles in a cycle than a request holds", at ? "; " : "");
    if (s->other && at < cap) snprintf(buf + at, cap - at, "%sthe job could not be checked", at ? "; " : "");
}

/* A hint, not a failure: walls with poses out of reach that the robot works
 * from the face away from the track axis (the side without the axis point
 * straight across from the midpoint; never for a wall near perpendicular,
 * where no face is toward the axis): an explicit `face` on the wrong side
 * fails as reach alone. */
static void zk__face_hints(const zk_job_t *j, const unsigned char *bad_wall, FILE *out)
{
    for (int w = 0; out && w < j->n_walls; w++) {
        const zk_job_wall_t *wl = &j->walls[w];
        int toward = zk_job_face_toward(j, wl); /* the reader's default */
        if (bad_wall[w] && (toward == 1 || toward == -1) && wl->face != toward)
            fprintf(out, "walls[%d].face: \"%s\" is the face away from the track axis, so the robot would reach "
                         "over the wall; its poses above may want \"%s\" (or no face: the one toward the axis)\n",
                    w, wl->face > 0 ? "right" : "left", wl->face > 0 ? "left" : "right");
    }
}

/* Cycle ci's poses (request r) not checked before (set: those checked),
 * each for a track interval within the bounds and an admissible IK
 * solution; each one out of reach is a line naming it by its label, in
 * the job's coordinates (jf: the track's frame). 1 when any of them (seen
 * now or before) is out of reach. */
static int zk__cycle_poses(const zk_job_t *j, const zk_model_t *m, int ci, const zk_request_t *r, zk__set_t *set,
                           const zk_job_frame_t *jf, FILE *out, zk_job_check_sum_t *sum)
{
    char name[160], why[400];
    zk_job_pose_label_t lab[ZK_MAX_POSES];
    int bad_here = 0, n_lab = 0;
    for (int pi = 1; pi < r->n_poses; pi++) {
        const zk_pose_t *p = &r->poses[pi];
        size_t *at = zk__find(set, p);
        if (*at) {
            bad_here |= set->v[*at - 1].bad;
            continue; /* the same pose once */
        }
        if (zk__grow(set)) {
            if (out) fprintf(out, "out of memory\n");
            sum->other++;
            break;
        }
        at = zk__find(set, p); /* the slots may have moved */
        zk__seen_t *e = &set->v[set->n];
        *at = ++set->n;
        e->pose = *p;
        e->bad = zk__pose_ok(m, p, j->bounds[0], j->bounds[1], why, sizeof why);
        if (!e->bad) continue;
        if (!n_lab) n_lab = zk_job_pose_labels(j, ci, lab); /* what the generator made it */
        zk_job_pose_name(&lab[pi], name, sizeof name);
        double jp[3]; /* the job's own coordinates (SPEC 12.3: the track's frame) */
        zk_job_frame_point_inv(jf, p->p, jp);
        if (out) fprintf(out, "cycle %d: %s at (%.4f, %.4f, %.4f): %s\n", ci, name, jp[0], jp[1], jp[2], why);
        sum->reach++;
        bad_here = 1;
    }
    return bad_here;
}

int zk_job_check_sum(const zk_job_t *j, const zk_model_t *m, FILE *out, zk_job_check_sum_t *sum)
{
    zk_job_check_sum_t none;
    if (!sum) sum = &none;
    memset(sum, 0, sizeof *sum);
    /* settings every request would refuse (bounds beyond the model's track
     * limits): said once, naming the key, by the library's rule */
    char msg[ZK_MSG_MAX];
    if (zk_job_check_settings(j, m, j->obstacles, NULL, msg, sizeof msg)) {
        if (out) fprintf(out, "request.%s\n", msg);
        return sum->values = 1;
    }
    /* SPEC 11.4: the track's strip, walls through each other, the obstacle
     * values; then no pose */
    int layout = zk_job_check_layout(j, m, out, sum);
    if (layout) return layout;
    zk_request_t *r = malloc(sizeof *r);
    zk__set_t set = {0};
    if (!r || zk__grow(&set)) {
        free(r);
        free(set.v);
        free(set.slot);
        if (out) fprintf(out, "out of memory\n");
        return sum->other = 1;
    }
    /* more boxes than a request holds: said once; the poses are then
     * checked without them (the per-cycle requests would refuse each) */
    int with_obstacles = j->obstacles && !zk_job_obstacle_overflow(j, out);
    sum->overflow = j->obstacles && !with_obstacles;
    unsigned char bad_wall[ZK_JOB_MAX_WALLS] = {0};
    zk_job_frame_t jf;
    if (zk_job_frame(m, &jf, msg, sizeof msg)) {
        if (out) fprintf(out, "%s\n", msg);
        free(set.v);
        free(set.slot);
        free(r);
        sum->other = 1;
        return 1 + sum->overflow;
    }
    for (int ci = 1; ci <= j->n_cycles; ci++) {
        const zk_job_cycle_t *c = &j->cycles[ci - 1];
        /* every cycle from q = 0: the start is the previous cycle's
         * depart, checked there, and no group's interval depends on it */
        if (zk_job_request(j, m, ci, NULL, with_obstacles, r, msg, sizeof msg)) {
            if (out) fprintf(out, "%s\n", msg); /* "cycle N: ...": a request of the job's values refused */
            sum->values++;
            continue;
        }
        if (zk__cycle_poses(j, m, ci, r, &set, &jf, out, sum)) {
            bad_wall[c->wall] = 1;
            continue;
        }
        /* every pose in reach: can each group stand somewhere? */
        zk_interval_t box[ZK_MAX_GROUPS];
        zk_status st = zk_request_validate(r, m, msg, sizeof msg);
        if (st == ZK_OK) st = zk_intervals(m, r, box, msg, sizeof msg);
        if (st != ZK_OK) {
            if (out)
                fprintf(out, "cycle %d (walls[%d] row %d pair %d): %s\n", ci, c->wall, c->row, c->pair, msg);
            sum->reach++;
        }
    }
    zk__face_hints(j, bad_wall, out);
    free(set.v);
    free(set.slot);
    free(r);
    return sum->values + sum->strip + sum->cross + sum->stand + sum->other + sum->overflow + sum->reach;
}

/* The cycles' box counts against a request's maximum: the worst cycle's
 * count by what gives it (walls, each pallet, the nozzle). */
int zk_job_obstacle_overflow(const zk_job_t *j, FILE *out)
{
    /* room for every box of a cycle: its runs (at most the cycles before
     * it), each pallet's base and stacks, the nozzle stand */
    int cap = j->n_cycles + 1;
    for (int p = 0; p < j->n_pallets; p++) cap += 1 + 2 * j->pallets[p].depth_rows;
    int over = 0, first = 0, last = 0, worst = 0, wn = 0;
    for (int k = 1; k <= j->n_cycles; k++) {
        int n = zk_job_obstacle_labels(j, k, NULL, cap); /* counted in full */
        if (n <= ZK_MAX_OBSTACLES) continue;
        if (!over++) first = k;
        last = k;
        if (n > wn) wn = n, worst = k;
    }
    if (!over || !out) return over > 0;
    zk_job_box_label_t *lab = malloc((size_t)cap * sizeof *lab);
    if (!lab) {
        fprintf(out, "request.obstacles: cycles %d .. %d need more than %d obstacle boxes (a request's maximum)\n",
                first, last, ZK_MAX_OBSTACLES);
        return 1;
    }
    int n = zk_job_obstacle_labels(j, worst, lab, cap), walls = 0, per[ZK_JOB_MAX_PALLETS] = {0};
    for (int i = 0; i < n; i++) {
        if (lab[i].kind == ZK_JOB_BOX_WALL) walls++;
        else if (lab[i].kind != ZK_JOB_BOX_NOZZLE) per[lab[i].index]++;
    }
    free(lab);
    fprintf(out, "request.obstacles: %d cycle%s (%d .. %d) need more obstacle boxes than a request holds (%d); "
                 "cycle %d needs %d: %d laid-wall run%s, the nozzle stand, and the pallets' bases and stacks:",
            over, over == 1 ? "" : "s", first, last, ZK_MAX_OBSTACLES, worst, n, walls, walls == 1 ? "" : "s");
    for (int p = 0, k = 0; p < j->n_pallets; p++)
        if (per[p]) fprintf(out, "%s pallets[%d] %d", k++ ? "," : "", p, per[p]);
    fprintf(out, "; a job is refused, never merged: fewer pallets, depth rows or openings, or request.obstacles "
                 "false\n");
    return 1;
}
