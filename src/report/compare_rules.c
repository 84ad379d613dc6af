/* ds_compare_rules: the [compare] section parsed into an ordered rule list. */
#include "ds_compare_rules.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_ini.h"

enum { MAX_GLOBS = 16 };

typedef struct rule {
    const char *name; /* the key (owned by the ini) or a static name */
    const char *globs_text;
    char *globs_copy; /* the value cut into words (owned) */
    const char *globs[MAX_GLOBS];
    int n_globs;
    int has_rtol, has_atol, has_rms;
    ds_compare_tol tol;
} rule;

struct ds_compare_rules {
    ds_ini *ini; /* keeps the names alive; NULL without a file */
    rule *rules;
    int n_rules; /* from the file */
    ds_compare_tol defaults;
};

/* Volatile members of any JSON file: never compared. */
static const struct {
    const char *glob;
    const char *name;
} BUILT_IN[] = {
    {"*.json:software", "built-in: the program's version"},
    {"*.json:*.software", "built-in: the program's version"},
    {"*.json:timing*", "built-in: run times"},
    {"*.json:*.timing*", "built-in: run times"},
};
enum { N_BUILT_IN = (int)(sizeof BUILT_IN / sizeof BUILT_IN[0]) };

int ds_compare_rules_glob(const char *pattern, const char *text) {
    /* the classic greedy match with one backtrack point: O(len(p) len(t)) */
    const char *p = pattern, *t = text, *star = NULL, *resume = NULL;
    while (*t) {
        if (*p == '*') {
            star = p++;
            resume = t;
        } else if (*p == '?' || *p == *t) {
            p++;
            t++;
        } else if (star) {
            p = star + 1;
            t = ++resume;
        } else {
            return 0;
        }
    }
    while (*p == '*') p++;
    return *p == '\0';
}

int ds_compare_rules_numbers_agree(double a, double b, const ds_compare_tol *tol) {
    if (isnan(a) || isnan(b)) return isnan(a) && isnan(b);
    if (a == b) return 1; /* also equal infinities */
    return fabs(b - a) <= tol->atol + tol->rtol * fabs(a);
}

static ds_compare_rules *alloc_rules(void) {
    ds_compare_rules *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    r->defaults = (ds_compare_tol){.rtol = DS_COMPARE_DEFAULT_RTOL,
                                   .atol = DS_COMPARE_DEFAULT_ATOL,
                                   .image_rms = DS_COMPARE_DEFAULT_IMAGE_RMS,
                                   .rule = "defaults"};
    return r;
}

int ds_compare_rules_new(ds_compare_rules **out, ds_error *err) {
    *out = alloc_rules();
    return *out ? DS_OK : ds_error_set(err, DS_ERR_NOMEM, "compare rules: out of memory");
}

void ds_compare_rules_free(ds_compare_rules *r) {
    if (!r) return;
    for (int i = 0; i < r->n_rules; i++) free(r->rules[i].globs_copy);
    free(r->rules);
    ds_ini_free(r->ini);
    free(r);
}

/* A tolerance value: a finite number >= 0, all of the word. */
static int parse_amount(const char *word, double *out) {
    if (!word) return 0;
    char *end;
    double x = strtod(word, &end);
    if (end == word || *end || !isfinite(x) || x < 0) return 0;
    *out = x;
    return 1;
}

static int is_keyword(const char *w) {
    return strcmp(w, "ignore") == 0 || strcmp(w, "exact") == 0 || strcmp(w, "rtol") == 0 ||
           strcmp(w, "atol") == 0 || strcmp(w, "rms") == 0;
}

