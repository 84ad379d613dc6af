/* ds_file: temporaries that belong to someone, write-through devices,
 * non-blocking strict reads, mkdir -p. */
#define _POSIX_C_SOURCE 200809L
#include "ds_file.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>
#include <unistd.h>

static const char TMP_MARK[] = ".tmp-drillscope-";

static char *dup_str(const char *s) {
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

int ds_path_blank(const char *s) {
    if (!s) return 1;
    for (; *s; s++)
        if (!isspace((unsigned char)*s)) return 0;
    return 1;
}

/* ---- whose temporary: PID, start time, host ------------------------------ */

typedef struct owner {
    long pid;
    unsigned long long start; /* /proc/PID/stat field 22; 0: unknown */
    unsigned host;            /* FNV-1a of the host name */
} owner;

/* 1 and *start if /proc/PID/stat exists, 0 if it does not (no such
 * process), -1 if it cannot be told (no procfs, unreadable). */
static int proc_start(long pid, unsigned long long *start) {
    char path[64], buf[1024];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return errno == ENOENT ? 0 : -1;
    ssize_t n = read(fd, buf, sizeof buf - 1);
    close(fd);
    if (n <= 0) return -1;
    buf[n] = '\0';
    /* the command name (field 2) may hold spaces and parentheses: count
     * from the last ')' on, where field 3 begins */
    const char *p = strrchr(buf, ')');
    if (!p) return -1;
    p++;
    for (int field = 3; field < 22; field++) {
        while (*p == ' ') p++;
        while (*p && *p != ' ') p++;
    }
    char *end;
    errno = 0;
    unsigned long long v = strtoull(p, &end, 10);
    if (end == p || errno) return -1;
    *start = v;
    return 1;
}

static unsigned host_hash(void) {
    char name[256] = "";
    if (gethostname(name, sizeof name - 1) != 0) name[0] = '\0';
    name[sizeof name - 1] = '\0';
    uint32_t h = 2166136261u;
    for (const char *p = name; *p; p++) h = (h ^ (unsigned char)*p) * 16777619u;
    return h;
}

static void self_owner(owner *o) {
    o->pid = (long)getpid();
    o->start = 0;
    if (proc_start(o->pid, &o->start) != 1) o->start = 0;
    o->host = host_hash();
}

/* Parses the part after TMP_MARK: "PID-START-HOST-RANDOM" (this version) or
 * "PID" (earlier versions, which named no start time or host).  1 if it
 * parses, with *full telling which. */
static int parse_owner(const char *s, owner *o, int *full) {
    char *end;
    errno = 0;
    long pid = strtol(s, &end, 10);
    if (end == s || errno || pid <= 0 || !isdigit((unsigned char)*s)) return 0;
    o->pid = pid;
    if (*end == '\0') {
        *full = 0;
        return 1;
    }
    if (*end != '-' || !isdigit((unsigned char)end[1])) return 0;
    const char *p = end + 1;
    o->start = strtoull(p, &end, 10);
    if (end == p || errno || *end != '-') return 0;
    p = end + 1;
    unsigned long h = strtoul(p, &end, 16);
    if (end - p != 8 || errno || *end != '-' || !isxdigit((unsigned char)end[1])) return 0;
    o->host = (unsigned)h;
    for (p = end + 1; *p; p++)
        if (!isxdigit((unsigned char)*p)) return 0;
    *full = 1;
    return 1;
}

/* 1 if the temporary named `name` is ours or its owner is provably gone. */
static int removable(const char *name, const owner *self) {
    const char *mark = strstr(name, TMP_MARK);
    owner o = {0};
    int full = 0;
    if (!mark || !parse_owner(mark + sizeof TMP_MARK - 1, &o, &full)) return 0;
    if (full && o.host != self->host) return 0; /* another machine's: cannot tell */
    if (full && o.pid == self->pid && o.start == self->start) return 1; /* our own */
    unsigned long long start = 0;
    int alive = self->start != 0 ? proc_start(o.pid, &start) : -1;
    if (alive == 0) return 1;                                        /* no such process */
    if (alive == 1) return full && o.start != 0 && start != o.start; /* PID reused */
    /* no procfs: only "no such process" proves anything */
    return kill((pid_t)o.pid, 0) != 0 && errno == ESRCH;
}

/* ---- writing ----------------------------------------------------------------- */

static void free_names(ds_afile *f) {
    free(f->path);
    free(f->tmp_path);
    f->path = f->tmp_path = NULL;
}

static unsigned random_bits(unsigned salt) {
    unsigned r = 0;
    if (getrandom(&r, sizeof r, GRND_NONBLOCK) == (ssize_t)sizeof r) return r;
    /* no entropy yet (early boot): unpredictable enough, and O_EXCL keeps a
     * guessed name harmless anyway */
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (unsigned)ts.tv_nsec ^ (unsigned)ts.tv_sec * 2654435761u ^ salt * 40503u;
}

static const char *kind_name(mode_t m) {
    if (S_ISDIR(m)) return "directory";
    if (S_ISSOCK(m)) return "socket";
    if (S_ISBLK(m)) return "block device";
    if (S_ISCHR(m)) return "character device";
    if (S_ISFIFO(m)) return "FIFO";
    return "special file";
}

/* How long a FIFO output waits for its reader: long enough for a reader
 * started beside the program, short of hanging when there is none. */
enum { FIFO_WAIT_MS = 5000, FIFO_POLL_MS = 10 };

/* A character device or FIFO: written where it is.  Opened without
 * blocking: a FIFO without a reader is polled for one, then refused. */
static int open_device(ds_afile *f, const char *path, ds_error *err) {
    int fd = -1;
    for (int waited = 0;; waited += FIFO_POLL_MS) {
        fd = open(path, O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
        if (fd >= 0 || errno != ENXIO || waited >= FIFO_WAIT_MS) break;
        nanosleep(&(struct timespec){0, FIFO_POLL_MS * 1000000L}, NULL);
    }
    if (fd < 0 && errno == ENXIO)
        return ds_error_set(err, DS_ERR_IO, "%s: a FIFO without a reader (waited %d s)", path,
                            FIFO_WAIT_MS / 1000);
    if (fd < 0) return ds_error_set(err, DS_ERR_IO, "%s: cannot write: %s", path, strerror(errno));
    struct stat st;
    int flags = fcntl(fd, F_GETFL);
    if (fstat(fd, &st) != 0 || !(S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) || flags < 0 ||
        fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0) {
        close(fd);
        return ds_error_set(err, DS_ERR_IO, "%s: changed while being opened", path);
    }
    f->fp = fdopen(fd, "wb");
    f->path = dup_str(path);
    if (!f->fp || !f->path) {
        if (f->fp)
            fclose(f->fp);
        else
            close(fd);
        f->fp = NULL;
        free_names(f);
        return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", path);
    }
    f->kind = DS_AFILE_DEVICE;
    return DS_OK;
}

static int open_temporary(ds_afile *f, const char *path, ds_error *err) {
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const size_t dir_len = (size_t)(base - path);
    if (!*base || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
        return ds_error_set(err, DS_ERR_USAGE, "%s: names a directory, not a file", path);
    owner self;
    self_owner(&self);
    size_t n = strlen(path) + sizeof TMP_MARK + 64;
    f->path = dup_str(path);
    f->tmp_path = malloc(n);
    if (!f->path || !f->tmp_path) {
        free_names(f);
        return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", path);
    }
    int fd = -1, e = 0;
    for (unsigned attempt = 0; fd < 0 && attempt < 32; attempt++) {
        snprintf(f->tmp_path, n, "%.*s.%s%s%ld-%llu-%08x-%08x", (int)dir_len, path, base, TMP_MARK,
                 self.pid, self.start, self.host, random_bits(attempt));
        /* O_EXCL with O_NOFOLLOW: whatever was planted under this name
         * (a file, a link to elsewhere) is never opened; try another name */
        fd = open(f->tmp_path, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
        e = errno;
        if (fd < 0 && e != EEXIST) break;
    }
    if (fd >= 0) f->fp = fdopen(fd, "wb");
    if (!f->fp) {
        if (fd >= 0) {
            e = errno;
            close(fd);
            unlink(f->tmp_path);
        }
        free_names(f);
        return ds_error_set(err, DS_ERR_IO, "%s: cannot write: %s", path, strerror(e ? e : EIO));
    }
    f->kind = DS_AFILE_ATOMIC;
    return DS_OK;
}

int ds_afile_open(ds_afile *f, const char *path, ds_error *err) {
    memset(f, 0, sizeof *f);
    if (ds_path_blank(path))
        return ds_error_set(err, DS_ERR_USAGE, "output path '%s' is empty", path ? path : "");
    if (strcmp(path, "-") == 0) {
        f->path = dup_str("stdout");
        if (!f->path) return ds_error_set(err, DS_ERR_NOMEM, "stdout: out of memory");
        f->fp = stdout;
        f->kind = DS_AFILE_STDOUT;
        return DS_OK;
    }
    struct stat st;
    if (stat(path, &st) == 0) { /* follows a link: what it names decides */
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) return open_device(f, path, err);
        if (!S_ISREG(st.st_mode))
            return ds_error_set(err, DS_ERR_USAGE,
                                "%s: is a %s, not a file: refusing to write there", path,
                                kind_name(st.st_mode));
    }
    return open_temporary(f, path, err);
}

int ds_afile_commit(ds_afile *f, ds_error *err) {
    if (!f->fp) {
        free_names(f);
        return ds_error_set(err, DS_ERR_IO, "file already closed");
    }
    errno = 0;
    int failed = ferror(f->fp);
    int e = errno;
    if (fflush(f->fp) != 0) failed = 1, e = errno;
    if (f->kind != DS_AFILE_STDOUT && fclose(f->fp) != 0) failed = 1, e = errno;
    f->fp = NULL;
    int rc = DS_OK;
    struct stat st;
    if (failed) {
        rc = ds_error_set(err, DS_ERR_IO, "%s: write failed: %s", f->path, strerror(e ? e : EIO));
    } else if (f->kind == DS_AFILE_ATOMIC && stat(f->path, &st) == 0 && !S_ISREG(st.st_mode)) {
        /* something else took the name while we wrote: never replace it */
        rc = ds_error_set(err, DS_ERR_IO, "%s: became a %s while being written; not replaced",
                          f->path, kind_name(st.st_mode));
    } else if (f->kind == DS_AFILE_ATOMIC && rename(f->tmp_path, f->path) != 0) {
        e = errno;
        rc = ds_error_set(err, DS_ERR_IO, "%s: cannot rename into place: %s", f->path, strerror(e));
    }
    if (rc != DS_OK && f->tmp_path) unlink(f->tmp_path);
    free_names(f);
    return rc;
}

void ds_afile_abort(ds_afile *f) {
    if (f->fp && f->kind != DS_AFILE_STDOUT) fclose(f->fp);
    f->fp = NULL;
    if (f->tmp_path) unlink(f->tmp_path);
    free_names(f);
}

/* ---- directories --------------------------------------------------------------- */

int ds_mkdir_p(const char *dir, ds_error *err) {
    if (ds_path_blank(dir))
        return ds_error_set(err, DS_ERR_USAGE, "directory path '%s' is empty", dir ? dir : "");
    char *buf = dup_str(dir);
    if (!buf) return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", dir);
    size_t n = strlen(buf);
    while (n > 1 && buf[n - 1] == '/') buf[--n] = '\0';
    for (char *p = buf + 1;; p++) {
        int end = (*p == '\0');
        if (*p == '/' || end) {
            char saved = *p;
            *p = '\0';
            struct stat st;
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                int e = errno;
                int rc = ds_error_set(err, DS_ERR_IO, "%s: cannot create directory: %s", buf,
                                      strerror(e));
                free(buf);
                return rc;
            }
            if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) {
                int rc = ds_error_set(err, DS_ERR_IO, "%s: exists and is not a directory", buf);
                free(buf);
                return rc;
            }
            *p = saved;
        }
        if (end) break;
    }
    free(buf);
    return DS_OK;
}

int ds_mkdir_below(const char *base, const char *sub, ds_error *err) {
    int rc = ds_mkdir_p(base, err);
    if (rc != DS_OK) return rc;
    size_t n = strlen(base) + strlen(sub) + 2;
    char *buf = malloc(n);
    if (!buf) return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", base);
    int len = snprintf(buf, n, "%s/", base);
    for (const char *p = sub; rc == DS_OK && *p;) {
        size_t k = strcspn(p, "/");
        if (k == 0) {
            p++;
            continue;
        }
        memcpy(buf + len, p, k);
        len += (int)k;
        buf[len] = '\0';
        p += k;
        struct stat st;
        if (mkdir(buf, 0777) != 0 && errno != EEXIST)
            rc = ds_error_set(err, DS_ERR_IO, "%s: cannot create directory: %s", buf,
                              strerror(errno));
        else if (lstat(buf, &st) != 0)
            rc = ds_error_set(err, DS_ERR_IO, "%s: %s", buf, strerror(errno));
        else if (S_ISLNK(st.st_mode))
            rc = ds_error_set(err, DS_ERR_IO,
                              "%s: is a symbolic link; drillscope makes its own subdirectories "
                              "and follows no links inside its output directory",
                              buf);
        else if (!S_ISDIR(st.st_mode))
            rc = ds_error_set(err, DS_ERR_IO, "%s: exists and is not a directory", buf);
        buf[len++] = '/';
    }
    free(buf);
    return rc;
}

static void walk_below(const char *dir, int depth, int max_depth,
                       int (*visit)(const char *, const char *, const struct stat *, int, void *),
                       void (*leave)(const char *, void *), void *user) {
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        size_t n = strlen(dir) + strlen(e->d_name) + 2;
        char *p = malloc(n);
        if (!p) break;
        snprintf(p, n, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) == 0 && visit(p, e->d_name, &st, depth, user) == 1 &&
            S_ISDIR(st.st_mode) && depth < max_depth) {
            walk_below(p, depth + 1, max_depth, visit, leave, user);
            if (leave) leave(p, user);
        }
        free(p);
    }
    closedir(d);
}

