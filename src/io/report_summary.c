/* report_summary: the comparison with the paper and summary.json. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "drillscope/ds_file.h"
#include "drillscope/ds_json.h"
#include "drillscope/ds_results.h"
#include "io/report_impl.h"

static const double FT_PER_HR = 0.3048 / 3600.0;

static int ok(const ds_report_data *d, int s) { return d->run[s].stats.status == DS_OK; }

/* Largest wearflat reduction 1 - <W_f>/W_f,max over a sweep [%]. */
static double max_wf_reduction(const ds_report_data *d, int s) {
    double best = (double)NAN;
    const double wf_max = d->rec[s].groups.wf_max;
    for (int p = 0; p < d->points; p++) {
        const ds_sim_stats *st = &d->sweep[s][p].stats;
        if (st->status != DS_OK) continue;
        double r = 100.0 * (1.0 - st->wf_mean / wf_max);
        if (!(r <= best)) best = r;
    }
    return best;
}

static void relative(ds_comparison *c, double tolerance) {
    double dev = (c->ours - c->paper) / c->paper;
    snprintf(c->deviation, sizeof c->deviation, "%+.1f %%", 100.0 * dev);
    c->agrees = fabs(dev) <= tolerance;
}

static void points(ds_comparison *c, double tolerance) {
    double dev = c->ours - c->paper;
    snprintf(c->deviation, sizeof c->deviation, "%+.1f points", dev);
    c->agrees = fabs(dev) <= tolerance;
}

