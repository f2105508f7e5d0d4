/* src/model_text.c - the strict parser of the text model format (SPEC
 * 6.6) and its hash check. Reads from a caller's buffer, no stdio, no
 * allocation; every error names the line. Writing the format needs exact
 * %.17g output and lives with the tools (tools/common/model_io.c). */
#include "zednik/model.h"
#include "model_priv.h"
#include "model_text.h"
#include "strbuf.h"
#include "zk_math.h"

#include <stdlib.h>
#include <string.h>

#define ZK__TOK_MAX 64

zk_status zk__perr(zk__parser_t *ps, const char *what, const char *key, size_t keylen)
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

zk_status zk__plausible(zk__parser_t *ps, int joint, const char *field, double v)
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

zk_status zk__numbers(zk__parser_t *ps, const char *s, const char *e, double *out, int n,
                      const char *key, size_t keylen)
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

int zk__is(const char *s, size_t n, const char *lit)
{
    return strlen(lit) == n && memcmp(s, lit, n) == 0;
}

/* Key tables. Bit positions double as "seen" flags. */
static const char zk__top_keys[][20] = {"format", "name", "carriage_height",
                                        "cable_limit", "world_base", "tool",
                                        "radius_base", "radius_lower_arm", "radius_elbow",
                                        "radius_forearm", "hash", "workspace"};
#define ZK__TOP_NKEYS 12
#define ZK__TOP_HASH 10
#define ZK__TOP_WORKSPACE 11
#define ZK__TOP_REQUIRED 0x1du /* format, carriage_height, cable_limit, world_base */
#define ZK__TOP_TRACK_KEYS 0x14u /* carriage_height, world_base: [track] gives them */
static const char zk__joint_keys[][8] = {"type", "theta", "d", "a", "alpha",
                                             "min", "max", "vmax", "dtheta", "dd",
                                             "da", "dalpha", "beta", "amax"};
#define ZK__JOINT_NKEYS 14
#define ZK__JOINT_AMAX 13
#define ZK__JOINT_REQUIRED 0xffu /* type .. vmax; the error terms default to 0 */
#define ZK__JOINT_DH 0x1eu       /* theta d a alpha: what [opw] / [track] give */
#define ZK__SEEN_SECTION 0x80000000u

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
                     &j->vmax, &j->dtheta, &j->dd, &j->da, &j->dalpha, &j->beta, &j->amax};
    zk_status st = zk__numbers(ps, v, e, dst[idx], 1, key, keylen);
    if (st) return st;
    /* 0 is how the library says none; a file says none by leaving it out */
    if (idx == ZK__JOINT_AMAX && j->amax == 0) {
        zk__sb_str(&ps->sb, "line ");
        zk__sb_int(&ps->sb, ps->line);
        zk__sb_str(&ps->sb, ": amax: 0 is no bound; leave the key out for a joint without an "
                            "acceleration limit");
        return ZK_ERANGE;
    }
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

/* A line "[name]". */
static zk_status zk__section(zk__parser_t *ps, zk__text_t *t, const char *a, const char *b)
{
    if (b[-1] != ']') return zk__perr(ps, "unterminated section header", NULL, 0);
    const char *n = a + 1;
    size_t nl = (size_t)(b - 1 - n);
    int sec = -2;
    if (nl == 6 && memcmp(n, "joint", 5) == 0 && n[5] >= '0' && n[5] <= '6') sec = n[5] - '0';
    else if (zk__is(n, nl, "opw")) sec = ZK__SEC_OPW;
    else if (zk__is(n, nl, "track")) sec = ZK__SEC_TRACK;
    if (sec == -2) return zk__perr(ps, "unknown section", n, nl);
    int seen = sec < ZK_NJ ? (t->joint_seen[sec] & ZK__SEEN_SECTION) != 0
               : sec == ZK__SEC_OPW ? t->opw_line != 0 : t->track_line != 0;
    if (seen) return zk__perr(ps, "duplicate section", n, nl);
    t->section = sec;
    if (sec < ZK_NJ) {
        t->joint_seen[sec] |= ZK__SEEN_SECTION;
        return ZK_OK;
    }
    return zk__form_header(ps, t, sec);
}

