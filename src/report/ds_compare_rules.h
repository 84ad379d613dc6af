/* ds_compare_rules: the tolerances of `drillscope compare`, per item.
 *
 * Items are named by path: a file ("fig05.png", "frames/ast_50/frame_00001.png"),
 * a JSON value ("summary.json:efficiency.ast_50", "summary.json:sweeps.bm_50.wob_mean_kN[3]")
 * or a CSV column ("fig10.csv:W_c_bm [kN]").  A rule names items by glob:
 * '*' matches any run of characters (including '.', '/', '[' and ':'), '?'
 * one character; everything else matches itself.
 *
 * A configuration file (read with ds_ini: errors are "FILE:LINE: ...") has
 * a [compare] section; other sections are left to other readers:
 *
 *   [compare]
 *   rtol = 1e-9                 # defaults for items no rule names
 *   atol = 1e-12
 *   image_rms = 0
 *   timings    = summary.json:timings_s.*  ignore
 *   efficiency = summary.json:efficiency.* summary.json:scenarios.*.efficiency  rtol 1e-3
 *   frames     = frames*.png  rms 1.5
 *   sweeps     = summary.json:sweeps.*  rtol 1e-6 atol 1e-9
 *
 * A rule is NAME = GLOB... TOLERANCE, where TOLERANCE is `ignore`, `exact`
 * (all zero) or any of `rtol X`, `atol X`, `rms X` (what it leaves out comes
 * from the defaults).  Rules are tried in file order and the first whose
 * glob matches wins; then the built-in rules (volatile members, below);
 * then the defaults.  A JSON value or CSV column no rule names takes the
 * rule of its file, if one names the file ("summary.json = rtol 1e-6").
 *
 * Built in, after the file's rules: members named software (the program's
 * version) or starting with "timing" (run times: summary.json's timings_s),
 * at any depth of any JSON file, are ignored. */
#ifndef DS_COMPARE_RULES_H
#define DS_COMPARE_RULES_H

#include <stddef.h>

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default tolerances.  Outputs are deterministic, so the defaults only
 * absorb the last printed digit (CSV cells carry 10 significant digits) and
 * round-off noise around zero; images must match pixel for pixel. */
#define DS_COMPARE_DEFAULT_RTOL 1e-9
#define DS_COMPARE_DEFAULT_ATOL 1e-12
#define DS_COMPARE_DEFAULT_IMAGE_RMS 0.0

/* The tolerance an item is compared with, and where it came from. */
typedef struct ds_compare_tol {
    int ignore;        /* not compared: reported as skipped */
    double rtol, atol; /* numbers: |new - baseline| <= atol + rtol |baseline| */
    double image_rms;  /* images: largest RMS (0-255, all channels) that passes */
    const char *rule;  /* "defaults", "built-in: ...", or the rule's name (owned by the rules) */
    int line;          /* the rule's line in the file, 0 if none */
} ds_compare_tol;

typedef struct ds_compare_rules ds_compare_rules;

/* Built-in rules and defaults only. */
int ds_compare_rules_new(ds_compare_rules **out, ds_error *err);
/* Reads the [compare] section of path (DS_ERR_CONFIG "FILE:LINE: ..." when
 * it is malformed or missing).  *out is owned by the caller. */
int ds_compare_rules_load(const char *path, ds_compare_rules **out, ds_error *err);
/* The same from text; name is used in messages. */
int ds_compare_rules_parse(const char *text, size_t len, const char *name, ds_compare_rules **out,
                           ds_error *err);
void ds_compare_rules_free(ds_compare_rules *r);

/* Overrides a default (the command line's --rtol, --atol, --image-rms);
 * a negative value keeps the one there is. */
void ds_compare_rules_set_defaults(ds_compare_rules *r, double rtol, double atol, double image_rms);
ds_compare_tol ds_compare_rules_defaults(const ds_compare_rules *r);

/* The tolerance of item; when no rule names it and file is not NULL, that
 * of file (the item's file, for values and columns). */
ds_compare_tol ds_compare_rules_lookup(const ds_compare_rules *r, const char *item,
                                       const char *file);

/* Number of rules read from the file, and each one (for reports). */
int ds_compare_rules_count(const ds_compare_rules *r);
/* its name, its value as written (globs and tolerance), its tolerance */
void ds_compare_rules_get(const ds_compare_rules *r, int i, const char **name, const char **value,
                          ds_compare_tol *tol);

/* 1 if text matches the glob pattern ('*' and '?' only). */
int ds_compare_rules_glob(const char *pattern, const char *text);

/* True when |b - a| <= atol + rtol |a| (a is the baseline); two NaN agree. */
int ds_compare_rules_numbers_agree(double a, double b, const ds_compare_tol *tol);

#ifdef __cplusplus
}
#endif
#endif
