/* tools/common/model_io.c - reading and writing model files (see model_io.h). */
#include "common/model_io.h"
#include "common/fmt.h"
#include "common/io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ZK_MODEL_FILE_MAX (1 << 20)
#define ZK_DEG_PER_RAD 57.295779513082320876

zk_status zk_tool_model_load(const char *path, zk_model_t *m, char *msg, size_t msglen)
{
    size_t n;
    char *buf = zk_read_file(path, &n, msg, msglen); /* "-": standard input */
    if (!buf) return ZK_EINVAL;
    if (n > ZK_MODEL_FILE_MAX) {
        free(buf);
        snprintf(msg, msglen, "model %s: file larger than 1 MiB", path);
        return ZK_ESIZE;
    }
    char inner[ZK_MSG_MAX];
    zk_status st = zk_model_parse(buf, n, m, inner, sizeof inner);
    free(buf);
    if (st) snprintf(msg, msglen, "model %s: %s", path, inner);
    return st;
}

static void zk__pose_line(FILE *f, const char *key, const zk_tf_t *t)
{
    zk_pose_t p;
    zk_pose_from_tf(t, &p);
    char b[7][32];
    for (int i = 0; i < 3; i++) zk_fmt_double(b[i], sizeof b[i], p.p[i]);
    for (int i = 0; i < 4; i++) zk_fmt_double(b[3 + i], sizeof b[3 + i], p.q[i]);
    fprintf(f, "%s = %s %s %s %s %s %s %s\n", key, b[0], b[1], b[2], b[3], b[4], b[5], b[6]);
}

static void zk__num_line(FILE *f, const char *key, double v, int angle)
{
    char b[32];
    zk_fmt_double(b, sizeof b, v);
    if (angle && v != 0)
        fprintf(f, "%s = %s  # %.6g deg\n", key, b, v * ZK_DEG_PER_RAD);
    else
        fprintf(f, "%s = %s\n", key, b);
}

int zk_tool_model_write(FILE *f, const zk_model_t *m)
{
    static const char *jn[ZK_NJ] = {"track", "S", "L", "U", "R", "B", "T"};
    fprintf(f, "# zednik kinematic model (SPEC 1.3). SI units: metres, radians.\n");
    fprintf(f, "# Row k: Rz(theta + dtheta [+ q]) Tz(d + dd [+ q]) Tx(a + da) "
               "Rx(alpha + dalpha) Ry(beta)\n");
    fprintf(f, "# Poses: x y z qw qx qy qz. Hash %016llx.\n",
            (unsigned long long)zk_model_hash(m));
    fprintf(f, "format = zednik-model-1\n");
    fprintf(f, "name = %s\n", m->name);
    zk__num_line(f, "carriage_height", m->carriage_height, 0);
    zk__num_line(f, "cable_limit", m->cable_limit, 1);
    zk__pose_line(f, "world_base", &m->world_base);
    zk__pose_line(f, "tool", &m->tool);
    /* the arm's capsules for clearance (SPEC 10.1) */
    static const char *rk[ZK_NLINKS] = {"radius_base", "radius_lower_arm", "radius_elbow",
                                        "radius_forearm"};
    for (int l = 0; l < ZK_NLINKS; l++) zk__num_line(f, rk[l], m->link_radius[l], 0);
    for (int k = 0; k < ZK_NJ; k++) {
        const zk_joint_t *j = &m->joint[k];
        int ang = j->type == ZK_REVOLUTE;
        fprintf(f, "\n[joint%d]  # %s\n", k, jn[k]);
        fprintf(f, "type = %s\n", ang ? "revolute" : "prismatic");
        zk__num_line(f, "theta", j->theta, 1);
        zk__num_line(f, "d", j->d, 0);
        zk__num_line(f, "a", j->a, 0);
        zk__num_line(f, "alpha", j->alpha, 1);
        zk__num_line(f, "min", j->min, ang);
        zk__num_line(f, "max", j->max, ang);
        zk__num_line(f, "vmax", j->vmax, ang);
        zk__num_line(f, "dtheta", j->dtheta, 1);
        zk__num_line(f, "dd", j->dd, 0);
        zk__num_line(f, "da", j->da, 0);
        zk__num_line(f, "dalpha", j->dalpha, 1);
        zk__num_line(f, "beta", j->beta, 1);
    }
    return ferror(f) ? -1 : 0;
}