/* cable_limit: a number or `none` (stored as 0: no cable limit, SPEC 12). */
static zk_status zk__cable_value(zk__parser_t *ps, zk_model_t *m, const char *v, const char *b,
                                 const char *a, size_t kl)
{
    if (zk__is(v, (size_t)(b - v), "none")) {
        m->cable_limit = 0;
        return ZK_OK;
    }
    zk_status st = zk__numbers(ps, v, b, &m->cable_limit, 1, a, kl);
    if (st) return st;
    /* 0 is how the library says none; a file says it in words, so a 0 left
     * by a typo or a tool is never taken for "no limit" */
    if (m->cable_limit == 0) {
        zk__sb_str(&ps->sb, "line ");
        zk__sb_int(&ps->sb, ps->line);
        zk__sb_str(&ps->sb, ": cable_limit: 0 is no bound; write `cable_limit = none` for an arm "
                            "without a cable limit");
        return ZK_ERANGE;
    }
    return zk__plausible(ps, -1, "cable_limit", m->cable_limit);
}

static zk_status zk__workspace_value(zk__parser_t *ps, zk_model_t *m, const char *v,
                                     const char *b, const char *a, size_t kl)
{
    if (zk__is(v, (size_t)(b - v), "thesis")) m->workspace = ZK_WORKSPACE_THESIS;
    else if (zk__is(v, (size_t)(b - v), "derived")) m->workspace = ZK_WORKSPACE_DERIVED;
    else return zk__perr(ps, "workspace must be thesis or derived, key", a, kl);
    return ZK_OK;
}

/* One top-level key = value. */
static zk_status zk__top_key(zk__parser_t *ps, zk__text_t *t, const char *a, size_t kl,
                             const char *v, const char *b)
{
    zk_model_t *m = &t->m;
    int idx = zk__find(&zk__top_keys[0][0], sizeof zk__top_keys[0], ZK__TOP_NKEYS, a, kl);
    if (idx < 0) return zk__perr(ps, "unknown key", a, kl);
    if (t->top_seen & (1u << idx)) return zk__perr(ps, "duplicate key", a, kl);
    t->top_seen |= 1u << idx;
    /* right after format, so that a file cut anywhere keeps it */
    if (idx == ZK__TOP_HASH && t->nkeys != 1)
        return zk__perr(ps, "hash must be the second key, right after format; key", a, kl);
    t->nkeys++;
    zk_status st;
    if ((ZK__TOP_TRACK_KEYS & (1u << idx)) && (st = zk__form_conflict(ps, t, -1, a, kl)))
        return st;
    switch (idx) {
    case 0:
        if (!zk__is(v, (size_t)(b - v), "zednik-model-1"))
            return zk__perr(ps, "unsupported format (want zednik-model-1), key", a, kl);
        return ZK_OK;
    case 1:
        if ((size_t)(b - v) >= sizeof m->name)
            return zk__perr(ps, "name longer than 63 bytes, key", a, kl);
        memcpy(m->name, v, (size_t)(b - v));
        m->name[b - v] = '\0';
        return ZK_OK;
    case 2:
        t->height_line = ps->line;
        if ((st = zk__numbers(ps, v, b, &m->carriage_height, 1, a, kl))) return st;
        return zk__plausible(ps, -1, "carriage_height", m->carriage_height);
    case 3: return zk__cable_value(ps, m, v, b, a, kl);
    case 4:
        t->base_line = ps->line;
        return zk__pose_value(ps, v, b, &m->world_base, "world_base", a, kl);
    case 5: return zk__pose_value(ps, v, b, &m->tool, "tool", a, kl);
    case ZK__TOP_HASH:
        if ((st = zk__hash_value(ps, v, b, &t->stated))) return st;
        t->hash_line = ps->line;
        return ZK_OK;
    case ZK__TOP_WORKSPACE: return zk__workspace_value(ps, m, v, b, a, kl);
    default: { /* radius_base .. radius_forearm (SPEC 10.1) */
        double *r = &m->link_radius[idx - 6];
        if ((st = zk__numbers(ps, v, b, r, 1, a, kl))) return st;
        return zk__plausible(ps, -1, zk__radius_key[idx - 6], *r);
    }
    }
}

/* One key = value of [jointk]. */
static zk_status zk__row_key(zk__parser_t *ps, zk__text_t *t, const char *a, size_t kl,
                             const char *v, const char *b)
{
    int k = t->section;
    int idx = zk__find(&zk__joint_keys[0][0], sizeof zk__joint_keys[0], ZK__JOINT_NKEYS, a, kl);
    if (idx < 0) return zk__perr(ps, "unknown key", a, kl);
    if (t->joint_seen[k] & (1u << idx)) return zk__perr(ps, "duplicate key", a, kl);
    t->joint_seen[k] |= 1u << idx;
    if (ZK__JOINT_DH & (1u << idx)) {
        zk_status st = zk__form_conflict(ps, t, k, a, kl);
        if (st) return st;
        int *first = k == 0 ? &t->dh0_line : &t->dh_arm_line;
        if (!*first) *first = ps->line;
    }
    return zk__joint_value(ps, &t->m.joint[k], k, idx, v, b, a, kl);
}

