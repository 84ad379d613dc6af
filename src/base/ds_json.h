/* ds_json: a small streaming JSON writer (objects, arrays, numbers in the
 * shortest form that reads back as the same double, escaped strings).  The
 * output is always valid JSON: non-finite numbers become null, and a byte
 * that is not part of valid UTF-8 (a stray 0xFF, a truncated or overlong
 * sequence, a UTF-16 surrogate) becomes U+FFFD, written \ufffd, one per
 * invalid byte. */
#ifndef DS_JSON_H
#define DS_JSON_H

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

enum { DS_JSON_MAX_DEPTH = 32 };

typedef struct ds_json {
    FILE *fp;
    int depth;
    int count[DS_JSON_MAX_DEPTH]; /* members written at each level */
} ds_json;

void ds_json_init(ds_json *j, FILE *fp);
/* key is the member name inside an object, NULL inside an array or at top */
void ds_json_begin_object(ds_json *j, const char *key);
void ds_json_end_object(ds_json *j);
void ds_json_begin_array(ds_json *j, const char *key);
void ds_json_end_array(ds_json *j);
void ds_json_number(ds_json *j, const char *key, double v);
/* v with at most `digits` significant digits (the shortest that reads back
 * as v when there is one): for values converted from SI back into the unit
 * a user gave them in, whose last bits are conversion noise (20 ft/hr, not
 * 20.000000000000004). */
void ds_json_number_digits(ds_json *j, const char *key, double v, int digits);
void ds_json_integer(ds_json *j, const char *key, long long v);
void ds_json_string(ds_json *j, const char *key, const char *s);
void ds_json_bool(ds_json *j, const char *key, int v);
/* Writes s as a JSON string literal (quotes included) to fp. */
void ds_json_write_string(FILE *fp, const char *s);
/* Writes v with `decimals` digits after the point ("%.*f"), or null when v
 * is not finite: for hand-laid members such as one-line objects. */
void ds_json_write_fixed(FILE *fp, double v, int decimals);

#ifdef __cplusplus
}
#endif
#endif
