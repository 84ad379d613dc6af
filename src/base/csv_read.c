/* ds_csv_read: fields are unquoted in place in one copy of the text (an
 * unquoted field never grows), so a table is four blocks: the text, the
 * cells, the header pointers and the row lines. */
#include "ds_csv_read.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ds_file.h"

typedef struct table_memory {
    char *text;
    ds_csv_cell *cells;
    const char **header;
    int *row_line;
} table_memory;

typedef struct reader {
    const char *name;
    char *src, *end; /* the copy; fields are written back into it */
    char *dst;
    int line;
    ds_csv_cell *cells;
    size_t n_cells, cap_cells;
    int *row_line;
    size_t n_rows, cap_rows; /* records, the header included */
    ds_error *err;
} reader;

static int binary(reader *r) {
    return ds_error_set(r->err, DS_ERR_CONFIG,
                        "%s:%d: NUL byte: this looks like a binary file, not a CSV", r->name,
                        r->line);
}

static int grow(void **array, size_t *cap, size_t need, size_t elem) {
    if (need <= *cap) return 0;
    size_t cap2 = *cap ? *cap * 2 : 256;
    while (cap2 < need) cap2 *= 2;
    void *p = realloc(*array, cap2 * elem);
    if (!p) return -1;
    *array = p;
    *cap = cap2;
    return 0;
}

/* The whole field is a decimal number: [+-] digits [. digits] [e [+-] digits],
 * with at least one digit before the exponent.  No hex, inf or nan, which
 * strtod would also take. */
static int is_decimal(const char *s) {
    const char *p = s;
    if (*p == '+' || *p == '-') p++;
    int digits = 0;
    while (*p >= '0' && *p <= '9') p++, digits++;
    if (*p == '.') {
        p++;
        while (*p >= '0' && *p <= '9') p++, digits++;
    }
    if (!digits) return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '+' || *p == '-') p++;
        if (!(*p >= '0' && *p <= '9')) return 0;
        while (*p >= '0' && *p <= '9') p++;
    }
    return *p == '\0';
}

static void classify(ds_csv_cell *c) {
    if (c->text[0] == '\0') {
        c->kind = DS_CSV_EMPTY;
        return;
    }
    if (is_decimal(c->text)) {
        double x = strtod(c->text, NULL);
        if (isfinite(x)) {
            c->kind = DS_CSV_NUMBER;
            c->number = x;
            return;
        }
    }
    c->kind = DS_CSV_TEXT;
}

/* One field starting at r->src; leaves r->src on the separator and says
 * which it was (',', '\n', '\r', or '\0' at the end): the terminator written
 * after the field may have overwritten it. */
static int read_field(reader *r, ds_csv_cell *cell, char *separator) {
    char *out = r->dst;
    if (r->src < r->end && *r->src == '"') {
        int open_line = r->line;
        r->src++;
        for (;;) {
            if (r->src >= r->end)
                return ds_error_set(r->err, DS_ERR_CONFIG,
                                    "%s:%d: unterminated quoted field: add the closing '\"'",
                                    r->name, open_line);
            char c = *r->src++;
            if (c == '\0') return binary(r);
            if (c == '"') {
                if (r->src < r->end && *r->src == '"') {
                    r->src++;
                    *r->dst++ = '"';
                    continue;
                }
                break;
            }
            if (c == '\n') r->line++;
            *r->dst++ = c;
        }
        if (r->src < r->end && *r->src != ',' && *r->src != '\n' && *r->src != '\r')
            return ds_error_set(r->err, DS_ERR_CONFIG,
                                "%s:%d: unexpected '%c' after a closing quote: a quoted field "
                                "ends at ',' or the end of the line",
                                r->name, r->line, *r->src);
    } else {
        while (r->src < r->end && *r->src != ',' && *r->src != '\n' && *r->src != '\r') {
            if (*r->src == '"')
                return ds_error_set(r->err, DS_ERR_CONFIG,
                                    "%s:%d: '\"' inside an unquoted field: quote the whole field "
                                    "and double the quote",
                                    r->name, r->line);
            if (*r->src == '\0') return binary(r);
            *r->dst++ = *r->src++;
        }
    }
    /* the separator has been looked at; the terminator may now overwrite it */
    char sep = r->src < r->end ? *r->src : '\0';
    *r->dst++ = '\0';
    if (sep == '\r' && !(r->src + 1 < r->end && r->src[1] == '\n'))
        return ds_error_set(r->err, DS_ERR_CONFIG,
                            "%s:%d: carriage return without a line feed: lines end in LF or CR LF",
                            r->name, r->line);
    *cell = (ds_csv_cell){.kind = DS_CSV_TEXT, .text = out};
    classify(cell);
    *separator = sep;
    return DS_OK;
}

