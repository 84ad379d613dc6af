/* Faults, as a user meets them: bad input, unwritable outputs, a file size
 * limit, SIGINT in the middle of a report, a scenario that leaves the
 * model's domain.  Each must end with a clear message and the documented
 * exit status, and leave no partial or temporary file.
 *
 * usage: test_faults DRILLSCOPE SOURCE_DIR WORK_DIR */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ds_test.h"

static const char *bin, *src, *work;

/* Runs a shell command; returns its exit status, stderr in err (if not NULL). */
static int run(const char *cmd, char *err, size_t size) {
    char full[16384], errfile[4096];
    snprintf(errfile, sizeof errfile, "%s/stderr.txt", work);
    snprintf(full, sizeof full, "%s 2>'%s'", cmd, errfile);
    int rc = system(full);
    if (err) {
        err[0] = '\0';
        FILE *fp = fopen(errfile, "r");
        if (fp) {
            size_t n = fread(err, 1, size - 1, fp);
            err[n] = '\0';
            fclose(fp);
        }
    }
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/* Number of leftover temporaries (and of all files) below dir. */
static void count_files(const char *dir, int *temporaries, int *files) {
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.' && (e->d_name[1] == '\0' || e->d_name[1] == '.')) continue;
        char path[8192];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (stat(path, &st) != 0) continue;
        if (S_ISDIR(st.st_mode)) {
            count_files(path, temporaries, files);
        } else {
            (*files)++;
            if (strstr(e->d_name, ".tmp-drillscope-")) (*temporaries)++;
        }
    }
    closedir(d);
}

