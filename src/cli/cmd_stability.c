/* drillscope stability: characteristic roots of nominal drilling. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "ds_constants.h"
#include "ds_file.h"
#include "ds_json.h"
#include "ds_stability.h"

static void help(void) {
    printf("usage: drillscope stability CONFIG --scenario NAME [--set section.key=value]...\n"
           "                            [--json FILE] [--quiet]\n\n"
           "Linear stability of the scenario's nominal drilling (constant rotary speed and\n"
           "ROP, the bit drilling): the rightmost roots s of the characteristic function\n"
           "det Delta(s) of the linearised equations, in physical units (growth rate Re s/t*\n"
           "[1/s], angular frequency Im s/t* [rad/s], frequency [Hz], period [s]), each with\n"
           "the part of the string that holds most of its energy (axial string, torsional\n"
           "string, bit on the tool spring), and the number of roots in the open right half\n"
           "plane by the argument principle (a complex pair counts as two).  Every root with\n"
           "a growth rate above the printed edge is listed; each is refined by Newton and\n"
           "certified, and the count of the region must equal the roots found.\n"
           "--json writes the same as one object ('-' for stdout, which replaces the text).\n"
           "Exit status 1 if the roots cannot be resolved (nothing unverified is printed).\n");
}

static const char *model_name(ds_model_kind k) { return k == DS_MODEL_TOOL ? "tool" : "benchmark"; }

static void json_members(ds_json *j, const ds_scenario *s, const ds_stab_result *r) {
    ds_json_string(j, "scenario", s->name);
    ds_json_string(j, "model", model_name(s->run.model));
    ds_json_number_digits(j, "rotary_speed_rpm", s->phys.drive.rotary_speed * DS_RPM_PER_RAD_S, 15);
    ds_json_number_digits(j, "rop_ft_per_hr", s->phys.drive.rop * DS_FT_HR_PER_M_S, 15);
    ds_json_number(j, "t_star_s", r->t_star);
    ds_json_number(j, "delay_s", DS_TWO_PI / (s->phys.drive.rotary_speed * s->phys.bit.blades));
    ds_json_integer(j, "unstable_count", r->unstable_count);
    ds_json_bool(j, "stable", r->unstable_count == 0);
    /* what "every root is listed" covers */
    ds_json_number(j, "region_growth_above_per_s", r->sigma_edge / r->t_star);
    ds_json_integer(j, "region_count", r->region_count);
    ds_json_begin_array(j, "roots");
    for (int i = 0; i < r->n_roots; i++) {
        const ds_stab_root *x = &r->roots[i];
        ds_json_begin_object(j, NULL);
        ds_json_number(j, "growth_per_s", x->growth_per_s);
        ds_json_number(j, "frequency_rad_s", x->omega_rad_s);
        ds_json_number(j, "frequency_hz", x->frequency_hz);
        ds_json_number(j, "period_s", x->period_s); /* a real root: null */
        ds_json_string(j, "mode", ds_stab_mode_name(x->mode));
        ds_json_begin_object(j, "energy_share");
        ds_json_number(j, "axial_string", x->energy_share[DS_STAB_AXIAL_STRING]);
        ds_json_number(j, "torsional_string", x->energy_share[DS_STAB_TORSIONAL_STRING]);
        if (s->run.model == DS_MODEL_TOOL)
            ds_json_number(j, "tool_spring", x->energy_share[DS_STAB_TOOL_SPRING]);
        ds_json_end_object(j);
        ds_json_number(j, "bit_axial_over_rotary", x->bit_axial_over_rotary);
        ds_json_number(j, "s_re", x->s_re);
        ds_json_number(j, "s_im", x->s_im);
        ds_json_number(j, "residual", x->residual);
        ds_json_end_object(j);
    }
    ds_json_end_array(j);
}

static int write_json(const char *path, const ds_scenario *s, const ds_stab_result *r,
                      ds_error *err) {
    ds_json j;
    if (strcmp(path, "-") == 0) {
        ds_json_init(&j, stdout);
        ds_json_begin_object(&j, NULL);
        json_members(&j, s, r);
        ds_json_end_object(&j);
        fputc('\n', stdout);
        return DS_OK;
    }
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    ds_json_init(&j, f.fp);
    ds_json_begin_object(&j, NULL);
    json_members(&j, s, r);
    ds_json_end_object(&j);
    fputc('\n', f.fp);
    return ds_afile_commit(&f, err);
}

/* "12.3 s" for a time that may be infinite */
static void print_time(double t) {
    if (isfinite(t))
        printf(" %11.4g", t);
    else
        printf(" %11s", "-");
}

