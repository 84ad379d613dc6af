/* ds_test_files: what the end-to-end tests do with files and commands. */
#ifndef DS_TEST_FILES_H
#define DS_TEST_FILES_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

/* The whole file, NUL-terminated (the caller frees), or NULL; *len (may be
 * NULL) its size.  Plain stdio: the black-box tests link no drillscope code. */
static inline char *ds_test_slurp(const char *path, size_t *len) {
    if (len) *len = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        n += fread(buf + n, 1, cap - n, fp);
        if (n < cap) break;
        char *bigger = realloc(buf, 2 * cap + 1);
        if (!bigger) {
            free(buf);
            buf = NULL;
            break;
        }
        buf = bigger;
        cap *= 2;
    }
    fclose(fp);
    if (!buf) return NULL;
    buf[n] = '\0';
    if (len) *len = n;
    return buf;
}

/* system(cmd): its exit status (-1 when it did not exit), said when not 0. */
static inline int ds_test_run(const char *cmd) {
    int st = system(cmd);
    int rc = st != -1 && WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    if (rc != 0) fprintf(stderr, "(exit %d): %s\n", rc, cmd);
    return rc;
}

/* 1 when both files exist and hold the same bytes up to the first `stop`
 * in each (NULL: the whole files). */
static inline int ds_test_same_until(const char *a, const char *b, const char *stop) {
    size_t la = 0, lb = 0;
    char *x = ds_test_slurp(a, &la), *y = ds_test_slurp(b, &lb);
    char *ex = x && stop ? strstr(x, stop) : NULL, *ey = y && stop ? strstr(y, stop) : NULL;
    if (ex) la = (size_t)(ex - x);
    if (ey) lb = (size_t)(ey - y);
    int same = x && y && la == lb && memcmp(x, y, la) == 0;
    if (!same) fprintf(stderr, "differ: %s %s\n", a, b);
    free(x);
    free(y);
    return same;
}

/* 1 when both files exist and hold the same bytes. */
static inline int ds_test_same_file(const char *a, const char *b) {
    return ds_test_same_until(a, b, NULL);
}

#endif