int ds_report_compare(const ds_report_data *d, ds_comparison *rows) {
    int n = 0;
    const double nan = (double)NAN;
    static const char *const eff_items[4] = {
        "efficiency, benchmark, 50 rev/min (Table 2)", "efficiency, with tool, 50 rev/min (Table 2)",
        "efficiency, benchmark, 120 rev/min (Table 2)",
        "efficiency, with tool, 120 rev/min (Table 2)"};
    static const double eff_paper[4] = {0.321, 0.372, 0.166, 0.205};
    static const char *const eff_text[4] = {"0.321", "0.372", "0.166", "0.205"};
    for (int s = 0; s < 4; s++) {
        ds_comparison *c = &rows[n++];
        memset(c, 0, sizeof *c);
        c->item = eff_items[s];
        c->paper_text = eff_text[s];
        c->paper = eff_paper[s];
        c->ours = ok(d, s) ? d->run[s].stats.efficiency : nan;
        snprintf(c->ours_text, sizeof c->ours_text, "%.3f", c->ours);
        relative(c, 0.05);
        if (!ok(d, s)) {
            snprintf(c->reason, sizeof c->reason, "the run stopped: %s", d->run[s].stats.message);
        } else if (!c->agrees && (s == DS_AST_50 || s == DS_AST_120)) {
            const ds_sim_stats *st = &d->run[s].stats;
            const double wf_max = d->rec[s].groups.wf_max;
            /* the W_f reduction Table 2 would need, with T_c at the run's <d_n> */
            const ds_scenario *sc = &d->scen[s];
            const double a = sc->phys.bit.radius, eps = sc->phys.bit.specific_energy;
            const double drev = 2.0 * 3.14159265358979 * sc->phys.drive.rop / sc->phys.drive.rotary_speed;
            const double t_needed = eps / eff_paper[s] * a * a * drev / 2.0;
            const double wf_needed = (t_needed - st->tc_mean) / (0.5 * sc->phys.bit.mu * sc->phys.bit.xi * a);
            snprintf(c->reason, sizeof c->reason,
                     "Table 2's value needs <T> = %.2f kN m, i.e. <W_f> %.0f %% below W_f,max "
                     "at 20 ft/hr with this run's cutting torque; the model gives %.1f %% "
                     "(%.2f kN m). The paper's text reports that reduction only as the "
                     "largest over V_0 (\"up to %s\"), and does not state its averaging "
                     "window or how the tool model treats torsional stick, which this run "
                     "spends %.0f %% of its time in; MODEL.md also notes the printed numbers "
                     "are not mutually consistent.",
                     t_needed / 1e3, 100.0 * (1.0 - wf_needed / wf_max),
                     100.0 * (1.0 - st->wf_mean / wf_max), st->tob_mean / 1e3,
                     s == DS_AST_50 ? "20 %" : "10 %", 100.0 * st->torsional_stick_fraction);
        } else if (!c->agrees) {
            snprintf(c->reason, sizeof c->reason,
                     "the benchmark stays close to its nominal state (W_f at W_f,max), whose "
                     "efficiency is eps/(eps + mu xi l_n sigma/d_n0)");
        }
    }
    static const char *const rop_items[4] = {
        "ROP at <W> = 75 kN, benchmark, 50 rev/min (Fig. 7a)",
        "ROP at <W> = 75 kN, with tool, 50 rev/min (Fig. 7a)",
        "ROP at <W> = 75 kN, benchmark, 120 rev/min (Fig. 7b)",
        "ROP at <W> = 75 kN, with tool, 120 rev/min (Fig. 7b)"};
    static const double rop_paper[4] = {10.0, 22.9, 15.7, 23.8};
    static const char *const rop_text[4] = {"10 ft/hr", "22.9 ft/hr", "15.7 ft/hr", "23.8 ft/hr"};
    for (int s = 0; s < 4; s++) {
        ds_comparison *c = &rows[n++];
        memset(c, 0, sizeof *c);
        c->item = rop_items[s];
        c->paper_text = rop_text[s];
        c->paper = rop_paper[s];
        c->ours = d->rop_at_target[s] / FT_PER_HR;
        snprintf(c->ours_text, sizeof c->ours_text, "%.1f ft/hr", c->ours);
        if (isnan(c->ours)) snprintf(c->ours_text, sizeof c->ours_text, "not reached");
        relative(c, 0.05);
        if (!c->agrees && s == DS_AST_120) {
            const double ours_gain = d->rop_at_target[DS_AST_120] / d->rop_at_target[DS_BM_120];
            snprintf(c->reason, sizeof c->reason,
                     "both read-offs at 120 rev/min lie above the paper's by about the same "
                     "factor (see the benchmark row: the paper's 15.7 ft/hr is not consistent "
                     "with its own Table 2); the tool's gain over the benchmark, %.2fx, is "
                     "close to the paper's %.2fx",
                     ours_gain, 23.8 / 15.7);
        } else if (!c->agrees && s == DS_BM_120) {
            const ds_scenario *sc = &d->scen[s];
            const double n_b = (double)sc->phys.bit.blades, a = sc->phys.bit.radius;
            const double eps = sc->phys.bit.specific_energy, wf_max = d->rec[s].groups.wf_max;
            const double v = rop_paper[s] * FT_PER_HR;
            const double dn0 = v * 2.0 * 3.14159265358979 / (n_b * sc->phys.drive.rotary_speed);
            const double dn_needed = (sc->report.target_wob - wf_max) /
                                     (n_b * a * sc->phys.bit.zeta * eps);
            snprintf(c->reason, sizeof c->reason,
                     "with W_f near W_f,max (the paper's own Figs. 8-9 at 120 rev/min), "
                     "<W> = 75 kN at %.1f ft/hr needs a mean depth of cut %.2f times the "
                     "nominal one; the same depth of cut would raise the cutting torque and "
                     "put the efficiency near %.3f, far below Table 2's %s. The printed "
                     "read-off and Table 2 cannot both hold in this model; drillscope "
                     "follows the model.",
                     rop_paper[s], dn_needed / dn0,
                     1.0 / (dn_needed / dn0 + sc->phys.bit.mu * sc->phys.bit.xi *
                                                  sc->phys.bit.wearflat_length *
                                                  sc->phys.bit.contact_strength / (eps * dn0)),
                     "0.166");
        }
    }
    {
        ds_comparison *c = &rows[n++];
        memset(c, 0, sizeof *c);
        c->item = "W_f,max = n a l_n sigma";
        c->paper_text = "69.12 kN";
        c->paper = 69.12;
        c->ours = d->rec[DS_BM_50].groups.wf_max / 1e3;
        snprintf(c->ours_text, sizeof c->ours_text, "%.2f kN", c->ours);
        relative(c, 0.001);
    }
    static const char *const wf_items[4] = {
        "<W_f> below W_f,max, benchmark, 50 rev/min (text, Fig. 8a)",
        "<W_f> below W_f,max, with tool, 50 rev/min (text, Fig. 8a)",
        "<W_f> below W_f,max, benchmark, 120 rev/min (text, Figs. 8b, 9a)",
        "<W_f> below W_f,max, with tool, 120 rev/min (text, Figs. 8b, 9b)"};
    static const double wf_paper[4] = {0.0, 20.0, 0.0, 10.0};
    static const char *const wf_text[4] = {"~0", "up to 20 %", "~0", "up to 10 %"};
    for (int s = 0; s < 4; s++) {
        ds_comparison *c = &rows[n++];
        memset(c, 0, sizeof *c);
        c->item = wf_items[s];
        c->paper_text = wf_text[s];
        c->paper = wf_paper[s];
        c->ours = max_wf_reduction(d, s);
        snprintf(c->ours_text, sizeof c->ours_text, "%s%.1f %%",
                 (s == DS_AST_50 || s == DS_AST_120) ? "up to " : "", c->ours);
        points(c, (s == DS_BM_50 || s == DS_BM_120) ? 1.0 : 5.0);
        if (!c->agrees)
            snprintf(c->reason, sizeof c->reason,
                     "largest reduction over the V_0 sweep (%.0f to %.0f ft/hr); the paper "
                     "reads it off its Fig. 8, whose sweep range and resolution it does not "
                     "state",
                     d->sweep_rop[0] / FT_PER_HR, d->sweep_rop[d->points - 1] / FT_PER_HR);
    }
    {
        ds_comparison *c = &rows[n++];
        memset(c, 0, sizeof *c);
        c->item = "peak bit axial velocity, tool vs benchmark, 50 rev/min (Fig. 5)";
        c->paper_text = "up to 5x";
        c->paper = 5.0;
        double vb = d->run[DS_BM_50].stats.bit_velocity_max;
        double vt = d->run[DS_AST_50].stats.bit_velocity_max;
        c->ours = (ok(d, DS_BM_50) && ok(d, DS_AST_50)) ? vt / vb : nan;
        snprintf(c->ours_text, sizeof c->ours_text, "%.1fx (%.1f vs %.1f mm/s)", c->ours, vt * 1e3,
                 vb * 1e3);
        relative(c, 0.25); /* "up to" read off a plot */
        if (!c->agrees)
            snprintf(c->reason, sizeof c->reason,
                     "peaks of a stick/slip limit cycle vary from cycle to cycle; the paper "
                     "gives an upper bound read off Fig. 5");
    }
    {
        ds_comparison *c = &rows[n++];
        memset(c, 0, sizeof *c);
        c->item = "transient before the limit cycle, benchmark, 50 rev/min (text)";
        c->paper_text = "~80 s";
        c->paper = 80.0;
        c->ours = d->transient_bm_50;
        snprintf(c->ours_text, sizeof c->ours_text, "%.0f s", c->ours);
        relative(c, 0.25);
        snprintf(c->reason, sizeof c->reason,
                 "%sthe first time after which the bit speed swings by 95 %% of its "
                 "limit-cycle amplitude within 20 s; it depends on the initial kick "
                 "(initial.* keys), which the paper gives only as \"small\"",
                 c->agrees ? "measured as " : "");
    }
    return n;
}

