/* ds_ini: strict INI parsing with file:line for every entry.
 *
 * The text is copied once; keys and values are cut out of the copy in place
 * (unescaping only ever shortens a value), so an ds_ini is three blocks. */
#include "ds_ini.h"
#include "ds_utf8.h"

#include "ds_file.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct parser {
    const char *file;
    char *text;
    ds_ini_section *sections;
    int n_sections, cap_sections;
    ds_ini_entry *entries;
    int n_entries, cap_entries;
    int *entry_section; /* section index of each entry, parallel to entries */
} parser;

static int is_space(char c) { return c == ' ' || c == '\t'; }
static int is_name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
}
static int is_comment(char c) { return c == '#' || c == ';'; }

static void format_limit(size_t bytes, char *buf, size_t size) {
    if (bytes >= (1u << 20) && bytes % (1u << 20) == 0)
        snprintf(buf, size, "%zu MiB", bytes >> 20);
    else if (bytes >= 1024 && bytes % 1024 == 0)
        snprintf(buf, size, "%zu KiB", bytes >> 10);
    else
        snprintf(buf, size, "%zu bytes", bytes);
}

/* Rejects what is not text before anything is interpreted. */
static int check_encoding(const char *file, const unsigned char *s, size_t len, ds_error *err) {
    int line = 1;
    for (size_t i = 0; i < len;) {
        unsigned char c = s[i];
        if (c == '\n') {
            line++;
            i++;
        } else if (c == 0) {
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d: NUL byte: this looks like a binary file, not a "
                                "configuration",
                                file, line);
        } else if (c == '\r' && i + 1 < len && s[i + 1] == '\n') {
            i++;
        } else if ((c < 0x20 && c != '\t') || c == 0x7F) {
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d: control character 0x%02X: only text is allowed", file, line,
                                (unsigned)c);
        } else if (c >= 0x80) {
            size_t n = ds_utf8_length(s + i, len - i);
            if (n == 0)
                return ds_error_set(err, DS_ERR_CONFIG,
                                    "%s:%d: invalid UTF-8 (byte 0x%02X): save the file as UTF-8",
                                    file, line, (unsigned)c);
            i += n;
        } else {
            i++;
        }
    }
    return DS_OK;
}

static int grow(void **array, int *cap, int need, size_t elem) {
    if (need <= *cap) return 0;
    int cap2 = *cap ? *cap * 2 : 16;
    void *p = realloc(*array, (size_t)cap2 * elem);
    if (!p) return -1;
    *array = p;
    *cap = cap2;
    return 0;
}

static int no_memory(const parser *ps, ds_error *err) {
    return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", ps->file);
}

/* Checks that word (NUL-terminated) is made of name characters. */
static int check_name(const parser *ps, int line, const char *what, const char *word,
                      ds_error *err) {
    for (const char *c = word; *c; c++)
        if (!is_name_char(*c))
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d: invalid character '%c' in %s '%s': use letters, digits, "
                                "'_', '-' and '.'",
                                ps->file, line, (unsigned char)*c >= 0x80 ? '?' : *c, what, word);
    return DS_OK;
}

static int parse_header(parser *ps, char *p, int line, ds_error *err) {
    char *close = strchr(p, ']');
    if (!close)
        return ds_error_set(err, DS_ERR_CONFIG, "%s:%d: malformed section header: missing ']'",
                            ps->file, line);
    char *after = close + 1;
    while (is_space(*after)) after++;
    if (*after && !is_comment(*after))
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s:%d: malformed section header: unexpected '%.20s' after ']'",
                            ps->file, line, after);
    *close = '\0';
    char *words[3] = {NULL, NULL, NULL};
    int n = 0;
    for (char *q = p + 1; *q;) {
        while (is_space(*q)) *q++ = '\0';
        if (!*q) break;
        if (n == 3) break;
        words[n++] = q;
        while (*q && !is_space(*q)) q++;
    }
    if (n == 0)
        return ds_error_set(err, DS_ERR_CONFIG, "%s:%d: empty section header '[]'", ps->file, line);
    if (n > 2)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s:%d: malformed section header: expected [section] or "
                            "[scenario NAME]",
                            ps->file, line);
    for (int k = 0; k < n; k++) {
        int rc = check_name(ps, line, "section header", words[k], err);
        if (rc != DS_OK) return rc;
    }
    if (grow((void **)&ps->sections, &ps->cap_sections, ps->n_sections + 1, sizeof *ps->sections))
        return no_memory(ps, err);
    ps->sections[ps->n_sections++] =
        (ds_ini_section){.name = words[0], .arg = words[1], .line = line};
    return DS_OK;
}

