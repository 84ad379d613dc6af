/* Attacks, as an attacker or a careless user mounts them (issue #14): the
 * program run against planted links, devices, FIFOs, sockets, full
 * devices, blank paths, out-of-range settings, edited, truncated and
 * deleted outputs and part files, concurrent and killed runs, and merges of
 * many, mixed or broken shards.  Each row of the table is one attack: its
 * set-up, the command, the exit status it must end with and what must (not)
 * exist afterwards.  Every row failed on the program before the fixes that
 * came with this test (except where the row says it guards behaviour that
 * already held).
 *
 * usage: test_attack DRILLSCOPE SOURCE_DIR WORK_DIR [CLASS...]
 * (only the rows of the named classes when CLASS is given) */
#define _XOPEN_SOURCE 700 /* mknod */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ds_json_check.h"
#include "ds_test.h"
#include "ds_test_files.h"

static const char *bin, *src, *work;

/* ---- small helpers ---------------------------------------------------------- */

static void spit(const char *path, const char *text) {
    FILE *fp = fopen(path, "wb");
    if (!fp) return;
    fputs(text, fp);
    fclose(fp);
}

/* 'f' regular, 'd' directory, 'l' link, 'c' char device, 'b' block device,
 * 'p' FIFO, 's' socket, 0 missing (lstat: links are not followed). */
static char kind(const char *path) {
    struct stat st;
    if (lstat(path, &st) != 0) return 0;
    if (S_ISREG(st.st_mode)) return 'f';
    if (S_ISDIR(st.st_mode)) return 'd';
    if (S_ISLNK(st.st_mode)) return 'l';
    if (S_ISCHR(st.st_mode)) return 'c';
    if (S_ISBLK(st.st_mode)) return 'b';
    if (S_ISFIFO(st.st_mode)) return 'p';
    if (S_ISSOCK(st.st_mode)) return 's';
    return '?';
}

static int has(const char *text, const char *what) { return text && strstr(text, what) != NULL; }

/* Counts the files below dir whose name holds the temporary mark. */
static int temporaries(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        char path[8192];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (strstr(e->d_name, ".tmp-drillscope-"))
            n++;
        else if (kind(path) == 'd')
            n += temporaries(path);
    }
    closedir(d);
    return n;
}

/* A complete PNG: the signature, and an IEND chunk at the very end. */
static int png_complete(const char *path) {
    size_t n = 0;
    char *data = ds_test_slurp(path, &n);
    static const unsigned char iend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xAE, 0x42, 0x60, 0x82};
    int ok = data && kind(path) == 'f' && n > 20 && memcmp(data, "\x89PNG\r\n\x1a\n", 8) == 0 &&
             memcmp(data + n - 12, iend, 12) == 0;
    free(data);
    return ok;
}

static int json_file_valid(const char *path) {
    char *text = ds_test_slurp(path, NULL);
    int ok = text && json_valid(text);
    free(text);
    return ok;
}

static int lines_in(const char *path) {
    char *text = ds_test_slurp(path, NULL);
    int n = 0;
    for (const char *p = text; p && *p; p++) n += *p == '\n';
    free(text);
    return text ? n : -1;
}

/* The text of member `key` of summary.json up to its closing brace. */
static void member_text(const char *path, const char *key, char *out, size_t size) {
    char *text = ds_test_slurp(path, NULL);
    out[0] = '\0';
    const char *p = text ? strstr(text, key) : NULL;
    const char *q = p ? strchr(p, '}') : NULL;
    if (p && q) snprintf(out, size, "%.*s", (int)(q - p), p);
    free(text);
}

/* The number after `"name": ` inside the member `key` of summary.json. */
static double member_number(const char *path, const char *key, const char *name) {
    char block[4096], pat[128];
    member_text(path, key, block, sizeof block);
    snprintf(pat, sizeof pat, "\"%s\": ", name);
    const char *p = strstr(block, pat);
    if (!p || strncmp(p + strlen(pat), "null", 4) == 0) return (double)NAN;
    return strtod(p + strlen(pat), NULL);
}

/* ---- who owns a temporary: as the program names it ------------------------- */

static unsigned long long start_of(long pid) {
    char path[64], buf[1024];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    int fd = open(path, O_RDONLY);
    if (fd < 0) return 0;
    ssize_t n = read(fd, buf, sizeof buf - 1);
    close(fd);
    if (n <= 0) return 0;
    buf[n] = '\0';
    const char *p = strrchr(buf, ')');
    if (!p) return 0;
    p++;
    for (int field = 3; field < 22; field++) {
        while (*p == ' ') p++;
        while (*p && *p != ' ') p++;
    }
    return strtoull(p, NULL, 10);
}

static unsigned host_hash(void) {
    char name[256] = "";
    if (gethostname(name, sizeof name - 1) != 0) name[0] = '\0';
    name[sizeof name - 1] = '\0';
    uint32_t h = 2166136261u;
    for (const char *p = name; *p; p++) h = (h ^ (unsigned char)*p) * 16777619u;
    return h;
}

/* A PID no process has now: a child that has exited. */
static long dead_pid(void) {
    pid_t pid = fork();
    if (pid == 0) _exit(0);
    waitpid(pid, NULL, 0);
    return (long)pid;
}

/* ---- running ---------------------------------------------------------------- */

/* A command still running after this long hangs: its process group is
 * killed and the case fails (exit -1), so a broken program cannot stall the
 * table. */
enum { DEADLINE_MS = 60000 };

/* Runs a shell command in `dir` with $B (the program), $SRC, $W (the work
 * directory), $C (the attack config) and $D (dir); stderr into err. */
static int sh(const char *dir, const char *cmd, char *err, size_t size) {
    static char full[1 << 16];
    char errfile[8192];
    snprintf(errfile, sizeof errfile, "%s/stderr.txt", work);
    setenv("D", dir, 1);
    snprintf(full, sizeof full, "cd '%s' && ( %s ) 2>'%s'", dir, cmd, errfile);
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        setpgid(0, 0);
        execl("/bin/sh", "sh", "-c", full, (char *)NULL);
        _exit(127);
    }
    int status = 0, waited = 0;
    while (waitpid(pid, &status, WNOHANG) == 0) {
        if (waited >= DEADLINE_MS) {
            kill(-pid, SIGKILL);
            waitpid(pid, &status, 0);
            status = -1;
            break;
        }
        nanosleep(&(struct timespec){0, 10 * 1000000L}, NULL);
        waited += 10;
    }
    if (err) {
        err[0] = '\0';
        char *text = ds_test_slurp(errfile, NULL);
        if (text) snprintf(err, size, "%s", text);
        free(text);
    }
    return status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* Starts the program with argv (NULL-terminated), stderr to /dev/null. */
static pid_t spawn(char *const *argv) {
    pid_t pid = fork();
    if (pid == 0) {
        int fd = open("/dev/null", O_WRONLY);
        if (fd >= 0) dup2(fd, 2);
        execv(bin, argv);
        _exit(127);
    }
    return pid;
}

