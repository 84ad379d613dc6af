/* libFuzzer target: any bytes through the JSON and CSV readers must give a
 * document or one error line, never a crash, a hang or a leak. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "ds_csv_read.h"
#include "ds_json_parse.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    ds_error err;
    ds_jdoc *doc;
    if (ds_jdoc_parse((const char *)data, size, "fuzz.json", 0, &doc, &err) == DS_OK)
        ds_jdoc_free(doc);
    else if (strchr(err.message, '\n'))
        __builtin_trap();
    ds_csv_table *t;
    if (ds_csv_read_parse((const char *)data, size, "fuzz.csv", &t, &err) == DS_OK) {
        for (size_t r = 0; r < t->rows; r++)
            for (int c = 0; c < t->columns; c++)
                if (!ds_csv_read_cell(t, r, c)->text) __builtin_trap();
        ds_csv_read_free(t);
    } else if (strchr(err.message, '\n')) {
        __builtin_trap();
    }
    return 0;
}
