/* ds_json_parse: what it accepts (every type, order, escapes, positions,
 * the writer's own output read back exactly) and what it rejects, each
 * with the line:column and reason it gives; limits (depth, a huge line,
 * huge objects) stay linear and never crash. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "ds_json.h"
#include "ds_json_parse.h"
#include "ds_test.h"

static ds_jdoc *parse(const char *text) {
    ds_jdoc *doc;
    ds_error err;
    if (ds_jdoc_parse(text, strlen(text), "t.json", 0, &doc, &err) != DS_OK) {
        fprintf(stderr, "unexpected error: %s\n", err.message);
        return NULL;
    }
    return doc;
}

/* The error for text must be exactly `message`. */
static int rejects(const char *text, size_t len, const char *message) {
    ds_jdoc *doc = (ds_jdoc *)1;
    ds_error err;
    int rc = ds_jdoc_parse(text, len, "t.json", 0, &doc, &err);
    if (rc != DS_ERR_CONFIG || doc != NULL || strcmp(err.message, message) != 0) {
        fprintf(stderr, "  input   %.60s\n  got     %d %s\n  expect  %s\n", text, rc,
                rc ? err.message : "(accepted)", message);
        if (rc == DS_OK) ds_jdoc_free(doc);
        return 0;
    }
    return 1;
}
#define REJECTS(text, message) CHECK(rejects(text, strlen(text), message))

static void accepts_every_type(void) {
    ds_jdoc *doc = parse("{\n  \"n\": null, \"t\": true, \"f\": false,\n"
                         "  \"x\": -12.5e-1, \"s\": \"a\\\"b\\\\c\\/\\n\\t\",\n"
                         "  \"a\": [1, [2, {}], []], \"o\": {\"z\": 1, \"a\": 2}\n}");
    CHECK(doc != NULL);
    if (!doc) return;
    const ds_jdoc_value *r = doc->root;
    CHECK(r->type == DS_JDOC_OBJECT && r->length == 7);
    const char *order[] = {"n", "t", "f", "x", "s", "a", "o"};
    for (int i = 0; i < 7; i++) CHECK(strcmp(r->keys[i].string, order[i]) == 0);
    CHECK(ds_jdoc_member(r, "n")->type == DS_JDOC_NULL);
    CHECK(ds_jdoc_member(r, "t")->type == DS_JDOC_BOOL && ds_jdoc_member(r, "t")->boolean == 1);
    CHECK(ds_jdoc_member(r, "f")->boolean == 0);
    CHECK(ds_jdoc_member(r, "x")->number == -1.25);
    const ds_jdoc_value *s = ds_jdoc_member(r, "s");
    CHECK(s->type == DS_JDOC_STRING && strcmp(s->string, "a\"b\\c/\n\t") == 0 && s->length == 8);
    const ds_jdoc_value *a = ds_jdoc_member(r, "a");
    CHECK(a->type == DS_JDOC_ARRAY && a->length == 3);
    CHECK(a->items[0].number == 1 && a->items[1].length == 2 && a->items[2].length == 0);
    CHECK(a->items[1].items[1].type == DS_JDOC_OBJECT && a->items[1].items[1].length == 0);
    const ds_jdoc_value *o = ds_jdoc_member(r, "o");
    CHECK(strcmp(o->keys[0].string, "z") == 0 && o->items[1].number == 2);
    CHECK(ds_jdoc_member(r, "missing") == NULL && ds_jdoc_member(a, "x") == NULL);
    /* positions: "x" is the 4th member, on line 3, column 3; its value at column 8 */
    const ds_jdoc_value *x = ds_jdoc_member(r, "x");
    CHECK(r->keys[3].line == 3 && r->keys[3].column == 3);
    CHECK(x->line == 3 && x->column == 8);
    CHECK(r->line == 1 && r->column == 1);
    CHECK(strcmp(doc->name, "t.json") == 0);
    ds_jdoc_free(doc);

    /* scalars at the top, surrounded by whitespace */
    doc = parse(" \r\n\t42 \n");
    CHECK(doc && doc->root->type == DS_JDOC_NUMBER && doc->root->number == 42);
    ds_jdoc_free(doc);
    doc = parse("\"\"");
    CHECK(doc && doc->root->type == DS_JDOC_STRING && doc->root->length == 0);
    ds_jdoc_free(doc);
}