static int parse_rule(const ds_ini *ini, const ds_ini_entry *e, rule *ru, ds_error *err) {
    const char *file = ini->name;
    *ru = (rule){.name = e->key, .globs_text = e->value};
    ru->globs_copy = malloc(strlen(e->value) + 1);
    if (!ru->globs_copy) return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", file);
    strcpy(ru->globs_copy, e->value);
    char *words[2 * MAX_GLOBS + 8];
    int n = 0;
    for (char *p = ru->globs_copy; *p;) {
        if (*p == ' ' || *p == '\t') {
            *p++ = '\0';
            continue;
        }
        if (n == (int)(sizeof words / sizeof words[0]))
            return ds_error_set(err, DS_ERR_CONFIG, "%s:%d: rule '%s' has too many words", file,
                                e->line, e->key);
        words[n++] = p;
        while (*p && *p != ' ' && *p != '\t') p++;
    }
    int k = 0;
    while (k < n && !is_keyword(words[k])) {
        if (ru->n_globs == MAX_GLOBS)
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d: rule '%s' has more than %d globs: "
                                "split it",
                                file, e->line, e->key, MAX_GLOBS);
        ru->globs[ru->n_globs++] = words[k++];
    }
    if (ru->n_globs == 0)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s:%d: rule '%s' names nothing: write NAME = GLOB... TOLERANCE, e.g. "
                            "'summary.json:efficiency.* rtol 1e-3'",
                            file, e->line, e->key);
    if (k == n)
        return ds_error_set(err, DS_ERR_CONFIG,
                            "%s:%d: rule '%s' has no tolerance: end it with ignore, exact, or "
                            "rtol X, atol X, rms X",
                            file, e->line, e->key);
    ru->tol.rule = e->key;
    ru->tol.line = e->line;
    while (k < n) {
        const char *w = words[k];
        if (strcmp(w, "ignore") == 0 || strcmp(w, "exact") == 0) {
            if (n - k != 1 || ru->has_rtol || ru->has_atol || ru->has_rms)
                return ds_error_set(err, DS_ERR_CONFIG,
                                    "%s:%d: rule '%s': '%s' stands alone "
                                    "after the globs",
                                    file, e->line, e->key, w);
            if (w[0] == 'i') ru->tol.ignore = 1;
            ru->has_rtol = ru->has_atol = ru->has_rms = 1;
            break;
        }
        if (!is_keyword(w))
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d: rule '%s': '%s' after the tolerance: globs come first, "
                                "then ignore, exact, or rtol X, atol X, rms X",
                                file, e->line, e->key, w);
        double x;
        if (!parse_amount(k + 1 < n ? words[k + 1] : NULL, &x))
            return ds_error_set(err, DS_ERR_CONFIG,
                                "%s:%d: rule '%s': '%s' needs a number >= 0, found '%s'", file,
                                e->line, e->key, w, k + 1 < n ? words[k + 1] : "nothing");
        int *has = w[0] == 'r' && w[1] == 't' ? &ru->has_rtol
                   : w[0] == 'a'              ? &ru->has_atol
                                              : &ru->has_rms;
        if (*has)
            return ds_error_set(err, DS_ERR_CONFIG, "%s:%d: rule '%s': '%s' given twice", file,
                                e->line, e->key, w);
        *has = 1;
        if (has == &ru->has_rtol)
            ru->tol.rtol = x;
        else if (has == &ru->has_atol)
            ru->tol.atol = x;
        else
            ru->tol.image_rms = x;
        k += 2; /* the keyword and its number */
    }
    return DS_OK;
}

static int parse_default(const ds_ini *ini, const ds_ini_entry *e, double *out, ds_error *err) {
    if (!parse_amount(e->value, out))
        return ds_error_set(err, DS_ERR_CONFIG, "%s:%d: %s needs a number >= 0, found '%s'",
                            ini->name, e->line, e->key, e->value);
    return DS_OK;
}

