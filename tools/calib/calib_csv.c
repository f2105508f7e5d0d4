/* tools/calib/calib_csv.c - the measurement CSV of SPEC 9: strict reading with
 * line numbers in every error, exact writing, the growing pose list. */
#include "calib/calib.h"
#include "common/fmt.h"

#include <stdlib.h>
#include <string.h>

#define ZK__NFIELDS 18

static const char zk__header[] =
    "set,q0,q1,q2,q3,q4,q5,q6,r1x,r1y,r1z,r2x,r2y,r2z,r3x,r3y,r3z,split";
static const char *const zk__field[ZK__NFIELDS] = {
    "set", "q0", "q1", "q2", "q3", "q4", "q5", "q6", "r1x", "r1y", "r1z",
    "r2x", "r2y", "r2z", "r3x", "r3y", "r3z", "split"};

int zk_meas_add(zk_meas_list_t *l, const zk_meas_t *m)
{
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 256;
        zk_meas_t *p = realloc(l->m, (size_t)cap * sizeof *p);
        if (!p) return -1;
        l->m = p;
        l->cap = cap;
    }
    l->m[l->n++] = *m;
    return 0;
}

int zk_meas_check_joints(const zk_model_t *m, const zk_meas_list_t *l, char *msg, size_t cap)
{
    for (int i = 0; i < l->n; i++)
        for (int j = 0; j < ZK_NJ; j++) {
            const zk_joint_t *jt = &m->joint[j];
            double q = l->m[i].q[j];
            /* written so that a NaN fails too */
            if (!(q >= jt->min - ZK_CAL_JOINT_MARGIN && q <= jt->max + ZK_CAL_JOINT_MARGIN))
                return zk_fail_msg(msg, cap, "line %d: field '%s': %g is beyond the joint "
                                   "limits [%g, %g] by more than %g %s", l->m[i].line,
                                   zk__field[1 + j], q, jt->min, jt->max, ZK_CAL_JOINT_MARGIN,
                                   jt->type == ZK_PRISMATIC ? "m" : "rad");
        }
    return 0;
}

int zk_meas_set_index(zk_meas_list_t *l, const char *name)
{
    for (int i = 0; i < l->nsets; i++)
        if (strcmp(l->set_name[i], name) == 0) return i;
    if (l->nsets == ZK_CAL_MAX_SETS || strlen(name) >= ZK_CAL_NAME_MAX) return -1;
    strcpy(l->set_name[l->nsets], name);
    return l->nsets++;
}

void zk_meas_free(zk_meas_list_t *l)
{
    free(l->m);
    memset(l, 0, sizeof *l);
}

static int zk__name_ok(const char *s)
{
    if (!*s) return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') ||
              (*s >= '0' && *s <= '9') || *s == '_' || *s == '-' || *s == '.'))
            return 0;
    return 1;
}

