/* src/model_text.c - the strict parser of the text model format (SPEC
 * 6.6) and its hash check. Reads from a caller's buffer, no stdio, no
 * allocation; every error names the line. Writing the format needs exact
 * %.17g output and lives with the tools (tools/common/model_io.c). */
#include "zednik/model.h"
#include "model_priv.h"
#include "strbuf.h"
#include "zk_math.h"

#include <stdlib.h>
#include <string.h>

#define ZK__TOK_MAX 64

typedef struct zk__parser_t {
    zk__sb_t sb;
    int line;
} zk__parser_t;

static zk_status zk__perr(zk__parser_t *ps, const char *what, const char *key,
                          size_t keylen)
{
    zk__sb_str(&ps->sb, "line ");
    zk__sb_int(&ps->sb, ps->line);
    zk__sb_str(&ps->sb, ": ");
    zk__sb_str(&ps->sb, what);
    if (key) {
        zk__sb_str(&ps->sb, " '");
        zk__sb_strn(&ps->sb, key, keylen);
        zk__sb_str(&ps->sb, "'");
    }
    return ZK_EPARSE;
}

/* "line N: " and the plausibility rule of the value (model.c) when it is
 * outside its range: ZK_ERANGE, else ZK_OK. */
static zk_status zk__plausible(zk__parser_t *ps, int joint, const char *field, double v)
{
    zk__sb_t probe;
    zk__sb_init(&probe, NULL, 0);
    if (!zk__model_check(&probe, joint, field, v)) return ZK_OK;
    zk__sb_str(&ps->sb, "line ");
    zk__sb_int(&ps->sb, ps->line);
    zk__sb_str(&ps->sb, ": ");
    zk__model_check(&ps->sb, joint, field, v);
    return ZK_ERANGE;
}

static int zk__isspace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/* Parses exactly n finite numbers separated by blanks from [s, e). */
static zk_status zk__numbers(zk__parser_t *ps, const char *s, const char *e, double *out,
                             int n, const char *key, size_t keylen)
{
    int got = 0;
    while (s < e) {
        while (s < e && zk__isspace(*s)) s++;
        if (s >= e) break;
        const char *t = s;
        while (t < e && !zk__isspace(*t)) t++;
        char tok[ZK__TOK_MAX];
        size_t len = (size_t)(t - s);
        if (got >= n) return zk__perr(ps, "too many numbers for", key, keylen);
        if (len >= sizeof tok) return zk__perr(ps, "number too long for", key, keylen);
        memcpy(tok, s, len);
        tok[len] = '\0';
        char *end;
        double v = strtod(tok, &end);
        if (end != tok + len) return zk__perr(ps, "not a number for", key, keylen);
        if (!isfinite(v)) return zk__perr(ps, "non-finite number for", key, keylen);
        out[got++] = v;
        s = t;
    }
    if (got < n) {
        if (got == 0) return zk__perr(ps, "missing value for", key, keylen);
        return zk__perr(ps, "too few numbers for", key, keylen);
    }
    return ZK_OK;
}

static int zk__is(const char *s, size_t n, const char *lit)
{
    return strlen(lit) == n && memcmp(s, lit, n) == 0;
}

/* Key tables. Bit positions double as "seen" flags. */
static const char zk__top_keys[][20] = {"format", "name", "carriage_height",
                                        "cable_limit", "world_base", "tool",
                                        "radius_base", "radius_lower_arm", "radius_elbow",
                                        "radius_forearm", "hash"};
#define ZK__TOP_NKEYS 11
#define ZK__TOP_HASH 10
#define ZK__TOP_REQUIRED 0x1du /* format, carriage_height, cable_limit, world_base */
static const char zk__joint_keys[][8] = {"type", "theta", "d", "a", "alpha",
                                             "min", "max", "vmax", "dtheta", "dd",
                                             "da", "dalpha", "beta"};
#define ZK__JOINT_REQUIRED 0xffu /* type .. vmax; the error terms default to 0 */

