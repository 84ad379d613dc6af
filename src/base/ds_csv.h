/* ds_csv: CSV files of numbers with a header line of names and units,
 * written atomically (ds_afile).  Numbers print with 10 significant digits
 * (enough for any plot, stable across runs); NaN prints as an empty field. */
#ifndef DS_CSV_H
#define DS_CSV_H

#include "drillscope/ds_error.h"
#include "ds_file.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_csv {
    ds_afile file;
    int columns;
} ds_csv;

/* Opens path and writes the header ("t [s],WOB [kN],..."). */
int ds_csv_open(ds_csv *csv, const char *path, const char *const *header, int columns,
                ds_error *err);
/* One row: `columns` numbers, or columns-1 numbers then the text `last`
 * when last is not NULL (e.g. a regime name). */
void ds_csv_row(ds_csv *csv, const double *values, const char *last);
/* Renames into place; DS_ERR_IO if anything failed. */
int ds_csv_close(ds_csv *csv, ds_error *err);
void ds_csv_abort(ds_csv *csv);

#ifdef __cplusplus
}
#endif
#endif