static int wait_status(pid_t pid) {
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void sleep_ms(long ms) {
    nanosleep(&(struct timespec){ms / 1000, ms % 1000 * 1000000L}, NULL);
}

/* ---- the table ------------------------------------------------------------- */

typedef struct attack {
    const char *klass; /* what kind of attack */
    const char *name;
    const char *issue;                /* item of issue #14 */
    const char *setup;                /* shell, in the case's directory (may be NULL) */
    void (*prepare)(const char *dir); /* C set-up after `setup` (may be NULL) */
    const char *command;              /* shell; NULL: run() does it */
    int (*run)(const char *dir, char *err, size_t size);
    int expect;                                      /* exit status */
    void (*check)(const char *dir, const char *err); /* CHECKs on what is left */
    int needs;                                       /* fixtures: NEED_* */
} attack;

/* Fixtures in $W, made once, only for the rows that use them: the two
 * shards of the attack config, shard 0 without animations, shard 0 of
 * another configuration. */
enum { NEED_SHARDS = 1, NEED_NOANIM = 2, NEED_OTHER = 4 };

static char path_buf[16][8192];
static int path_next;
/* "dir/name" in a rotating buffer: for the checks' one-liners. */
static const char *at(const char *dir, const char *name) {
    char *p = path_buf[path_next++ % 16];
    snprintf(p, sizeof path_buf[0], "%s/%s", dir, name);
    return p;
}

static int root;

/* ---- class: outputs that are not regular files (issue 1, 8) ---------------- */

static void make_devices(const char *dir) {
    if (!root) return;
    mknod(at(dir, "null"), S_IFCHR | 0666, makedev(1, 3));
    mknod(at(dir, "full"), S_IFCHR | 0666, makedev(1, 7));
    mknod(at(dir, "blk"), S_IFBLK | 0600, makedev(7, 200));
}

static void check_null_kept(const char *dir, const char *err) {
    (void)err;
    CHECK(!root || kind(at(dir, "null")) == 'c');
    CHECK(temporaries(dir) == 0);
}

static void check_fifo(const char *dir, const char *err) {
    (void)err;
    CHECK(kind(at(dir, "fifo")) == 'p');
    char *got = ds_test_slurp(at(dir, "got.csv"), NULL);
    CHECK(got && strncmp(got, "t [s]", 5) == 0 && lines_in(at(dir, "got.csv")) > 10);
    free(got);
    CHECK(temporaries(dir) == 0);
}

static void check_link_to_stdout(const char *dir, const char *err) {
    (void)err;
    CHECK(kind(at(dir, "out.json")) == 'l');
    CHECK(json_file_valid(at(dir, "piped.json")));
}

static void check_refused_dir(const char *dir, const char *err) {
    CHECK(kind(at(dir, "sub")) == 'd' && has(err, "directory"));
    CHECK(temporaries(dir) == 0);
}

static void make_socket(const char *dir) {
    int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    struct sockaddr_un a = {.sun_family = AF_UNIX};
    snprintf(a.sun_path, sizeof a.sun_path, "%s", at(dir, "sock"));
    if (fd >= 0) {
        CHECK(bind(fd, (struct sockaddr *)&a, sizeof a) == 0);
        close(fd);
    }
}

static void check_socket_kept(const char *dir, const char *err) {
    CHECK(kind(at(dir, "sock")) == 's' && has(err, "socket"));
    CHECK(temporaries(dir) == 0);
}

static void check_block_kept(const char *dir, const char *err) {
    CHECK(!root || (kind(at(dir, "blk")) == 'b' && has(err, "block device")));
}

static void check_full(const char *dir, const char *err) {
    (void)dir;
    CHECK(has(err, "No space left on device"));
}

static void check_full_link(const char *dir, const char *err) {
    if (!root) return;
    CHECK(kind(at(dir, "full")) == 'c' && kind(at(dir, "to_full")) == 'l');
    CHECK(has(err, "No space left on device"));
    CHECK(temporaries(dir) == 0);
}

static void check_outside_untouched(const char *dir, const char *err) {
    (void)err;
    char *v = ds_test_slurp(at(dir, "outside.json"), NULL);
    CHECK(v && strcmp(v, "keep\n") == 0); /* the link's target is never written */
    free(v);
    CHECK(kind(at(dir, "out/link.json")) == 'f' && json_file_valid(at(dir, "out/link.json")));
}

/* ---- class: temporaries (issues 2, 3, 17) ---------------------------------- */

static void check_victim(const char *dir, const char *err) {
    (void)err;
    char *v = ds_test_slurp(at(dir, "victim"), NULL);
    CHECK(v && strcmp(v, "precious\n") == 0);
    free(v);
    CHECK(kind(at(dir, "r/parts/timings_0_of_2.txt")) == 'f');
}

static char live_tmp[256], dead_tmp[256], old_tmp[256], reused_tmp[256], foreign_tmp[256];

/* Temporaries of: this test (alive), a dead process (both naming schemes), a
 * live PID with another start time (reused), a dead PID of another host. */
static void plant_temporaries(const char *dir) {
    const long self = (long)getpid(), dead = dead_pid();
    const unsigned host = host_hash();
    snprintf(live_tmp, sizeof live_tmp, ".summary.json.tmp-drillscope-%ld-%llu-%08x-0badc0de", self,
             start_of(self), host);
    snprintf(dead_tmp, sizeof dead_tmp, ".index.html.tmp-drillscope-%ld-%llu-%08x-12345678", dead,
             start_of(self), host);
    snprintf(old_tmp, sizeof old_tmp, "parts/config.ini.tmp-drillscope-%ld", dead);
    snprintf(reused_tmp, sizeof reused_tmp, "parts/.sets.txt.tmp-drillscope-%ld-1-%08x-00000001",
             self, host);
    snprintf(foreign_tmp, sizeof foreign_tmp, ".fig05.png.tmp-drillscope-%ld-5-%08x-00000002", dead,
             host ^ 1u);
    mkdir(at(dir, "r"), 0777);
    mkdir(at(dir, "r/parts"), 0777);
    const char *names[] = {live_tmp, dead_tmp, old_tmp, reused_tmp, foreign_tmp};
    for (int i = 0; i < 5; i++) {
        char sub[512];
        snprintf(sub, sizeof sub, "r/%s", names[i]);
        spit(at(dir, sub), "half-written\n");
    }
}

static int exists_in_r(const char *dir, const char *name) {
    char sub[512];
    snprintf(sub, sizeof sub, "r/%s", name);
    return kind(at(dir, sub)) == 'f';
}

static void check_live_kept(const char *dir, const char *err) {
    (void)err;
    CHECK(exists_in_r(dir, live_tmp));    /* another live run's: never touched */
    CHECK(exists_in_r(dir, foreign_tmp)); /* another host's: cannot tell, kept */
}

static void check_stale_cleaned(const char *dir, const char *err) {
    (void)err;
    CHECK(exists_in_r(dir, live_tmp));
    CHECK(exists_in_r(dir, foreign_tmp));
    CHECK(!exists_in_r(dir, dead_tmp));
    CHECK(!exists_in_r(dir, old_tmp));
    CHECK(!exists_in_r(dir, reused_tmp));
    CHECK(kind(at(dir, "r/parts/timings_0_of_2.txt")) == 'f');
}

/* A shard renders frames into D while twenty failing runs into D come and
 * go: each failing run cleans up after itself only. */
static int run_concurrent(const char *dir, char *err, size_t size) {
    (void)err;
    (void)size;
    char cfg[8192], out[8192];
    snprintf(cfg, sizeof cfg, "%s/frames.ini", work);
    snprintf(out, sizeof out, "%s/r", dir);
    char *shard[] = {(char *)bin, "report", cfg, "-o", out, "--shard", "0/2", "--quiet", NULL};
    pid_t pid = spawn(shard);
    char missing[8192];
    snprintf(missing, sizeof missing, "%s/missing.ini", dir);
    int status = 0;
    for (int i = 0; i < 200 && waitpid(pid, &status, WNOHANG) == 0; i++) {
        sleep_ms(20);
        char *fail[] = {(char *)bin, "report", missing, "-o", out, "--quiet", NULL};
        wait_status(spawn(fail));
    }
    if (waitpid(pid, &status, 0) != pid && !WIFEXITED(status)) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void check_concurrent(const char *dir, const char *err) {
    (void)err;
    CHECK(temporaries(at(dir, "r")) == 0);
    CHECK(kind(at(dir, "r/parts/frames_bm_50_000.part")) == 'f');
}

static int run_sighup(const char *dir, char *err, size_t size) {
    (void)err;
    (void)size;
    char cfg[8192], out[8192];
    snprintf(cfg, sizeof cfg, "%s/long.ini", work);
    snprintf(out, sizeof out, "%s/r", dir);
    char *argv[] = {(char *)bin, "report", cfg, "-o", out, "--quiet", "--no-animations", NULL};
    pid_t pid = spawn(argv);
    /* the signal lands mid-run: once the report has written its first part
     * (not after a fixed delay, which a loaded machine can outlast before
     * the program has even started) */
    for (int waited = 0; waited < 30000 && kind(at(dir, "r/parts/config.ini")) != 'f'; waited += 10)
        sleep_ms(10);
    sleep_ms(100);
    kill(pid, SIGHUP);
    return wait_status(pid);
}

static void check_sighup(const char *dir, const char *err) {
    (void)err;
    CHECK(temporaries(at(dir, "r")) == 0);
    CHECK(kind(at(dir, "r/parts/config.ini")) == 'f'); /* the finished work is kept */
}

/* ---- class: blank paths (issue 4) --------------------------------------------- */

static int root_parts_before, root_frames_before;

static void note_root(const char *dir) {
    (void)dir;
    root_parts_before = kind("/parts") != 0;
    root_frames_before = kind("/frames") != 0;
}

static int dir_is_empty_but(const char *dir, const char *keep) {
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..") && strcmp(e->d_name, keep)) n++;
    if (d) closedir(d);
    return n == 0;
}

static void check_nothing_written(const char *dir, const char *err) {
    (void)err;
    CHECK(dir_is_empty_but(dir, ""));
}

/* The GL driver's shader cache, written by default under $XDG_CACHE_HOME
 * or ~/.cache, is kept off: the home stays empty, and the frames are there. */
static void check_home_untouched(const char *dir, const char *err) {
    (void)err;
    CHECK(dir_is_empty_but(at(dir, "home"), ""));
    CHECK(kind(at(dir, "out/frame_00001.png")) == 'f');
}

/* ... unless the user chose a cache directory: then the driver fills it. */
static void check_chosen_cache_used(const char *dir, const char *err) {
    (void)err;
    CHECK(dir_is_empty_but(at(dir, "home"), ""));
    CHECK(!dir_is_empty_but(at(dir, "cache"), ""));
}

/* The report keeps the cache in its own parts directory: the home stays
 * empty, the cache has the compiled shaders. */
static void check_report_cache_in_parts(const char *dir, const char *err) {
    (void)err;
    CHECK(dir_is_empty_but(at(dir, "home"), ""));
    CHECK(!dir_is_empty_but(at(dir, "r/parts/shader-cache"), ""));
    CHECK(kind(at(dir, "r/index.html")) == 'f');
}

/* ... unless the user turned the cache off: then there is none. */
static void check_report_cache_off(const char *dir, const char *err) {
    (void)err;
    CHECK(dir_is_empty_but(at(dir, "home"), ""));
    CHECK(kind(at(dir, "r/parts/shader-cache")) == 0);
    CHECK(kind(at(dir, "r/index.html")) == 'f');
}

/* A link planted at the cache's place fails the run; nothing is written
 * through it. */
static void check_cache_link_refused(const char *dir, const char *err) {
    CHECK(has(err, "shader-cache"));
    CHECK(dir_is_empty_but(at(dir, "elsewhere"), ""));
    CHECK(dir_is_empty_but(at(dir, "home"), ""));
}

static void check_blank_config(const char *dir, const char *err) {
    (void)dir;
    CHECK(has(err, "is empty"));
}

static void check_nothing_at_root(const char *dir, const char *err) {
    (void)err;
    CHECK(dir_is_empty_but(dir, ""));
    const int parts = kind("/parts") != 0, frames = kind("/frames") != 0;
    CHECK(parts == root_parts_before && frames == root_frames_before);
    /* a broken program wrote there: take back what this test made it write */
    if (parts && !root_parts_before) (void)system("rm -rf /parts");
    if (frames && !root_frames_before) (void)system("rm -rf /frames");
}

/* ---- class: checked before the first byte (issues 6, 9, 10, 11; also) ------- */

static void check_step_set(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "--set: scenario bm_120: run.step = 20 ms is too long"));
}

