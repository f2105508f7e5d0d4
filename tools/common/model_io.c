/* tools/common/model_io.c - reading and writing model files (see model_io.h). */
#include "common/model_io.h"
#include "common/fmt.h"
#include "common/io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define ZK_MODEL_FILE_MAX (1 << 20)
#define ZK_DEG_PER_RAD 57.295779513082320876

/* What a file without the hash line risks, and the command that adds it. */
static void zk__no_hash_warning(const char *path, char *warn, size_t cap)
{
    int n = snprintf(warn, cap, "model %s: no hash line (written by hand or by a zednik before "
                     "hash lines); it loads, but a cut or edited file cannot be told: ", path);
    if (n < 0 || (size_t)n >= cap) return;
    if (strcmp(path, "-") == 0)
        snprintf(warn + n, cap - (size_t)n, "write it with zk model --model FILE");
    else
        snprintf(warn + n, cap - (size_t)n, "rewrite it: zk model --model %s > %s.new && mv %s.new %s",
                 path, path, path, path);
}

zk_status zk_tool_model_load_warn(const char *path, zk_model_t *m, char *msg, size_t msglen,
                                  char *warn, size_t warnlen)
{
    size_t n;
    if (warn && warnlen) warn[0] = '\0';
    char *buf = zk_read_file_max(path, ZK_MODEL_FILE_MAX, &n, msg, msglen); /* "-": stdin */
    if (!buf) return ZK_EINVAL;
    char inner[ZK_MSG_MAX];
    int hashed = 0;
    zk_status st = zk_model_parse_hashed(buf, n, m, &hashed, inner, sizeof inner);
    free(buf);
    if (st) snprintf(msg, msglen, "model %s: %s", path, inner);
    else if (!hashed && warn && warnlen)
        zk__no_hash_warning(path, warn, warnlen);
    return st;
}

zk_status zk_tool_model_load(const char *path, zk_model_t *m, char *msg, size_t msglen)
{
    return zk_tool_model_load_warn(path, m, msg, msglen, NULL, 0);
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

/* The text; with hashed, the hash line (hash is the model's as read back). */
static void zk__model_text(FILE *f, const zk_model_t *m, int hashed, unsigned long long hash)
{
    static const char *jn[ZK_NJ] = {"track", "S", "L", "U", "R", "B", "T"};
    fprintf(f, "# zednik kinematic model (SPEC 1.3). SI units: metres, radians.\n");
    fprintf(f, "# Row k: Rz(theta + dtheta [+ q]) Tz(d + dd [+ q]) Tx(a + da) "
               "Rx(alpha + dalpha) Ry(beta)\n");
    fprintf(f, "# Poses: x y z qw qx qy qz. Hash %016llx.\n", hash);
    fprintf(f, "format = zednik-model-1\n");
    /* right after format: a file cut anywhere keeps it and fails the check */
    if (hashed) fprintf(f, "hash = %016llx\n", hash);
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
}

/* zk_model_hash of m as a reader gets it from the text: world_base and tool
 * go through a quaternion, which need not give back R bit for bit. */
static unsigned long long zk__hash_as_read(const zk_model_t *m)
{
    char *text = NULL;
    size_t len = 0;
    zk_model_t back;
    unsigned long long h = (unsigned long long)zk_model_hash(m);
    FILE *mem = open_memstream(&text, &len);
    if (mem) {
        zk__model_text(mem, m, 0, 0);
        if (fclose(mem) == 0 && zk_model_parse(text, len, &back, NULL, 0) == ZK_OK)
            h = (unsigned long long)zk_model_hash(&back);
    }
    free(text);
    return h;
}

int zk_tool_model_write(FILE *f, const zk_model_t *m)
{
    zk__model_text(f, m, 1, zk__hash_as_read(m));
    return ferror(f) ? -1 : 0;
}

void zk_tool_model_save(const char *name, const char *path, const zk_model_t *m)
{
    zk_atomic_t a;
    FILE *f = zk_open_atomic(name, path, &a);
    zk_tool_model_write(f, m);
    zk_commit_atomic(name, f, &a);
}