/* tab: n names of stride bytes each */
static int zk__find(const char *tab, size_t stride, int n, const char *s, size_t len)
{
    for (int i = 0; i < n; i++)
        if (zk__is(s, len, tab + (size_t)i * stride)) return i;
    return -1;
}

static zk_status zk__pose_value(zk__parser_t *ps, const char *v, const char *e,
                                zk_tf_t *out, const char *field, const char *key,
                                size_t keylen)
{
    zk_pose_t pose, norm;
    double x[7];
    zk_status st = zk__numbers(ps, v, e, x, 7, key, keylen);
    if (st) return st;
    for (int i = 0; i < 3; i++)
        if ((st = zk__plausible(ps, -1, field, x[i]))) return st;
    memcpy(pose.p, x, sizeof pose.p);
    memcpy(pose.q, x + 3, sizeof pose.q);
    if (zk_pose_normalize(&pose, &norm) != ZK_OK)
        return zk__perr(ps, "quaternion is not of unit norm in", key, keylen);
    zk_tf_from_pose(&norm, out);
    return ZK_OK;
}

static zk_status zk__joint_value(zk__parser_t *ps, zk_joint_t *j, int joint, int idx,
                                 const char *v, const char *e, const char *key, size_t keylen)
{
    if (idx == 0) {
        const char *t = e;
        while (t > v && zk__isspace(t[-1])) t--;
        if (zk__is(v, (size_t)(t - v), "revolute")) j->type = ZK_REVOLUTE;
        else if (zk__is(v, (size_t)(t - v), "prismatic")) j->type = ZK_PRISMATIC;
        else if (t == v) return zk__perr(ps, "missing value for", key, keylen);
        else return zk__perr(ps, "type must be revolute or prismatic, key", key, keylen);
        return ZK_OK;
    }
    double *dst[] = {NULL, &j->theta, &j->d, &j->a, &j->alpha, &j->min, &j->max,
                     &j->vmax, &j->dtheta, &j->dd, &j->da, &j->dalpha, &j->beta};
    zk_status st = zk__numbers(ps, v, e, dst[idx], 1, key, keylen);
    if (st) return st;
    return zk__plausible(ps, joint, zk__joint_keys[idx], *dst[idx]);
}

/* The hash key's value: exactly 16 hex digits (as zk_tool_model_write
 * prints zk_model_hash). */
static zk_status zk__hash_value(zk__parser_t *ps, const char *v, const char *e, uint64_t *h)
{
    if (e - v != 16) return zk__perr(ps, "hash: want 16 hex digits, key", "hash", 4);
    uint64_t x = 0;
    for (; v < e; v++) {
        int d = *v >= '0' && *v <= '9'   ? *v - '0'
                : *v >= 'a' && *v <= 'f' ? *v - 'a' + 10
                : *v >= 'A' && *v <= 'F' ? *v - 'A' + 10
                                         : -1;
        if (d < 0) return zk__perr(ps, "hash: want 16 hex digits, key", "hash", 4);
        x = x << 4 | (uint64_t)d;
    }
    *h = x;
    return ZK_OK;
}

static void zk__sb_hex(zk__sb_t *sb, uint64_t h)
{
    char b[17];
    for (int i = 15; i >= 0; i--, h >>= 4) b[i] = "0123456789abcdef"[h & 15u];
    b[16] = '\0';
    zk__sb_str(sb, b);
}

/* A stated hash that the numbers do not give: a cut or edited file. */
static zk_status zk__hash_mismatch(zk__parser_t *ps, int line, uint64_t stated, uint64_t got)
{
    ps->line = line;
    zk__perr(ps, "hash: the file states ", NULL, 0);
    zk__sb_hex(&ps->sb, stated);
    zk__sb_str(&ps->sb, " but its numbers give ");
    zk__sb_hex(&ps->sb, got);
    zk__sb_str(&ps->sb, ": the file was cut short or a number edited; if its numbers are "
                        "right, delete this line and rewrite it: zk model --model FILE > NEW "
                        "&& mv NEW FILE; else restore the file (zk calibrate --out writes it again)");
    return ZK_EPARSE;
}

