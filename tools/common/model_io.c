/* tools/common/model_io.c - reading and writing model files (see model_io.h):
 * the one loader every program uses (a path or a shipped model's name),
 * and the writer, which picks the file's forms (DH rows or [opw], world_base
 * or [track]) so that the text reads back to the same model bit for bit. */
#include "common/model_io.h"
#include "common/fmt.h"
#include "common/io.h"
#include "zednik/opw.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

/* SPEC 12.6: the folders of the shipped models, in the order they are
 * searched: the source tree's models/ when the program runs from
 * TREE/build/bin, then PREFIX/share/zednik/models beside PREFIX/bin (the
 * installed tree and the .deb's /usr). */
int zk_tool_model_dirs(char dirs[][PATH_MAX], int max)
{
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0 || max < 2) return 0;
    exe[n] = '\0';
    char *slash = strrchr(exe, '/');
    if (!slash) return 0;
    *slash = '\0'; /* the program's folder */
    int k = 0;
    size_t len = strlen(exe);
    struct stat st;
    if (len >= 10 && strcmp(exe + len - 10, "/build/bin") == 0 &&
        snprintf(dirs[k], PATH_MAX, "%.*s/models", (int)(len - 10), exe) < PATH_MAX &&
        stat(dirs[k], &st) == 0 && S_ISDIR(st.st_mode))
        k++;
    slash = strrchr(exe, '/');
    if (slash && snprintf(dirs[k], PATH_MAX, "%.*s/share/zednik/models", (int)(slash - exe),
                          exe) < PATH_MAX)
        k++;
    return k;
}

/* A shipped model's name: letters, digits, . _ - (no path). */
static int zk__model_name(const char *s)
{
    if (!*s || *s == '.' || *s == '-') return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '.' || *s == '_' || *s == '-'))
            return 0;
    return 1;
}

int zk_tool_model_find_in(const char *arg, char dirs[][PATH_MAX], int ndirs, char *out,
                          size_t cap)
{
    struct stat st;
    if (strcmp(arg, "-") == 0 || !zk__model_name(arg) || stat(arg, &st) == 0) return 0;
    size_t al = strlen(arg);
    const char *ext = al > 6 && strcmp(arg + al - 6, ".model") == 0 ? "" : ".model";
    for (int i = 0; i < ndirs; i++) {
        int w = snprintf(out, cap, "%s/%s%s", dirs[i], arg, ext);
        if (w > 0 && (size_t)w < cap && stat(out, &st) == 0) return 1;
    }
    return -1;
}

int zk_tool_model_find(const char *arg, char *out, size_t cap)
{
    char dirs[2][PATH_MAX];
    int n = zk_tool_model_dirs(dirs, 2);
    return zk_tool_model_find_in(arg, dirs, n, out, cap);
}

/* A name that is neither a file nor a shipped model. */
static void zk__not_found(const char *name, char *msg, size_t cap)
{
    char dirs[2][PATH_MAX];
    int n = zk_tool_model_dirs(dirs, 2);
    int w = snprintf(msg, cap, "cannot open %s: no such file, nor a shipped model %s in ", name,
                     name);
    for (int i = 0; i < n && w > 0 && (size_t)w < cap; i++)
        w += snprintf(msg + w, cap - (size_t)w, "%s%s", i ? " or " : "", dirs[i]);
}

