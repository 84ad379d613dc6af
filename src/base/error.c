/* ds_error: status names and message formatting. */
#include "drillscope/ds_error.h"

#include <stdarg.h>
#include <stdio.h>

const char *ds_status_name(int code) {
    switch (code) {
    case DS_OK: return "DS_OK";
    case DS_STOP_BIT_BOUNCE: return "DS_STOP_BIT_BOUNCE";
    case DS_STOP_BACKWARD_ROTATION: return "DS_STOP_BACKWARD_ROTATION";
    case DS_STOP_NONFINITE: return "DS_STOP_NONFINITE";
    case DS_STOP_INTERRUPTED: return "DS_STOP_INTERRUPTED";
    case DS_ERR_USAGE: return "DS_ERR_USAGE";
    case DS_ERR_CONFIG: return "DS_ERR_CONFIG";
    case DS_ERR_RANGE: return "DS_ERR_RANGE";
    case DS_ERR_NOMEM: return "DS_ERR_NOMEM";
    case DS_ERR_IO: return "DS_ERR_IO";
    case DS_ERR_GL: return "DS_ERR_GL";
    case DS_ERR_NUMERIC: return "DS_ERR_NUMERIC";
    case DS_ERR_INTERNAL: return "DS_ERR_INTERNAL";
    default: return "DS_UNKNOWN_STATUS";
    }
}

int ds_error_set(ds_error *err, int code, const char *fmt, ...) {
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

void ds_error_clear(ds_error *err) {
    if (err) {
        err->code = DS_OK;
        err->message[0] = '\0';
    }
}
