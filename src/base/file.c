/* ds_file: temporary-then-rename output files, mkdir -p. */
#define _POSIX_C_SOURCE 200809L
#include "ds_file.h"

#include <dirent.h>
#include <stdarg.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char TMP_MARK[] = ".tmp-drillscope-";

static char *dup_str(const char *s) {
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static void free_names(ds_afile *f) {
    free(f->path);
    free(f->tmp_path);
    f->path = f->tmp_path = NULL;
}

int ds_afile_open(ds_afile *f, const char *path, ds_error *err) {
    f->fp = NULL;
    f->path = dup_str(path);
    size_t n = strlen(path) + sizeof TMP_MARK + 24;
    f->tmp_path = malloc(n);
    if (!f->path || !f->tmp_path) {
        free_names(f);
        return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", path);
    }
    /* pid in the name: concurrent shards writing one directory never collide */
    snprintf(f->tmp_path, n, "%s%s%ld", path, TMP_MARK, (long)getpid());
    f->fp = fopen(f->tmp_path, "wb");
    if (!f->fp) {
        int e = errno;
        free_names(f);
        return ds_error_set(err, DS_ERR_IO, "%s: cannot write: %s", path, strerror(e));
    }
    return DS_OK;
}

int ds_afile_commit(ds_afile *f, ds_error *err) {
    if (!f->fp) {
        free_names(f);
        return ds_error_set(err, DS_ERR_IO, "file already closed");
    }
    int failed = ferror(f->fp);
    int e = errno;
    if (fflush(f->fp) != 0) { failed = 1; e = errno; }
    if (fclose(f->fp) != 0) { failed = 1; e = errno; }
    f->fp = NULL;
    int rc = DS_OK;
    if (failed) {
        rc = ds_error_set(err, DS_ERR_IO, "%s: write failed: %s", f->path,
                          strerror(e ? e : EIO));
        remove(f->tmp_path);
    } else if (rename(f->tmp_path, f->path) != 0) {
        e = errno;
        rc = ds_error_set(err, DS_ERR_IO, "%s: cannot rename into place: %s", f->path,
                          strerror(e));
        remove(f->tmp_path);
    }
    free_names(f);
    return rc;
}

void ds_afile_abort(ds_afile *f) {
    if (f->fp) {
        fclose(f->fp);
        f->fp = NULL;
    }
    if (f->tmp_path) remove(f->tmp_path);
    free_names(f);
}

int ds_mkdir_p(const char *dir, ds_error *err) {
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

/* Output trees are shallow (DIR/frames/NAME); the bound keeps a
 * pathological tree from recursing without end. */
enum { MAX_TREE_DEPTH = 8 };

static int remove_temporaries_below(const char *dir, int depth) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    int count = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        size_t n = strlen(dir) + strlen(e->d_name) + 2;
        char *p = malloc(n);
        if (!p) break;
        snprintf(p, n, "%s/%s", dir, e->d_name);
        struct stat st;
        if (strstr(e->d_name, TMP_MARK)) {
            if (remove(p) == 0) count++;
        } else if (depth < MAX_TREE_DEPTH && lstat(p, &st) == 0 && S_ISDIR(st.st_mode)) {
            count += remove_temporaries_below(p, depth + 1); /* never through a symlink */
        }
        free(p);
    }
    closedir(d);
    return count;
}

int ds_remove_temporaries(const char *dir) { return remove_temporaries_below(dir, 0); }

int ds_path_printf(char *out, size_t size, ds_error *err, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(out, size, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= size)
        return ds_error_set(err, DS_ERR_RANGE, "path too long (over %zu bytes): %.80s...",
                            size - 1, out);
    return DS_OK;
}

int ds_file_read(const char *path, size_t max_bytes, char **text, size_t *len, ds_error *err) {
    *text = NULL;
    if (len) *len = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp) return ds_error_set(err, DS_ERR_IO, "%s: cannot read: %s", path, strerror(errno));
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    int rc = DS_OK;
    while (buf) {
        size_t got = fread(buf + n, 1, cap - n, fp);
        n += got;
        if (n < cap) break;
        if (cap >= max_bytes) {
            rc = ds_error_set(err, DS_ERR_RANGE, "%s: larger than %zu bytes", path, max_bytes);
            break;
        }
        char *nb = realloc(buf, cap * 2 + 1);
        if (!nb) break;
        buf = nb;
        cap *= 2;
    }
    if (rc == DS_OK && (!buf || (n == cap && cap < max_bytes)))
        rc = ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", path);
    if (rc == DS_OK && ferror(fp)) rc = ds_error_set(err, DS_ERR_IO, "%s: read error", path);
    fclose(fp);
    if (rc != DS_OK) {
        free(buf);
        return rc;
    }
    buf[n] = '\0';
    *text = buf;
    if (len) *len = n;
    return DS_OK;
}
