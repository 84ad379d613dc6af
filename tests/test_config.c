/* ds_config and ds_ini: the malformed corpus, a good file, scenario and
 * override order, derived values, suggestions, limits, the key docs. */
#define _POSIX_C_SOURCE 200809L
#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "drillscope/ds_config.h"
#include "ds_config_keys.h"
#include "ds_ini.h"
#include "ds_test.h"

static const double PI = 3.14159265358979323846;

static int one_line(const char *s) { return s[0] != '\0' && strchr(s, '\n') == NULL; }

static int contains(const char *message, const char *want) {
    if (strstr(message, want)) return 1;
    fprintf(stderr, "  message: %s\n  wanted:  %s\n", message, want);
    return 0;
}

static ds_config *load_text(const char *text) {
    ds_config *cfg = NULL;
    ds_error err;
    int rc = ds_config_load_memory(text, strlen(text), "mem.ini", &cfg, &err);
    if (rc != DS_OK) fprintf(stderr, "unexpected: %s\n", err.message);
    CHECK(rc == DS_OK);
    return cfg;
}

/* The text fails to load with code and a message containing want. */
static void check_load_fails(const char *text, int code, const char *want) {
    ds_config *cfg = (ds_config *)&cfg; /* must be reset to NULL */
    ds_error err;
    CHECK(ds_config_load_memory(text, strlen(text), "mem.ini", &cfg, &err) == code);
    CHECK(cfg == NULL);
    CHECK(err.code == code);
    CHECK(contains(err.message, want));
    CHECK(one_line(err.message));
}

/* cfg loads but resolving fails with code and want */
static void check_resolve_fails(const ds_config *cfg, const char *scenario,
                                const char *const *overrides, int n, int code, const char *want) {
    ds_scenario s;
    ds_error err;
    CHECK(ds_config_resolve(cfg, scenario, overrides, n, &s, &err) == code);
    CHECK(err.code == code);
    CHECK(contains(err.message, want));
    CHECK(one_line(err.message));
}

/* ---- the malformed corpus ---------------------------------------------- */

static int status_code(const char *name) {
    if (strcmp(name, "CONFIG") == 0) return DS_ERR_CONFIG;
    if (strcmp(name, "RANGE") == 0) return DS_ERR_RANGE;
    return 1; /* no ds_status: the check below fails */
}

static int listed(char **names, int n, const char *name) {
    for (int i = 0; i < n; i++)
        if (strcmp(names[i], name) == 0) return 1;
    return 0;
}

static void test_corpus(const char *source_dir) {
    char dir[1024], path[2048], line[2048];
    snprintf(dir, sizeof dir, "%s/tests/configs_bad", source_dir);
    snprintf(path, sizeof path, "%s/EXPECTED", dir);
    FILE *fp = fopen(path, "r");
    CHECK(fp != NULL);
    if (!fp) return;
    char *names[256];
    int n_cases = 0;
    while (fgets(line, sizeof line, fp) && n_cases < 256) {
        if (line[0] == '#' || line[0] == '\n') continue;
        line[strcspn(line, "\n")] = '\0';
        char *name = strtok(line, "\t"), *status = strtok(NULL, "\t");
        char *scenario = strtok(NULL, "\t"), *want = strtok(NULL, "");
        CHECK(name && status && scenario && want);
        if (!(name && status && scenario && want)) continue;
        names[n_cases++] = strdup(name);
        snprintf(path, sizeof path, "%s/%s", dir, name);
        int code = status_code(status);
        ds_config *cfg = NULL;
        ds_error err;
        ds_error_clear(&err);
        int rc = ds_config_load(path, &cfg, &err);
        if (rc == DS_OK) {
            /* errors found only when resolving; every scenario must
             * resolve or fail cleanly */
            ds_scenario s;
            for (int i = 0; i < ds_config_scenario_count(cfg); i++)
                if (ds_config_resolve(cfg, ds_config_scenario_name(cfg, i), NULL, 0, &s, &err))
                    CHECK(one_line(err.message));
            rc = ds_config_resolve(cfg, strcmp(scenario, "-") ? scenario : NULL, NULL, 0, &s, &err);
            ds_config_free(cfg);
        } else {
            CHECK(cfg == NULL);
        }
        int ok =
            rc == code && err.code == code && strstr(err.message, want) && one_line(err.message);
        if (!ok)
            fprintf(stderr, "%s: status %s, message '%s'\n  wanted %s '%s'\n", name,
                    ds_status_name(rc), err.message, status, want);
        CHECK(ok);
    }
    fclose(fp);
    CHECK(n_cases >= 30);
    /* every file of the corpus has an expectation */
    DIR *d = opendir(dir);
    CHECK(d != NULL);
    int n_files = 0;
    for (struct dirent *e; d && (e = readdir(d));) {
        size_t len = strlen(e->d_name);
        if (len < 4 || strcmp(e->d_name + len - 4, ".ini") != 0) continue;
        n_files++;
        int found = listed(names, n_cases, e->d_name);
        if (!found) fprintf(stderr, "%s has no line in EXPECTED\n", e->d_name);
        CHECK(found);
    }
    if (d) closedir(d);
    CHECK(n_files == n_cases);
    for (int i = 0; i < n_cases; i++) free(names[i]);
}