/* One non-blank line [a, b) (comment and blanks cut). */
static zk_status zk__line(zk__parser_t *ps, zk__text_t *t, const char *a, const char *b)
{
    /* the format names how to read the rest: it comes first (SPEC 6.6) */
    if (!(t->top_seen & 1u)) {
        const char *eq0 = memchr(a, '=', (size_t)(b - a)), *k1 = eq0 ? eq0 : b;
        while (k1 > a && zk__isspace(k1[-1])) k1--;
        if (*a == '[' || !zk__is(a, (size_t)(k1 - a), "format"))
            return zk__perr(ps, "the first key must be format = zednik-model-1", NULL, 0);
    }
    if (*a == '[') return zk__section(ps, t, a, b);
    const char *eq = memchr(a, '=', (size_t)(b - a));
    if (!eq) return zk__perr(ps, "expected key = value", NULL, 0);
    const char *ke = eq;
    while (ke > a && zk__isspace(ke[-1])) ke--;
    size_t kl = (size_t)(ke - a);
    if (kl == 0) return zk__perr(ps, "missing key before '='", NULL, 0);
    const char *v = eq + 1;
    while (v < b && zk__isspace(*v)) v++;
    if (v == b) return zk__perr(ps, "missing value for", a, kl);
    if (t->section == ZK__SEC_TOP) return zk__top_key(ps, t, a, kl, v, b);
    if (t->section < ZK_NJ) return zk__row_key(ps, t, a, kl, v, b);
    return zk__form_key(ps, t, a, kl, v, b);
}

/* Missing keys, reported after the last line. A row whose DH values come
 * from a form ([track] for row 0, [opw] for rows 1..6) needs only its
 * limits and speed. */
static zk_status zk__missing(zk__parser_t *ps, const zk__text_t *t)
{
    unsigned top_req = ZK__TOP_REQUIRED & ~(t->track_line ? ZK__TOP_TRACK_KEYS : 0u);
    for (int i = 0; i < ZK__TOP_NKEYS; i++)
        if ((top_req & (1u << i)) && !(t->top_seen & (1u << i)))
            return zk__perr(ps, "end of file: missing key", zk__top_keys[i],
                            strlen(zk__top_keys[i]));
    for (int k = 0; k < ZK_NJ; k++) {
        char sec[8] = "joint0";
        sec[5] = (char)('0' + k);
        if (!(t->joint_seen[k] & ZK__SEEN_SECTION))
            return zk__perr(ps, "end of file: missing section", sec, 6);
        int form = k == 0 ? t->track_line != 0 : t->opw_line != 0;
        unsigned req = form ? ZK__JOINT_REQUIRED & ~(ZK__JOINT_DH | 1u) : ZK__JOINT_REQUIRED;
        for (int i = 0; i < ZK__JOINT_NKEYS; i++)
            if ((req & (1u << i)) && !(t->joint_seen[k] & (1u << i))) {
                zk__perr(ps, "end of file: missing key", zk__joint_keys[i],
                         strlen(zk__joint_keys[i]));
                zk__sb_str(&ps->sb, " in [");
                zk__sb_str(&ps->sb, sec);
                zk__sb_str(&ps->sb, "]");
                return ZK_EPARSE;
            }
    }
    return ZK_OK;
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
    zk__text_t text_state;
    zk__text_t *tx = &text_state;
    memset(tx, 0, sizeof *tx);
    zk_tf_identity(&tx->m.tool);
    zk__model_default_radii(&tx->m);
    tx->section = ZK__SEC_TOP;
    const char *s = text, *end = text + len;
    zk_status st;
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
        if ((st = zk__line(&ps, tx, a, b))) return st;
    }
    ps.line++;
    if ((st = zk__missing(&ps, tx))) return st;
    if ((st = zk__form_finish(&ps, tx))) return st;
    if ((st = zk_model_validate(&tx->m, msg, msglen))) return st;
    if (tx->hash_line && zk_model_hash(&tx->m) != tx->stated)
        return zk__hash_mismatch(&ps, tx->hash_line, tx->stated, zk_model_hash(&tx->m));
    if (hashed) *hashed = tx->hash_line != 0;
    *out = tx->m;
    return ZK_OK;
}