zk_status zk_model_parse(const char *text, size_t len, zk_model_t *out, char *msg,
                         size_t msglen)
{
    return zk_model_parse_hashed(text, len, out, NULL, msg, msglen);
}

zk_status zk_model_parse_hashed(const char *text, size_t len, zk_model_t *out, int *hashed,
                                char *msg, size_t msglen)
{
    zk__parser_t ps;
    zk__sb_init(&ps.sb, msg, msglen);
    ps.line = 0;
    if (hashed) *hashed = 0;
    if (!text || !out) {
        zk__sb_str(&ps.sb, !out ? "model: NULL" : "text: NULL");
        return ZK_EINVAL;
    }
    zk_model_t m;
    memset(&m, 0, sizeof m);
    zk_tf_identity(&m.tool);
    zk__model_default_radii(&m);
    unsigned top_seen = 0, joint_seen[ZK_NJ] = {0};
    int section = -1; /* -1: top level, k: [jointk] */
    int nkeys = 0, hash_line = 0; /* keys read; the line of the hash key */
    uint64_t stated = 0;
    const char *s = text, *end = text + len;
    while (s < end) {
        ps.line++;
        const char *eol = memchr(s, '\n', (size_t)(end - s));
        if (!eol) eol = end;
        const char *a = s, *b = eol;
        s = eol < end ? eol + 1 : end;
        const char *hash = memchr(a, '#', (size_t)(b - a));
        if (hash) b = hash;
        if (memchr(a, '\0', (size_t)(b - a))) return zk__perr(&ps, "NUL byte", NULL, 0);
        while (a < b && zk__isspace(*a)) a++;
        while (b > a && zk__isspace(b[-1])) b--;
        if (a == b) continue;
        /* the format names how to read the rest: it comes first (SPEC 6.6) */
        if (!(top_seen & 1u)) {
            const char *eq0 = memchr(a, '=', (size_t)(b - a)), *k1 = eq0 ? eq0 : b;
            while (k1 > a && zk__isspace(k1[-1])) k1--;
            if (*a == '[' || !zk__is(a, (size_t)(k1 - a), "format"))
                return zk__perr(&ps, "the first key must be format = zednik-model-1", NULL, 0);
        }
        if (*a == '[') {
            if (b[-1] != ']') return zk__perr(&ps, "unterminated section header", NULL, 0);
            const char *n = a + 1;
            size_t nl = (size_t)(b - 1 - n);
            if (nl == 6 && memcmp(n, "joint", 5) == 0 && n[5] >= '0' && n[5] <= '6') {
                section = n[5] - '0';
                if (joint_seen[section] & 0x80000000u)
                    return zk__perr(&ps, "duplicate section", n, nl);
                joint_seen[section] |= 0x80000000u;
                continue;
            }
            return zk__perr(&ps, "unknown section", n, nl);
        }
        const char *eq = memchr(a, '=', (size_t)(b - a));
        if (!eq) return zk__perr(&ps, "expected key = value", NULL, 0);
        const char *ke = eq;
        while (ke > a && zk__isspace(ke[-1])) ke--;
        size_t kl = (size_t)(ke - a);
        if (kl == 0) return zk__perr(&ps, "missing key before '='", NULL, 0);
        const char *v = eq + 1;
        while (v < b && zk__isspace(*v)) v++;
        if (v == b) return zk__perr(&ps, "missing value for", a, kl);
        zk_status st;
        if (section < 0) {
            int idx = zk__find(&zk__top_keys[0][0], sizeof zk__top_keys[0], ZK__TOP_NKEYS, a, kl);
            if (idx < 0) return zk__perr(&ps, "unknown key", a, kl);
            if (top_seen & (1u << idx)) return zk__perr(&ps, "duplicate key", a, kl);
            top_seen |= 1u << idx;
            /* right after format, so that a file cut anywhere keeps it */
            if (idx == ZK__TOP_HASH && nkeys != 1)
                return zk__perr(&ps, "hash must be the second key, right after format; key",
                                a, kl);
            nkeys++;
            switch (idx) {
            case 0:
                if (!zk__is(v, (size_t)(b - v), "zednik-model-1"))
                    return zk__perr(&ps, "unsupported format (want zednik-model-1), key",
                                    a, kl);
                break;
            case 1:
                if ((size_t)(b - v) >= sizeof m.name)
                    return zk__perr(&ps, "name longer than 63 bytes, key", a, kl);
                memcpy(m.name, v, (size_t)(b - v));
                m.name[b - v] = '\0';
                break;
            case 2:
                if ((st = zk__numbers(&ps, v, b, &m.carriage_height, 1, a, kl)) ||
                    (st = zk__plausible(&ps, -1, "carriage_height", m.carriage_height)))
                    return st;
                break;
            case 3:
                if ((st = zk__numbers(&ps, v, b, &m.cable_limit, 1, a, kl)) ||
                    (st = zk__plausible(&ps, -1, "cable_limit", m.cable_limit)))
                    return st;
                break;
            case 4:
                if ((st = zk__pose_value(&ps, v, b, &m.world_base, "world_base", a, kl)))
                    return st;
                break;
            case 5:
                if ((st = zk__pose_value(&ps, v, b, &m.tool, "tool", a, kl))) return st;
                break;
            case ZK__TOP_HASH:
                if ((st = zk__hash_value(&ps, v, b, &stated))) return st;
                hash_line = ps.line;
                break;
            default: { /* radius_base .. radius_forearm (SPEC 10.1) */
                double *r = &m.link_radius[idx - 6];
                if ((st = zk__numbers(&ps, v, b, r, 1, a, kl)) ||
                    (st = zk__plausible(&ps, -1, zk__radius_key[idx - 6], *r)))
                    return st;
                break;
            }
            }
        } else {
            int idx = zk__find(&zk__joint_keys[0][0], sizeof zk__joint_keys[0], 13, a, kl);
            if (idx < 0) return zk__perr(&ps, "unknown key", a, kl);
            if (joint_seen[section] & (1u << idx)) return zk__perr(&ps, "duplicate key", a, kl);
            joint_seen[section] |= 1u << idx;
            if ((st = zk__joint_value(&ps, &m.joint[section], section, idx, v, b, a, kl))) return st;
        }
    }
    /* Missing keys are reported after the last line. */
    ps.line++;
    for (int i = 0; i < ZK__TOP_NKEYS; i++)
        if ((ZK__TOP_REQUIRED & (1u << i)) && !(top_seen & (1u << i)))
            return zk__perr(&ps, "end of file: missing key", zk__top_keys[i],
                            strlen(zk__top_keys[i]));
    for (int k = 0; k < ZK_NJ; k++) {
        if (!(joint_seen[k] & 0x80000000u)) {
            char sec[8] = "joint0";
            sec[5] = (char)('0' + k);
            return zk__perr(&ps, "end of file: missing section", sec, 6);
        }
        for (int i = 0; i < 13; i++)
            if ((ZK__JOINT_REQUIRED & (1u << i)) && !(joint_seen[k] & (1u << i))) {
                zk__perr(&ps, "end of file: missing key", zk__joint_keys[i],
                         strlen(zk__joint_keys[i]));
                zk__sb_str(&ps.sb, " in [joint");
                zk__sb_int(&ps.sb, k);
                zk__sb_str(&ps.sb, "]");
                return ZK_EPARSE;
            }
    }
    zk_status st = zk_model_validate(&m, msg, msglen);
    if (st) return st;
    if (hash_line && zk_model_hash(&m) != stated)
        return zk__hash_mismatch(&ps, hash_line, stated, zk_model_hash(&m));
    if (hashed) *hashed = hash_line != 0;
    *out = m;
    return ZK_OK;
}