/* ---- summary.json --------------------------------------------------------- */

static void per_scenario(ds_json *j, const char *key, const ds_report_data *d,
                         double (*value)(const ds_report_data *, int)) {
    ds_json_begin_object(j, key);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        ds_json_number(j, ds_report_scenario_names[s], value(d, s));
    ds_json_end_object(j);
}

static double v_eff(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.efficiency : (double)NAN;
}
static double v_wob(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.wob_mean / 1e3 : (double)NAN;
}
static double v_wf(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.wf_mean / 1e3 : (double)NAN;
}
static double v_wc(const ds_report_data *d, int s) {
    return ok(d, s) ? d->run[s].stats.wc_mean / 1e3 : (double)NAN;
}
static double v_rop(const ds_report_data *d, int s) { return d->rop_at_target[s] / FT_PER_HR; }

int ds_report_summary(const ds_report_data *d, const char *out_dir, ds_error *err) {
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/summary.json", out_dir);
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    ds_json j;
    ds_json_init(&j, f.fp);
    ds_json_begin_object(&j, NULL);
    ds_json_string(&j, "software", "drillscope " DS_VERSION);
    ds_json_string(&j, "config", d->config_name);
    ds_json_string(&j, "config_hash", d->config_hash);
    per_scenario(&j, "efficiency", d, v_eff);
    per_scenario(&j, "wob_mean_kN", d, v_wob);
    per_scenario(&j, "wc_mean_kN", d, v_wc);
    per_scenario(&j, "wf_mean_kN", d, v_wf);
    per_scenario(&j, "rop_at_75kN_ft_per_hr", d, v_rop);
    ds_json_number(&j, "target_wob_kN", d->scen[DS_BM_50].report.target_wob / 1e3);
    ds_json_begin_object(&j, "status");
    int failed = 0;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        ds_json_string(&j, ds_report_scenario_names[s],
                       ok(d, s) ? "ok" : "failed");
        failed += !ok(d, s);
    }
    ds_json_end_object(&j);
    ds_json_integer(&j, "failed_scenarios", failed);

    ds_comparison rows[DS_REPORT_MAX_COMPARISONS];
    int n = ds_report_compare(d, rows);
    ds_json_begin_array(&j, "comparison");
    for (int i = 0; i < n; i++) {
        ds_json_begin_object(&j, NULL);
        ds_json_string(&j, "item", rows[i].item);
        ds_json_string(&j, "paper", rows[i].paper_text);
        ds_json_string(&j, "drillscope", rows[i].ours_text);
        ds_json_string(&j, "deviation", rows[i].deviation);
        ds_json_number(&j, "paper_value", rows[i].paper);
        ds_json_number(&j, "drillscope_value", rows[i].ours);
        ds_json_bool(&j, "agrees", rows[i].agrees);
        ds_json_string(&j, "reason", rows[i].reason);
        ds_json_end_object(&j);
    }
    ds_json_end_array(&j);

    ds_json_begin_object(&j, "scenarios");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        ds_json_begin_object(&j, ds_report_scenario_names[s]);
        ds_results_json_members(&j, &d->scen[s], &d->run[s].stats);
        ds_json_end_object(&j);
    }
    ds_json_end_object(&j);

    ds_json_begin_object(&j, "sweeps");
    ds_json_begin_array(&j, "rop_ft_per_hr");
    for (int p = 0; p < d->points; p++) ds_json_number(&j, NULL, d->sweep_rop[p] / FT_PER_HR);
    ds_json_end_array(&j);
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        ds_json_begin_object(&j, ds_report_scenario_names[s]);
        const char *keys[3] = {"wob_mean_kN", "wc_mean_kN", "wf_mean_kN"};
        for (int k = 0; k < 3; k++) {
            ds_json_begin_array(&j, keys[k]);
            for (int p = 0; p < d->points; p++) {
                const ds_sim_stats *st = &d->sweep[s][p].stats;
                double v = k == 0 ? st->wob_mean : (k == 1 ? st->wc_mean : st->wf_mean);
                ds_json_number(&j, NULL, st->status == DS_OK ? v / 1e3 : (double)NAN);
            }
            ds_json_end_array(&j);
        }
        ds_json_begin_array(&j, "efficiency");
        for (int p = 0; p < d->points; p++) {
            const ds_sim_stats *st = &d->sweep[s][p].stats;
            ds_json_number(&j, NULL, st->status == DS_OK ? st->efficiency : (double)NAN);
        }
        ds_json_end_array(&j);
        ds_json_end_object(&j);
    }
    ds_json_end_object(&j);

    ds_json_begin_array(&j, "figures");
    for (int i = 0; i < d->n_figures; i++) {
        ds_json_begin_object(&j, NULL);
        ds_json_string(&j, "png", d->figures[i].stem);
        ds_json_string(&j, "title", d->figures[i].title);
        ds_json_end_object(&j);
    }
    ds_json_end_array(&j);
    /* measurements: the only member that differs between identical runs;
     * kept last and on one line so comparisons can drop it */
    const char *const timing_names[5] = {"simulate", "sweep", "render", "encode", "total"};
    const double timing[5] = {d->timings.simulate, d->timings.sweep, d->timings.render,
                              d->timings.encode, d->timings.total};
    fputs(",\n  \"timings_s\": {", f.fp);
    for (int k = 0; k < 5; k++) {
        fprintf(f.fp, "%s\"%s\": ", k ? ", " : "", timing_names[k]);
        ds_json_write_fixed(f.fp, timing[k], 3);
    }
    fputc('}', f.fp);
    j.count[j.depth]++;
    ds_json_end_object(&j);
    return ds_afile_commit(&f, err);
}