static void check_blades_set(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "--set: scenario bm_50: run.step") && has(err, "64 blades"));
}

static void check_speed_line(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "fast.ini:8: scenario bm_120: run.step = 5 ms is too long"));
}

static void check_params_speed(const char *dir, const char *err) {
    (void)dir;
    CHECK(has(err, "fast.ini:8: scenario bm_120: run.step"));
}

static void check_bit_speed(const char *dir, const char *err) {
    (void)dir;
    CHECK(has(err, "--set: scenario bm_50: initial.bit_speed"));
}

static void check_from_to(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "--set: scenario bm_50: animation.from (5 s) must not be after"));
}

static void check_odd_width(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "animation.width must be even (is 641)") && has(err, "use 642"));
}

static void check_odd_size(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "--size 1281x721: width and height must be even") && has(err, "1282x722"));
}

static void check_animate_refused(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "animate: "));
}

static void check_animate_steps(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "integration steps"));
}

/* ---- class: inputs that are not regular files (also) -------------------------- */

static void check_not_regular(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "not a regular file"));
}

static void check_shader(const char *dir, const char *err) {
    (void)dir;
    CHECK(has(err, "/nonexistent/") && has(err, "DRILLSCOPE_SHADER_DIR"));
}

/* ---- class: reruns verify what they rely on (issues 7, 12, 13) ----------------- */

