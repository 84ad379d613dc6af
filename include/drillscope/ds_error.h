/* ds_error: status codes and error messages shared by every module.
 *
 * Convention (after SUNDIALS' CV_* codes): 0 is success, > 0 is an
 * informational outcome (a run that stopped on purpose), < 0 is an error by
 * cause.  Functions that can fail take a ds_error * (may be NULL) and fill it
 * with one line of the form "file:line: what is wrong" or "subsystem: what is
 * wrong"; ds_status_name() names every code. */
#ifndef DS_ERROR_H
#define DS_ERROR_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_status {
    DS_OK = 0,
    /* informational: the simulation ended outside the model's domain */
    DS_STOP_BIT_BOUNCE = 1,        /* depth of cut became negative */
    DS_STOP_BACKWARD_ROTATION = 2, /* bit would rotate backwards */
    DS_STOP_NONFINITE = 3,         /* a state variable became NaN or infinite */
    DS_STOP_INTERRUPTED = 4,       /* the caller asked to stop (signal) */
    /* errors */
    DS_ERR_USAGE = -1,   /* bad command line */
    DS_ERR_CONFIG = -2,  /* bad configuration file or value */
    DS_ERR_RANGE = -3,   /* a value or request outside its allowed range */
    DS_ERR_NOMEM = -4,   /* allocation failed */
    DS_ERR_IO = -5,      /* reading or writing a file failed */
    DS_ERR_GL = -6,      /* the OpenGL/OSMesa context or a shader failed */
    DS_ERR_NUMERIC = -7, /* a numerical procedure failed (singular matrix ...) */
    DS_ERR_INTERNAL = -8 /* a bug: an invariant did not hold */
} ds_status;

enum { DS_ERROR_MESSAGE_MAX = 1024 };

typedef struct ds_error {
    int code;                           /* a ds_status value */
    char message[DS_ERROR_MESSAGE_MAX]; /* one line, no trailing newline */
} ds_error;

/* Names a status code ("DS_STOP_BIT_BOUNCE", ...); never NULL. */
const char *ds_status_name(int code);

/* Sets err (if not NULL) and returns code, so callers can write
 * `return ds_error_set(err, DS_ERR_IO, "%s: %s", path, strerror(errno));`. */
int ds_error_set(ds_error *err, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Clears err to DS_OK with an empty message. */
void ds_error_clear(ds_error *err);

#ifdef __cplusplus
}
#endif
#endif