/* ---- a good configuration ---------------------------------------------- */

static const char GOOD[] =
    "# the paper's case, written as an engineer would\n"
    "[bit]\n"
    "radius = 12.25 in   # 0.31115 m\n"
    "specific_energy = 60 MPa\n"
    "wearflat_length = 1.2 mm ; inline comment\n"
    "contact_strength=60MPa\n"
    "blades = 6\n"
    "zeta = 0.6\n"
    "\n"
    "[string]\r\n"
    "steel_density = 8000 kg/m^3\n"
    "shear_modulus = 77 GPa\n"
    "axial_damping = 67.7e3 N s/m\n"
    "[tool]\n"
    "lead_angle = 45 deg\n"
    "spring_stiffness = 9.5e5 N/m\n"
    "damping = 14.3e3 N*s/m\n"
    "[drive]\n"
    "rotary_speed = 50 rpm\n"
    "rop = 20 ft/hr\n"
    "[run]\n"
    "model = tool\n"
    "duration = 400 s\n"
    "step = 2 ms\n"
    "sample_rate = 100 Hz\n"
    "bit_rock = on\n"
    "[initial]\n"
    "bit_speed = -5 rev/min\n"
    "bit_depth = 1 mm\n"
    "\n"
    "[scenario bm_120]\n"
    "description = \"benchmark at 120 rpm, \\\"fast\\\" # not a comment\"  # a comment\n"
    "run.model = benchmark\n"
    "drive.rotary_speed = 120 rpm\n"
    "run.duration = 10 min\n"
    "[scenario heavy]\n"
    "string.mass = 2e5 kg\n"
    "string.torsional_stiffness = 273.9 N m/rad\n"
    "run.bit_rock = off\n";

