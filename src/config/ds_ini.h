/* ds_ini: a strict INI reader that remembers where every entry came from.
 *
 * Syntax: `[section]` or `[scenario NAME]` headers (one or two words of
 * letters, digits, '_', '-', '.'), `key = value` lines, comments starting
 * with '#' or ';' on their own line or after whitespace at the end of a value,
 * values optionally "double-quoted" with \" and \\ as the only escapes.  The
 * file must be UTF-8 (a leading byte-order mark is skipped) without control
 * characters other than tab and CR LF line ends.  Every error is one line
 * "FILE:LINE: what is wrong", status DS_ERR_CONFIG (DS_ERR_IO when the file
 * cannot be read). */
#ifndef DS_INI_H
#define DS_INI_H

#include <stddef.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Configurations are hand-written; anything bigger is a wrong file. */
enum { DS_INI_MAX_BYTES = 1 << 20 };

typedef struct ds_ini_entry {
    const char *key;   /* never empty */
    const char *value; /* trimmed, comment removed, quotes removed and unescaped */
    int quoted;        /* the value was written as a "quoted string" */
    int line;          /* 1-based */
} ds_ini_entry;

typedef struct ds_ini_section {
    const char *name; /* first word of the header */
    const char *arg;  /* second word ("[scenario NAME]"), NULL if none */
    int line;
    int n_entries;
    const ds_ini_entry *entries; /* in file order */
} ds_ini_section;

typedef struct ds_ini {
    const char *name; /* file name used in messages */
    int n_sections;
    const ds_ini_section *sections; /* in file order, names unique */
    /* private */
    char *text_;
    ds_ini_section *sections_;
    ds_ini_entry *entries_;
} ds_ini;

/* Reads path (at most max_bytes).  On success *out is owned by the caller
 * (ds_ini_free); on failure *out is NULL. */
int ds_ini_load(const char *path, size_t max_bytes, ds_ini **out, ds_error *err);

/* Parses len bytes of text (need not be NUL-terminated); name is used in
 * messages and copied. */
int ds_ini_parse(const char *text, size_t len, const char *name, size_t max_bytes, ds_ini **out,
                 ds_error *err);

void ds_ini_free(ds_ini *ini);

#ifdef __cplusplus
}
#endif
#endif
