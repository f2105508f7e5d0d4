/* src/strbuf.c - the private message builder (see strbuf.h). */
#include "strbuf.h"
#include <math.h>

void zk__sb_init(zk__sb_t *sb, char *buf, size_t cap)
{
    sb->buf = buf;
    sb->cap = buf ? cap : 0;
    sb->len = 0;
    sb->full = 0;
    if (sb->cap) sb->buf[0] = '\0';
}

/* Appends one byte while it fits. At the first byte that does not, a
 * message is cut: if that cut splits a UTF-8 character (from a request's
 * text), the character's first bytes go too, so the message stays valid
 * UTF-8 for JSON and the wire. */
static void zk__sb_ch(zk__sb_t *sb, char c)
{
    if (sb->full) return;
    if (sb->len + 1 < sb->cap) {
        sb->buf[sb->len++] = c;
        sb->buf[sb->len] = '\0';
        return;
    }
    sb->full = 1;
    if (((unsigned char)c & 0xC0) != 0x80 || !sb->cap) return; /* cut between characters */
    while (sb->len > 0 && ((unsigned char)sb->buf[sb->len - 1] & 0xC0) == 0x80) sb->len--;
    if (sb->len > 0 && (unsigned char)sb->buf[sb->len - 1] >= 0xC0) sb->len--;
    sb->buf[sb->len] = '\0';
}

void zk__sb_strn(zk__sb_t *sb, const char *s, size_t n)
{
    for (size_t i = 0; i < n && s[i]; i++) zk__sb_ch(sb, s[i]);
}

void zk__sb_str(zk__sb_t *sb, const char *s)
{
    while (s && *s) zk__sb_ch(sb, *s++);
}

void zk__sb_int(zk__sb_t *sb, long v)
{
    char tmp[24];
    int n = 0;
    unsigned long u = v < 0 ? 0ul - (unsigned long)v : (unsigned long)v;
    do { tmp[n++] = (char)('0' + u % 10); u /= 10; } while (u);
    if (v < 0) zk__sb_ch(sb, '-');
    while (n) zk__sb_ch(sb, tmp[--n]);
}

/* Six significant digits, fixed for 1e-4 <= |v| < 1e6, else d.ddddde+XX;
 * trailing zeros trimmed. Enough to name a value in a message. */
void zk__sb_num(zk__sb_t *sb, double v)
{
    if (isnan(v)) { zk__sb_str(sb, "nan"); return; }
    if (isinf(v)) { zk__sb_str(sb, v < 0 ? "-inf" : "inf"); return; }
    if (v < 0) { zk__sb_ch(sb, '-'); v = -v; }
    if (v == 0) { zk__sb_ch(sb, '0'); return; }
    int e = (int)floor(log10(v));
    /* 1 <= m < 10; 10^e underflows for subnormal v: scale first */
    double m = e < -300 ? (v * 1e300) / pow(10.0, e + 300) : v / pow(10.0, e);
    long digits = lround(m * 1e5);         /* 6 significant digits */
    if (digits >= 1000000) { digits /= 10; e++; }
    char d[6];
    for (int i = 5; i >= 0; i--) { d[i] = (char)('0' + digits % 10); digits /= 10; }
    int last = 5;
    while (last > 0 && d[last] == '0') last--;
    if (e >= -4 && e < 6) {
        if (e < 0) {
            zk__sb_str(sb, "0.");
            for (int i = 0; i < -e - 1; i++) zk__sb_ch(sb, '0');
            for (int i = 0; i <= last; i++) zk__sb_ch(sb, d[i]);
        } else {
            for (int i = 0; i <= e; i++) zk__sb_ch(sb, i <= 5 ? d[i] : '0');
            if (last > e) {
                zk__sb_ch(sb, '.');
                for (int i = e + 1; i <= last; i++) zk__sb_ch(sb, d[i]);
            }
        }
    } else {
        zk__sb_ch(sb, d[0]);
        if (last > 0) {
            zk__sb_ch(sb, '.');
            for (int i = 1; i <= last; i++) zk__sb_ch(sb, d[i]);
        }
        zk__sb_ch(sb, 'e');
        zk__sb_ch(sb, e < 0 ? '-' : '+');
        if (e < 0) e = -e;
        if (e < 10) zk__sb_ch(sb, '0');
        zk__sb_int(sb, e);
    }
}

/* Shortest round trip, without stdio: v = M 2^E exactly, scaled by 4 so
 * the midpoints to its neighbours are integers too (L = 4M - 2, or 4M - 1
 * below a power of two, H = 4M + 2), all three as decimal big integers
 * of one scale 10^d. A decimal of N digits reads back to v when it lies
 * between L and H (on them when M is even: ties go to even). */
#define ZK__BIG_LIMBS 90 /* base 1e9: 2^1026 and 5^1076 2^55 fit in 810 digits */
typedef struct zk__big_t {
    unsigned n;
    unsigned v[ZK__BIG_LIMBS]; /* little-endian, base 1e9 */
} zk__big_t;

static void zk__big_set(zk__big_t *b, unsigned long long x)
{
    b->n = 0;
    do { b->v[b->n++] = (unsigned)(x % 1000000000u); x /= 1000000000u; } while (x);
}

static void zk__big_mul(zk__big_t *b, unsigned k)
{
    unsigned long long carry = 0;
    for (unsigned i = 0; i < b->n; i++) {
        unsigned long long t = (unsigned long long)b->v[i] * k + carry;
        b->v[i] = (unsigned)(t % 1000000000u);
        carry = t / 1000000000u;
    }
    if (carry && b->n < ZK__BIG_LIMBS) b->v[b->n++] = (unsigned)carry;
}