static void test_good(void) {
    ds_config *cfg = load_text(GOOD);
    if (!cfg) return;
    CHECK(ds_config_scenario_count(cfg) == 2);
    CHECK(strcmp(ds_config_scenario_name(cfg, 0), "bm_120") == 0);
    CHECK(strcmp(ds_config_scenario_name(cfg, 1), "heavy") == 0);
    CHECK(ds_config_scenario_name(cfg, 2) == NULL);

    ds_scenario s;
    ds_error err;
    CHECK(ds_config_resolve(cfg, NULL, NULL, 0, &s, &err) == DS_OK);
    CHECK(strcmp(s.name, "") == 0);
    CHECK_NEAR(s.phys.bit.radius, 0.31115, 1e-15);
    CHECK_NEAR(s.phys.bit.specific_energy, 60e6, 1e-6);
    CHECK_NEAR(s.phys.bit.wearflat_length, 1.2e-3, 1e-18);
    CHECK_NEAR(s.phys.bit.contact_strength, 60e6, 1e-6);
    CHECK(s.phys.bit.blades == 6);
    CHECK_NEAR(s.phys.string.steel_density, 8000.0, 0.0);
    CHECK_NEAR(s.phys.string.shear_modulus, 77e9, 1e-3);
    CHECK_NEAR(s.phys.string.axial_damping, 67.7e3, 1e-9);
    CHECK_NEAR(s.phys.tool.lead_angle, PI / 4.0, 1e-15);
    CHECK_NEAR(s.phys.tool.spring_stiffness, 9.5e5, 1e-9);
    CHECK_NEAR(s.phys.tool.damping, 14.3e3, 1e-9);
    CHECK_NEAR(s.phys.drive.rotary_speed, 5.235987755982988, 1e-14);
    CHECK_NEAR(s.phys.drive.rop, 1.0 / 1.0 * 0.3048 * 20.0 / 3600.0, 1e-18);
    CHECK(s.run.model == DS_MODEL_TOOL);
    CHECK_NEAR(s.run.duration, 400.0, 0.0);
    CHECK_NEAR(s.run.step, 2e-3, 1e-18);
    CHECK_NEAR(s.run.sample_rate, 100.0, 0.0);
    CHECK(s.run.bit_rock == 1);
    CHECK_NEAR(s.run.initial.bit_speed, -5.0 * 2.0 * PI / 60.0, 1e-15);
    CHECK_NEAR(s.run.initial.bit_depth, 1e-3, 1e-18);
    /* resolved: derived from the geometry, not NaN */
    CHECK(isfinite(s.phys.string.mass) && s.phys.string.mass > 1.38e5 &&
          s.phys.string.mass < 1.39e5);
    CHECK(isfinite(s.phys.tool.lead) && s.phys.tool.lead > 0.0);

    /* scenario over base: its keys win, the rest comes from the base */
    CHECK(ds_config_resolve(cfg, "bm_120", NULL, 0, &s, &err) == DS_OK);
    CHECK(strcmp(s.name, "bm_120") == 0);
    CHECK(strcmp(s.description, "benchmark at 120 rpm, \"fast\" # not a comment") == 0);
    CHECK(s.run.model == DS_MODEL_BENCHMARK);
    CHECK_NEAR(s.phys.drive.rotary_speed, 120.0 * 2.0 * PI / 60.0, 1e-14);
    CHECK_NEAR(s.run.duration, 600.0, 0.0);
    CHECK_NEAR(s.phys.bit.radius, 0.31115, 1e-15);
    CHECK_NEAR(s.run.step, 2e-3, 1e-18);

    /* overrides over the scenario, in order: the last one wins */
    const char *const set[] = {"run.duration=300 s", " drive.rop = 6 m/h ", "run.duration=450 s",
                               "run.model=tool", "scenario.description=from the command line"};
    CHECK(ds_config_resolve(cfg, "bm_120", set, 5, &s, &err) == DS_OK);
    CHECK_NEAR(s.run.duration, 450.0, 0.0);
    CHECK_NEAR(s.phys.drive.rop, 6.0 / 3600.0, 1e-18);
    CHECK(s.run.model == DS_MODEL_TOOL);
    CHECK_NEAR(s.phys.drive.rotary_speed, 120.0 * 2.0 * PI / 60.0, 1e-14);
    CHECK(strcmp(s.description, "from the command line") == 0);

    /* derived values: NaN before ds_params_resolve, kept when set */
    CHECK(ds_config_apply(cfg, NULL, NULL, 0, &s, &err) == DS_OK);
    CHECK(isnan(s.phys.string.mass) && isnan(s.phys.string.inertia));
    CHECK(isnan(s.phys.string.torsional_stiffness) && isnan(s.phys.string.axial_stiffness));
    CHECK(isnan(s.phys.tool.lower_mass) && isnan(s.phys.tool.lower_inertia));
    CHECK(isnan(s.phys.tool.lead));
    CHECK(ds_config_apply(cfg, "heavy", NULL, 0, &s, &err) == DS_OK);
    CHECK_NEAR(s.phys.string.mass, 2e5, 0.0);
    CHECK_NEAR(s.phys.string.torsional_stiffness, 273.9, 1e-12);
    CHECK(isnan(s.phys.string.inertia));
    CHECK(s.run.bit_rock == 0);
    ds_scenario base;
    CHECK(ds_config_resolve(cfg, NULL, NULL, 0, &base, &err) == DS_OK);
    CHECK(ds_config_resolve(cfg, "heavy", NULL, 0, &s, &err) == DS_OK);
    CHECK_NEAR(s.phys.string.mass, 2e5, 0.0);
    CHECK_NEAR(s.phys.string.torsional_stiffness, 273.9, 1e-12);
    CHECK_NEAR(s.phys.string.inertia, base.phys.string.inertia, 0.0);
    CHECK(isfinite(s.phys.string.inertia));
    const char *const set_lead[] = {"tool.lead=100 mm"};
    CHECK(ds_config_resolve(cfg, NULL, set_lead, 1, &s, &err) == DS_OK);
    CHECK_NEAR(s.phys.tool.lead, 0.1, 1e-17);
    ds_config_free(cfg);
}