void ds_dir_walk(const char *dir, int max_depth,
                 int (*visit)(const char *path, const char *name, const struct stat *st, int depth,
                              void *user),
                 void (*leave)(const char *path, void *user), void *user) {
    walk_below(dir, 0, max_depth, visit, leave, user);
}

typedef struct temp_sweep {
    owner self;
    int count;
} temp_sweep;

static int remove_if_stale(const char *path, const char *name, const struct stat *st, int depth,
                           void *user) {
    (void)depth;
    temp_sweep *t = user;
    if (!strstr(name, TMP_MARK)) return 1; /* look inside directories */
    /* a temporary is a file (or a link planted in its place): never a directory */
    if (!S_ISDIR(st->st_mode) && removable(name, &t->self) && unlink(path) == 0) t->count++;
    return 0;
}

int ds_remove_temporaries(const char *dir, int max_depth) {
    if (ds_path_blank(dir)) return 0;
    temp_sweep t = {.count = 0};
    self_owner(&t.self);
    ds_dir_walk(dir, max_depth, remove_if_stale, NULL, &t);
    return t.count;
}

int ds_path_printf(char *out, size_t size, ds_error *err, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(out, size, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= size)
        return ds_error_set(err, DS_ERR_RANGE, "path too long (over %zu bytes): %.80s...", size - 1,
                            out);
    return DS_OK;
}

