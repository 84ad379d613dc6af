/* ds_json: whatever it is given, the writer emits valid JSON: non-finite
 * numbers as null, control characters escaped, valid UTF-8 kept byte for
 * byte and every byte that is not part of valid UTF-8 as \ufffd. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_json.h"
#include "ds_json_check.h"
#include "ds_test.h"

/* The string literal ds_json_write_string makes of s, without the quotes. */
static char *literal(const char *s) {
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    if (!fp) return NULL;
    ds_json_write_string(fp, s);
    fclose(fp);
    if (len >= 2) {
        memmove(buf, buf + 1, len - 2);
        buf[len - 2] = '\0';
    }
    return buf;
}

static void check_literal(const char *in, const char *want) {
    char *got = literal(in);
    CHECK(got && strcmp(got, want) == 0);
    if (got && strcmp(got, want) != 0) fprintf(stderr, "  got '%s', want '%s'\n", got, want);
    free(got);
}

static void test_strings(void) {
    check_literal("plain", "plain");
    check_literal("q\"b\\n\nt\tr\r", "q\\\"b\\\\n\\nt\\tr\\r");
    check_literal("\x01\x1f", "\\u0001\\u001f");
    /* valid UTF-8 of every length stays as it is */
    check_literal("\xC3\xA9 \xE2\x80\x94 \xF0\x9F\x9B\xA2 \xF4\x8F\xBF\xBF",
                  "\xC3\xA9 \xE2\x80\x94 \xF0\x9F\x9B\xA2 \xF4\x8F\xBF\xBF");
    /* a stray byte, a lone continuation, overlong forms, a surrogate, above
     * U+10FFFF, a sequence cut by the end: one U+FFFD per bad byte */
    check_literal("a\xFF"
                  "b",
                  "a\\ufffdb");
    check_literal("\x80", "\\ufffd");
    check_literal("\xC0\xAF", "\\ufffd\\ufffd");
    check_literal("\xE0\x80\xAF", "\\ufffd\\ufffd\\ufffd");
    check_literal("\xED\xA0\x80", "\\ufffd\\ufffd\\ufffd");
    check_literal("\xF4\x90\x80\x80", "\\ufffd\\ufffd\\ufffd\\ufffd");
    check_literal("\xE2\x80", "\\ufffd\\ufffd");
    check_literal("\xF0\x9F\x9B", "\\ufffd\\ufffd\\ufffd");
}

static void test_document(void) {
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    CHECK(fp != NULL);
    if (!fp) return;
    ds_json j;
    ds_json_init(&j, fp);
    ds_json_begin_object(&j, NULL);
    ds_json_number(&j, "nan", (double)NAN);
    ds_json_number(&j, "inf", (double)INFINITY);
    ds_json_number(&j, "minus_inf", -(double)INFINITY);
    ds_json_number(&j, "x", 0.1);
    ds_json_string(&j, "bad\xFE key", "bad \xFF value");
    ds_json_begin_array(&j, "a");
    ds_json_integer(&j, NULL, -3);
    ds_json_bool(&j, NULL, 1);
    ds_json_end_array(&j);
    fputs(",\n  \"fixed\": [", fp);
    ds_json_write_fixed(fp, 1.23456, 3);
    fputs(", ", fp);
    ds_json_write_fixed(fp, (double)NAN, 3);
    fputs(", ", fp);
    ds_json_write_fixed(fp, -(double)INFINITY, 3);
    fputc(']', fp);
    j.count[j.depth]++;
    ds_json_end_object(&j);
    fclose(fp);
    CHECK(buf && json_valid(buf));
    CHECK(buf && strstr(buf, "\"nan\": null") && strstr(buf, "\"inf\": null") &&
          strstr(buf, "\"minus_inf\": null") && strstr(buf, "\"x\": 0.1,"));
    CHECK(buf && strstr(buf, "\"fixed\": [1.235, null, null]"));
    CHECK(buf && strstr(buf, "\"bad\\ufffd key\": \"bad \\ufffd value\""));
    /* the checker itself refuses what the writer must never emit */
    CHECK(!json_valid("{\"a\": nan}") && !json_valid("{\"a\": \"\xFF\"}") &&
          !json_valid("{\"a\": \"\xC0\xAF\"}") && json_valid("{\"a\": \"\xC3\xA9\"}"));
    free(buf);
}

int main(void) {
    test_strings();
    test_document();
    return ds_test_finish();
}