/* Defaults come from ds_params_defaults/ds_run_defaults. */
static void test_defaults(void) {
    ds_config *cfg = load_text("[bit]\n");
    if (!cfg) return;
    ds_scenario s;
    ds_error err;
    CHECK(ds_config_apply(cfg, NULL, NULL, 0, &s, &err) == DS_OK);
    ds_physical_params p;
    ds_run_settings r;
    ds_params_defaults(&p);
    ds_run_defaults(&r);
    CHECK_NEAR(s.phys.bit.radius, p.bit.radius, 0.0);
    CHECK_NEAR(s.phys.drive.rop, p.drive.rop, 0.0);
    CHECK_NEAR(s.run.duration, r.duration, 0.0);
    CHECK(s.run.model == r.model);
    CHECK(ds_config_scenario_count(cfg) == 0);
    ds_config_free(cfg);
}

static void test_overrides(void) {
    ds_config *cfg = load_text("[run]\nduration = 100 s\naverage_from = 50 s\n[scenario a]\n");
    if (!cfg) return;
    const char *const no_eq[] = {"run.duration"};
    check_resolve_fails(cfg, NULL, no_eq, 1, DS_ERR_CONFIG,
                        "--set: malformed override 'run.duration': expected section.key=value");
    const char *const no_key[] = {"=5 s"};
    check_resolve_fails(cfg, NULL, no_key, 1, DS_ERR_CONFIG, "--set: malformed override '=5 s'");
    const char *const no_dot[] = {"duration=5 s"};
    check_resolve_fails(cfg, NULL, no_dot, 1, DS_ERR_CONFIG, "--set: malformed override");
    const char *const typo[] = {"bit.radious=0.2 m"};
    check_resolve_fails(cfg, NULL, typo, 1, DS_ERR_CONFIG,
                        "--set: unknown key 'bit.radious'; did you mean 'bit.radius'?");
    const char *const ctl[] = {"scenario.description=a\tb"};
    check_resolve_fails(cfg, NULL, ctl, 1, DS_ERR_CONFIG, "--set: control character");
    const char *const neg[] = {"run.duration=-1 s"};
    check_resolve_fails(cfg, "a", neg, 1, DS_ERR_RANGE,
                        "--set: run.duration must be > 0 s (is -1 s)");
    const char *const unitless[] = {"run.duration=600"};
    check_resolve_fails(cfg, NULL, unitless, 1, DS_ERR_CONFIG,
                        "--set: run.duration needs a unit of time, e.g. 400 s");
    const char *const steps[] = {"run.step=1e-9 s"};
    check_resolve_fails(cfg, NULL, steps, 1, DS_ERR_RANGE,
                        "--set: run.duration / run.step is 1e+11 integration steps, above the "
                        "limit of 1e+10");
    const char *const window[] = {"run.duration=20 s"};
    check_resolve_fails(cfg, NULL, window, 1, DS_ERR_RANGE,
                        "--set: run.average_from (50 s) must be before the end of the run");
    /* an override can also repair the file's value */
    const char *const fix[] = {"run.duration=20 s", "run.average_from=0 s"};
    ds_scenario s;
    ds_error err;
    CHECK(ds_config_resolve(cfg, NULL, fix, 2, &s, &err) == DS_OK);
    CHECK_NEAR(s.run.average_from, 0.0, 0.0);
    ds_config_free(cfg);
}

