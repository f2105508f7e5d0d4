/* tools/jobs/job_strip.c - SPEC 11.4: what a job's layout must keep clear of
 * once the model (its track) is known: the track's own strip, which no wall
 * may cross, the other walls (no two walls laid through each other), and
 * (with obstacles) the values that would make an invalid obstacle box. zk_job_check runs it first (so `zk job check` and `zk wall
 * --job` both do). The pallets' and the stand's footprints are the
 * generator's own boxes (zk_job_obstacles, named by their labels). */
#include "jobs/job.h"

#include <math.h>
#include <stdlib.h>

/* The extent [*s0, *s1] along u of every pair of wall w: pairs x 2 L from
 * the start, and the even rows' shift when there are even rows. */
static void zk__extent(const zk_job_t *j, const zk_job_wall_t *w, double *s0, double *s1)
{
    double shift = w->rows > 1 ? w->even_row_shift : 0.0;
    *s0 = fmin(0.0, shift);
    *s1 = 2 * j->brick[0] * w->pairs + fmax(0.0, shift);
}

/* A rectangle in the floor plane: centre c, unit direction u, half-lengths
 * hu along u and hn across it. */
typedef struct zk__rect_t {
    double c[2], u[2], hu, hn;
} zk__rect_t;

/* Do a and b overlap deeper than slack on every separating axis (their
 * edges' directions)? slack 0: any positive area. */
static int zk__overlap(const zk__rect_t *a, const zk__rect_t *b, double slack)
{
    const zk__rect_t *r[2] = {a, b};
    for (int k = 0; k < 4; k++) {
        const double *u = r[k / 2]->u, e[2] = {k % 2 ? -u[1] : u[0], k % 2 ? u[0] : u[1]};
        double d = fabs((a->c[0] - b->c[0]) * e[0] + (a->c[1] - b->c[1]) * e[1]), ra = 0;
        for (int i = 0; i < 2; i++) {
            const zk__rect_t *q = r[i];
            ra += q->hu * fabs(q->u[0] * e[0] + q->u[1] * e[1]) + q->hn * fabs(-q->u[1] * e[0] + q->u[0] * e[1]);
        }
        if (d >= ra - slack) return 0;
    }
    return 1;
}

/* Wall w's footprint: its pairs' extent along u, D deep about its line. */
static zk__rect_t zk__footprint(const zk_job_t *j, const zk_job_wall_t *w)
{
    double s0, s1;
    zk__extent(j, w, &s0, &s1);
    double sm = (s0 + s1) / 2;
    return (zk__rect_t){{w->start[0] + sm * w->u[0], w->start[1] + sm * w->u[1]}, {w->u[0], w->u[1]},
                        (s1 - s0) / 2, j->brick[1] / 2};
}

/* Row r's pairs of wall w: from the start (odd rows) or the shift (even
 * rows) over pairs x 2 L, D deep about the wall's line. */
static zk__rect_t zk__row_rect(const zk_job_t *j, const zk_job_wall_t *w, int r)
{
    double s0 = r % 2 ? 0.0 : w->even_row_shift, sm = s0 + j->brick[0] * w->pairs;
    return (zk__rect_t){{w->start[0] + sm * w->u[0], w->start[1] + sm * w->u[1]}, {w->u[0], w->u[1]},
                        j->brick[0] * w->pairs, j->brick[1] / 2};
}

/* Walls laid through each other: in a row both have, pairs overlapping by
 * more than 1 mm (walls may touch, and at a corner the rows interleave:
 * the walls' footprints over all rows may overlap there, a row's may not).
 * One line per pair of walls, naming the first such row. */
static int zk__walls_cross(const zk_job_t *j, FILE *out)
{
    int fails = 0;
    for (int a = 0; a < j->n_walls; a++)
        for (int b = a + 1; b < j->n_walls; b++) {
            const zk_job_wall_t *wa = &j->walls[a], *wb = &j->walls[b];
            int rows = wa->rows < wb->rows ? wa->rows : wb->rows, r = 1;
            for (; r <= rows; r++) {
                zk__rect_t ra = zk__row_rect(j, wa, r), rb = zk__row_rect(j, wb, r);
                if (zk__overlap(&ra, &rb, ZK_JOB_MIN_SIZE)) break;
            }
            if (r > rows) continue;
            if (out)
                fprintf(out, "walls[%d] and walls[%d]: their pairs of row %d overlap (the walls would be laid "
                             "through each other); move one: walls may touch, as at a corner, not cross\n", a, b, r);
            fails++;
        }
    return fails;
}