/* Unquotes in place the value starting at the opening quote q. */
static int parse_quoted(const parser *ps, char *q, int line, ds_error *err) {
    char *src = q + 1, *dst = q;
    for (;; src++) {
        if (*src == '\0')
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d: unterminated quoted value: add the closing '\"'", ps->file,
                                line);
        if (*src == '"') break;
        if (*src == '\\') {
            src++;
            if (*src != '"' && *src != '\\')
                return ds_error_set(err, DS_ERR_CONFIG,
                                    "%s:%d: unknown escape '\\%c' in quoted value: only \\\" and "
                                    "\\\\ are allowed",
                                    ps->file, line, *src ? *src : ' ');
        }
        *dst++ = *src;
    }
    char *after = src + 1;
    *dst = '\0';
    while (is_space(*after)) after++;
    if (*after && !is_comment(*after))
        return ds_error_set(err, DS_ERR_CONFIG, "%s:%d: unexpected '%.20s' after the closing quote",
                            ps->file, line, after);
    return DS_OK;
}

static int parse_entry(parser *ps, char *p, int line, ds_error *err) {
    char *eq = strchr(p, '=');
    if (!eq)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s:%d: expected 'key = value', found no '=' in '%.40s'", ps->file,
                            line, p);
    char *key_end = eq;
    while (key_end > p && is_space(key_end[-1])) key_end--;
    *key_end = '\0';
    if (*p == '\0')
        return ds_error_set(err, DS_ERR_CONFIG, "%s:%d: empty key before '='", ps->file, line);
    int rc = check_name(ps, line, "key", p, err);
    if (rc != DS_OK) return rc;
    if (ps->n_sections == 0)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s:%d: key '%s' outside any section: put it under a header such as "
                            "[bit]",
                            ps->file, line, p);
    char *v = eq + 1;
    while (is_space(*v)) v++;
    int quoted = *v == '"';
    if (quoted) {
        rc = parse_quoted(ps, v, line, err);
        if (rc != DS_OK) return rc;
    } else {
        /* a comment starts at '#' or ';' after whitespace (or as the whole value) */
        char *end = v;
        while (*end && !(is_comment(*end) && (end == v || is_space(end[-1])))) end++;
        while (end > v && is_space(end[-1])) end--;
        *end = '\0';
    }
    if (grow((void **)&ps->entries, &ps->cap_entries, ps->n_entries + 1, sizeof *ps->entries))
        return no_memory(ps, err);
    ps->entries[ps->n_entries++] =
        (ds_ini_entry){.key = p, .value = v, .quoted = quoted, .line = line};
    ps->sections[ps->n_sections - 1].n_entries++;
    return DS_OK;
}

/* Duplicates are found by sorting, so a big file costs n log n, not n^2. */
typedef struct named_item {
    int group; /* section index for keys; 0 for sections */
    const char *a, *b;
    int line;
} named_item;

static int cmp_opt(const char *x, const char *y) {
    if (!x || !y) return (x != NULL) - (y != NULL);
    return strcmp(x, y);
}
static int same_name(const named_item *x, const named_item *y) {
    return x->group == y->group && cmp_opt(x->a, y->a) == 0 && cmp_opt(x->b, y->b) == 0;
}
static int cmp_item(const void *pa, const void *pb) {
    const named_item *x = pa, *y = pb;
    if (x->group != y->group) return x->group < y->group ? -1 : 1;
    int c = cmp_opt(x->a, y->a);
    if (c == 0) c = cmp_opt(x->b, y->b);
    if (c == 0) c = (x->line > y->line) - (x->line < y->line);
    return c;
}

/* Sorts items and returns the index of the earliest second occurrence (its
 * first occurrence precedes it in the array), or -1. */
static int earliest_duplicate(named_item *items, int n) {
    qsort(items, (size_t)n, sizeof *items, cmp_item);
    int best = -1;
    for (int i = 1; i < n; i++)
        if (same_name(&items[i - 1], &items[i]) && (i < 2 || !same_name(&items[i - 2], &items[i])))
            if (best < 0 || items[i].line < items[best].line) best = i;
    return best;
}

static int check_duplicates(parser *ps, ds_error *err) {
    int n = ps->n_sections > ps->n_entries ? ps->n_sections : ps->n_entries;
    named_item *items = malloc((size_t)(n ? n : 1) * sizeof *items);
    if (!items) return no_memory(ps, err);
    for (int i = 0; i < ps->n_sections; i++)
        items[i] = (named_item){0, ps->sections[i].name, ps->sections[i].arg, ps->sections[i].line};
    int s = earliest_duplicate(items, ps->n_sections);
    named_item dup_section = s >= 0 ? items[s] : (named_item){0};
    int first_section = s >= 0 ? items[s - 1].line : 0;
    for (int i = 0; i < ps->n_entries; i++)
        items[i] =
            (named_item){ps->entry_section[i], ps->entries[i].key, NULL, ps->entries[i].line};
    int k = earliest_duplicate(items, ps->n_entries);
    int rc = DS_OK;
    if (s >= 0 && (k < 0 || dup_section.line < items[k].line)) {
        rc = ds_error_set(err, DS_ERR_CONFIG,
                          "%s:%d: duplicate section [%s%s%s] (first at line %d): merge the two",
                          ps->file, dup_section.line, dup_section.a, dup_section.b ? " " : "",
                          dup_section.b ? dup_section.b : "", first_section);
    } else if (k >= 0) {
        const ds_ini_section *sec = &ps->sections[items[k].group];
        rc = ds_error_set(err, DS_ERR_CONFIG,
                          "%s:%d: duplicate key '%s' in [%s%s%s] (first set at line %d)", ps->file,
                          items[k].line, items[k].a, sec->name, sec->arg ? " " : "",
                          sec->arg ? sec->arg : "", items[k - 1].line);
    }
    free(items);
    return rc;
}

