/* tests/test_file_io.c - the tools' file reads and atomic writes
 * (tools/common/io): a file of exactly the limit is read and one byte more
 * refused, naming the path once; a FIFO or device refused before it could
 * block; a write replaces the file whole (a new inode by rename), leaves no
 * temporary file, keeps the umask and writes a device in place. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/io.h"

static char DIR_[] = "/tmp/zk_test_file_io_XXXXXX";

static int setup(void **st)
{
    (void)st;
    return mkdtemp(DIR_) ? 0 : -1;
}

static int teardown(void **st)
{
    (void)st;
    DIR *d = opendir(DIR_);
    struct dirent *e;
    char p[512];
    while (d && (e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            snprintf(p, sizeof p, "%s/%s", DIR_, e->d_name);
            unlink(p);
        }
    if (d) closedir(d);
    return rmdir(DIR_);
}

static void write_bytes(const char *path, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    for (size_t i = 0; i < n; i++) fputc('a' + (int)(i % 26), f);
    assert_int_equal(fclose(f), 0);
}

/* Around the buffer's sizes (64 KiB, doubling) and small limits. */
static void test_limit_is_inclusive(void **st)
{
    (void)st;
    const size_t limits[] = {0, 1, 100, 65534, 65535, 65536, 65537, 131071, 131072, 1u << 20};
    char path[128], msg[256], want[256];
    snprintf(path, sizeof path, "%s/f", DIR_);
    for (size_t i = 0; i < sizeof limits / sizeof limits[0]; i++) {
        size_t max = limits[i], len = 7;
        for (size_t n = max ? max - 1 : 0; n <= max + 1; n++) {
            write_bytes(path, n);
            char *t = zk_read_file_max(path, max, &len, msg, sizeof msg);
            if (n <= max) {
                if (!t) fail_msg("limit %zu, %zu bytes: %s", max, n, msg);
                assert_int_equal(len, n);
                assert_int_equal(t[n], '\0');
                if (n) assert_int_equal(t[n - 1], 'a' + (int)((n - 1) % 26));
                free(t);
            } else {
                assert_null(t);
                if (max == 1u << 20) snprintf(want, sizeof want, "%s: larger than 1 MiB", path);
                else snprintf(want, sizeof want, "%s: larger than %zu bytes", path, max);
                assert_string_equal(msg, want);
            }
        }
    }
}

/* The 64 MiB of every other reader: exactly 64 MiB is read (it was refused,
 * with 64 MiB - 1 too). A sparse file: no 64 MiB written to the disk. */
static void test_64_mib(void **st)
{
    (void)st;
    char path[128], msg[256], want[256];
    snprintf(path, sizeof path, "%s/big", DIR_);
    size_t len = 0;
    for (size_t n = ZK_READ_MAX - 1; n <= ZK_READ_MAX + 1; n++) {
        FILE *f = fopen(path, "wb");
        assert_non_null(f);
        assert_int_equal(ftruncate(fileno(f), (off_t)n), 0);
        assert_int_equal(fclose(f), 0);
        char *t = zk_read_file(path, &len, msg, sizeof msg);
        if (n <= ZK_READ_MAX) {
            if (!t) fail_msg("%zu bytes: %s", n, msg);
            assert_int_equal(len, n);
            free(t);
        } else {
            assert_null(t);
            snprintf(want, sizeof want, "%s: larger than 64 MiB", path);
            assert_string_equal(msg, want);
        }
    }
    unlink(path);
}