/* Cross-key errors point at the line that set the key last. */
static void test_blame(void) {
    ds_config *cfg = load_text("[run]\n"
                               "duration = 300 s\n"
                               "average_from = 100 s\n"
                               "[scenario short]\n"
                               "run.model = benchmark\n"
                               "run.duration = 60 s\n"
                               "[scenario quiet]\n"
                               "run.model = benchmark\n");
    if (!cfg) return;
    check_resolve_fails(
        cfg, "short", NULL, 0, DS_ERR_RANGE,
        "mem.ini:6: scenario short: run.average_from (100 s) must be before the end of the run "
        "(run.duration = 60 s)");
    check_resolve_fails(cfg, "nope", NULL, 0, DS_ERR_CONFIG,
                        "mem.ini: unknown scenario 'nope'; the file defines: short, quiet");
    ds_scenario s;
    ds_error err;
    CHECK(ds_config_resolve(cfg, "quiet", NULL, 0, &s, &err) == DS_OK);
    ds_config_free(cfg);

    cfg = load_text("[bit]\n");
    if (!cfg) return;
    check_resolve_fails(cfg, "x", NULL, 0, DS_ERR_CONFIG,
                        "unknown scenario 'x'; the file defines no scenarios");
    ds_config_free(cfg);
}

static void test_suggestions(void) {
    check_load_fails(
        "[drive]\nrotary_sped = 50 rpm\n", DS_ERR_CONFIG,
        "mem.ini:2: unknown key 'drive.rotary_sped'; did you mean 'drive.rotary_speed'?");
    check_load_fails("[run]\nrun.duration = 5 s\n", DS_ERR_CONFIG,
                     "unknown key 'run.run.duration'; did you mean 'run.duration'?");
    check_load_fails("[scenario a]\nbit.blads = 3\n", DS_ERR_CONFIG,
                     "mem.ini:2: unknown key 'bit.blads'; did you mean 'bit.blades'?");
    check_load_fails("[tol]\n", DS_ERR_CONFIG,
                     "mem.ini:1: unknown section [tol]; did you mean [tool]?");
    check_load_fails("[run]\nmodel = benchmrk\n", DS_ERR_CONFIG, "did you mean 'benchmark'?");
    /* nothing close: no suggestion */
    ds_config *cfg = NULL;
    ds_error err;
    const char far[] = "[bit]\nxyzzy = 1\n";
    CHECK(ds_config_load_memory(far, strlen(far), "mem.ini", &cfg, &err) == DS_ERR_CONFIG);
    CHECK(contains(err.message, "mem.ini:2: unknown key 'bit.xyzzy'"));
    CHECK(strstr(err.message, "did you mean") == NULL);
    check_load_fails("[run]\nmodel = quantum\n", DS_ERR_CONFIG,
                     "run.model must be one of benchmark, tool, got 'quantum'");
}

static void test_values(void) {
    ds_config *cfg = load_text("[run]\n"
                               "bit_rock = No\n"
                               "model = benchmark\n"
                               "[bit]\n"
                               "blades = +3\n"
                               "radius = 6.3 in\n"
                               "[tool]\n"
                               "lead_angle = 0.5 rad\n"
                               "[scenario unquoted]\n"
                               "description = plain text, kept as written\n");
    if (!cfg) return;
    ds_scenario s;
    ds_error err;
    CHECK(ds_config_resolve(cfg, "unquoted", NULL, 0, &s, &err) == DS_OK);
    CHECK(s.run.bit_rock == 0);
    CHECK(s.phys.bit.blades == 3);
    CHECK_NEAR(s.phys.tool.lead_angle, 0.5, 0.0);
    CHECK(strcmp(s.description, "plain text, kept as written") == 0);
    ds_config_free(cfg);
    for (int i = 0; i < 8; i++) {
        static const char *const words[] = {"on", "off", "true", "false", "YES", "no", "1", "0"};
        char text[64];
        snprintf(text, sizeof text, "[run]\nbit_rock = %s\n", words[i]);
        cfg = load_text(text);
        if (!cfg) continue;
        CHECK(ds_config_apply(cfg, NULL, NULL, 0, &s, &err) == DS_OK);
        CHECK(s.run.bit_rock == (i % 2 == 0));
        ds_config_free(cfg);
    }
    check_load_fails("[bit]\nblades = 1234567890\n", DS_ERR_CONFIG, "expects a whole number");
    check_load_fails("[bit]\nblades = 65\n", DS_ERR_RANGE,
                     "bit.blades must be between 1 and 64 (is 65)");
    check_load_fails("[bit]\nwearflat_length = -1 mm\n", DS_ERR_RANGE,
                     "bit.wearflat_length must be >= 0 mm (is -1 mm)");
    check_load_fails("[bit]\nradius =\n", DS_ERR_CONFIG,
                     "mem.ini:2: bit.radius: expected a number");
    check_load_fails("[scenario a]\nrun.model = \"tool\"\n", DS_ERR_CONFIG,
                     "takes a value without quotes");
}