static void unicode(void) {
    /* \u escapes to UTF-8, a surrogate pair to one 4-byte character, raw UTF-8 kept */
    ds_jdoc *doc = parse("[\"\\u00e9\\u20AC\\ud83d\\ude00\", \"é€😀\", \"a\\u0000b\"]");
    CHECK(doc != NULL);
    if (!doc) return;
    const ds_jdoc_value *a = doc->root;
    CHECK(strcmp(a->items[0].string, "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80") == 0);
    CHECK(strcmp(a->items[0].string, a->items[1].string) == 0);
    CHECK(a->items[2].length == 3 && memcmp(a->items[2].string, "a\0b", 4) == 0);
    ds_jdoc_free(doc);
    /* columns count characters, not bytes: 'x' is the 8th character */
    REJECTS("{\"é€\": x}", "t.json:1:8: unknown word 'x': a value is a string (in double "
                           "quotes), a number, true, false, null, an object or an array");
}

static void numbers(void) {
    ds_jdoc *doc = parse("[0, -0, 1e2, 1E+2, 2.5e-3, 123456789012345678901234567890, 1e-400, "
                         "0.1, 9007199254740993]");
    CHECK(doc != NULL);
    if (!doc) return;
    const ds_jdoc_value *a = doc->root;
    CHECK(a->items[0].number == 0 && a->items[1].number == 0);
    CHECK(a->items[2].number == 100 && a->items[3].number == 100);
    CHECK(a->items[4].number == 2.5e-3);
    CHECK(a->items[5].number == 1.2345678901234568e29);
    CHECK(a->items[6].number == 0); /* below the smallest double: zero, as RFC 8259 allows */
    CHECK(a->items[7].number == 0.1);
    CHECK(a->items[8].number == 9007199254740992.0); /* nearest double */
    ds_jdoc_free(doc);
    REJECTS("[1e400]", "t.json:1:2: number 1e400 is too large for a double");
    REJECTS("[01]", "t.json:1:2: leading zero in a number (JSON writes 7, not 07)");
    REJECTS("[-]", "t.json:1:2: a number needs a digit after '-'");
    REJECTS("[1.]", "t.json:1:4: a digit must follow the decimal point");
    REJECTS("[1e]", "t.json:1:4: an exponent needs digits");
    REJECTS("[+1]", "t.json:1:2: expected a value, found '+'");
    REJECTS("[.5]", "t.json:1:2: expected a value, found '.'");
    REJECTS("[NaN]", "t.json:1:2: unknown word 'NaN': a value is a string (in double quotes), a "
                     "number, true, false, null, an object or an array");
    REJECTS("[Infinity]", "t.json:1:2: unknown word 'Infinity': a value is a string (in double "
                          "quotes), a number, true, false, null, an object or an array");
}