zk_status zk_tool_model_load_warn(const char *path, zk_model_t *m, char *msg, size_t msglen,
                                  char *warn, size_t warnlen)
{
    size_t n;
    if (warn && warnlen) warn[0] = '\0';
    char found[PATH_MAX];
    int shipped = zk_tool_model_find(path, found, sizeof found);
    if (shipped < 0) {
        zk__not_found(path, msg, msglen);
        return ZK_EINVAL;
    }
    if (shipped) path = found;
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

/* The file's forms (SPEC 12.2-12.3): [opw] for the arm and [track] for the
 * track's placement, when they read back to the model bit for bit. */
typedef struct zk__forms_t {
    int opw, track;
    zk_opw_t o;
    double origin[3], dir[2];
} zk__forms_t;

static void zk__list_line(FILE *f, const char *key, const double *v, int n, int angle)
{
    char b[32];
    fprintf(f, "%s =", key);
    for (int i = 0; i < n; i++) {
        zk_fmt_double(b, sizeof b, v[i]);
        fprintf(f, " %s", b);
    }
    if (angle) {
        fprintf(f, "  # deg");
        for (int i = 0; i < n; i++) fprintf(f, " %.6g", v[i] * ZK_DEG_PER_RAD);
    }
    fputc('\n', f);
}

static void zk__form_sections(FILE *f, const zk_model_t *m, const zk__forms_t *fm)
{
    if (fm->track) {
        fprintf(f, "\n[track]  # world_base and row 0 from the track's placement (SPEC 12.3)\n");
        zk__list_line(f, "origin", fm->origin, 3, 0);
        zk__list_line(f, "direction", fm->dir, 2, 0);
        zk__num_line(f, "carriage_height", m->carriage_height, 0);
    }
    if (fm->opw) {
        const zk_opw_t *o = &fm->o;
        static const char *k[7] = {"a1", "a2", "b", "c1", "c2", "c3", "c4"};
        const double v[7] = {o->a1, o->a2, o->b, o->c1, o->c2, o->c3, o->c4};
        fprintf(f, "\n[opw]  # the arm as OPW parameters (SPEC 12.1); rows 1..6 from them\n");
        for (int i = 0; i < 7; i++) zk__num_line(f, k[i], v[i], 0);
        zk__list_line(f, "offsets", o->offset, ZK_NARM, 1);
        zk__list_line(f, "signs", o->sign, ZK_NARM, 0);
    }
}

static void zk__row(FILE *f, const zk_joint_t *j, int dh)
{
    int ang = j->type == ZK_REVOLUTE;
    if (dh) {
        fprintf(f, "type = %s\n", ang ? "revolute" : "prismatic");
        zk__num_line(f, "theta", j->theta, 1);
        zk__num_line(f, "d", j->d, 0);
        zk__num_line(f, "a", j->a, 0);
        zk__num_line(f, "alpha", j->alpha, 1);
    }
    zk__num_line(f, "min", j->min, ang);
    zk__num_line(f, "max", j->max, ang);
    zk__num_line(f, "vmax", j->vmax, ang);
    zk__num_line(f, "dtheta", j->dtheta, 1);
    zk__num_line(f, "dd", j->dd, 0);
    zk__num_line(f, "da", j->da, 0);
    zk__num_line(f, "dalpha", j->dalpha, 1);
    zk__num_line(f, "beta", j->beta, 1);
    if (j->amax != 0) zk__num_line(f, "amax", j->amax, 0); /* SPEC 13; absent: none */
}

/* The text; with hashed, the hash line (hash is the model's as read back). */
static void zk__model_text(FILE *f, const zk_model_t *m, const zk__forms_t *fm, int hashed,
                           unsigned long long hash)
{
    static const char *jn[ZK_NJ] = {"track", "S", "L", "U", "R", "B", "T"};
    static const char *ws[3] = {"", "thesis", "derived"};
    fprintf(f, "# zednik kinematic model (SPEC 1.3). SI units: metres, radians.\n");
    fprintf(f, "# Row k: Rz(theta + dtheta [+ q]) Tz(d + dd [+ q]) Tx(a + da) "
               "Rx(alpha + dalpha) Ry(beta)\n");
    fprintf(f, "# Poses: x y z qw qx qy qz. Hash %016llx.\n", hash);
    fprintf(f, "format = zednik-model-1\n");
    /* right after format: a file cut anywhere keeps it and fails the check */
    if (hashed) fprintf(f, "hash = %016llx\n", hash);
    fprintf(f, "name = %s\n", m->name);
    if (!fm->track) zk__num_line(f, "carriage_height", m->carriage_height, 0);
    if (m->cable_limit == 0) fprintf(f, "cable_limit = none\n");
    else zk__num_line(f, "cable_limit", m->cable_limit, 1);
    if (m->workspace == ZK_WORKSPACE_THESIS || m->workspace == ZK_WORKSPACE_DERIVED)
        fprintf(f, "workspace = %s\n", ws[m->workspace]);
    if (!fm->track) zk__pose_line(f, "world_base", &m->world_base);
    zk__pose_line(f, "tool", &m->tool);
    /* the arm's capsules for clearance (SPEC 10.1) */
    static const char *rk[ZK_NLINKS] = {"radius_base", "radius_lower_arm", "radius_elbow",
                                        "radius_forearm"};
    for (int l = 0; l < ZK_NLINKS; l++) zk__num_line(f, rk[l], m->link_radius[l], 0);
    zk__form_sections(f, m, fm);
    for (int k = 0; k < ZK_NJ; k++) {
        fprintf(f, "\n[joint%d]  # %s\n", k, jn[k]);
        zk__row(f, &m->joint[k], k == 0 ? !fm->track : !fm->opw);
    }
}

/* The model the text of m in forms fm reads back as; 0 on success. */
static int zk__read_back(const zk_model_t *m, const zk__forms_t *fm, zk_model_t *back)
{
    char *text = NULL;
    size_t len = 0;
    int rc = -1;
    FILE *mem = open_memstream(&text, &len);
    if (mem) {
        zk__model_text(mem, m, fm, 0, 0);
        if (fclose(mem) == 0 && zk_model_parse(text, len, back, NULL, 0) == ZK_OK) rc = 0;
    }
    free(text);
    return rc;
}

static int zk__same_tf(const zk_tf_t *a, const zk_tf_t *b)
{
    for (int i = 0; i < 3; i++) {
        if (a->p[i] != b->p[i]) return 0;
        for (int j = 0; j < 3; j++)
            if (a->R[i][j] != b->R[i][j]) return 0;
    }
    return 1;
}

/* Every defining field equal (== on doubles: -0 and 0 alike, as the hash). */
static int zk__same(const zk_model_t *a, const zk_model_t *b)
{
    for (int k = 0; k < ZK_NJ; k++) {
        const zk_joint_t *x = &a->joint[k], *y = &b->joint[k];
        if (x->type != y->type || x->theta != y->theta || x->d != y->d || x->a != y->a ||
            x->alpha != y->alpha || x->dtheta != y->dtheta || x->dd != y->dd ||
            x->da != y->da || x->dalpha != y->dalpha || x->beta != y->beta ||
            x->min != y->min || x->max != y->max || x->vmax != y->vmax || x->amax != y->amax)
            return 0;
    }
    for (int l = 0; l < ZK_NLINKS; l++)
        if (a->link_radius[l] != b->link_radius[l]) return 0;
    return strcmp(a->name, b->name) == 0 && zk__same_tf(&a->world_base, &b->world_base) &&
           zk__same_tf(&a->tool, &b->tool) && a->carriage_height == b->carriage_height &&
           a->cable_limit == b->cable_limit && a->workspace == b->workspace;
}

/* world_base in the track form: R = [[dy 0 dx] [-dx 0 dy] [0 -1 0]]. */
static int zk__track_of(const zk_model_t *m, zk__forms_t *fm)
{
    const double (*R)[3] = m->world_base.R;
    if (!(R[2][0] == 0 && R[2][1] == -1 && R[2][2] == 0 && R[0][1] == 0 && R[1][1] == 0 &&
          R[0][0] == R[1][2] && R[1][0] == -R[0][2]))
        return 0;
    fm->dir[0] = R[0][2];
    fm->dir[1] = R[1][2];
    memcpy(fm->origin, m->world_base.p, sizeof fm->origin);
    return 1;
}

/* zk_model_opw gives c1 = d1 - carriage_height (0.6500000000000001 for
 * 0.456 + 0.65): write the shortest length that reads back the same. */
static void zk__tidy_opw(const zk_model_t *m, zk__forms_t *fm)
{
    double *len[7] = {&fm->o.a1, &fm->o.a2, &fm->o.b, &fm->o.c1, &fm->o.c2, &fm->o.c3, &fm->o.c4};
    zk_model_t back;
    for (int i = 0; i < 7; i++) {
        char b[32];
        double keep = *len[i];
        snprintf(b, sizeof b, "%.15g", keep);
        *len[i] = strtod(b, NULL);
        if (*len[i] != keep && !(zk__read_back(m, fm, &back) == 0 && zk__same(m, &back)))
            *len[i] = keep;
    }
}

/* The forms to write m in. The GP180-120's files stay as today (DH rows,
 * world_base: the reference of SPEC 1-11); any other arm gets [opw] and
 * [track] where they read back to m bit for bit. */
static void zk__choose_forms(const zk_model_t *m, zk__forms_t *fm)
{
    memset(fm, 0, sizeof *fm);
    if (!zk_model_ready(m) || m->prep.gp180) return;
    zk__forms_t c = *fm;
    int has_opw = zk_model_opw(m, &c.o) == ZK_OK, has_track = zk__track_of(m, &c);
    zk_model_t back;
    for (int opw = has_opw; opw >= 0; opw--)
        for (int track = has_track; track >= 0; track--) {
            c.opw = opw;
            c.track = track;
            if ((opw || track) && zk__read_back(m, &c, &back) == 0 && zk__same(m, &back)) {
                *fm = c;
                if (opw) zk__tidy_opw(m, fm);
                return;
            }
        }
}

/* zk_model_hash of m as a reader gets it from the text: world_base and tool
 * go through a quaternion, which need not give back R bit for bit. */
static unsigned long long zk__hash_as_read(const zk_model_t *m, const zk__forms_t *fm)
{
    zk_model_t back;
    if (zk__read_back(m, fm, &back) == 0) return (unsigned long long)zk_model_hash(&back);
    return (unsigned long long)zk_model_hash(m);
}

int zk_tool_model_write(FILE *f, const zk_model_t *m)
{
    zk__forms_t fm;
    zk__choose_forms(m, &fm);
    zk__model_text(f, m, &fm, 1, zk__hash_as_read(m, &fm));
    return ferror(f) ? -1 : 0;
}

void zk_tool_model_save(const char *name, const char *path, const zk_model_t *m)
{
    zk_atomic_t a;
    FILE *f = zk_open_atomic(name, path, &a);
    zk_tool_model_write(f, m);
    zk_commit_atomic(name, f, &a);
}
