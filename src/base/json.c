/* ds_json: indentation, commas and escaping for the JSON writer. */
#include "ds_json.h"
#include "ds_utf8.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void ds_json_init(ds_json *j, FILE *fp) {
    j->fp = fp;
    j->depth = 0;
    j->count[0] = 0;
}

static void member(ds_json *j, const char *key) {
    if (j->depth > 0) {
        fputs(j->count[j->depth] ? ",\n" : "\n", j->fp);
        for (int i = 0; i < j->depth; i++) fputs("  ", j->fp);
    }
    j->count[j->depth]++;
    if (key) {
        ds_json_write_string(j->fp, key);
        fputs(": ", j->fp);
    }
}

static void open_level(ds_json *j, const char *key, char bracket) {
    member(j, key);
    fputc(bracket, j->fp);
    if (j->depth + 1 < DS_JSON_MAX_DEPTH) j->depth++;
    j->count[j->depth] = 0;
}

static void close_level(ds_json *j, char bracket) {
    int had = j->count[j->depth];
    if (j->depth > 0) j->depth--;
    if (had) {
        fputc('\n', j->fp);
        for (int i = 0; i < j->depth; i++) fputs("  ", j->fp);
    }
    fputc(bracket, j->fp);
    if (j->depth == 0) fputc('\n', j->fp);
}

void ds_json_begin_object(ds_json *j, const char *key) { open_level(j, key, '{'); }
void ds_json_end_object(ds_json *j) { close_level(j, '}'); }
void ds_json_begin_array(ds_json *j, const char *key) { open_level(j, key, '['); }
void ds_json_end_array(ds_json *j) { close_level(j, ']'); }

/* The fewest significant digits that read back as v (rounded first to
 * max_digits), written as a reader expects: fixed notation for
 * exponents -4 to 15 (50, 0.005, 20.5), scientific beyond (1e-07). */
static void write_number(FILE *fp, double v, int max_digits) {
    if (!isfinite(v)) {
        fputs("null", fp);
        return;
    }
    char buf[48];
    if (max_digits < 17) { /* round to max_digits first: drop the noise below them */
        snprintf(buf, sizeof buf, "%.*e", max_digits - 1, v);
        v = strtod(buf, NULL);
    }
    int digits = 1;
    for (; digits < 17; digits++) {
        snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
        if (strtod(buf, NULL) == v) break;
    }
    snprintf(buf, sizeof buf, "%.*e", digits - 1, v);
    const int exponent = atoi(strchr(buf, 'e') + 1);
    if (exponent >= -4 && exponent < 16) {
        const int decimals = digits - 1 - exponent;
        fprintf(fp, "%.*f", decimals > 0 ? decimals : 0, v);
    } else {
        fputs(buf, fp);
    }
}

void ds_json_number(ds_json *j, const char *key, double v) {
    member(j, key);
    write_number(j->fp, v, 17);
}

void ds_json_number_digits(ds_json *j, const char *key, double v, int digits) {
    member(j, key);
    write_number(j->fp, v, digits < 1 ? 1 : (digits > 17 ? 17 : digits));
}

void ds_json_integer(ds_json *j, const char *key, long long v) {
    member(j, key);
    fprintf(j->fp, "%lld", v);
}

void ds_json_string(ds_json *j, const char *key, const char *s) {
    member(j, key);
    ds_json_write_string(j->fp, s);
}

void ds_json_bool(ds_json *j, const char *key, int v) {
    member(j, key);
    fputs(v ? "true" : "false", j->fp);
}

void ds_json_write_string(FILE *fp, const char *s) {
    fputc('"', fp);
    for (const unsigned char *p = (const unsigned char *)s; *p;) {
        switch (*p) {
        case '"': fputs("\\\"", fp); break;
        case '\\': fputs("\\\\", fp); break;
        case '\n': fputs("\\n", fp); break;
        case '\t': fputs("\\t", fp); break;
        case '\r': fputs("\\r", fp); break;
        default:
            if (*p < 0x20) {
                fprintf(fp, "\\u%04x", *p);
            } else {
                size_t n = ds_utf8_length(p, 4); /* NUL-terminated: 4 is safe */
                if (n == 0) {
                    fputs("\\ufffd", fp);
                    n = 1;
                } else {
                    fwrite(p, 1, n, fp);
                }
                p += n;
                continue;
            }
        }
        p++;
    }
    fputc('"', fp);
}

void ds_json_write_fixed(FILE *fp, double v, int decimals) {
    if (isfinite(v))
        fprintf(fp, "%.*f", decimals, v);
    else
        fputs("null", fp);
}