static int exists(const char *path) {
    struct stat st;
    return stat(path, &st) == 0;
}

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
    if (argc != 4) return 2;
    bin = argv[1];
    src = argv[2];
    work = argv[3];
    char cmd[16384], err[8192], dir[4096], path[8192];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s'", work, work);
    CHECK(system(cmd) == 0);
    char small[4096];
    snprintf(small, sizeof small, "%s/tests/configs/report_small.ini", src);

    /* bad input: exit 2, one line "file:line: ...", nothing written */
    snprintf(path, sizeof path, "%s/bad.ini", work);
    FILE *fp = fopen(path, "w");
    fprintf(fp, "[bit]\nradious = 0.16 m\n");
    fclose(fp);
    snprintf(dir, sizeof dir, "%s/never", work);
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s'", bin, path, dir);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(strstr(err, "bad.ini:2: unknown key 'bit.radious'; did you mean 'bit.radius'?") != NULL);
    CHECK(!exists(dir));
    snprintf(cmd, sizeof cmd, "'%s' simulate '%s/missing.ini' --scenario x", bin, work);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(strstr(err, "missing.ini") != NULL);
    snprintf(cmd, sizeof cmd, "'%s' report '%s/missing.ini' -o '%s'", bin, work, dir);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(!exists(dir));
    snprintf(cmd, sizeof cmd, "'%s' simulate '%s' --scenario nope", bin, small);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(strstr(err, "unknown scenario 'nope'") != NULL);
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s' --shard 3/2", bin, small, dir);
    CHECK(run(cmd, err, sizeof err) == 2);
    snprintf(cmd, sizeof cmd, "'%s' simulate '%s' --scenario bm_50 --set run.step=1e-12s", bin,
             small);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(strstr(err, "limit") != NULL);
    /* requests beyond sense are refused before anything is written */
    snprintf(dir, sizeof dir, "%s/frames_never", work);
    snprintf(cmd, sizeof cmd,
             "'%s' animate '%s' --scenario ast_50 -o '%s' --fps 1000 --speed 0.0001", bin, small,
             dir);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(strstr(err, "the limit is 1000000") != NULL);
    CHECK(!exists(dir));
    snprintf(cmd, sizeof cmd, "'%s' animate '%s' --scenario ast_50 -o '%s' --size 100000x100000",
             bin, small, dir);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(!exists(dir));
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s' --set report.sweep_points=2000000", bin,
             small, dir);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(strstr(err, "between 2 and 10000") != NULL);
    CHECK(!exists(dir));
    snprintf(cmd, sizeof cmd, "'%s' simulate '%s' --scenario bm_50 --set run.duration=1e12s", bin,
             small);
    CHECK(run(cmd, err, sizeof err) == 2);
    CHECK(strstr(err, "limit") != NULL);
    snprintf(cmd, sizeof cmd, "'%s' frobnicate", bin);
    CHECK(run(cmd, err, sizeof err) == 2);

    /* an output directory that cannot be created: under a regular file */
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s/bad.ini/out' --no-animations", bin, small,
             work);
    CHECK(run(cmd, err, sizeof err) == 3);
    CHECK(strstr(err, "bad.ini") != NULL);
    snprintf(cmd, sizeof cmd, "'%s' simulate '%s' --scenario bm_50 --csv '%s/bad.ini/x.csv'", bin,
             small, work);
    CHECK(run(cmd, err, sizeof err) == 3);

    /* a file size limit (100 kB): the write fails cleanly, no temporaries */
    snprintf(dir, sizeof dir, "%s/fsize", work);
    snprintf(cmd, sizeof cmd, "ulimit -f 100; '%s' report '%s' -o '%s' --no-animations", bin, small,
             dir);
    CHECK(run(cmd, err, sizeof err) == 3);
    CHECK(strstr(err, "File too large") != NULL || strstr(err, "write failed") != NULL);
    int tmp = 0, files = 0;
    count_files(dir, &tmp, &files);
    CHECK(tmp == 0);

    /* disk full and a read-only directory, on small tmpfs mounts (root, as
     * CI runs): the write fails with the system's reason, nothing partial */
    if (geteuid() == 0) {
        char full[1024], ro[1024];
        snprintf(full, sizeof full, "%.900s/full", work);
        snprintf(ro, sizeof ro, "%.900s/ro", work);
        snprintf(cmd, sizeof cmd,
                 "mkdir -p '%s' '%s' && mount -t tmpfs -o size=256k tmpfs '%s' && "
                 "mount -t tmpfs -o ro,size=64k tmpfs '%s'",
                 full, ro, full, ro);
        CHECK(run(cmd, err, sizeof err) == 0);
        snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s/report' --no-animations", bin, small,
                 full);
        CHECK(run(cmd, err, sizeof err) == 3);
        CHECK(strstr(err, "No space left on device") != NULL);
        tmp = files = 0;
        count_files(full, &tmp, &files);
        CHECK(tmp == 0);
        snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s' --no-animations", bin, small, ro);
        CHECK(run(cmd, err, sizeof err) == 3);
        CHECK(strstr(err, "Read-only file system") != NULL);
        snprintf(cmd, sizeof cmd, "umount '%s'; umount '%s'", full, ro);
        CHECK(system(cmd) == 0);
    }

    /* SIGINT in the middle: exit 130 within a second, finished parts kept,
     * temporaries removed; running again finishes the job */
    snprintf(path, sizeof path, "%s/long.ini", work);
    fp = fopen(path, "w");
    fprintf(fp, "[run]\nduration = 600 s\naverage_from = 300 s\n[initial]\nbit_velocity = 1 mm/s\n"
                "[report]\nsweep_points = 12\n[scenario bm_50]\nrun.model = benchmark\n"
                "[scenario ast_50]\nrun.model = tool\n[scenario bm_120]\nrun.model = benchmark\n"
                "drive.rotary_speed = 120 rpm\nrun.duration = 3000 s\n[scenario ast_120]\n"
                "drive.rotary_speed = 120 rpm\n");
    fclose(fp);
    snprintf(dir, sizeof dir, "%s/interrupted", work);
    pid_t pid = fork();
    if (pid == 0) {
        execl(bin, bin, "report", path, "-o", dir, "--quiet", "--no-animations", (char *)NULL);
        _exit(127);
    }
    nanosleep(&(struct timespec){0, 600 * 1000 * 1000}, NULL);
    double t0 = now_s();
    kill(pid, SIGINT);
    int status = 0;
    waitpid(pid, &status, 0);
    double stop = now_s() - t0;
    printf("stopped %.3f s after SIGINT, exit %d\n", stop, WEXITSTATUS(status));
    CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 130);
    CHECK(stop < 1.0);
    tmp = files = 0;
    count_files(dir, &tmp, &files);
    CHECK(tmp == 0);
    CHECK(files >= 3); /* config copy and some finished parts */
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s' --quiet --no-animations", bin, path, dir);
    CHECK(run(cmd, err, sizeof err) == 0);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    CHECK(exists(path));

    /* a scenario that bounces: marked failed, the rest finishes, exit 1 */
    snprintf(path, sizeof path, "%s/bounce.ini", work);
    fp = fopen(path, "w");
    fprintf(fp, "[run]\nduration = 30 s\naverage_from = 10 s\nsample_rate = 50 Hz\n"
                "[report]\nsweep_points = 2\n[scenario bm_50]\nrun.model = benchmark\n"
                "[scenario ast_50]\nrun.model = tool\n[scenario bm_120]\nrun.model = benchmark\n"
                "drive.rotary_speed = 120 rpm\n[scenario ast_120]\ndrive.rotary_speed = 120 rpm\n"
                "initial.bit_velocity = 0.2 m/s\n");
    fclose(fp);
    snprintf(dir, sizeof dir, "%s/bounce", work);
    snprintf(cmd, sizeof cmd, "'%s' report '%s' -o '%s' --quiet --no-animations", bin, path, dir);
    CHECK(run(cmd, err, sizeof err) == 1);
    char summary[8192];
    snprintf(summary, sizeof summary, "%s/summary.json", dir);
    FILE *sf = fopen(summary, "r");
    char buf[65536] = "";
    if (sf) {
        size_t n = fread(buf, 1, sizeof buf - 1, sf);
        buf[n] = '\0';
        fclose(sf);
    }
    CHECK(strstr(buf, "\"ast_120\": \"failed\"") != NULL);
    CHECK(strstr(buf, "\"bm_50\": \"ok\"") != NULL);
    CHECK(strstr(buf, "bit bounce") != NULL);
    snprintf(summary, sizeof summary, "%s/index.html", dir);
    CHECK(exists(summary));
    snprintf(cmd, sizeof cmd, "'%s' simulate '%s' --scenario ast_120 --json -", bin, path);
    CHECK(run(cmd, err, sizeof err) == 1);
    CHECK(strstr(err, "bit bounce") != NULL && strstr(err, "t = ") != NULL);
    return ds_test_finish();
}