static int parse_lines(parser *ps, char *p, ds_error *err) {
    for (int line = 1;; line++) {
        char *nl = strchr(p, '\n');
        if (nl) *nl = '\0';
        size_t n = strlen(p);
        if (n && p[n - 1] == '\r') p[n - 1] = '\0';
        char *start = p;
        while (is_space(*start)) start++;
        int rc = DS_OK;
        if (*start == '[')
            rc = parse_header(ps, start, line, err);
        else if (*start && !is_comment(*start))
            rc = parse_entry(ps, start, line, err);
        if (rc != DS_OK) return rc;
        if (!nl) return DS_OK;
        p = nl + 1;
    }
}

void ds_ini_free(ds_ini *ini) {
    if (!ini) return;
    free(ini->text_);
    free(ini->sections_);
    free(ini->entries_);
    free(ini);
}

int ds_ini_parse(const char *text, size_t len, const char *name, size_t max_bytes, ds_ini **out,
                 ds_error *err) {
    *out = NULL;
    if (len > max_bytes) {
        char limit[32];
        format_limit(max_bytes, limit, sizeof limit);
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: %zu bytes is larger than the %s limit for a configuration file",
                            name, len, limit);
    }
    int rc = check_encoding(name, (const unsigned char *)text, len, err);
    if (rc != DS_OK) return rc;
    size_t name_len = strlen(name);
    parser ps = {.file = name};
    /* one block: the text, its terminator, then the file name */
    ps.text = malloc(len + 1 + name_len + 1);
    if (!ps.text) return no_memory(&ps, err);
    if (len) memcpy(ps.text, text, len);
    ps.text[len] = '\0';
    memcpy(ps.text + len + 1, name, name_len + 1);
    ps.file = ps.text + len + 1;
    char *body = ps.text;
    if (len >= 3 && memcmp(body, "\xEF\xBB\xBF", 3) == 0) body += 3; /* BOM */

    rc = parse_lines(&ps, body, err);
    if (rc == DS_OK && ps.n_sections == 0)
        rc = ds_error_set(err, DS_ERR_CONFIG, "%s: empty configuration (no [section] found)",
                          ps.file);
    if (rc == DS_OK) {
        /* entries are grouped by section, in order */
        ps.entry_section = malloc((size_t)(ps.n_entries ? ps.n_entries : 1) * sizeof(int));
        if (!ps.entry_section) rc = no_memory(&ps, err);
    }
    if (rc == DS_OK) {
        for (int s = 0, e = 0; s < ps.n_sections; s++)
            for (int k = 0; k < ps.sections[s].n_entries; k++) ps.entry_section[e++] = s;
        rc = check_duplicates(&ps, err);
    }
    ds_ini *ini = rc == DS_OK ? malloc(sizeof *ini) : NULL;
    if (rc == DS_OK && !ini) rc = no_memory(&ps, err);
    free(ps.entry_section);
    if (rc != DS_OK) {
        free(ps.text);
        free(ps.sections);
        free(ps.entries);
        return rc;
    }
    for (int s = 0, e = 0; s < ps.n_sections; s++) {
        /* a file without any key has no entries array at all */
        ps.sections[s].entries = ps.entries ? ps.entries + e : NULL;
        e += ps.sections[s].n_entries;
    }
    *ini = (ds_ini){.name = ps.file,
                    .n_sections = ps.n_sections,
                    .sections = ps.sections,
                    .text_ = ps.text,
                    .sections_ = ps.sections,
                    .entries_ = ps.entries};
    *out = ini;
    return DS_OK;
}

int ds_ini_load(const char *path, size_t max_bytes, ds_ini **out, ds_error *err) {
    *out = NULL;
    /* one byte past the limit: ds_ini_parse words "larger than" itself */
    char *buf = NULL;
    size_t len = 0;
    int rc = ds_file_read(path, max_bytes + 1, &buf, &len, err);
    if (rc == DS_ERR_RANGE) {
        char limit[32];
        format_limit(max_bytes, limit, sizeof limit);
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s: more than %zu bytes, larger than the %s limit for a "
                            "configuration file",
                            path, max_bytes, limit);
    }
    if (rc != DS_OK) return rc;
    rc = ds_ini_parse(buf, len, path, max_bytes, out, err);
    free(buf);
    return rc;
}