static void test_not_regular(void **st)
{
    (void)st;
    char path[128], msg[256], want[256];
    size_t len;
    snprintf(path, sizeof path, "%s/fifo", DIR_);
    assert_int_equal(mkfifo(path, 0600), 0);
    alarm(10); /* a blocking open would hang the suite: end it instead */
    assert_null(zk_read_file(path, &len, msg, sizeof msg));
    alarm(0);
    snprintf(want, sizeof want, "cannot read %s: not a regular file (a FIFO)", path);
    assert_string_equal(msg, want);
    assert_null(zk_read_file("/dev/null", &len, msg, sizeof msg));
    assert_string_equal(msg, "cannot read /dev/null: not a regular file (a character device)");
    assert_null(zk_read_file(DIR_, &len, msg, sizeof msg));
    snprintf(want, sizeof want, "cannot read %s: Is a directory", DIR_);
    assert_string_equal(msg, want);
    snprintf(path, sizeof path, "%s/none", DIR_);
    assert_null(zk_read_file(path, &len, msg, sizeof msg));
    snprintf(want, sizeof want, "cannot open %s: No such file or directory", path);
    assert_string_equal(msg, want);
}

static int count_entries(void)
{
    DIR *d = opendir(DIR_);
    assert_non_null(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    closedir(d);
    return n;
}

static void test_atomic_write(void **st)
{
    (void)st;
    char path[128], link[128], msg[256];
    snprintf(path, sizeof path, "%s/out.model", DIR_);
    snprintf(link, sizeof link, "%s/link.model", DIR_);
    write_bytes(path, 1000);
    assert_int_equal(chmod(path, 0604), 0); /* a mode the umask below would not give */
    struct stat a, b;
    assert_int_equal(stat(path, &a), 0);
    int n0 = count_entries();
    mode_t old = umask(027);
    zk_atomic_t at;
    FILE *f = zk_open_atomic("test", path, &at);
    fputs("new\n", f);
    assert_int_equal(stat(path, &b), 0); /* the old file, untouched until the rename */
    assert_int_equal(b.st_size, 1000);
    assert_int_equal(count_entries(), n0 + 1); /* the temporary beside it */
    zk_commit_atomic("test", f, &at);
    umask(old);
    assert_int_equal(stat(path, &b), 0);
    assert_true(a.st_ino != b.st_ino);
    assert_int_equal(b.st_mode & 0777, 0604); /* the replaced file's mode, not the umask's */
    assert_int_equal(b.st_gid, a.st_gid);
    assert_int_equal(count_entries(), n0);
    /* a new file: the umask's mode */
    char fresh[128];
    snprintf(fresh, sizeof fresh, "%s/fresh.model", DIR_);
    old = umask(027);
    f = zk_open_atomic("test", fresh, &at);
    fputs("x\n", f);
    zk_commit_atomic("test", f, &at);
    umask(old);
    assert_int_equal(stat(fresh, &b), 0);
    assert_int_equal(b.st_mode & 0777, 0640);
    assert_int_equal(unlink(fresh), 0);
    size_t len;
    char *t = zk_read_file(path, &len, msg, sizeof msg);
    assert_non_null(t);
    assert_string_equal(t, "new\n");
    free(t);
    /* through a symlink: its file is replaced, the link stays */
    assert_int_equal(symlink("out.model", link), 0);
    f = zk_open_atomic("test", link, &at);
    fputs("newer\n", f);
    zk_commit_atomic("test", f, &at);
    struct stat l;
    assert_int_equal(lstat(link, &l), 0);
    assert_true(S_ISLNK(l.st_mode));
    t = zk_read_file(path, &len, msg, sizeof msg);
    assert_non_null(t);
    assert_string_equal(t, "newer\n");
    free(t);
    /* a device: written in place, never renamed over */
    f = zk_open_atomic("test", "/dev/null", &at);
    assert_string_equal(at.tmp, "");
    fputs("x\n", f);
    zk_commit_atomic("test", f, &at);
    assert_int_equal(stat("/dev/null", &l), 0);
    assert_true(S_ISCHR(l.st_mode));
    assert_int_equal(count_entries(), n0 + 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_limit_is_inclusive),
        cmocka_unit_test(test_64_mib),
        cmocka_unit_test(test_not_regular),
        cmocka_unit_test(test_atomic_write),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
