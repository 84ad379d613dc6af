/* ds_json_parse: recursive descent over the RFC 8259 grammar.
 *
 * Values live in an arena (freed at once).  While an array or object is
 * open its children wait on a scratch stack; when it closes they are copied
 * into the arena as one block, so every container's items are contiguous
 * and the work is linear in the input.  Recursion is bounded by max_depth. */
#include "ds_json_parse.h"
#include "ds_utf8.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_file.h"

/* ---- arena ---- */

typedef struct block {
    struct block *next;
    size_t used, size;
    max_align_t data[]; /* aligned for any value */
} block;

enum { BLOCK_BYTES = 64 * 1024 };

static void *arena_alloc(block **head, size_t n) {
    n = (n + sizeof(max_align_t) - 1) / sizeof(max_align_t) * sizeof(max_align_t);
    block *b = *head;
    if (!b || b->size - b->used < n) {
        size_t size = n > BLOCK_BYTES ? n : BLOCK_BYTES;
        block *nb = malloc(sizeof *nb + size);
        if (!nb) return NULL;
        nb->used = 0;
        nb->size = size;
        if (b && n > BLOCK_BYTES) {
            /* a big block goes behind the current one, which keeps its room */
            nb->next = b->next;
            b->next = nb;
        } else {
            nb->next = b;
            *head = nb;
        }
        b = nb;
    }
    void *p = (char *)b->data + b->used;
    b->used += n;
    return p;
}

static void arena_free(block *b) {
    while (b) {
        block *next = b->next;
        free(b);
        b = next;
    }
}

/* ---- parser ---- */

typedef struct parser {
    const char *name;
    const unsigned char *p, *end, *start;
    int max_depth;
    block *arena;
    /* the line and column of p, kept up to date lazily (see position) */
    int line;
    const unsigned char *line_start;
    const unsigned char *col_at; /* position whose column is col */
    int col;
    /* children of the open containers */
    ds_jdoc_value *stack;
    size_t n_stack, cap_stack;
    ds_error *err;
    int failed;
} parser;

/* Column of q (on the current line, at or after col_at): counted
 * incrementally so that a document on one long line stays linear. */