/* One data line (NUL-terminated, no newline) into *m. */
static int zk__line(char *s, int line, zk_meas_list_t *l, zk_meas_t *m, char *msg, size_t cap)
{
    char *f[ZK__NFIELDS];
    int n = 0;
    for (char *p = s;; p++) {
        if (n == ZK__NFIELDS)
            return zk_fail_msg(msg, cap, "line %d: more than %d fields", line, ZK__NFIELDS);
        f[n++] = p;
        p = strchr(p, ',');
        if (!p) break;
        *p = '\0';
    }
    if (n != ZK__NFIELDS)
        return zk_fail_msg(msg, cap, "line %d: %d fields, expected %d (%s)", line, n,
                        ZK__NFIELDS, zk__header);
    memset(m, 0, sizeof *m);
    m->line = line;
    if (!zk__name_ok(f[0]) || strlen(f[0]) >= ZK_CAL_NAME_MAX)
        return zk_fail_msg(msg, cap, "line %d: field 'set': '%s' is not a name (letters, digits,"
                        " _ - ., at most %d characters)", line, f[0], ZK_CAL_NAME_MAX - 1);
    m->set = zk_meas_set_index(l, f[0]);
    if (m->set < 0)
        return zk_fail_msg(msg, cap, "line %d: field 'set': more than %d measurement sets", line,
                        ZK_CAL_MAX_SETS);
    for (int j = 0; j < ZK_NJ; j++)
        if (zk_parse_double(f[1 + j], &m->q[j]))
            return zk_fail_msg(msg, cap, "line %d: field '%s': %s", line, zk__field[1 + j],
                            *f[1 + j] ? "not a finite number" : "empty (joints are required)");
    for (int k = 0; k < ZK_CAL_NREFL; k++) {
        int empty = 0;
        for (int c = 0; c < 3; c++) {
            const char *v = f[8 + 3 * k + c];
            if (!*v) {
                empty++;
                continue;
            }
            if (zk_parse_double(v, &m->r[k][c]))
                return zk_fail_msg(msg, cap, "line %d: field '%s': '%s' is not a finite number",
                                line, zk__field[8 + 3 * k + c], v);
        }
        if (empty == 0) m->have |= 1u << k;
        else if (empty != 3)
            return zk_fail_msg(msg, cap, "line %d: reflector %d: partly measured (give all of "
                            "r%dx,r%dy,r%dz or none)", line, k + 1, k + 1, k + 1, k + 1);
    }
    if (strcmp(f[17], "cal") == 0) m->val = 0;
    else if (strcmp(f[17], "val") == 0) m->val = 1;
    else
        return zk_fail_msg(msg, cap, "line %d: field 'split': '%s', expected cal or val", line,
                        f[17]);
    return 0;
}

int zk_meas_parse(const char *text, size_t len, zk_meas_list_t *out, char *msg, size_t cap)
{
    memset(out, 0, sizeof *out);
    char buf[1024];
    int line = 0, header = 0;
    size_t pos = 0;
    while (pos < len) {
        size_t e = pos;
        while (e < len && text[e] != '\n') e++;
        size_t n = e - pos;
        line++;
        if (n && text[pos + n - 1] == '\r') n--;
        if (n >= sizeof buf) {
            zk_meas_free(out);
            return zk_fail_msg(msg, cap, "line %d: longer than %zu characters", line,
                            sizeof buf - 1);
        }
        memcpy(buf, text + pos, n);
        buf[n] = '\0';
        pos = e + 1;
        if (memchr(buf, '\0', n)) {
            zk_meas_free(out);
            return zk_fail_msg(msg, cap, "line %d: NUL byte", line);
        }
        if (n == 0 || buf[0] == '#') continue; /* blank and comment lines */
        if (!header) {
            if (strcmp(buf, zk__header) != 0) {
                zk_meas_free(out);
                return zk_fail_msg(msg, cap, "line %d: header must be '%s'", line, zk__header);
            }
            header = 1;
            continue;
        }
        zk_meas_t m;
        if (out->n == ZK_CAL_MAX_POSES) {
            zk_meas_free(out);
            return zk_fail_msg(msg, cap, "line %d: more than %d poses", line, ZK_CAL_MAX_POSES);
        }
        if (zk__line(buf, line, out, &m, msg, cap)) {
            zk_meas_free(out);
            return -1;
        }
        if (zk_meas_add(out, &m)) {
            zk_meas_free(out);
            return zk_fail_msg(msg, cap, "line %d: out of memory", line);
        }
    }
    if (!header) return zk_fail_msg(msg, cap, "no header line '%s'", zk__header);
    return 0;
}

int zk_meas_write(FILE *f, const zk_meas_list_t *l)
{
    fprintf(f, "%s\n", zk__header);
    char b[40];
    for (int i = 0; i < l->n; i++) {
        const zk_meas_t *m = &l->m[i];
        fputs(l->set_name[m->set], f);
        for (int j = 0; j < ZK_NJ; j++) {
            zk_fmt_double(b, sizeof b, m->q[j]);
            fprintf(f, ",%s", b);
        }
        for (int k = 0; k < ZK_CAL_NREFL; k++)
            for (int c = 0; c < 3; c++) {
                if (m->have & (1u << k)) zk_fmt_double(b, sizeof b, m->r[k][c]);
                else b[0] = '\0';
                fprintf(f, ",%s", b);
            }
        fprintf(f, ",%s\n", m->val ? "val" : "cal");
    }
    return ferror(f) ? -1 : 0;
}