/* ---- reading ------------------------------------------------------------------ */

int ds_file_read(const char *path, size_t max_bytes, char **text, size_t *len, ds_error *err) {
    *text = NULL;
    if (len) *len = 0;
    if (ds_path_blank(path))
        return ds_error_set(err, DS_ERR_IO, "input path '%s' is empty", path ? path : "");
    /* O_NONBLOCK: opening a FIFO must not wait for a writer */
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return ds_error_set(err, DS_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return ds_error_set(err, DS_ERR_IO, "%s: cannot read: %s", path, strerror(e));
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return ds_error_set(err, DS_ERR_IO, "%s: is a %s, not a regular file", path,
                            kind_name(st.st_mode));
    }
    /* one byte past the limit tells "at the limit" from "above it" */
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    int rc = buf ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", path);
    while (rc == DS_OK && n <= max_bytes) {
        if (n == cap) {
            char *nb = realloc(buf, cap * 2 + 1);
            if (!nb) {
                rc = ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t want = cap - n;
        if (want > max_bytes + 1 - n) want = max_bytes + 1 - n;
        ssize_t got = read(fd, buf + n, want);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) {
            rc = ds_error_set(err, DS_ERR_IO, "%s: read error: %s", path, strerror(errno));
            break;
        }
        if (got == 0) break;
        n += (size_t)got;
    }
    close(fd);
    if (rc == DS_OK && n > max_bytes)
        rc = ds_error_set(err, DS_ERR_RANGE, "%s: larger than %zu bytes", path, max_bytes);
    if (rc != DS_OK) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *text = buf;
    if (len) *len = n;
    return DS_OK;
}