static int column_of(parser *ps, const unsigned char *q) {
    if (ps->col_at < ps->line_start || q < ps->col_at) {
        ps->col_at = ps->line_start;
        ps->col = 1;
    }
    for (; ps->col_at < q; ps->col_at++)
        if ((*ps->col_at & 0xC0) != 0x80) ps->col++;
    return ps->col;
}

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static int
fail_at(parser *ps, const unsigned char *q, const char *fmt, ...) {
    if (ps->failed) return DS_ERR_CONFIG;
    ps->failed = 1;
    char what[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return ds_error_set(ps->err, DS_ERR_CONFIG, "%s:%d:%d: %s", ps->name, ps->line,
                        column_of(ps, q), what);
}

static int no_memory(parser *ps) {
    if (ps->failed) return DS_ERR_NOMEM;
    ps->failed = 1;
    return ds_error_set(ps->err, DS_ERR_NOMEM, "%s: out of memory", ps->name);
}

/* What stands at q, for messages: a printable character, or a name. */
static void describe(const parser *ps, const unsigned char *q, char *buf, size_t size) {
    if (q >= ps->end)
        snprintf(buf, size, "the end of the text");
    else if (*q >= 0x21 && *q < 0x7F)
        snprintf(buf, size, "'%c'", *q);
    else if (*q == '\n' || *q == '\r' || *q == '\t' || *q == ' ')
        snprintf(buf, size, "whitespace");
    else
        snprintf(buf, size, "byte 0x%02X", (unsigned)*q);
}

static void skip_space(parser *ps) {
    while (ps->p < ps->end) {
        unsigned char c = *ps->p;
        if (c == '\n') {
            ps->line++;
            ps->line_start = ps->p + 1;
        } else if (c != ' ' && c != '\t' && c != '\r') {
            return;
        }
        ps->p++;
    }
}

/* A member name fit for a one-line message: at most 40 bytes, control
 * characters (a decoded \n) shown as '?'. */
static const char *printable(const char *s, char buf[48]) {
    size_t n = 0;
    for (; s[n] && n < 40; n++) buf[n] = (unsigned char)s[n] < 0x20 || s[n] == 0x7F ? '?' : s[n];
    buf[n] = '\0';
    return buf;
}

static int push(parser *ps, const ds_jdoc_value *v) {
    if (ps->n_stack == ps->cap_stack) {
        size_t cap = ps->cap_stack ? ps->cap_stack * 2 : 64;
        ds_jdoc_value *s = realloc(ps->stack, cap * sizeof *s);
        if (!s) return no_memory(ps);
        ps->stack = s;
        ps->cap_stack = cap;
    }
    ps->stack[ps->n_stack++] = *v;
    return DS_OK;
}

/* Moves the top n stack entries into one arena block. */
static ds_jdoc_value *pop_block(parser *ps, size_t n) {
    if (n == 0) return NULL;
    ds_jdoc_value *b = arena_alloc(&ps->arena, n * sizeof *b);
    if (!b) {
        no_memory(ps);
        return NULL;
    }
    memcpy(b, ps->stack + ps->n_stack - n, n * sizeof *b);
    ps->n_stack -= n;
    return b;
}

static int hex4(const unsigned char *q, unsigned *out) {
    unsigned v = 0;
    for (int i = 0; i < 4; i++) {
        unsigned c = q[i], d;
        if (c >= '0' && c <= '9')
            d = c - '0';
        else if (c >= 'a' && c <= 'f')
            d = c - 'a' + 10;
        else if (c >= 'A' && c <= 'F')
            d = c - 'A' + 10;
        else
            return 0;
        v = v * 16 + d;
    }
    *out = v;
    return 1;
}

static size_t put_utf8(unsigned char *o, unsigned cp) {
    if (cp < 0x80) {
        o[0] = (unsigned char)cp;
        return 1;
    }
    if (cp < 0x800) {
        o[0] = (unsigned char)(0xC0 | cp >> 6);
        o[1] = (unsigned char)(0x80 | (cp & 0x3F));
        return 2;
    }
    if (cp < 0x10000) {
        o[0] = (unsigned char)(0xE0 | cp >> 12);
        o[1] = (unsigned char)(0x80 | (cp >> 6 & 0x3F));
        o[2] = (unsigned char)(0x80 | (cp & 0x3F));
        return 3;
    }
    o[0] = (unsigned char)(0xF0 | cp >> 18);
    o[1] = (unsigned char)(0x80 | (cp >> 12 & 0x3F));
    o[2] = (unsigned char)(0x80 | (cp >> 6 & 0x3F));
    o[3] = (unsigned char)(0x80 | (cp & 0x3F));
    return 4;
}

/* A string at ps->p (the opening quote); fills v.  Decoding never makes a
 * string longer than its escaped form, so the raw length bounds the copy. */
static int parse_string(parser *ps, ds_jdoc_value *v) {
    const unsigned char *open = ps->p, *q = ps->p + 1;
    const unsigned char *close = q;
    while (close < ps->end && *close != '"')
        close += (*close == '\\' && close + 1 < ps->end) ? 2 : 1;
    if (close >= ps->end) return fail_at(ps, open, "unterminated string: add the closing '\"'");
    unsigned char *out = arena_alloc(&ps->arena, (size_t)(close - q) + 1);
    if (!out) return no_memory(ps);
    size_t n = 0;
    while (q < close) {
        unsigned char c = *q;
        if (c < 0x20)
            return fail_at(ps, q, "control character 0x%02X in a string: write it as \\u%04X",
                           (unsigned)c, (unsigned)c);
        if (c >= 0x80) {
            size_t k = ds_utf8_length(q, (size_t)(close - q));
            if (k == 0)
                return fail_at(ps, q, "invalid UTF-8 (byte 0x%02X) in a string", (unsigned)c);
            memcpy(out + n, q, k);
            n += k;
            q += k;
            continue;
        }
        if (c != '\\') {
            out[n++] = c;
            q++;
            continue;
        }
        unsigned char e = q[1];
        const char *simple = strchr("\"\\/bfnrt", e);
        if (e && simple) {
            static const char MAP[] = "\"\\/\b\f\n\r\t";
            out[n++] = (unsigned char)MAP[simple - "\"\\/bfnrt"];
            q += 2;
            continue;
        }
        if (e != 'u') {
            char what[32];
            describe(ps, q + 1, what, sizeof what);
            return fail_at(ps, q,
                           "unknown escape '\\' then %s: use \\\" \\\\ \\/ \\b \\f \\n "
                           "\\r \\t or \\uXXXX",
                           what);
        }
        unsigned cp;
        if (close - q < 6 || !hex4(q + 2, &cp))
            return fail_at(ps, q, "\\u must be followed by four hexadecimal digits");
        const unsigned char *esc = q;
        q += 6;
        if (cp >= 0xDC00 && cp <= 0xDFFF) return fail_at(ps, esc, "lone low surrogate \\u%04X", cp);
        if (cp >= 0xD800 && cp <= 0xDBFF) {
            unsigned lo;
            if (close - q < 6 || q[0] != '\\' || q[1] != 'u' || !hex4(q + 2, &lo) || lo < 0xDC00 ||
                lo > 0xDFFF)
                return fail_at(ps, esc, "high surrogate \\u%04X without its low surrogate", cp);
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            q += 6;
        }
        n += put_utf8(out + n, cp);
    }
    out[n] = '\0';
    v->type = DS_JDOC_STRING;
    v->string = (const char *)out;
    v->length = n;
    ps->p = close + 1;
    return DS_OK;
}

static int is_digit(unsigned char c) { return c >= '0' && c <= '9'; }

static int parse_number(parser *ps, ds_jdoc_value *v) {
    const unsigned char *s = ps->p, *q = s;
    if (q < ps->end && *q == '-') q++;
    if (q >= ps->end || !is_digit(*q)) return fail_at(ps, s, "a number needs a digit after '-'");
    if (*q == '0') {
        q++;
        if (q < ps->end && is_digit(*q))
            return fail_at(ps, s, "leading zero in a number (JSON writes 7, not 07)");
    } else {
        while (q < ps->end && is_digit(*q)) q++;
    }
    if (q < ps->end && *q == '.') {
        q++;
        if (q >= ps->end || !is_digit(*q))
            return fail_at(ps, q, "a digit must follow the decimal point");
        while (q < ps->end && is_digit(*q)) q++;
    }
    if (q < ps->end && (*q == 'e' || *q == 'E')) {
        q++;
        if (q < ps->end && (*q == '+' || *q == '-')) q++;
        if (q >= ps->end || !is_digit(*q)) return fail_at(ps, q, "an exponent needs digits");
        while (q < ps->end && is_digit(*q)) q++;
    }
    /* strtod needs a terminated copy; the grammar above already holds */
    size_t n = (size_t)(q - s);
    char small[64];
    char *buf = n < sizeof small ? small : malloc(n + 1);
    if (!buf) return no_memory(ps);
    memcpy(buf, s, n);
    buf[n] = '\0';
    errno = 0;
    double x = strtod(buf, NULL);
    if (buf != small) free(buf);
    if (isinf(x))
        return fail_at(ps, s, "number %.*s is too large for a double", n > 40 ? 40 : (int)n,
                       (const char *)s);
    v->type = DS_JDOC_NUMBER;
    v->number = x;
    ps->p = q;
    return DS_OK;
}

static int parse_literal(parser *ps, ds_jdoc_value *v) {
    static const struct {
        const char *word;
        ds_jdoc_type type;
        int b;
    } WORDS[] = {{"true", DS_JDOC_BOOL, 1}, {"false", DS_JDOC_BOOL, 0}, {"null", DS_JDOC_NULL, 0}};
    for (size_t i = 0; i < sizeof WORDS / sizeof WORDS[0]; i++) {
        size_t n = strlen(WORDS[i].word);
        if ((size_t)(ps->end - ps->p) >= n && memcmp(ps->p, WORDS[i].word, n) == 0) {
            const unsigned char *after = ps->p + n;
            if (after < ps->end &&
                ((*after >= 'a' && *after <= 'z') || (*after >= 'A' && *after <= 'Z') ||
                 is_digit(*after) || *after == '_'))
                break;
            v->type = WORDS[i].type;
            v->boolean = WORDS[i].b;
            ps->p = after;
            return DS_OK;
        }
    }
    const unsigned char *q = ps->p;
    int n = 0;
    while (q + n < ps->end && n < 20 &&
           ((q[n] >= 'a' && q[n] <= 'z') || (q[n] >= 'A' && q[n] <= 'Z')))
        n++;
    if (n > 0)
        return fail_at(ps, q,
                       "unknown word '%.*s': a value is a string (in double quotes), a "
                       "number, true, false, null, an object or an array",
                       n, (const char *)q);
    char what[32];
    describe(ps, q, what, sizeof what);
    return fail_at(ps, q, "expected a value, found %s", what);
}

static int parse_value(parser *ps, ds_jdoc_value *v, int depth);

static int key_cmp(const ds_jdoc_value *a, const ds_jdoc_value *b) {
    size_t n = a->length < b->length ? a->length : b->length;
    int c = memcmp(a->string, b->string, n);
    if (c) return c;
    return (a->length > b->length) - (a->length < b->length);
}

static int cmp_key_ptr(const void *pa, const void *pb) {
    const ds_jdoc_value *a = *(const ds_jdoc_value *const *)pa;
    const ds_jdoc_value *b = *(const ds_jdoc_value *const *)pb;
    int c = key_cmp(a, b);
    if (c) return c;
    return (a > b) - (a < b); /* document order among equals */
}

/* RFC 8259 leaves duplicate names to the reader; a comparison by path
 * needs them unique.  Sorting keeps a huge object n log n. */
static int check_unique(parser *ps, const ds_jdoc_value *keys, size_t n) {
    if (n < 2) return DS_OK;
    const ds_jdoc_value **idx = malloc(n * sizeof *idx);
    if (!idx) return no_memory(ps);
    for (size_t i = 0; i < n; i++) idx[i] = &keys[i];
    qsort(idx, n, sizeof *idx, cmp_key_ptr);
    const ds_jdoc_value *dup = NULL, *first = NULL;
    for (size_t i = 1; i < n; i++)
        if (key_cmp(idx[i - 1], idx[i]) == 0 && (!dup || idx[i] < dup)) {
            dup = idx[i];
            first = idx[i - 1];
        }
    free(idx);
    if (!dup) return DS_OK;
    if (ps->failed) return DS_ERR_CONFIG;
    ps->failed = 1;
    char name[48];
    return ds_error_set(ps->err, DS_ERR_CONFIG,
                        "%s:%d:%d: duplicate member name \"%s\" (first at line %d, column %d)",
                        ps->name, dup->line, dup->column, printable(dup->string, name), first->line,
                        first->column);
}

static int parse_container(parser *ps, ds_jdoc_value *v, int depth) {
    int object = *ps->p == '{';
    const unsigned char *open = ps->p;
    if (depth >= ps->max_depth)
        return fail_at(ps, open, "nesting deeper than %d levels", ps->max_depth);
    ps->p++;
    size_t base = ps->n_stack, count = 0;
    skip_space(ps);
    char close = object ? '}' : ']';
    if (ps->p < ps->end && *ps->p == close) {
        ps->p++;
    } else {
        for (;;) {
            ds_jdoc_value key = {0};
            if (object) {
                if (ps->p >= ps->end || *ps->p != '"') {
                    char what[32];
                    describe(ps, ps->p, what, sizeof what);
                    return fail_at(ps, ps->p, "expected a member name in double quotes, found %s%s",
                                   what,
                                   count && ps->p < ps->end && *ps->p == '}'
                                       ? " (a trailing comma is not allowed)"
                                       : "");
                }
                key.line = ps->line;
                key.column = column_of(ps, ps->p);
                int rc = parse_string(ps, &key);
                if (rc != DS_OK) return rc;
                skip_space(ps);
                if (ps->p >= ps->end || *ps->p != ':') {
                    char what[32];
                    describe(ps, ps->p, what, sizeof what);
                    char name[48];
                    return fail_at(ps, ps->p, "expected ':' after member name \"%s\", found %s",
                                   printable(key.string, name), what);
                }
                ps->p++;
                skip_space(ps);
                if ((rc = push(ps, &key)) != DS_OK) return rc;
            }
            if (!object && ps->p < ps->end && *ps->p == ']' && count)
                return fail_at(ps, ps->p, "a trailing comma is not allowed before ']'");
            ds_jdoc_value item = {0};
            int rc = parse_value(ps, &item, depth + 1);
            if (rc != DS_OK) return rc;
            if ((rc = push(ps, &item)) != DS_OK) return rc;
            count++;
            skip_space(ps);
            if (ps->p < ps->end && *ps->p == ',') {
                ps->p++;
                skip_space(ps);
                continue;
            }
            if (ps->p < ps->end && *ps->p == close) {
                ps->p++;
                break;
            }
            char what[32];
            describe(ps, ps->p, what, sizeof what);
            if (ps->p >= ps->end)
                return fail_at(ps, ps->p,
                               "unterminated %s (opened at line %d): expected ',' or "
                               "'%c'",
                               object ? "object" : "array", v->line, close);
            return fail_at(ps, ps->p, "expected ',' or '%c' after %s, found %s", close,
                           object ? "an object member" : "an array item", what);
        }
    }
    v->type = object ? DS_JDOC_OBJECT : DS_JDOC_ARRAY;
    v->length = count;
    if (!object) {
        v->items = pop_block(ps, count);
        return count && !v->items ? DS_ERR_NOMEM : DS_OK;
    }
    /* keys and values alternate on the stack: split them into two blocks */
    ds_jdoc_value *keys = count ? arena_alloc(&ps->arena, count * sizeof *keys) : NULL;
    ds_jdoc_value *items = count ? arena_alloc(&ps->arena, count * sizeof *items) : NULL;
    if (count && (!keys || !items)) return no_memory(ps);
    for (size_t i = 0; i < count; i++) {
        keys[i] = ps->stack[base + 2 * i];
        items[i] = ps->stack[base + 2 * i + 1];
    }
    ps->n_stack = base;
    v->keys = keys;
    v->items = items;
    return check_unique(ps, keys, count);
}

static int parse_value(parser *ps, ds_jdoc_value *v, int depth) {
    v->line = ps->line;
    v->column = column_of(ps, ps->p);
    if (ps->p >= ps->end) return fail_at(ps, ps->p, "expected a value, found the end of the text");
    unsigned char c = *ps->p;
    if (c == '{' || c == '[') return parse_container(ps, v, depth);
    if (c == '"') return parse_string(ps, v);
    if (c == '-' || is_digit(c)) return parse_number(ps, v);
    return parse_literal(ps, v);
}

int ds_jdoc_parse(const char *text, size_t len, const char *name, int max_depth, ds_jdoc **out,
                  ds_error *err) {
    *out = NULL;
    parser ps = {.name = name,
                 .p = (const unsigned char *)text,
                 .end = (const unsigned char *)text + len,
                 .start = (const unsigned char *)text,
                 .max_depth = max_depth > 0 ? max_depth : DS_JDOC_DEFAULT_DEPTH,
                 .line = 1,
                 .line_start = (const unsigned char *)text,
                 .col_at = (const unsigned char *)text,
                 .col = 1,
                 .err = err};
    size_t name_len = strlen(name) + 1;
    ds_jdoc *doc = arena_alloc(&ps.arena, sizeof *doc);
    char *name_copy = arena_alloc(&ps.arena, name_len);
    ds_jdoc_value *root = arena_alloc(&ps.arena, sizeof *root);
    if (!doc || !name_copy || !root) {
        arena_free(ps.arena);
        return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", name);
    }
    memcpy(name_copy, name, name_len);
    ps.name = name_copy;
    int rc = DS_OK;
    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0)
        rc = fail_at(&ps, ps.p,
                     "byte-order mark: a JSON text must not start with one (RFC 8259, "
                     "section 8.1)");
    if (rc == DS_OK) {
        skip_space(&ps);
        if (ps.p >= ps.end) rc = fail_at(&ps, ps.p, "empty document: expected a JSON value");
    }
    if (rc == DS_OK) {
        *root = (ds_jdoc_value){0};
        rc = parse_value(&ps, root, 0);
    }
    if (rc == DS_OK) {
        skip_space(&ps);
        if (ps.p < ps.end) {
            char what[32];
            describe(&ps, ps.p, what, sizeof what);
            rc = fail_at(&ps, ps.p, "%s after the document's value: only one value is allowed",
                         what);
        }
    }
    free(ps.stack);
    if (rc != DS_OK) {
        arena_free(ps.arena);
        return rc;
    }
    doc->root = root;
    doc->name = name_copy;
    doc->arena_ = ps.arena;
    *out = doc;
    return DS_OK;
}

int ds_jdoc_load(const char *path, size_t max_bytes, int max_depth, ds_jdoc **out, ds_error *err) {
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
    rc = ds_jdoc_parse(text, len, path, max_depth, out, err);
    free(text);
    return rc;
}

void ds_jdoc_free(ds_jdoc *doc) {
    if (doc) arena_free(doc->arena_); /* the document itself lives in its arena */
}

const ds_jdoc_value *ds_jdoc_member(const ds_jdoc_value *v, const char *key) {
    if (!v || v->type != DS_JDOC_OBJECT) return NULL;
    size_t n = strlen(key);
    for (size_t i = 0; i < v->length; i++)
        if (v->keys[i].length == n && memcmp(v->keys[i].string, key, n) == 0) return &v->items[i];
    return NULL;
}

const char *ds_jdoc_type_name(ds_jdoc_type t) {
    switch (t) {
    case DS_JDOC_NULL: return "null";
    case DS_JDOC_BOOL: return "boolean";
    case DS_JDOC_NUMBER: return "number";
    case DS_JDOC_STRING: return "string";
    case DS_JDOC_ARRAY: return "array";
    case DS_JDOC_OBJECT: return "object";
    }
    return "?";
}