/* A wall standing on a pallet or on the nozzle's stand: its bottom row's
 * pairs overlapping (by more than 1 mm) the floor footprint of a pallet's
 * base (4 L wide, its depth rows deep, on its side) or of the stand (0.1 m
 * square): the generator's boxes of cycle 1, named by their labels. One
 * line per wall and thing; -1 when out of memory (said). */
static int zk__walls_stand(const zk_job_t *j, FILE *out)
{
    int max = 1 + ZK_JOB_MAX_PALLETS * (1 + 2 * ZK_JOB_MAX_STACK); /* cycle 1: no wall runs */
    zk_obstacle_t *ob = malloc((size_t)max * sizeof *ob);
    zk_job_box_label_t *lab = malloc((size_t)max * sizeof *lab);
    if (!ob || !lab) {
        free(ob), free(lab);
        if (out) fprintf(out, "out of memory\n");
        return -1;
    }
    int n = zk_job_obstacles(j, 1, ob, max), fails = 0;
    zk_job_obstacle_labels(j, 1, lab, max);
    for (int w = 0; w < j->n_walls; w++) {
        zk__rect_t row1 = zk__row_rect(j, &j->walls[w], 1);
        for (int k = 0; k < n; k++) {
            if (lab[k].kind != ZK_JOB_BOX_PALLET_BASE && lab[k].kind != ZK_JOB_BOX_NOZZLE) continue;
            zk__rect_t b = {{ob[k].c[0], ob[k].c[1]}, {1, 0}, ob[k].h[0], ob[k].h[1]}; /* boxes along x */
            if (!zk__overlap(&row1, &b, ZK_JOB_MIN_SIZE)) continue;
            if (out && lab[k].kind == ZK_JOB_BOX_PALLET_BASE)
                fprintf(out, "walls[%d] and pallets[%d]: the wall's bottom row stands on the pallet's footprint; move "
                             "one of them\n", w, lab[k].index);
            else if (out)
                fprintf(out, "walls[%d] and nozzle.position: the wall's bottom row stands on the nozzle's stand (0.1 m "
                             "square); move one of them\n", w);
            fails++;
        }
    }
    free(ob), free(lab);
    return fails;
}

int zk_job_check_layout(const zk_job_t *j, const zk_model_t *m, FILE *out, zk_job_check_sum_t *sum)
{
    zk_job_check_sum_t none = {0};
    if (!sum) sum = &none;
    int fails = 0;
    char msg[ZK_MSG_MAX];
    if (j->obstacles && zk_job_obstacle_values(j, msg, sizeof msg)) {
        if (out) fprintf(out, "%s\n", msg);
        fails++;
        sum->values++;
    }
    zk_job_frame_t f;
    if (zk_job_frame(m, &f, msg, sizeof msg)) return fails; /* zk_job_check says why */
    /* the carriage's path: the track's limits in the job's frame */
    double x[2];
    for (int e = 0; e < 2; e++) {
        double t = e ? m->joint[0].max : m->joint[0].min, w[3], jp[3];
        for (int i = 0; i < 3; i++) w[i] = m->prep.frame0.p[i] + t * m->prep.track_dir[i];
        zk_job_frame_point_inv(&f, w, jp);
        x[e] = jp[0];
    }
    double xlo = fmin(x[0], x[1]), xhi = fmax(x[0], x[1]);
    for (int i = 0; i < j->n_walls; i++) {
        const zk_job_wall_t *w = &j->walls[i];
        double s0, s1;
        zk__extent(j, w, &s0, &s1);
        zk__rect_t fp = zk__footprint(j, w), strip = {{(xlo + xhi) / 2, 0}, {1, 0}, (xhi - xlo) / 2, ZK_JOB_STRIP_HALF};
        if (!zk__overlap(&fp, &strip, 0)) continue;
        if (out)
            fprintf(out,
                    "walls[%d]: its footprint (from (%.4f, %.4f) to (%.4f, %.4f), %g m deep) crosses the track's "
                    "strip (the carriage's path: x in [%.4f, %.4f], |y| <= %g m); move the wall off it (beyond "
                    "the track's ends a wall may cross the axis)\n",
                    i, w->start[0] + s0 * w->u[0], w->start[1] + s0 * w->u[1], w->start[0] + s1 * w->u[0],
                    w->start[1] + s1 * w->u[1], j->brick[1], xlo, xhi, ZK_JOB_STRIP_HALF);
        fails++;
        sum->strip++;
    }
    int cross = zk__walls_cross(j, out), stand = zk__walls_stand(j, out);
    if (stand < 0) {
        sum->other++;
        stand = 1;
    } else {
        sum->stand += stand;
    }
    sum->cross += cross;
    return fails + cross + stand;
}