static int zk__big_cmp(const zk__big_t *a, const zk__big_t *b)
{
    if (a->n != b->n) return a->n < b->n ? -1 : 1;
    for (unsigned i = a->n; i-- > 0;)
        if (a->v[i] != b->v[i]) return a->v[i] < b->v[i] ? -1 : 1;
    return 0;
}

/* The decimal digits of b (most significant first); returns their count. */
static int zk__big_digits(const zk__big_t *b, char *d)
{
    int n = 0;
    for (unsigned i = b->n; i-- > 0;) {
        char tmp[9];
        unsigned x = b->v[i];
        for (int k = 8; k >= 0; k--) { tmp[k] = (char)('0' + x % 10); x /= 10; }
        int k = 0;
        if (i == b->n - 1)
            while (k < 8 && tmp[k] == '0') k++;
        while (k < 9) d[n++] = tmp[k++];
    }
    return n;
}

/* The big integer of digits d[0..n) followed by z zeros. */
static void zk__big_from_digits(zk__big_t *b, const char *d, int n, int z)
{
    int total = n + z;
    b->n = 0;
    for (int end = total; end > 0; end -= 9) {
        unsigned x = 0;
        for (int k = end - 9 < 0 ? 0 : end - 9; k < end; k++) x = x * 10 + (unsigned)(k < n ? d[k] - '0' : 0);
        b->v[b->n++] = x;
    }
    while (b->n > 1 && !b->v[b->n - 1]) b->n--;
}

/* x 2^e as a big integer times 10^*d (e < 0: x 5^-e 10^e). */
static void zk__big_scaled(zk__big_t *b, unsigned long long x, int e, int *d)
{
    zk__big_set(b, x);
    for (int i = 0; i < e; i++) zk__big_mul(b, 2);
    for (int i = 0; i < -e; i++) zk__big_mul(b, 5);
    *d = e < 0 ? e : 0;
}

/* %.{prec}g of the digits d[0..n) with decimal exponent x (d[0] d[1].. x
 * 10^x), trailing zeros trimmed, as printf writes it. */
static void zk__sb_g(zk__sb_t *sb, const char *d, int n, int x, int prec)
{
    while (n > 1 && d[n - 1] == '0') n--;
    if (x < -4 || x >= prec) {
        zk__sb_ch(sb, d[0]);
        if (n > 1) {
            zk__sb_ch(sb, '.');
            zk__sb_strn(sb, d + 1, (size_t)(n - 1));
        }
        zk__sb_ch(sb, 'e');
        zk__sb_ch(sb, x < 0 ? '-' : '+');
        if (x < 0) x = -x;
        if (x < 10) zk__sb_ch(sb, '0');
        zk__sb_int(sb, x);
    } else if (x < 0) {
        zk__sb_str(sb, "0.");
        for (int i = 0; i < -x - 1; i++) zk__sb_ch(sb, '0');
        zk__sb_strn(sb, d, (size_t)n);
    } else {
        for (int i = 0; i <= x; i++) zk__sb_ch(sb, i < n ? d[i] : '0');
        if (n > x + 1) {
            zk__sb_ch(sb, '.');
            zk__sb_strn(sb, d + x + 1, (size_t)(n - x - 1));
        }
    }
}

void zk__sb_exact(zk__sb_t *sb, double v)
{
    if (isnan(v) || isinf(v) || v == 0) { zk__sb_num(sb, v); return; }
    if (v < 0) { zk__sb_ch(sb, '-'); v = -v; }
    int e2;
    double f = frexp(v, &e2);                    /* v = f 2^e2, 0.5 <= f < 1 */
    unsigned long long M = (unsigned long long)ldexp(f, 53);
    int E = e2 - 53;
    if (E < -1074) { M >>= -1074 - E; E = -1074; } /* subnormal: exact */
    int tight = M == (1ull << 52) && E > -1074;  /* the gap below is half */
    zk__big_t V, L, H, D;
    int d;
    zk__big_scaled(&V, 4 * M, E - 2, &d);
    zk__big_scaled(&L, 4 * M - (tight ? 1 : 2), E - 2, &d);
    zk__big_scaled(&H, 4 * M + 2, E - 2, &d);
    char digits[ZK__BIG_LIMBS * 9 + 1];
    char rd[18];
    int nd = zk__big_digits(&V, digits);
    for (int prec = 15; prec <= 17; prec++) {
        int x = nd - 1 + d, n = nd < prec ? nd : prec;
        for (int i = 0; i < n; i++) rd[i] = digits[i];
        if (nd > prec) { /* round half to even on the exact digits */
            int up = digits[prec] > '5', tie = digits[prec] == '5';
            for (int i = prec + 1; i < nd && tie; i++) tie = digits[i] == '0';
            if (digits[prec] == '5' && !tie) up = 1;
            if (tie) up = (rd[prec - 1] - '0') % 2;
            int i = prec - 1;
            while (up && i >= 0) {
                if (rd[i] == '9') rd[i--] = '0';
                else { rd[i]++; up = 0; }
            }
            if (up) { /* 99..9 became 100..0 */
                rd[0] = '1';
                for (int k = 1; k < prec; k++) rd[k] = '0';
                x++;
            }
        }
        int z = x - d + 1 - n; /* the zeros after rd at V's scale */
        if (z < 0) z = 0;
        zk__big_from_digits(&D, rd, n, z);
        int lo = zk__big_cmp(&D, &L), hi = zk__big_cmp(&D, &H);
        int even = M % 2 == 0;
        if (prec == 17 || nd <= prec || ((lo > 0 || (even && lo == 0)) && (hi < 0 || (even && hi == 0)))) {
            zk__sb_g(sb, rd, n, x, prec);
            return;
        }
    }
}
