/* tools/jobs/job_frame.c - SPEC 12.3: job coordinates are in the track's
 * frame (x along the track, z up, origin at t = 0 on the floor); this file
 * turns them into world coordinates through the model's track: poses and
 * obstacle boxes. For the GP180-120 on its nominal track the frame is W
 * itself, and nothing is computed (the published numbers stay bit for bit).
 * Also the one turn about z_W as a quaternion (zk_job_turn_z) and a wall's
 * direction as u and that turn (zk_job_direction). */
#include "jobs/job.h"
#include "common/fmt.h"

#include <math.h>

int zk_job_frame(const zk_model_t *m, zk_job_frame_t *f, char *msg, size_t cap)
{
    const double *o = m->prep.frame0.p, *u = m->prep.track_dir;
    f->identity = o[0] == 0 && o[1] == 0 && u[0] == 1 && u[1] == 0 && u[2] == 0;
    f->o[0] = o[0];
    f->o[1] = o[1];
    f->o[2] = 0; /* on the floor */
    f->c = 1;
    f->s = 0;
    f->qw = 1;
    f->qz = 0;
    if (f->identity) return 0;
    /* x: the track's direction in the floor plane */
    double n = hypot(u[0], u[1]);
    if (!(n > 1e-9))
        return zk_fail_msg(msg, cap, "the model's track is vertical: job coordinates need one in the floor plane "
                                     "(SPEC 12.3)");
    f->c = u[0] / n;
    f->s = u[1] / n;
    double q[4];
    zk_job_turn_z(atan2(f->s, f->c), q);
    f->qw = q[0];
    f->qz = q[3];
    return 0;
}

void zk_job_turn_z(double a, double q[4])
{
    double half = 0.5 * a; /* = a / 2 to the bit (a scaling by 2) */
    q[0] = cos(half);
    q[1] = 0;
    q[2] = 0;
    q[3] = sin(half);
}

void zk_job_direction(double deg, double u[2], double q[4])
{
    double a = deg * (M_PI / 180.0);
    u[0] = cos(a);
    u[1] = sin(a);
    if (fmod(deg, 90.0) == 0) { /* along an axis exactly (0: as computed, SPEC 8's numbers) */
        int k = (int)(deg / 90.0);
        u[0] = k == 0 ? 1.0 : k == 2 ? -1.0 : 0.0;
        u[1] = k == 1 ? 1.0 : k == -1 ? -1.0 : 0.0;
    }
    zk_job_turn_z(a, q);
}

void zk_job_frame_point(const zk_job_frame_t *f, const double in[3], double out[3])
{
    if (f->identity) {
        for (int i = 0; i < 3; i++) out[i] = in[i];
        return;
    }
    double x = in[0], y = in[1];
    out[0] = f->o[0] + f->c * x - f->s * y;
    out[1] = f->o[1] + f->s * x + f->c * y;
    out[2] = f->o[2] + in[2];
}

void zk_job_frame_point_inv(const zk_job_frame_t *f, const double in[3], double out[3])
{
    if (f->identity) {
        for (int i = 0; i < 3; i++) out[i] = in[i];
        return;
    }
    double x = in[0] - f->o[0], y = in[1] - f->o[1];
    out[0] = f->c * x + f->s * y;
    out[1] = -f->s * x + f->c * y;
    out[2] = in[2] - f->o[2];
}

void zk_job_frame_quat(const zk_job_frame_t *f, const double in[4], double out[4])
{
    if (f->identity) {
        for (int i = 0; i < 4; i++) out[i] = in[i];
        return;
    }
    /* (qw, 0, 0, qz) * in, Hamilton product (w, x, y, z) */
    double w = in[0], x = in[1], y = in[2], z = in[3];
    out[0] = f->qw * w - f->qz * z;
    out[1] = f->qw * x - f->qz * y;
    out[2] = f->qw * y + f->qz * x;
    out[3] = f->qw * z + f->qz * w;
}

void zk_job_frame_obstacles(const zk_job_frame_t *f, zk_obstacle_t *ob, int n)
{
    if (f->identity) return;
    for (int k = 0; k < n; k++) {
        double c[3], q[4];
        zk_job_frame_point(f, ob[k].c, c);
        zk_job_frame_quat(f, ob[k].q, q);
        for (int i = 0; i < 3; i++) ob[k].c[i] = c[i];
        for (int i = 0; i < 4; i++) ob[k].q[i] = q[i];
    }
}

int zk_job_obstacles_at(const zk_job_t *j, const zk_model_t *m, int cycle, zk_obstacle_t *out, int max)
{
    zk_job_frame_t f;
    char msg[ZK_MSG_MAX];
    if (zk_job_frame(m, &f, msg, sizeof msg)) return -1;
    int n = zk_job_obstacles(j, cycle, out, max);
    zk_job_frame_obstacles(&f, out, n < max ? n : max);
    return n;
}
