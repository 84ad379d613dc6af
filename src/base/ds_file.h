/* ds_file: atomic output files and directories.
 *
 * Every output (PNG, CSV, JSON, HTML) is written to a temporary name beside
 * its destination and renamed into place on success, so an interrupted or
 * failed run never leaves a truncated file under the final name. */
#ifndef DS_FILE_H
#define DS_FILE_H

#include <stdio.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_afile {
    FILE *fp;          /* write here */
    char *path;        /* final name (owned) */
    char *tmp_path;    /* temporary name (owned) */
} ds_afile;

/* Opens a temporary file beside path.  DS_ERR_IO with "path: reason". */
int ds_afile_open(ds_afile *f, const char *path, ds_error *err);
/* Flushes, closes and renames into place; on any failure removes the
 * temporary and returns DS_ERR_IO.  Frees f's strings either way. */
int ds_afile_commit(ds_afile *f, ds_error *err);
/* Closes and removes the temporary; safe to call on a failed/closed file. */
void ds_afile_abort(ds_afile *f);

/* Reads a whole file (at most max_bytes) into a NUL-terminated buffer owned
 * by the caller (free()).  DS_ERR_IO "path: reason", DS_ERR_RANGE if larger
 * than max_bytes, DS_ERR_NOMEM. */
int ds_file_read(const char *path, size_t max_bytes, char **text, size_t *len, ds_error *err);

/* snprintf for paths: DS_ERR_RANGE ("path too long") instead of a silently
 * truncated name. */
int ds_path_printf(char *out, size_t size, ds_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* mkdir -p; DS_ERR_IO naming the component that could not be created. */
int ds_mkdir_p(const char *dir, ds_error *err);

/* Removes every leftover temporary (*.tmp-drillscope-*) in dir and its
 * subdirectories; returns the count. */
int ds_remove_temporaries(const char *dir);

#ifdef __cplusplus
}
#endif
#endif