static void test_limits(const char *binary_dir) {
    /* at the limit is fine, one byte more is not */
    size_t n = (size_t)DS_INI_MAX_BYTES;
    char *big = malloc(n + 1);
    CHECK(big != NULL);
    if (!big) return;
    memset(big, '#', n + 1);
    memcpy(big, "[bit]\n", 6);
    big[n - 1] = '\n';
    ds_config *cfg = NULL;
    ds_error err;
    CHECK(ds_config_load_memory(big, n, "big.ini", &cfg, &err) == DS_OK);
    ds_config_free(cfg);
    CHECK(ds_config_load_memory(big, n + 1, "big.ini", &cfg, &err) == DS_ERR_CONFIG);
    CHECK(contains(err.message, "big.ini: 1048577 bytes is larger than the 1 MiB limit"));

    /* the same through a file, which is read only up to the limit */
    char path[1024];
    snprintf(path, sizeof path, "%s/test_config_big.ini", binary_dir);
    FILE *fp = fopen(path, "wb");
    CHECK(fp != NULL);
    if (fp) {
        for (int i = 0; i < 3; i++) fwrite(big, 1, n, fp);
        fclose(fp);
        CHECK(ds_config_load(path, &cfg, &err) == DS_ERR_CONFIG);
        CHECK(contains(err.message, "test_config_big.ini: more than 1048576 bytes, larger than "
                                    "the 1 MiB limit"));
        CHECK(cfg == NULL);
        remove(path);
    }
    free(big);

    CHECK(ds_config_load("/nonexistent/drillscope.ini", &cfg, &err) == DS_ERR_IO);
    CHECK(contains(err.message,
                   "/nonexistent/drillscope.ini: cannot read: No such file or directory"));
    CHECK(cfg == NULL);
    CHECK(ds_config_load(binary_dir, &cfg, &err) == DS_ERR_IO);
    CHECK(contains(err.message, "is a directory, not a regular file"));

    /* a byte-order mark is text; so are UTF-8 descriptions */
    /* names are ASCII: 'é' is not a name character */
    check_load_fails("\xEF\xBB\xBF[scenario caf\xC3\xA9]\n", DS_ERR_CONFIG,
                     "mem.ini:1: invalid character '?' in section header");
    cfg =
        load_text("\xEF\xBB\xBF[scenario cafe]\ndescription = \"\xE2\x80\x94 \xF0\x9F\x9B\xA2\"\n");
    ds_config_free(cfg);
    check_load_fails("[scenario a]\ndescription = \"\xED\xA0\x80\"\n", DS_ERR_CONFIG,
                     "mem.ini:2: invalid UTF-8 (byte 0xED)");
    check_load_fails("[scenario a]\ndescription = \"\xE2\x80\"\n", DS_ERR_CONFIG,
                     "invalid UTF-8 (byte 0xE2)");
    const char nul[] = "[bit]\n\0";
    CHECK(ds_config_load_memory(nul, sizeof nul - 1, "nul.ini", &cfg, &err) == DS_ERR_CONFIG);
    CHECK(contains(err.message, "nul.ini:2: NUL byte"));
}