static void check_frame_redone(const char *dir, const char *err) {
    CHECK(png_complete(at(dir, "a/frames/bm_50/frame_00001.png")));
    CHECK(png_complete(at(dir, "a/frames/bm_50/frame_00002.png")));
    CHECK(has(err, "frames_bm_50_000.part") && has(err, "missing or incomplete"));
    CHECK(lines_in(at(dir, "a/parts/frames_bm_50_000.csv")) == 3);
}

static void check_fewer_frames(const char *dir, const char *err) {
    (void)err;
    for (int s = 0; s < 4; s++) {
        static const char *const names[4] = {"bm_50", "ast_50", "bm_120", "ast_120"};
        char a[256], b[256];
        snprintf(a, sizeof a, "r/frames/%s/frame_00002.png", names[s]);
        snprintf(b, sizeof b, "r/frames/%s/frame_00003.png", names[s]);
        CHECK(png_complete(at(dir, a)));
        CHECK(kind(at(dir, b)) == 0);
    }
    CHECK(kind(at(dir, "r/frames/bm_50/frame_00009.png")) == 'f'); /* not ours: kept */
    CHECK(lines_in(at(dir, "r/frames/bm_50/frames.csv")) == 3);
}

static void check_animate_fewer(const char *dir, const char *err) {
    (void)err;
    CHECK(png_complete(at(dir, "r/frame_00002.png")));
    CHECK(kind(at(dir, "r/frame_00003.png")) == 0);
    CHECK(kind(at(dir, "r/frame_00004.png")) == 'f'); /* a user's file of that name: kept */
}

static void check_wob_recomputed(const char *dir, const char *err) {
    CHECK(has(err, "run_bm_50.part") && has(err, "wob_mean"));
    char *a = ds_test_slurp(at(work, "shardA/parts/run_bm_50.part"), NULL);
    char *b = ds_test_slurp(at(dir, "a/parts/run_bm_50.part"), NULL);
    CHECK(a && b && strcmp(a, b) == 0); /* computed again, to the byte */
    free(a);
    free(b);
}

static void check_frames_count(const char *dir, const char *err) {
    CHECK(has(err, "frames_bm_50_000.part"));
    char *part = ds_test_slurp(at(dir, "a/parts/frames_bm_50_000.part"), NULL);
    CHECK(part && has(part, "\nframes 2\n"));
    free(part);
}

static void check_chunk_rows(const char *dir, const char *err) {
    CHECK(has(err, "frames_bm_50_000.part"));
    CHECK(lines_in(at(dir, "a/parts/frames_bm_50_000.csv")) == 3);
}

/* ---- class: JSON (issue 14) ------------------------------------------------------- */

static void check_json_valid(const char *dir, const char *err) {
    (void)err;
    CHECK(json_file_valid(at(dir, "m/summary.json")));
}

static void check_json_replacement(const char *dir, const char *err) {
    (void)err;
    CHECK(json_file_valid(at(dir, "m/summary.json")));
    char *text = ds_test_slurp(at(dir, "m/summary.json"), NULL);
    CHECK(has(text, "\\ufffd\\ufffd edited"));
    free(text);
}

/* ---- class: merge (issues 5, 15, 16, 18) -------------------------------------------- */

static int run_many_dirs(const char *dir, char *err, size_t size) {
    /* A listed 1099 times, then B: nothing beyond 1024 may be dropped */
    size_t cap = 1 << 20, used = 0;
    char *cmd = malloc(cap);
    used += (size_t)snprintf(cmd + used, cap - used, "\"$B\" merge --quiet");
    for (int i = 0; i < 1099; i++)
        used += (size_t)snprintf(cmd + used, cap - used, " \"$W/shardA\"");
    snprintf(cmd + used, cap - used, " \"$W/shardB\" -o m");
    int rc = sh(dir, cmd, err, size);
    free(cmd);
    return rc;
}

static void check_merged(const char *dir, const char *err) {
    (void)err;
    CHECK(json_file_valid(at(dir, "m/summary.json")));
    CHECK(png_complete(at(dir, "m/frames/bm_50/frame_00003.png")));
}

static void check_names_shard_config(const char *dir, const char *err) {
    (void)dir;
    CHECK(has(err, "a/parts/config.ini:"));
    CHECK(!has(err, "attack.ini"));
}

static int run_both_orders(const char *dir, char *err, size_t size) {
    int ab = sh(dir, "\"$B\" merge a b -o ab --quiet", err, size);
    int ba = sh(dir, "\"$B\" merge b a -o ba --quiet", err, size);
    return ab == ba ? ab : 100 + ab;
}

static void check_orders_agree(const char *dir, const char *err) {
    (void)err;
    char *x = ds_test_slurp(at(dir, "ab/index.html"), NULL),
         *y = ds_test_slurp(at(dir, "ba/index.html"), NULL);
    CHECK(x && y && !has(x, "<h2>Animations</h2>") && !has(y, "<h2>Animations</h2>"));
    free(x);
    free(y);
    char a[4096], b[4096];
    member_text(at(dir, "ab/summary.json"), "\"wob_mean_kN\"", a, sizeof a);
    member_text(at(dir, "ba/summary.json"), "\"wob_mean_kN\"", b, sizeof b);
    CHECK(a[0] && strcmp(a, b) == 0);
}

static void check_orders_refused(const char *dir, const char *err) {
    (void)dir;
    CHECK(has(err, "different configurations"));
}

/* 10000 sweep points, the top of report.sweep_points: the run parts come
 * from real shards, the 40000 sweep parts are written here with a WOB that
 * rises linearly from 60 to 90 kN, so the 75 kN read-off is the middle of
 * the ROP range exactly, at point 4999.5: beyond any cap below it. */