static void rejected(void) {
    REJECTS("", "t.json:1:1: empty document: expected a JSON value");
    REJECTS(" \n ", "t.json:2:2: empty document: expected a JSON value");
    REJECTS("\xEF\xBB\xBF{}", "t.json:1:1: byte-order mark: a JSON text must not start with one "
                              "(RFC 8259, section 8.1)");
    REJECTS("{} {}", "t.json:1:4: '{' after the document's value: only one value is allowed");
    REJECTS("[1, 2,]", "t.json:1:7: a trailing comma is not allowed before ']'");
    REJECTS("{\"a\": 1,\n}", "t.json:2:1: expected a member name in double quotes, found '}' (a "
                             "trailing comma is not allowed)");
    REJECTS("{'a': 1}", "t.json:1:2: expected a member name in double quotes, found '''");
    REJECTS("{a: 1}", "t.json:1:2: expected a member name in double quotes, found 'a'");
    REJECTS("{\"a\" 1}", "t.json:1:6: expected ':' after member name \"a\", found '1'");
    REJECTS("{\"a\": 1 \"b\": 2}", "t.json:1:9: expected ',' or '}' after an object member, found "
                                   "'\"'");
    REJECTS("[1 2]", "t.json:1:4: expected ',' or ']' after an array item, found '2'");
    REJECTS("[1,\n 2", "t.json:2:3: unterminated array (opened at line 1): expected ',' or ']'");
    REJECTS("{\"a\":", "t.json:1:6: expected a value, found the end of the text");
    REJECTS("// c\n{}", "t.json:1:1: expected a value, found '/'");
    REJECTS("[tru]", "t.json:1:2: unknown word 'tru': a value is a string (in double quotes), a "
                     "number, true, false, null, an object or an array");
    REJECTS("[truex]", "t.json:1:2: unknown word 'truex': a value is a string (in double "
                       "quotes), a number, true, false, null, an object or an array");
    REJECTS("\"abc", "t.json:1:1: unterminated string: add the closing '\"'");
    REJECTS("[\"a\tb\"]", "t.json:1:4: control character 0x09 in a string: write it as \\u0009");
    REJECTS("[\"a\nb\"]", "t.json:1:4: control character 0x0A in a string: write it as \\u000A");
    REJECTS("[\"\\x\"]", "t.json:1:3: unknown escape '\\' then 'x': use \\\" \\\\ \\/ \\b \\f \\n "
                         "\\r \\t or \\uXXXX");
    REJECTS("[\"\\u12\"]", "t.json:1:3: \\u must be followed by four hexadecimal digits");
    REJECTS("[\"\\udc00\"]", "t.json:1:3: lone low surrogate \\uDC00");
    REJECTS("[\"\\ud800x\"]", "t.json:1:3: high surrogate \\uD800 without its low surrogate");
    REJECTS("[\"\\ud800\\u0041\"]", "t.json:1:3: high surrogate \\uD800 without its low "
                                    "surrogate");
    REJECTS("[\"\xC3\"]", "t.json:1:3: invalid UTF-8 (byte 0xC3) in a string");
    REJECTS("[\"\xC0\xAF\"]", "t.json:1:3: invalid UTF-8 (byte 0xC0) in a string"); /* overlong */
    REJECTS("[\"\xED\xA0\x80\"]",
            "t.json:1:3: invalid UTF-8 (byte 0xED) in a string"); /* surrogate */
    REJECTS("{\"a\": 1, \"b\": 2,\n \"a\": 3}", "t.json:2:2: duplicate member name \"a\" (first at "
                                                "line 1, column 2)");
    CHECK(rejects("[1, \0]", 6, "t.json:1:5: expected a value, found byte 0x00"));
}

static void limits(void) {
    /* 64 levels pass, 65 do not; 100000 fail at the limit without recursing further */
    char deep[200001];
    for (int n = 64; n <= 65; n++) {
        memset(deep, '[', (size_t)n);
        memset(deep + n, ']', (size_t)n);
        deep[2 * n] = '\0';
        ds_jdoc *doc;
        ds_error err;
        int rc = ds_jdoc_parse(deep, strlen(deep), "t.json", 0, &doc, &err);
        CHECK(n == 64 ? rc == DS_OK : rc == DS_ERR_CONFIG);
        if (rc == DS_OK)
            ds_jdoc_free(doc);
        else
            CHECK(strcmp(err.message, "t.json:1:65: nesting deeper than 64 levels") == 0);
    }
    memset(deep, '[', 100000);
    deep[100000] = '\0';
    CHECK(rejects(deep, 100000, "t.json:1:65: nesting deeper than 64 levels"));
    ds_jdoc *doc;
    ds_error err;
    CHECK(ds_jdoc_parse("[[[1]]]", 7, "t.json", 2, &doc, &err) == DS_ERR_CONFIG);
    CHECK(strcmp(err.message, "t.json:1:3: nesting deeper than 2 levels") == 0);

    /* 200000 numbers and an object of 50000 members on one line; the error
     * at the end of that line gets its column right */
    size_t cap = 3000000, n = 0;
    char *big = malloc(cap);
    CHECK(big != NULL);
    if (!big) return;
    big[n++] = '[';
    for (int i = 0; i < 200000; i++) n += (size_t)sprintf(big + n, "%s%d", i ? "," : "", i);
    big[n++] = ']';
    CHECK(ds_jdoc_parse(big, n, "big.json", 0, &doc, &err) == DS_OK);
    if (doc) {
        CHECK(doc->root->length == 200000 && doc->root->items[199999].number == 199999);
        CHECK(doc->root->items[199999].column == (int)n - 6);
        ds_jdoc_free(doc);
    }
    big[n - 1] = ',';
    CHECK(ds_jdoc_parse(big, n, "big.json", 0, &doc, &err) == DS_ERR_CONFIG);
    char expect[80];
    snprintf(expect, sizeof expect, "big.json:1:%zu: expected a value, found the end of the text",
             n + 1);
    CHECK(strcmp(err.message, expect) == 0);
    n = 0;
    big[n++] = '{';
    for (int i = 0; i < 50000; i++)
        n += (size_t)sprintf(big + n, "%s\"k%d\":%d", i ? "," : "", i, i);
    big[n++] = '}';
    CHECK(ds_jdoc_parse(big, n, "big.json", 0, &doc, &err) == DS_OK);
    if (doc) {
        CHECK(doc->root->length == 50000 && ds_jdoc_member(doc->root, "k49999")->number == 49999);
        ds_jdoc_free(doc);
    }
    /* the same object with its last name made a copy of one far before it */
    memcpy(strstr(big, "\"k49999\""), "\"k12345\"", 8);
    CHECK(ds_jdoc_parse(big, n, "big.json", 0, &doc, &err) == DS_ERR_CONFIG);
    CHECK(strstr(err.message, "duplicate member name \"k12345\" (first at line 1, column") != NULL);
    free(big);
}

