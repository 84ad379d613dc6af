/* ds_json_parse: a strict JSON reader (RFC 8259) into a read-only DOM.
 *
 * Strict means: exactly one value (any type) with only whitespace around
 * it; no comments, trailing commas, leading zeros, NaN/Infinity, single
 * quotes, raw control characters in strings, invalid UTF-8, lone surrogate
 * escapes, byte-order mark or duplicate member names.  Numbers are IEEE
 * doubles (a number too large for one is an error; one too small rounds to
 * zero).  Objects keep their members in document order.  Nesting is
 * limited (max_depth), and the parser never recurses deeper than that, so
 * any input gives a DOM or one error line "NAME:LINE:COLUMN: what is wrong"
 * (columns count characters, from 1), status DS_ERR_CONFIG; DS_ERR_IO when
 * a file cannot be read, DS_ERR_NOMEM.  The DOM takes at most about 60
 * bytes per input byte.
 *
 * The writer is ds_json.h; the two share nothing but the format. */
#ifndef DS_JSON_PARSE_H
#define DS_JSON_PARSE_H

#include <stddef.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { DS_JDOC_DEFAULT_DEPTH = 64 };

typedef enum ds_jdoc_type {
    DS_JDOC_NULL = 0,
    DS_JDOC_BOOL,
    DS_JDOC_NUMBER,
    DS_JDOC_STRING,
    DS_JDOC_ARRAY,
    DS_JDOC_OBJECT
} ds_jdoc_type;

typedef struct ds_jdoc_value ds_jdoc_value;
struct ds_jdoc_value {
    ds_jdoc_type type;
    int line, column;           /* where the value starts, both from 1 */
    int boolean;                /* DS_JDOC_BOOL: 0 or 1 */
    double number;              /* DS_JDOC_NUMBER */
    const char *string;         /* DS_JDOC_STRING: UTF-8, NUL-terminated; may hold
                                 * NULs of its own (\u0000): length counts bytes */
    size_t length;              /* string bytes; array items; object members */
    const ds_jdoc_value *items; /* ARRAY and OBJECT: length values */
    const ds_jdoc_value *keys;  /* OBJECT: length member names (strings), in order */
};

/* A parsed document: the root and the memory behind every value. */
typedef struct ds_jdoc {
    const ds_jdoc_value *root;
    const char *name; /* the name used in messages (owned by the document) */
    void *arena_;     /* private */
} ds_jdoc;

/* Parses len bytes (need not be NUL-terminated).  name appears in error
 * messages and is copied; max_depth <= 0 means DS_JDOC_DEFAULT_DEPTH.  On
 * success *out is owned by the caller (ds_jdoc_free), on failure NULL. */
int ds_jdoc_parse(const char *text, size_t len, const char *name, int max_depth, ds_jdoc **out,
                  ds_error *err);

/* Reads path (DS_ERR_RANGE above max_bytes) and parses it, naming it path. */
int ds_jdoc_load(const char *path, size_t max_bytes, int max_depth, ds_jdoc **out, ds_error *err);

void ds_jdoc_free(ds_jdoc *doc);

/* The member called key (NUL-terminated) of an object, or NULL (also when v
 * is not an object). */
const ds_jdoc_value *ds_jdoc_member(const ds_jdoc_value *v, const char *key);

/* "null", "boolean", "number", "string", "array", "object". */
const char *ds_jdoc_type_name(ds_jdoc_type t);

#ifdef __cplusplus
}
#endif
#endif
