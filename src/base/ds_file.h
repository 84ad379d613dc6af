/* ds_file: safe output files, strict input files, directories.
 *
 * Outputs.  A regular file (or a name that does not exist yet) is written to
 * a temporary beside it and renamed into place on success, so an
 * interrupted or failed run never leaves a truncated file under the final
 * name.  The temporary is `.NAME.tmp-drillscope-PID-START-HOST-RANDOM` in
 * the destination directory, created with O_CREAT|O_EXCL|O_NOFOLLOW (a file
 * or link planted there is never followed nor reused): PID and START (the
 * process's start time, /proc/PID/stat field 22) and HOST (a hash of the
 * host name) say whose it is, RANDOM makes it unpredictable.  A symbolic
 * link at the final name is replaced by the new file; its target is never
 * written (unless it is a character device or a FIFO, below).
 *
 * Character devices (/dev/null, a terminal), FIFOs and "-" (standard
 * output) are written through, never replaced; any other kind of file
 * (directory, socket, block device) is refused with DS_ERR_USAGE.
 *
 * Inputs.  ds_file_read opens without blocking and reads only regular
 * files, at most max_bytes: a FIFO, a device or a directory given as input
 * is refused at once. */
#ifndef DS_FILE_H
#define DS_FILE_H

#include <stdio.h>
#include <sys/stat.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_afile_kind {
    DS_AFILE_ATOMIC = 0, /* temporary, then rename */
    DS_AFILE_DEVICE,     /* a character device or FIFO, written in place */
    DS_AFILE_STDOUT      /* "-": standard output (flushed, never closed) */
} ds_afile_kind;

typedef struct ds_afile {
    FILE *fp;       /* write here */
    char *path;     /* final name (owned) */
    char *tmp_path; /* temporary name (owned; NULL unless DS_AFILE_ATOMIC) */
    ds_afile_kind kind;
} ds_afile;

/* Opens path for writing as described above.  DS_ERR_IO "path: reason",
 * DS_ERR_USAGE for an empty path or one that names a directory, socket or
 * block device. */
int ds_afile_open(ds_afile *f, const char *path, ds_error *err);
/* Flushes and closes (stdout: flushes only), checks for write errors and
 * renames into place; on any failure removes the temporary and returns
 * DS_ERR_IO.  Frees f's strings either way. */
int ds_afile_commit(ds_afile *f, ds_error *err);
/* Closes and removes the temporary; safe to call on a failed/closed file. */
void ds_afile_abort(ds_afile *f);

/* Reads a whole regular file (at most max_bytes) into a NUL-terminated
 * buffer owned by the caller (free()).  DS_ERR_IO "path: reason" (also for
 * a FIFO, device or directory: "not a regular file"), DS_ERR_RANGE if larger
 * than max_bytes, DS_ERR_NOMEM. */
int ds_file_read(const char *path, size_t max_bytes, char **text, size_t *len, ds_error *err);

/* snprintf for paths: DS_ERR_RANGE ("path too long") instead of a silently
 * truncated name. */
int ds_path_printf(char *out, size_t size, ds_error *err, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* 1 if s is NULL, empty or only white space (never a usable path). */
int ds_path_blank(const char *s);

/* mkdir -p; DS_ERR_IO naming the component that could not be created. */
int ds_mkdir_p(const char *dir, ds_error *err);

/* mkdir -p base (links followed: base is the user's choice), then each
 * component of sub below it, each of which must be a real directory, not a
 * symbolic link: a program's own subdirectories (DIR/parts, DIR/frames/NAME)
 * never lead out of DIR.  DS_ERR_IO naming the component. */
int ds_mkdir_below(const char *base, const char *sub, ds_error *err);

/* Calls visit for every entry below dir but . and .., with its path, its
 * name and its lstat (a symbolic link is never followed), depth 0 for
 * dir's own entries; descends into a directory for which visit returns 1,
 * up to max_depth levels, and then calls leave (may be NULL) with it.
 * Entries lstat cannot read are skipped. */
void ds_dir_walk(const char *dir, int max_depth,
                 int (*visit)(const char *path, const char *name, const struct stat *st, int depth,
                              void *user),
                 void (*leave)(const char *path, void *user), void *user);

/* Depth for ds_remove_temporaries: dir alone, or its tree. */
enum { DS_TEMP_DIR_ONLY = 0, DS_TEMP_TREE = 8 };

/* Removes the temporaries (see above) in dir and, to max_depth levels, its
 * subdirectories (never through a symbolic link) that belong to this
 * process or whose owner is provably gone: on this host, its PID is not
 * running or runs with another start time.  Another live run's temporaries,
 * and those of other hosts, are left alone.  Returns the count removed. */
int ds_remove_temporaries(const char *dir, int max_depth);

#ifdef __cplusplus
}
#endif
#endif