static int from_ini(ds_ini *ini, ds_compare_rules **out, ds_error *err) {
    *out = NULL;
    const ds_ini_section *sec = NULL;
    for (int i = 0; i < ini->n_sections; i++)
        if (strcmp(ini->sections[i].name, "compare") == 0) {
            if (ini->sections[i].arg)
                return ds_error_set(err, DS_ERR_CONFIG,
                                    "%s:%d: [compare %s]: the section takes no name; rules are "
                                    "entries of [compare]",
                                    ini->name, ini->sections[i].line, ini->sections[i].arg);
            sec = &ini->sections[i];
        }
    if (!sec) return ds_error_set(err, DS_ERR_CONFIG, "%s: no [compare] section", ini->name);
    ds_compare_rules *r = alloc_rules();
    if (r) r->rules = calloc((size_t)sec->n_entries + 1, sizeof *r->rules);
    if (!r || !r->rules) {
        ds_compare_rules_free(r);
        return ds_error_set(err, DS_ERR_NOMEM, "%s: out of memory", ini->name);
    }
    int rc = DS_OK;
    for (int i = 0; i < sec->n_entries && rc == DS_OK; i++) {
        const ds_ini_entry *e = &sec->entries[i];
        if (strcmp(e->key, "rtol") == 0)
            rc = parse_default(ini, e, &r->defaults.rtol, err);
        else if (strcmp(e->key, "atol") == 0)
            rc = parse_default(ini, e, &r->defaults.atol, err);
        else if (strcmp(e->key, "image_rms") == 0)
            rc = parse_default(ini, e, &r->defaults.image_rms, err);
        else {
            rc = parse_rule(ini, e, &r->rules[r->n_rules], err);
            r->n_rules++; /* counted even on failure, so that free() releases its words */
        }
    }
    if (rc != DS_OK) {
        ds_compare_rules_free(r);
        return rc;
    }
    r->ini = ini;
    *out = r;
    return DS_OK;
}

int ds_compare_rules_load(const char *path, ds_compare_rules **out, ds_error *err) {
    *out = NULL;
    ds_ini *ini;
    int rc = ds_ini_load(path, DS_INI_MAX_BYTES, &ini, err);
    if (rc != DS_OK) return rc;
    rc = from_ini(ini, out, err);
    if (rc != DS_OK) ds_ini_free(ini);
    return rc;
}

int ds_compare_rules_parse(const char *text, size_t len, const char *name, ds_compare_rules **out,
                           ds_error *err) {
    *out = NULL;
    ds_ini *ini;
    int rc = ds_ini_parse(text, len, name, DS_INI_MAX_BYTES, &ini, err);
    if (rc != DS_OK) return rc;
    rc = from_ini(ini, out, err);
    if (rc != DS_OK) ds_ini_free(ini);
    return rc;
}

void ds_compare_rules_set_defaults(ds_compare_rules *r, double rtol, double atol,
                                   double image_rms) {
    if (rtol >= 0) r->defaults.rtol = rtol;
    if (atol >= 0) r->defaults.atol = atol;
    if (image_rms >= 0) r->defaults.image_rms = image_rms;
}

ds_compare_tol ds_compare_rules_defaults(const ds_compare_rules *r) { return r->defaults; }

/* The rule's tolerance with what it leaves out taken from the defaults. */
static ds_compare_tol complete(const ds_compare_rules *r, const rule *ru) {
    ds_compare_tol t = ru->tol;
    if (!ru->has_rtol) t.rtol = r->defaults.rtol;
    if (!ru->has_atol) t.atol = r->defaults.atol;
    if (!ru->has_rms) t.image_rms = r->defaults.image_rms;
    return t;
}

static int find(const ds_compare_rules *r, const char *item, ds_compare_tol *out) {
    for (int i = 0; i < r->n_rules; i++)
        for (int g = 0; g < r->rules[i].n_globs; g++)
            if (ds_compare_rules_glob(r->rules[i].globs[g], item)) {
                *out = complete(r, &r->rules[i]);
                return 1;
            }
    for (int i = 0; i < N_BUILT_IN; i++)
        if (ds_compare_rules_glob(BUILT_IN[i].glob, item)) {
            *out = r->defaults;
            out->ignore = 1;
            out->rule = BUILT_IN[i].name;
            out->line = 0;
            return 1;
        }
    return 0;
}

ds_compare_tol ds_compare_rules_lookup(const ds_compare_rules *r, const char *item,
                                       const char *file) {
    ds_compare_tol t;
    if (find(r, item, &t)) return t;
    if (file && find(r, file, &t)) return t;
    return r->defaults;
}

int ds_compare_rules_count(const ds_compare_rules *r) { return r->n_rules; }

void ds_compare_rules_get(const ds_compare_rules *r, int i, const char **name, const char **value,
                          ds_compare_tol *tol) {
    *name = r->rules[i].name;
    *value = r->rules[i].globs_text;
    *tol = complete(r, &r->rules[i]);
}