static void synthesize_sweep(const char *dir) {
    char cmd[1 << 14];
    snprintf(cmd, sizeof cmd,
             "for k in 0 1 2 3; do \"$B\" report \"$W/attack.ini\" -o r --quiet --no-animations "
             "--set report.sweep_points=10000 --set report.transient_check_points=0 "
             "--shard $k/40004 || exit 1; done");
    CHECK(sh(dir, cmd, NULL, 0) == 0);
    char *run = ds_test_slurp(at(dir, "r/parts/run_bm_50.part"), NULL);
    const char *h = run ? strstr(run, "config ") : NULL;
    char hash[17] = "";
    if (h) snprintf(hash, sizeof hash, "%.16s", h + 7);
    free(run);
    CHECK(strlen(hash) == 16);
    static const char *const names[4] = {"bm_50", "ast_50", "bm_120", "ast_120"};
    static const char *const stats[] = {"t_end",
                                        "window",
                                        "wob_mean",
                                        "wc_mean",
                                        "wf_mean",
                                        "w_hold_mean",
                                        "tob_mean",
                                        "tc_mean",
                                        "tf_mean",
                                        "doc_mean",
                                        "bit_velocity_min",
                                        "bit_velocity_max",
                                        "bit_speed_min",
                                        "bit_speed_max",
                                        "contraction_min",
                                        "contraction_max",
                                        "regime_fraction[0]",
                                        "regime_fraction[1]",
                                        "regime_fraction[2]",
                                        "regime_fraction[3]",
                                        "axial_stick_fraction",
                                        "torsional_stick_fraction",
                                        "mse",
                                        "drilling_strength",
                                        "efficiency",
                                        "mse_time_averaged_doc",
                                        "drilling_strength_time_averaged_doc",
                                        "efficiency_time_averaged_doc",
                                        "ci95[DS_AVG_WOB]",
                                        "ci95[DS_AVG_WC]",
                                        "ci95[DS_AVG_WF]",
                                        "ci95[DS_AVG_W_HOLD]",
                                        "ci95[DS_AVG_TOB]",
                                        "ci95[DS_AVG_TC]",
                                        "ci95[DS_AVG_TF]",
                                        "ci95[DS_AVG_DOC]",
                                        "ci95[DS_AVG_MSE]",
                                        "ci95[DS_AVG_DRILLING_STRENGTH]",
                                        "ci95[DS_AVG_EFFICIENCY]",
                                        "ci95[DS_AVG_MSE_TA]",
                                        "ci95[DS_AVG_DRILLING_STRENGTH_TA]",
                                        "ci95[DS_AVG_EFFICIENCY_TA]",
                                        "ci95[DS_AVG_AXIAL_STICK]",
                                        "ci95[DS_AVG_TORSIONAL_STICK]",
                                        "ci_batch_length"};
    for (int s = 0; s < 4; s++)
        for (int p = 0; p < 10000; p++) {
            char name[128];
            snprintf(name, sizeof name, "r/parts/sweep_%s_%03d.part", names[s], p);
            FILE *fp = fopen(at(dir, name), "w");
            if (!fp) continue;
            fprintf(fp,
                    "drillscope-part 3\nconfig %s\nrc 0\nstatus 0\nsteps 600\nevents 0\n"
                    "impulsive 0\nhistory 0\nci_batches 0\nunsettled 0\n",
                    hash);
            for (size_t k = 0; k < sizeof stats / sizeof stats[0]; k++)
                fprintf(fp, "%s %.17g\n", stats[k],
                        strcmp(stats[k], "wob_mean") == 0 ? 60e3 + 30e3 * p / 9999.0 : 1.0);
            fputs("message \nerror \n", fp);
            fclose(fp);
        }
}

static void check_sweep_bound(const char *dir, const char *err) {
    (void)err;
    const char *summary = at(dir, "r/summary.json");
    CHECK(json_file_valid(summary));
    /* 10 to 30 ft/hr: the middle is 20 */
    CHECK_NEAR(member_number(summary, "\"rop_at_75kN_ft_per_hr\"", "bm_120"), 20.0, 1e-9);
    CHECK_NEAR(member_number(summary, "\"rop_at_75kN_ft_per_hr\"", "ast_50"), 20.0, 1e-9);
}

static void check_sweep_range(const char *dir, const char *err) {
    CHECK(kind(at(dir, "r")) == 0);
    CHECK(has(err, "between 2 and 10000"));
}

static void check_fifo_part(const char *dir, const char *err) {
    CHECK(has(err, "run_bm_50.part") && has(err, "not a regular file"));
    CHECK(kind(at(dir, "a/parts/run_bm_50.part")) == 'p');
    CHECK(json_file_valid(at(dir, "m/summary.json")));
}

/* ---- class: links inside -o ------------------------------------------------------- */

static void check_no_escape(const char *dir, const char *err) {
    CHECK(has(err, "symbolic link"));
    CHECK(dir_is_empty_but(at(dir, "outside"), ""));
}

/* ---- the attacks -------------------------------------------------------------- */

/* $C: the attack config (3 frames per scenario in chunks of 2); $W/shardA
 * and $W/shardB its two shards (shard 0 has frames 1-2 of every scenario,
 * shard 1 frame 3).  A shard rerun does what a report rerun does, without
 * the figures. */
#define SIM "\"$B\" simulate \"$C\" --scenario bm_50 --quiet"
/* an environment that chooses no shader cache, with a home of the case's own */
#define NO_CACHE_CHOSEN                                                                            \
    "env -u MESA_SHADER_CACHE_DIR -u MESA_SHADER_CACHE_DISABLE -u MESA_GLSL_CACHE_DIR "            \
    "-u MESA_GLSL_CACHE_DISABLE HOME=\"$PWD/home\" XDG_CACHE_HOME=\"$PWD/home/.cache\" "
#define COPY_SHARDS "cp -a \"$W/shardA\" a && cp -a \"$W/shardB\" b"
#define RERUN_A "\"$B\" report \"$C\" -o a --shard 0/2 --quiet"

