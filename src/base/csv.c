/* ds_csv: header + numeric rows through an atomic file. */
#include "ds_csv.h"

#include <math.h>
#include <string.h>

/* RFC 4180: a field with a comma, quote or line break is quoted, with its
 * quotes doubled, so any label survives. */
static void put_field(FILE *fp, const char *s) {
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, fp);
        return;
    }
    fputc('"', fp);
    for (; *s; s++) {
        if (*s == '"') fputc('"', fp);
        fputc(*s, fp);
    }
    fputc('"', fp);
}

int ds_csv_open(ds_csv *csv, const char *path, const char *const *header, int columns,
                ds_error *err) {
    csv->columns = columns;
    int rc = ds_afile_open(&csv->file, path, err);
    if (rc != DS_OK) return rc;
    for (int i = 0; i < columns; i++) {
        if (i) fputc(',', csv->file.fp);
        put_field(csv->file.fp, header[i]);
    }
    fputc('\n', csv->file.fp);
    return DS_OK;
}

void ds_csv_row(ds_csv *csv, const double *values, const char *last) {
    FILE *fp = csv->file.fp;
    const int numbers = last ? csv->columns - 1 : csv->columns;
    for (int i = 0; i < numbers; i++) {
        if (i) fputc(',', fp);
        if (isfinite(values[i])) fprintf(fp, "%.10g", values[i]);
    }
    if (last) {
        if (numbers) fputc(',', fp);
        put_field(fp, last);
    }
    fputc('\n', fp);
}

int ds_csv_close(ds_csv *csv, ds_error *err) { return ds_afile_commit(&csv->file, err); }

void ds_csv_abort(ds_csv *csv) { ds_afile_abort(&csv->file); }
