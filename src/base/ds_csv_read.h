/* ds_csv_read: a CSV reader for comparing tables of numbers (RFC 4180).
 *
 * A header row of names, then rows of fields, each row as wide as the
 * header; fields may be "double-quoted" (with "" for a quote, and commas or
 * line breaks inside); lines end in LF or CR LF.  Every field is kept as
 * text, and also as a number when the whole field is a decimal number
 * ("12", "-3.5", "1e-9"); an empty field is EMPTY (the writer's NaN).
 * Errors are one line "NAME:LINE: what is wrong", DS_ERR_CONFIG (DS_ERR_IO
 * when the file cannot be read, DS_ERR_RANGE when it is over max_bytes).
 * The writer is ds_csv.h. */
#ifndef DS_CSV_READ_H
#define DS_CSV_READ_H

#include <stddef.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_csv_cell_kind {
    DS_CSV_EMPTY = 0, /* "" */
    DS_CSV_NUMBER,    /* a finite decimal number */
    DS_CSV_TEXT       /* anything else ("ok", "axial stick") */
} ds_csv_cell_kind;

typedef struct ds_csv_cell {
    ds_csv_cell_kind kind;
    double number;    /* DS_CSV_NUMBER */
    const char *text; /* the field, unquoted; never NULL */
} ds_csv_cell;

typedef struct ds_csv_table {
    const char *name;          /* used in messages */
    int columns;               /* header fields, >= 1 */
    size_t rows;               /* data rows (the header not counted) */
    const char *const *header; /* columns names */
    const ds_csv_cell *cells;  /* rows * columns, row after row */
    const int *row_line;       /* the line each data row starts on */
    void *memory_;             /* private */
} ds_csv_table;

/* Parses len bytes (need not be NUL-terminated).  On success *out is owned
 * by the caller (ds_csv_read_free); on failure it is NULL. */
int ds_csv_read_parse(const char *text, size_t len, const char *name, ds_csv_table **out,
                      ds_error *err);
/* Reads path (at most max_bytes) and parses it, naming it path. */
int ds_csv_read_load(const char *path, size_t max_bytes, ds_csv_table **out, ds_error *err);
void ds_csv_read_free(ds_csv_table *t);

/* The cell at (row, column), both from 0; NULL outside the table. */
const ds_csv_cell *ds_csv_read_cell(const ds_csv_table *t, size_t row, int column);

#ifdef __cplusplus
}
#endif
#endif