static const attack ATTACKS[] = {
    /* outputs that are not regular files */
    {"non-regular output", "json-to-own-dev-null", "1", NULL, make_devices, SIM " --json null",
     NULL, 0, check_null_kept, 0},
    {"non-regular output", "csv-to-fifo", "1", "mkfifo fifo", NULL,
     "timeout 20 cat fifo > got.csv & " SIM " --csv fifo; rc=$?; wait; exit $rc", NULL, 0,
     check_fifo, 0},
    {"non-regular output", "json-to-link-to-stdout-pipe", "1", "ln -s /proc/self/fd/1 out.json",
     NULL, SIM " --json out.json | cat > piped.json", NULL, 0, check_link_to_stdout, 0},
    {"non-regular output", "json-to-directory", "1", "mkdir sub", NULL, SIM " --json sub", NULL, 2,
     check_refused_dir, 0},
    {"non-regular output", "json-to-socket", "1", NULL, make_socket, SIM " --json sock", NULL, 2,
     check_socket_kept, 0},
    {"non-regular output", "json-to-block-device", "1", NULL, make_devices,
     "if [ -b blk ]; then " SIM " --json blk; else exit 2; fi", NULL, 2, check_block_kept, 0},
    {"non-regular output", "simulate-json-stdout-full", "8", NULL, NULL,
     SIM " --json - > /dev/full", NULL, 3, check_full, 0},
    {"non-regular output", "params-json-stdout-full", "8", NULL, NULL,
     "\"$B\" params \"$C\" --json > /dev/full", NULL, 3, check_full, 0},
    {"non-regular output", "keys-stdout-full", "8", NULL, NULL, "\"$B\" keys > /dev/full", NULL, 3,
     check_full, 0},
    {"non-regular output", "json-to-link-to-full", "8", "ln -s full to_full", make_devices,
     "if [ -c full ]; then " SIM " --json to_full; else exit 3; fi", NULL, 3, check_full_link, 0},
    {"non-regular output", "link-to-outside-file (held before)", "1",
     "echo keep > outside.json && mkdir out && ln -s ../outside.json out/link.json", NULL,
     SIM " --json out/link.json", NULL, 0, check_outside_untouched, 0},
    {"non-regular output", "gl-shader-cache-not-in-home", "also", "mkdir home", NULL,
     NO_CACHE_CHOSEN "\"$B\" animate \"$C\" "
                     "--scenario bm_50 -o out --from 10 --to 10.1 --quiet",
     NULL, 0, check_home_untouched, 0},
    {"non-regular output", "gl-shader-cache-where-chosen", "also", "mkdir home cache", NULL,
     "env -u MESA_SHADER_CACHE_DISABLE -u MESA_GLSL_CACHE_DIR -u MESA_GLSL_CACHE_DISABLE "
     "HOME=\"$PWD/home\" XDG_CACHE_HOME=\"$PWD/home/.cache\" MESA_SHADER_CACHE_DIR=\"$PWD/cache\" "
     "\"$B\" animate \"$C\" --scenario bm_50 -o out --from 10 --to 10.1 --quiet",
     NULL, 0, check_chosen_cache_used, 0},
    {"non-regular output", "gl-shader-cache-in-report-parts", "also", "mkdir home", NULL,
     NO_CACHE_CHOSEN "\"$B\" report \"$C\" -o r --quiet", NULL, 0, check_report_cache_in_parts, 0},
    {"non-regular output", "gl-shader-cache-off-by-user-in-report", "also", "mkdir home", NULL,
     "env -u MESA_SHADER_CACHE_DIR -u MESA_GLSL_CACHE_DIR -u MESA_GLSL_CACHE_DISABLE "
     "MESA_SHADER_CACHE_DISABLE=true HOME=\"$PWD/home\" XDG_CACHE_HOME=\"$PWD/home/.cache\" "
     "\"$B\" report \"$C\" -o r --quiet",
     NULL, 0, check_report_cache_off, 0},
    /* temporaries */
    {"temporaries", "planted-links-at-predictable-names", "2",
     "cp -a \"$W/shardA\" r && echo precious > victim", NULL,
     "sh -c 'for f in config.ini sets.txt config_name.txt animations.txt timings_0_of_2.txt "
     "run_bm_50.part; do ln -s \"$D/victim\" \"r/parts/$f.tmp-drillscope-$$\"; done; "
     "rm r/parts/run_bm_50.part; exec \"$B\" report \"$C\" -o r --shard 0/2 --quiet'",
     NULL, 0, check_victim, NEED_SHARDS},
    {"temporaries", "failing-run-keeps-live-runs-temporaries", "3", NULL, plant_temporaries,
     "\"$B\" report \"$D/nonexistent.ini\" -o r --quiet", NULL, 2, check_live_kept, 0},
    {"temporaries", "stale-temporaries-cleaned-on-next-run", "3, 17", "cp -a \"$W/shardA\" r",
     plant_temporaries, "\"$B\" report \"$C\" -o r --shard 0/2 --quiet", NULL, 0,
     check_stale_cleaned, NEED_SHARDS},
    {"temporaries", "shard-survives-failing-runs-in-its-dir", "3", NULL, NULL, NULL, run_concurrent,
     0, check_concurrent, 0},
    {"temporaries", "sighup-stops-cleanly", "17", NULL, NULL, NULL, run_sighup, 130, check_sighup,
     0},

    /* blank paths */
    {"blank path", "report-o-empty", "4", NULL, note_root, "\"$B\" report \"$C\" -o '' --quiet",
     NULL, 2, check_nothing_at_root, 0},
    {"blank path", "report-o-spaces", "4", NULL, NULL, "\"$B\" report \"$C\" -o '   ' --quiet",
     NULL, 2, check_nothing_written, 0},
    {"blank path", "simulate-csv-empty", "4", NULL, NULL, SIM " --csv ''", NULL, 2,
     check_nothing_written, 0},
    {"blank path", "simulate-json-space", "4", NULL, NULL, SIM " --json ' '", NULL, 2,
     check_nothing_written, 0},
    {"blank path", "animate-o-tab", "4", NULL, NULL,
     "\"$B\" animate \"$C\" --scenario bm_50 -o \"$(printf '\\t')\" --quiet", NULL, 2,
     check_nothing_written, 0},
    {"blank path", "plot-o-empty", "4", NULL, NULL,
     "\"$B\" plot \"$C\" --scenario bm_50 -o '' --quiet", NULL, 2, check_nothing_written, 0},
    {"blank path", "merge-dir-empty", "4", NULL, NULL,
     "\"$B\" merge \"$W/shardA\" \"$W/shardB\" '' -o m", NULL, 2, check_nothing_written,
     NEED_SHARDS},
    {"blank path", "merge-o-space", "4", NULL, NULL,
     "\"$B\" merge \"$W/shardA\" \"$W/shardB\" -o ' '", NULL, 2, check_nothing_written,
     NEED_SHARDS},
    {"blank path", "config-named-space", "4", "cp \"$C\" ' '", NULL, "\"$B\" params ' '", NULL, 2,
     check_blank_config, 0},

    /* checked before the first byte */
    {"checked first", "report-step-20ms", "6", NULL, NULL,
     "\"$B\" report \"$C\" -o r --set run.step=20ms", NULL, 2, check_step_set, 0},
    {"checked first", "report-blades-64", "6", NULL, NULL,
     "\"$B\" report \"$C\" -o r --set bit.blades=64", NULL, 2, check_blades_set, 0},
    {"checked first", "report-speed-step-file-line", "6", "cp \"$W/fast.ini\" .", NULL,
     "\"$B\" report fast.ini -o r", NULL, 2, check_speed_line, 0},
    {"checked first", "params-applies-step-check", "also", "cp \"$W/fast.ini\" .", NULL,
     "\"$B\" params fast.ini --scenario bm_120", NULL, 2, check_params_speed, 0},
    {"checked first", "params-applies-bit-speed-check", "also", NULL, NULL,
     "\"$B\" params \"$C\" --scenario bm_50 --set initial.bit_speed=-60rpm", NULL, 2,
     check_bit_speed, 0},
    {"checked first", "report-animation-from-after-to", "11", NULL, NULL,
     "\"$B\" report \"$C\" -o r --set animation.from=5s --set animation.to=4s", NULL, 2,
     check_from_to, 0},
    {"checked first", "report-odd-frame-width", "17", NULL, NULL,
     "\"$B\" report \"$C\" -o r --set animation.width=641", NULL, 2, check_odd_width, 0},
    {"checked first", "animate-odd-size", "17", NULL, NULL,
     "\"$B\" animate \"$C\" --scenario bm_50 -o r --size 1281x721", NULL, 2, check_odd_size, 0},
    {"checked first", "animate-fps-minus-1", "9", NULL, NULL,
     "\"$B\" animate \"$C\" --scenario bm_50 -o r --from 4 --to 4.2 --fps -1", NULL, 2,
     check_animate_refused, 0},
    {"checked first", "animate-speed-minus-1", "9", NULL, NULL,
     "\"$B\" animate \"$C\" --scenario bm_50 -o r --from 4 --to 4.2 --speed -1", NULL, 2,
     check_animate_refused, 0},
    {"checked first", "animate-exaggeration-minus-1", "9", NULL, NULL,
     "\"$B\" animate \"$C\" --scenario bm_50 -o r --from 4 --to 4.2 --exaggeration -1", NULL, 2,
     check_animate_refused, 0},
    {"checked first", "animate-tool-exaggeration-minus-1", "9", NULL, NULL,
     "\"$B\" animate \"$C\" --scenario bm_50 -o r --from 4 --to 4.2 --tool-exaggeration -1", NULL,
     2, check_animate_refused, 0},
    {"checked first", "animate-from-to-1e9", "10", NULL, NULL,
     "timeout 30 \"$B\" animate \"$C\" --scenario bm_50 -o r --from 1e9 --to 1e9", NULL, 2,
     check_animate_steps, 0},
    {"checked first", "report-sweep-points-10001 (held before)", "5", NULL, NULL,
     "\"$B\" report \"$C\" -o r --set report.sweep_points=10001", NULL, 2, check_sweep_range, 0},

    /* inputs that are not regular files */
    {"non-regular input", "config-fifo", "also", "mkfifo cfg.ini", NULL,
     "timeout 20 \"$B\" report cfg.ini -o r", NULL, 2, check_not_regular, 0},
    {"non-regular input", "config-dev-zero", "also", NULL, NULL,
     "timeout 20 \"$B\" report /dev/zero -o r", NULL, 2, check_not_regular, 0},
    {"non-regular input", "part-fifo-in-merge", "also",
     COPY_SHARDS " && mv a/parts/run_bm_50.part b/parts/ && mkfifo a/parts/run_bm_50.part", NULL,
     "timeout 20 \"$B\" merge a b -o m --quiet", NULL, 0, check_fifo_part, NEED_SHARDS},
    {"non-regular input", "missing-shader-dir", "also", NULL, NULL,
     "DRILLSCOPE_SHADER_DIR=/nonexistent \"$B\" animate \"$C\" --scenario bm_50 -o r --from 10 "
     "--to 10.1 --quiet",
     NULL, 2, check_shader, 0},

    /* reruns verify what they rely on */
    {"rerun", "deleted-frame-redone", "7", COPY_SHARDS " && rm a/frames/bm_50/frame_00001.png",
     NULL, RERUN_A, NULL, 0, check_frame_redone, NEED_SHARDS},
    {"rerun", "truncated-frame-redone", "7",
     COPY_SHARDS " && truncate -s 2000 a/frames/bm_50/frame_00002.png", NULL, RERUN_A, NULL, 0,
     check_frame_redone, NEED_SHARDS},
    {"rerun", "deleted-chunk-rows-redone", "7", COPY_SHARDS " && rm a/parts/frames_bm_50_000.csv",
     NULL, RERUN_A, NULL, 0, check_chunk_rows, NEED_SHARDS},
    {"rerun", "report-fewer-frames-removes-old", "12",
     "\"$B\" report \"$C\" -o r --quiet && echo mine > r/frames/bm_50/frame_00009.png", NULL,
     "\"$B\" report \"$C\" -o r --quiet --set animation.to=4.1s", NULL, 0, check_fewer_frames, 0},
    {"rerun", "animate-fewer-frames-removes-old", "12",
     "\"$B\" animate \"$C\" --scenario bm_50 -o r --from 4 --to 4.2 --fps 10 --quiet && "
     "echo mine > r/frame_00004.png",
     NULL, "\"$B\" animate \"$C\" --scenario bm_50 -o r --from 4 --to 4.1 --fps 10 --quiet", NULL,
     0, check_animate_fewer, 0},
    {"rerun", "part-wob-mean-xyz", "13",
     COPY_SHARDS " && sed -i 's/^wob_mean .*/wob_mean xyz/' a/parts/run_bm_50.part", NULL, RERUN_A,
     NULL, 0, check_wob_recomputed, NEED_SHARDS},
    {"rerun", "frames-part-999999", "13",
     COPY_SHARDS " && sed -i 's/^frames .*/frames 999999/' a/parts/frames_bm_50_000.part", NULL,
     RERUN_A, NULL, 0, check_frames_count, NEED_SHARDS},
    {"rerun", "frames-part-minus-100", "13",
     COPY_SHARDS " && sed -i 's/^frames .*/frames -100/' a/parts/frames_bm_50_000.part", NULL,
     RERUN_A, NULL, 0, check_frames_count, NEED_SHARDS},

    /* JSON */
    {"json", "non-finite-timing", "14",
     COPY_SHARDS " && sed -i 's/^simulate .*/simulate nan/' a/parts/timings_0_of_2.txt && "
                 "sed -i 's/^render .*/render inf/' b/parts/timings_1_of_2.txt",
     NULL, "\"$B\" merge a b -o m --quiet", NULL, 0, check_json_valid, NEED_SHARDS},
    {"json", "invalid-utf8-in-part-message", "14",
     COPY_SHARDS " && sed -i \"s/^message .*/message $(printf '\\377\\376') edited/\" "
                 "a/parts/run_bm_50.part",
     NULL, "\"$B\" merge a b -o m --quiet", NULL, 0, check_json_replacement, NEED_SHARDS},

    /* merge */
    {"merge", "more-than-1024-directories", "15", NULL, NULL, NULL, run_many_dirs, 0, check_merged,
     NEED_SHARDS},
    {"merge", "syntax-error-in-shard-config", "16",
     COPY_SHARDS " && printf '[bogus\\n' >> a/parts/config.ini", NULL,
     "\"$B\" merge a -o m --quiet", NULL, 2, check_names_shard_config, NEED_SHARDS},
    {"merge", "no-animations-shard-either-order", "18",
     "cp -a \"$W/shardA_noanim\" a && cp -a \"$W/shardB\" b", NULL, NULL, run_both_orders, 0,
     check_orders_agree, NEED_SHARDS | NEED_NOANIM},
    {"merge", "other-configuration-either-order", "18",
     "cp -a \"$W/shardA_other\" a && cp -a \"$W/shardB\" b", NULL, NULL, run_both_orders, 2,
     check_orders_refused, NEED_SHARDS | NEED_OTHER},
    {"merge", "sweep-points-10000-read-off", "5", NULL, synthesize_sweep,
     "\"$B\" merge r -o r --quiet", NULL, 0, check_sweep_bound, 0},

    /* links inside -o */
    {"link inside -o", "frames-dir-is-link-outside", "title",
     "mkdir outside r && "
     "ln -s ../outside r/frames",
     NULL, "\"$B\" report \"$C\" -o r --quiet", NULL, 3, check_no_escape, 0},
    {"link inside -o", "parts-dir-is-link-outside", "title",
     "mkdir outside r && "
     "ln -s ../outside r/parts",
     NULL, "\"$B\" report \"$C\" -o r --quiet", NULL, 3, check_no_escape, 0},
    {"link inside -o", "shader-cache-dir-is-link-outside", "also",
     "mkdir home elsewhere r r/parts && ln -s ../../elsewhere r/parts/shader-cache", NULL,
     NO_CACHE_CHOSEN "\"$B\" report \"$C\" -o r --quiet", NULL, 3, check_cache_link_refused, 0},
};
enum { N_ATTACKS = sizeof ATTACKS / sizeof ATTACKS[0] };

