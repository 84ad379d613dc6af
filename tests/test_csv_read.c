/* ds_csv_read: the project's own CSVs (header, numbers, empty cells, a text
 * last column) read back exactly; RFC 4180 quoting; what is not a number
 * stays text; malformed files give NAME:LINE and a reason. */
#include <stdlib.h>
#include <string.h>

#include "ds_csv.h"
#include "ds_csv_read.h"
#include "ds_test.h"

static ds_csv_table *parse(const char *text) {
    ds_csv_table *t;
    ds_error err;
    if (ds_csv_read_parse(text, strlen(text), "t.csv", &t, &err) != DS_OK) {
        fprintf(stderr, "unexpected error: %s\n", err.message);
        return NULL;
    }
    return t;
}

static int rejects(const char *text, size_t len, const char *message) {
    ds_csv_table *t = (ds_csv_table *)1;
    ds_error err;
    int rc = ds_csv_read_parse(text, len, "t.csv", &t, &err);
    if (rc != DS_ERR_CONFIG || t != NULL || strcmp(err.message, message) != 0) {
        fprintf(stderr, "  input   %.60s\n  got     %d %s\n  expect  %s\n", text, rc,
                rc ? err.message : "(accepted)", message);
        if (rc == DS_OK) ds_csv_read_free(t);
        return 0;
    }
    return 1;
}
#define REJECTS(text, message) CHECK(rejects(text, strlen(text), message))

/* A file from the project's writer reads back as written. */
static void reads_the_writer(const char *dir) {
    char path[512];
    snprintf(path, sizeof path, "%s/test_csv_read.csv", dir);
    static const char *const header[] = {"t [s]", "W [kN]", "regime"};
    ds_csv csv;
    ds_error err;
    CHECK(ds_csv_open(&csv, path, header, 3, &err) == DS_OK);
    const double rows[3][2] = {{0, 80.82432}, {0.01, 1.0 / 3.0}, {0.02, 0.0 / 0.0}};
    const char *regime[3] = {"drilling", "axial stick", "ok"};
    for (int i = 0; i < 3; i++) ds_csv_row(&csv, rows[i], regime[i]);
    CHECK(ds_csv_close(&csv, &err) == DS_OK);
    ds_csv_table *t;
    CHECK(ds_csv_read_load(path, 1 << 20, &t, &err) == DS_OK);
    if (!t) return;
    CHECK(t->columns == 3 && t->rows == 3);
    CHECK(strcmp(t->header[0], "t [s]") == 0 && strcmp(t->header[2], "regime") == 0);
    CHECK(ds_csv_read_cell(t, 0, 1)->kind == DS_CSV_NUMBER);
    CHECK(ds_csv_read_cell(t, 0, 1)->number == 80.82432);
    CHECK_NEAR(ds_csv_read_cell(t, 1, 1)->number, 1.0 / 3.0, 1e-10); /* 10 digits written */
    CHECK(ds_csv_read_cell(t, 2, 1)->kind == DS_CSV_EMPTY);          /* NaN */
    CHECK(ds_csv_read_cell(t, 1, 2)->kind == DS_CSV_TEXT);
    CHECK(strcmp(ds_csv_read_cell(t, 1, 2)->text, "axial stick") == 0);
    CHECK(t->row_line[0] == 2 && t->row_line[2] == 4);
    CHECK(ds_csv_read_cell(t, 3, 0) == NULL && ds_csv_read_cell(t, 0, 3) == NULL);
    CHECK(strcmp(t->name, path) == 0);
    ds_csv_read_free(t);
    remove(path);
    CHECK(ds_csv_read_load(path, 1 << 20, &t, &err) == DS_ERR_IO && t == NULL);
}

static void fields(void) {
    ds_csv_table *t = parse("a,\"b,c\",d\r\n"
                            "1,\"say \"\"hi\"\"\",\"two\nlines\"\r\n"
                            "+1.5e3,-0,.5\n"
                            "1e,0x10,inf\n"
                            "nan, 1,\"\"\n"
                            "\n\n");
    CHECK(t != NULL);
    if (!t) return;
    CHECK(t->columns == 3 && t->rows == 4);
    CHECK(strcmp(t->header[1], "b,c") == 0);
    CHECK(strcmp(ds_csv_read_cell(t, 0, 1)->text, "say \"hi\"") == 0);
    CHECK(strcmp(ds_csv_read_cell(t, 0, 2)->text, "two\nlines") == 0);
    CHECK(t->row_line[1] == 4); /* the quoted line break counted */
    CHECK(ds_csv_read_cell(t, 1, 0)->number == 1500 &&
          ds_csv_read_cell(t, 1, 0)->kind == DS_CSV_NUMBER);
    CHECK(ds_csv_read_cell(t, 1, 1)->kind == DS_CSV_NUMBER &&
          ds_csv_read_cell(t, 1, 1)->number == 0);
    CHECK(ds_csv_read_cell(t, 1, 2)->number == 0.5);
    /* not decimal numbers: text */
    for (int c = 0; c < 3; c++) CHECK(ds_csv_read_cell(t, 2, c)->kind == DS_CSV_TEXT);
    CHECK(ds_csv_read_cell(t, 3, 0)->kind == DS_CSV_TEXT);
    CHECK(ds_csv_read_cell(t, 3, 1)->kind == DS_CSV_TEXT); /* " 1": no spaces in numbers */
    CHECK(ds_csv_read_cell(t, 3, 2)->kind == DS_CSV_EMPTY);
    ds_csv_read_free(t);

    t = parse("only");
    CHECK(t && t->columns == 1 && t->rows == 0);
    ds_csv_read_free(t);
    /* one column: an empty line inside is an empty cell */
    t = parse("x\n1\n\n3");
    CHECK(t && t->rows == 3 && ds_csv_read_cell(t, 1, 0)->kind == DS_CSV_EMPTY &&
          ds_csv_read_cell(t, 2, 0)->number == 3);
    ds_csv_read_free(t);
}

static void rejected(void) {
    REJECTS("", "t.csv:1: empty file: expected a header row");
    REJECTS("\n\n", "t.csv:1: empty file: expected a header row");
    REJECTS("a,b\n1,2\n3\n", "t.csv:3: 1 field, but the header (line 1) has 2");
    REJECTS("a,b\n1,2,3\n", "t.csv:2: 3 fields, but the header (line 1) has 2");
    REJECTS("a,b\n1,\"2\n", "t.csv:2: unterminated quoted field: add the closing '\"'");
    REJECTS("a,b\n1,\"2\"x\n", "t.csv:2: unexpected 'x' after a closing quote: a quoted field "
                               "ends at ',' or the end of the line");
    REJECTS("a,b\n1,2\"3\n", "t.csv:2: '\"' inside an unquoted field: quote the whole field and "
                             "double the quote");
    REJECTS("a,b\r1,2\n", "t.csv:1: carriage return without a line feed: lines end in LF or CR LF");
    CHECK(rejects("a,b\n1,\0\n", 8, "t.csv:2: NUL byte: this looks like a binary file, not a CSV"));
}

int main(void) {
    const char *dir = getenv("DS_BINARY_DIR");
    reads_the_writer(dir ? dir : ".");
    fields();
    rejected();
    return ds_test_finish();
}
