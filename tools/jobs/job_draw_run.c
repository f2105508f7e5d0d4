/* tools/jobs/job_draw_run.c - `zk job draw`'s gnuplot: found ($ZK_GNUPLOT
 * or PATH, as zk calibrate --plots finds it), run on DIR/draw.gp in DIR
 * with a time bound (a hung gnuplot is killed), its exit status checked,
 * and every picture it should have made checked to be there. */
#include "jobs/job_draw.h"
#include "common/fmt.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Waits for pid at most timeout_s seconds (then kills it): its wait
 * status, or -1 (msg says why). */
static int zk__wait(pid_t pid, const char *gnuplot, int timeout_s, char *msg, size_t cap)
{
    const struct timespec tick = {0, 20 * 1000 * 1000};
    for (long k = 0;; k++) {
        int st;
        pid_t r = waitpid(pid, &st, WNOHANG);
        if (r == pid) return st;
        if (r < 0 && errno != EINTR) return zk_fail_msg(msg, cap, "waitpid: %s", strerror(errno));
        if (k * 20 >= 1000L * timeout_s) {
            kill(pid, SIGKILL);
            while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {}
            return zk_fail_msg(msg, cap, "%s took longer than %d s: stopped", gnuplot, timeout_s);
        }
        nanosleep(&tick, NULL);
    }
}

/* DIR/NAME non-empty? */
static int zk__nonempty(const char *dir, const char *name)
{
    char path[4096];
    struct stat s;
    int n = snprintf(path, sizeof path, "%s/%s", dir, name);
    return n > 0 && (size_t)n < sizeof path && stat(path, &s) == 0 && s.st_size > 0;
}

int zk_job_draw_run(const char *gnuplot, const char *dir, const zk_job_t *j, int timeout_s, char *msg,
                    size_t cap)
{
    fflush(NULL); /* nothing buffered twice in the child */
    pid_t pid = fork();
    if (pid < 0) return zk_fail_msg(msg, cap, "fork: %s", strerror(errno));
    if (pid == 0) {
        int null = open("/dev/null", O_WRONLY);
        if (null >= 0) dup2(null, STDOUT_FILENO);
        if (chdir(dir) == 0) execlp(gnuplot, gnuplot, ZK_JOB_DRAW_SCRIPT, (char *)NULL);
        _exit(127);
    }
    int st = zk__wait(pid, gnuplot, timeout_s, msg, cap);
    if (st == -1) return -1;
    if (!WIFEXITED(st) || WEXITSTATUS(st) != 0)
        return zk_fail_msg(msg, cap, "%s %s/%s failed (%s %d)", gnuplot, dir, ZK_JOB_DRAW_SCRIPT,
                           WIFEXITED(st) ? "exit" : "signal", WIFEXITED(st) ? WEXITSTATUS(st) : WTERMSIG(st));
    if (!zk__nonempty(dir, "plan.png")) return zk_fail_msg(msg, cap, "gnuplot left no %s/plan.png", dir);
    for (int w = 0; w < j->n_walls; w++) {
        char name[32];
        snprintf(name, sizeof name, "wall_%d.png", w + 1);
        if (!zk__nonempty(dir, name)) return zk_fail_msg(msg, cap, "gnuplot left no %s/%s", dir, name);
    }
    return 0;
}