/* What ds_json writes, ds_json_parse reads back exactly (%.17g round trips). */
static void reads_the_writer(void) {
    char *buf = NULL;
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    CHECK(fp != NULL);
    if (!fp) return;
    ds_json j;
    ds_json_init(&j, fp);
    ds_json_begin_object(&j, NULL);
    ds_json_number(&j, "third", 1.0 / 3.0);
    ds_json_number(&j, "tiny", 4.9406564584124654e-324);
    ds_json_number(&j, "inf", 1.0 / 0.0);
    ds_json_integer(&j, "big", 9007199254740991LL);
    ds_json_string(&j, "text", "tab\there \"quoted\" \x01 é");
    ds_json_begin_array(&j, "list");
    for (int i = 0; i < 5; i++) ds_json_number(&j, NULL, i * 0.1);
    ds_json_end_array(&j);
    ds_json_bool(&j, "yes", 1);
    ds_json_end_object(&j);
    fclose(fp);
    ds_jdoc *doc;
    ds_error err;
    int rc = ds_jdoc_parse(buf, len, "mem.json", 0, &doc, &err);
    CHECK(rc == DS_OK);
    if (rc != DS_OK) fprintf(stderr, "%s\n%s\n", err.message, buf);
    if (rc == DS_OK) {
        const ds_jdoc_value *r = doc->root;
        CHECK(ds_jdoc_member(r, "third")->number == 1.0 / 3.0);
        CHECK(ds_jdoc_member(r, "tiny")->number == 4.9406564584124654e-324);
        CHECK(ds_jdoc_member(r, "inf")->type == DS_JDOC_NULL);
        CHECK(ds_jdoc_member(r, "big")->number == 9007199254740991.0);
        CHECK(strcmp(ds_jdoc_member(r, "text")->string, "tab\there \"quoted\" \x01 é") == 0);
        const ds_jdoc_value *l = ds_jdoc_member(r, "list");
        CHECK(l->length == 5 && l->items[3].number == 3 * 0.1);
        CHECK(ds_jdoc_member(r, "yes")->boolean == 1);
        ds_jdoc_free(doc);
    }
    free(buf);
}

static void files(void) {
    ds_jdoc *doc;
    ds_error err;
    CHECK(ds_jdoc_load("/nonexistent/x.json", 1024, 0, &doc, &err) == DS_ERR_IO && doc == NULL);
    CHECK(strstr(err.message, "/nonexistent/x.json") != NULL);
    char path[] = "/tmp/test_json_parse_XXXXXX";
    int fd = mkstemp(path);
    CHECK(fd >= 0);
    if (fd < 0) return;
    FILE *fp = fdopen(fd, "w");
    fputs("{\"a\": [1, 2, 3]}\n", fp);
    fclose(fp);
    CHECK(ds_jdoc_load(path, 1024, 0, &doc, &err) == DS_OK);
    if (doc) {
        CHECK(strcmp(doc->name, path) == 0 && ds_jdoc_member(doc->root, "a")->length == 3);
        ds_jdoc_free(doc);
    }
    CHECK(ds_jdoc_load(path, 8, 0, &doc, &err) == DS_ERR_RANGE && doc == NULL);
    remove(path);
    CHECK(strcmp(ds_jdoc_type_name(DS_JDOC_OBJECT), "object") == 0);
}

int main(void) {
    accepts_every_type();
    unicode();
    numbers();
    rejected();
    limits();
    reads_the_writer();
    files();
    return ds_test_finish();
}