static void test_ini(void) {
    const char text[] = "[a]\n"
                        "  k = v w  # c\n"
                        "q = \"x \\\\ \\\" y\"\n"
                        "e =\n"
                        "h = a#b\n"
                        "[scenario s1]\n"
                        "x.y = 1\n";
    ds_ini *ini = NULL;
    ds_error err;
    CHECK(ds_ini_parse(text, sizeof text - 1, "t.ini", DS_INI_MAX_BYTES, &ini, &err) == DS_OK);
    if (!ini) return;
    CHECK(strcmp(ini->name, "t.ini") == 0);
    CHECK(ini->n_sections == 2);
    const ds_ini_section *a = &ini->sections[0];
    CHECK(strcmp(a->name, "a") == 0 && a->arg == NULL && a->line == 1 && a->n_entries == 4);
    CHECK(strcmp(a->entries[0].key, "k") == 0 && strcmp(a->entries[0].value, "v w") == 0);
    CHECK(a->entries[0].line == 2 && !a->entries[0].quoted);
    CHECK(strcmp(a->entries[1].value, "x \\ \" y") == 0 && a->entries[1].quoted);
    CHECK(strcmp(a->entries[2].value, "") == 0 && a->entries[2].line == 4);
    CHECK(strcmp(a->entries[3].value, "a#b") == 0);
    const ds_ini_section *s = &ini->sections[1];
    CHECK(strcmp(s->name, "scenario") == 0 && strcmp(s->arg, "s1") == 0 && s->line == 6);
    CHECK(s->n_entries == 1 && s->entries[0].line == 7);
    ds_ini_free(ini);
    /* text need not be NUL-terminated: the length is what counts */
    CHECK(ds_ini_parse("[a]\nk = 1XYZ", 9, "t.ini", DS_INI_MAX_BYTES, &ini, &err) == DS_OK);
    if (ini) CHECK(strcmp(ini->sections[0].entries[0].value, "1") == 0);
    ds_ini_free(ini);
    CHECK(ds_ini_parse("[a]\n", 4, "t.ini", 3, &ini, &err) == DS_ERR_CONFIG);
    CHECK(contains(err.message, "t.ini: 4 bytes is larger than the 3 bytes limit"));
    CHECK(ini == NULL);
}

static void test_keys(void) {
    int n = ds_config_key_count();
    CHECK(n >= 52); /* every key of ds_params.h, ds_run_settings and [report] */
    CHECK(ds_config_key_at(n) == NULL && ds_config_key_at(-1) == NULL);
    CHECK(ds_config_find_key("bit.radius") == ds_config_key_at(0));
    CHECK(ds_config_find_key("bit.nothing") == NULL);
    FILE *fp = tmpfile();
    CHECK(fp != NULL);
    if (!fp) return;
    ds_config_print_keys(fp);
    long size = ftell(fp);
    CHECK(size > 0);
    char *doc = calloc(1, (size_t)size + 1);
    rewind(fp);
    CHECK(doc && fread(doc, 1, (size_t)size, fp) == (size_t)size);
    fclose(fp);
    if (!doc) return;
    for (int i = 0; i < n; i++) {
        const ds_config_key *k = ds_config_key_at(i);
        CHECK(strstr(doc, k->name) != NULL);
        CHECK(k->help && k->help[0]);
        /* every key is settable through the table */
        CHECK(ds_config_find_key(k->name) == k);
    }
    CHECK(contains(doc, "[scenario NAME]"));
    CHECK(contains(doc, "bit.radius"));
    CHECK(contains(doc, "length [m]"));
    CHECK(contains(doc, "default 0.16 m, > 0 m"));
    CHECK(contains(doc, "default 50 rpm"));
    CHECK(contains(doc, "default 20 ft/hr"));
    CHECK(contains(doc, "default 5 ms"));
    CHECK(contains(doc, "default 45 deg, > 0 deg and < 90 deg"));
    CHECK(contains(doc, "default derived from the geometry"));
    CHECK(contains(doc, "benchmark|tool"));
    CHECK(contains(doc, "default on"));
    CHECK(contains(doc, "between 1 and 64"));
    free(doc);
}

int main(void) {
    const char *source_dir = getenv("DS_SOURCE_DIR");
    const char *binary_dir = getenv("DS_BINARY_DIR");
    CHECK(source_dir != NULL && binary_dir != NULL);
    if (!source_dir || !binary_dir) return ds_test_finish();
    test_corpus(source_dir);
    DS_RUN(test_good);
    DS_RUN(test_defaults);
    DS_RUN(test_overrides);
    DS_RUN(test_blame);
    DS_RUN(test_suggestions);
    DS_RUN(test_values);
    test_limits(binary_dir);
    DS_RUN(test_ini);
    DS_RUN(test_keys);
    return ds_test_finish();
}