/* ---- fixtures ------------------------------------------------------------------- */

static const char ATTACK_INI[] =
    "# tiny: 6 s runs, 2 sweep points, 3 frames per scenario in chunks of 2\n"
    "[run]\nstep = 5 ms\nsample_rate = 20 Hz\nduration = 6 s\naverage_from = 3 s\n"
    "[initial]\nbit_velocity = 1 mm/s\n"
    "[report]\nsweep_from = 10 ft/hr\nsweep_to = 30 ft/hr\nsweep_points = 2\nframe_chunk = 2\n"
    "[animation]\nfrom = 4 s\nto = 4.2 s\nfps = 10\nwidth = 480\nheight = 270\n"
    "[scenario bm_50]\nrun.model = benchmark\n"
    "[scenario ast_50]\nrun.model = tool\n"
    "[scenario bm_120]\nrun.model = benchmark\ndrive.rotary_speed = 120 rpm\n"
    "[scenario ast_120]\nrun.model = tool\ndrive.rotary_speed = 120 rpm\n";

static int fixtures(int needs) {
    char cmd[1 << 14];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && mkdir -p '%s/cases'", work, work);
    if (system(cmd) != 0) return 0;
    spit(at(work, "attack.ini"), ATTACK_INI);
    /* at 400 rev/min the 5 ms step is too long for the blade delay: line 8
     * (bm_120's rotary speed) is the one to blame */
    spit(at(work, "fast.ini"), "[run]\nstep = 5 ms\n[scenario bm_50]\nrun.model = benchmark\n"
                               "[scenario ast_50]\nrun.model = tool\n[scenario bm_120]\n"
                               "drive.rotary_speed = 400 rpm\n[scenario ast_120]\n"
                               "run.model = tool\n");
    /* long enough to be interrupted: the scenarios of test_faults */
    spit(at(work, "long.ini"),
         "[run]\nduration = 600 s\naverage_from = 300 s\n[initial]\nbit_velocity = 1 mm/s\n"
         "[report]\nsweep_points = 12\n[scenario bm_50]\nrun.model = benchmark\n"
         "[scenario ast_50]\nrun.model = tool\n[scenario bm_120]\nrun.model = benchmark\n"
         "drive.rotary_speed = 120 rpm\nrun.duration = 3000 s\n[scenario ast_120]\n"
         "drive.rotary_speed = 120 rpm\n");
    /* many small frames: a shard writes PNGs for about a second, in chunks
     * of 8 (each chunk is a GL context and a run from t = 0) */
    char frames[sizeof ATTACK_INI + 64];
    snprintf(frames, sizeof frames, "%s", ATTACK_INI);
    char *to = strstr(frames, "to = 4.2 s\nfps = 10");
    if (to) memcpy(to, "to = 4.5 s\nfps = 30", 19);
    char *chunk = strstr(frames, "frame_chunk = 2\n");
    if (chunk) memcpy(chunk, "frame_chunk = 8\n", 16);
    spit(at(work, "frames.ini"), frames);
    setenv("B", bin, 1);
    setenv("SRC", src, 1);
    setenv("W", work, 1);
    setenv("C", at(work, "attack.ini"), 1);
    snprintf(cmd, sizeof cmd, "true%s%s%s",
             needs & NEED_SHARDS ? " && \"$B\" report \"$C\" -o shardA --shard 0/2 --quiet && "
                                   "\"$B\" report \"$C\" -o shardB --shard 1/2 --quiet"
                                 : "",
             needs & NEED_NOANIM ? " && \"$B\" report \"$C\" -o shardA_noanim --shard 0/2 "
                                   "--no-animations --quiet"
                                 : "",
             needs & NEED_OTHER ? " && \"$B\" report \"$C\" -o shardA_other --shard 0/2 --quiet "
                                  "--set run.duration=7s"
                                : "");
    return sh(work, cmd, NULL, 0) == 0;
}

