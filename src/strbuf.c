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