static int no_memory(reader *r) {
    return ds_error_set(r->err, DS_ERR_NOMEM, "%s: out of memory", r->name);
}

static int read_records(reader *r, int *columns) {
    *columns = 0;
    /* blank lines at the very end close the table; elsewhere they are rows */
    const char *content_end = r->end;
    while (content_end > r->src && (content_end[-1] == '\n' || content_end[-1] == '\r'))
        content_end--;
    while (r->src < content_end) {
        int line = r->line, fields = 0;
        for (;;) {
            if (grow((void **)&r->cells, &r->cap_cells, r->n_cells + 1, sizeof *r->cells))
                return no_memory(r);
            char sep = '\0';
            int rc = read_field(r, &r->cells[r->n_cells], &sep);
            if (rc != DS_OK) return rc;
            r->n_cells++;
            fields++;
            if (sep == '\0') break;
            if (sep == ',') {
                r->src++;
                continue;
            }
            r->src += sep == '\r' ? 2 : 1; /* CR LF checked by read_field */
            r->line++;
            break;
        }
        if (*columns == 0) {
            *columns = fields;
        } else if (fields != *columns) {
            return ds_error_set(r->err, DS_ERR_CONFIG,
                                "%s:%d: %d field%s, but the header (line 1) has %d", r->name, line,
                                fields, fields == 1 ? "" : "s", *columns);
        }
        if (grow((void **)&r->row_line, &r->cap_rows, r->n_rows + 1, sizeof *r->row_line))
            return no_memory(r);
        r->row_line[r->n_rows++] = line;
    }
    if (*columns == 0)
        return ds_error_set(r->err, DS_ERR_CONFIG, "%s:1: empty file: expected a header row",
                            r->name);
    return DS_OK;
}

int ds_csv_read_parse(const char *text, size_t len, const char *name, ds_csv_table **out,
                      ds_error *err) {
    *out = NULL;
    size_t name_len = strlen(name) + 1;
    /* one block: the text and its terminator, then the name */
    char *copy = malloc(len + 1 + name_len);
    if (!copy) return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", name);
    if (len) memcpy(copy, text, len);
    copy[len] = '\0';
    memcpy(copy + len + 1, name, name_len);
    reader r = {
        .name = copy + len + 1, .src = copy, .end = copy + len, .dst = copy, .line = 1, .err = err};
    int columns = 0;
    int rc = read_records(&r, &columns);
    table_memory *mem = NULL;
    ds_csv_table *t = NULL;
    const char **header = NULL;
    if (rc == DS_OK) {
        mem = malloc(sizeof *mem);
        t = malloc(sizeof *t);
        header = malloc((size_t)columns * sizeof *header);
        if (!mem || !t || !header) rc = no_memory(&r);
    }
    if (rc != DS_OK) {
        free(mem);
        free(t);
        free(header);
        free(r.cells);
        free(r.row_line);
        free(copy);
        return rc;
    }
    for (int c = 0; c < columns; c++) header[c] = r.cells[c].text;
    *mem = (table_memory){.text = copy, .cells = r.cells, .header = header, .row_line = r.row_line};
    *t = (ds_csv_table){.name = r.name,
                        .columns = columns,
                        .rows = r.n_rows - 1,
                        .header = header,
                        .cells = r.cells + columns,
                        .row_line = r.row_line + 1,
                        .memory_ = mem};
    *out = t;
    return DS_OK;
}

int ds_csv_read_load(const char *path, size_t max_bytes, ds_csv_table **out, ds_error *err) {
    *out = NULL;
    char *text;
    size_t len;
    int rc = ds_file_read(path, max_bytes, &text, &len, err);
    if (rc != DS_OK) return rc;
    /* ds_file_read reads whole buffers: it lets a little more than max_bytes through */
    if (len > max_bytes) {
        free(text);
        return ds_error_set(err, DS_ERR_RANGE, "%s: larger than %zu bytes", path, max_bytes);
    }
    rc = ds_csv_read_parse(text, len, path, out, err);
    free(text);
    return rc;
}

void ds_csv_read_free(ds_csv_table *t) {
    if (!t) return;
    table_memory *mem = t->memory_;
    free(mem->text);
    free(mem->cells);
    free(mem->header);
    free(mem->row_line);
    free(mem);
    free(t);
}

const ds_csv_cell *ds_csv_read_cell(const ds_csv_table *t, size_t row, int column) {
    if (!t || row >= t->rows || column < 0 || column >= t->columns) return NULL;
    return &t->cells[row * (size_t)t->columns + (size_t)column];
}