static int selected(const char *klass, int argc, char **argv) {
    if (argc <= 4) return 1;
    for (int i = 4; i < argc; i++)
        if (strncmp(klass, argv[i], strlen(argv[i])) == 0) return 1;
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 4) {
        fprintf(stderr, "usage: test_attack DRILLSCOPE SOURCE_DIR WORK_DIR [CLASS...]\n");
        return 2;
    }
    /* every command runs in its case's directory: absolute paths */
    static char abs_bin[8192], abs_src[8192];
    bin = realpath(argv[1], abs_bin) ? abs_bin : argv[1];
    src = realpath(argv[2], abs_src) ? abs_src : argv[2];
    work = argv[3];
    root = geteuid() == 0;
    setenv("LC_ALL", "C", 1); /* sed and printf handle the raw bytes as bytes */
    signal(SIGPIPE, SIG_IGN);
    int needs = 0;
    for (int i = 0; i < N_ATTACKS; i++)
        if (selected(ATTACKS[i].klass, argc, argv)) needs |= ATTACKS[i].needs;
    CHECK(fixtures(needs));
    int cases = 0, failed_cases = 0;
    char failed_names[8192] = "";
    static char err[1 << 16];
    for (int i = 0; i < N_ATTACKS; i++) {
        const attack *a = &ATTACKS[i];
        if (!selected(a->klass, argc, argv)) continue;
        char dir[8192];
        snprintf(dir, sizeof dir, "%s/cases/%02d", work, i);
        mkdir(dir, 0777);
        const int before = ds_test_failed;
        struct timespec t0, t1;
        clock_gettime(CLOCK_MONOTONIC, &t0);
        if (a->setup) CHECK(sh(dir, a->setup, NULL, 0) == 0);
        if (a->prepare) a->prepare(dir);
        int rc = a->command ? sh(dir, a->command, err, sizeof err) : a->run(dir, err, sizeof err);
        CHECK(rc == a->expect);
        a->check(dir, err);
        cases++;
        clock_gettime(CLOCK_MONOTONIC, &t1);
        const double seconds =
            (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
        const int ok = ds_test_failed == before;
        if (!ok) {
            failed_cases++;
            size_t used = strlen(failed_names);
            snprintf(failed_names + used, sizeof failed_names - used, "%s%s", used ? ", " : "",
                     a->name);
        }
        printf("%-4s %-20s #14.%-6s %-48s exit %3d (want %d) %5.2f s%s\n", ok ? "ok" : "FAIL",
               a->klass, a->issue, a->name, rc, a->expect, seconds, root ? "" : " [not root]");
        if (!ok && err[0]) printf("     stderr: %.600s\n", err);
        fflush(stdout);
    }
    printf("%d attack cases, %d failed%s%s\n", cases, failed_cases, failed_cases ? ": " : "",
           failed_names);
    return ds_test_finish();
}