static void print_text(const ds_scenario *s, const ds_stab_result *r) {
    const int tool = s->run.model == DS_MODEL_TOOL;
    printf("%s: %s model, %.4g rev/min, %.4g ft/hr (t* = %.4g s, blade delay %.4g s)\n",
           s->name[0] ? s->name : "(base)", tool ? "antistall-tool" : "benchmark",
           s->phys.drive.rotary_speed * DS_RPM_PER_RAD_S, s->phys.drive.rop * DS_FT_HR_PER_M_S,
           r->t_star, DS_TWO_PI / (s->phys.drive.rotary_speed * s->phys.bit.blades));
    printf("\n  %12s %14s %11s %11s %8s  %s\n", "growth [1/s]", "omega [rad/s]", "f [Hz]",
           "period [s]", "ax/rot", "mode (its share of the energy)");
    for (int i = 0; i < r->n_roots; i++) {
        const ds_stab_root *x = &r->roots[i];
        printf("  %+12.5g %14.6g %11.5g", x->growth_per_s, x->omega_rad_s, x->frequency_hz);
        print_time(x->period_s);
        printf(" %8.3g  %s (%.0f %%)\n", x->bit_axial_over_rotary, ds_stab_mode_name(x->mode),
               100.0 * x->energy_share[x->mode]);
    }
    printf("\n  ax/rot: the mode's swing of the bit's axial velocity relative to V0 over that\n"
           "  of its rotary speed relative to Omega0 (well above 1: axial stick comes first)\n");
    printf("\n  every root with growth above %.4g 1/s is listed (Im s >= 0; the argument\n"
           "  principle counts %d there, a complex pair as two)\n",
           r->sigma_edge / r->t_star, r->region_count);
    int pairs = 0, real = 0;
    for (int i = 0; i < r->n_roots; i++)
        if (r->roots[i].growth_per_s > 0.0) {
            if (r->roots[i].omega_rad_s > 0.0)
                pairs++;
            else
                real++;
        }
    printf("  unstable: %d root%s in the open right half plane", r->unstable_count,
           r->unstable_count == 1 ? "" : "s");
    if (r->unstable_count > 0)
        printf(" (%d complex pair%s, %d real)", pairs, pairs == 1 ? "" : "s", real);
    printf("\n\n");
    const ds_stab_root *top = &r->roots[0];
    const double ratio = top->bit_axial_over_rotary;
    const char *stick = ratio > 2.0 ? "axial stick first"
                        : ratio < 0.5
                            ? "torsional stick first"
                            : "axial and torsional stick together (it keeps to its helix)";
    if (r->unstable_count == 0)
        printf("verdict: nominal drilling is linearly stable; the slowest mode (%s,\n"
               "%.4g Hz) decays with time constant %.4g s\n",
               ds_stab_mode_name(top->mode), top->frequency_hz, -1.0 / top->growth_per_s);
    else
        printf("verdict: nominal drilling is unstable; the %s mode grows fastest,\n"
               "by e every %.4g s at %.4g Hz, and brings the bit to\n%s\n",
               ds_stab_mode_name(top->mode), 1.0 / top->growth_per_s, top->frequency_hz, stick);
}

int ds_cmd_stability(int argc, char **argv) {
    ds_cli_common c = {0};
    const char *json_path = NULL;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            help();
            return DS_EXIT_OK;
        }
        if (strcmp(argv[i], "--json") == 0) {
            if (!(json_path = ds_cli_value(argc, argv, &i, "stability"))) return DS_EXIT_USAGE;
            continue;
        }
        int r = ds_cli_common_arg(&c, argc, argv, &i, "stability");
        if (r < 0) return DS_EXIT_USAGE;
        if (r == 0) {
            ds_cli_error("stability", "unknown option '%s' (see --help)", argv[i]);
            return DS_EXIT_USAGE;
        }
    }
    if (!c.config || !c.scenario) {
        ds_cli_error("stability", "needs CONFIG and --scenario NAME (see --help)");
        return DS_EXIT_USAGE;
    }
    ds_scenario s;
    int rc = ds_cli_load_scenario(&c, &s);
    if (rc) return rc;
    ds_error err;
    ds_stab_result res;
    rc = ds_stability(&s.phys, s.run.model, NULL, &res, &err);
    if (rc != DS_OK) {
        fprintf(stderr, "%s: scenario %s: %s\n", c.config, s.name, err.message);
        return ds_cli_exit_code(rc);
    }
    if (json_path && (rc = write_json(json_path, &s, &res, &err)) != DS_OK) {
        fprintf(stderr, "%s\n", err.message);
        return ds_cli_exit_code(rc);
    }
    if (!c.quiet && !(json_path && strcmp(json_path, "-") == 0)) print_text(&s, &res);
    return DS_EXIT_OK;
}
