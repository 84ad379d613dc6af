/* report_html: index.html, an offline gallery (no scripts, no fonts, no
 * links outside the report directory). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "ds_file.h"
#include "ds_html.h"
#include "ds_player.h"
#include "report_impl.h"
#include "ds_constants.h"
#include "drillscope/ds_version.h"

static int exists(const char *dir, const char *name) {
    char path[4096];
    struct stat st;
    ds_path_printf(path, sizeof path, NULL, "%s/%s", dir, name);
    return stat(path, &st) == 0;
}

static const char STYLE[] =
    "body{font-family:sans-serif;margin:2em auto;padding:0 1em;max-width:1400px;color:#222;"
    "line-height:1.4}"
    "h1{font-size:1.6em}h2{margin-top:2em;border-bottom:1px solid #ccc}"
    "table{border-collapse:collapse;margin:1em 0;display:block;max-width:100%;overflow-x:auto}"
    "td,th{border:1px solid #ccc;padding:4px 5px;"
    "vertical-align:top;font-size:0.85em}th{background:#f2f2f2;text-align:left}"
    ".num{text-align:right;font-variant-numeric:tabular-nums;white-space:nowrap}.bad{background:#fff0e8}"
    ".good{background:#eef8ee}.failed{color:#b00;font-weight:bold}"
    ".gallery{display:flex;flex-wrap:wrap;gap:1.5em}.fig{width:360px}"
    ".fig img{width:360px;border:1px solid #ddd}.caption{font-size:0.85em}"
    ".wide{max-width:1280px;margin:1.5em 0}.wide img{width:100%;border:1px solid #ddd}"
    "code,pre{background:#f6f6f6;padding:2px 4px;font-size:0.85em}pre{padding:0.6em;"
    "white-space:pre-wrap}";

static double rpm(const ds_report_data *d, int s) {
    return d->scen[s].phys.drive.rotary_speed * DS_RPM_PER_RAD_S;
}

static void param_row(FILE *fp, const char *name, const char *symbol, double value,
                      const char *unit) {
    fprintf(fp, "<tr><td>%s</td><td>%s</td><td class=\"num\">%.6g</td><td>%s</td></tr>\n", name,
            symbol, value, unit);
}

/* "1 frame", "2 frames". */
static const char *plural(double n, const char *one, const char *many) {
    return n == 1.0 ? one : many;
}

/* A number with its 95 % interval: "74.42 &plusmn; 0.13". */
static void num_ci(FILE *fp, double v, double ci, int decimals) {
    if (isfinite(ci))
        fprintf(fp, "%.*f&nbsp;&plusmn;&nbsp;%.*f", decimals, v, decimals, ci);
    else
        fprintf(fp, "%.*f", decimals, v);
}

static void html_head(FILE *fp, const ds_report_data *d) {
    fprintf(fp,
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            "<title>drillscope report</title><style>%s</style></head><body>\n",
            STYLE);
    fprintf(fp, "<h1>Drillstring dynamics with an antistall tool: the paper reproduced</h1>\n");
    fprintf(fp,
            "<p>Vromen, Detournay, Nijmeijer and van de Wouw, <i>Dynamics of Drilling "
            "Systems With an Antistall Tool: Effect on Rate of Penetration and Mechanical "
            "Specific Energy</i>, recomputed by drillscope %s from <code>",
            DRILLSCOPE_VERSION);
    ds_html_text(fp, d->config_name);
    fprintf(fp,
            "</code> (configuration hash %s). Every figure links to its PNG and to a CSV "
            "of exactly the data it plots; <a href=\"summary.json\">summary.json</a> holds "
            "every number on this page. What drillscope implements, and where it departs "
            "from the paper's printed text, is in the project's <code>docs/model.md</code>."
            "</p>\n",
            d->config_hash);
}

static void html_scenarios(FILE *fp, const ds_report_data *d) {
    fprintf(fp, "<h2>Scenarios</h2>\n<p>Averages over each run's window with their 95 %% "
                "confidence intervals (batch means: the window is cut into batches long enough "
                "that their means no longer correlate). A run is <i>not settled</i> when an "
                "average over the first half of its window and one over the second half "
                "disagree by more than their intervals.</p>\n");
    fprintf(fp, "<table><tr><th>scenario</th><th>model</th><th>rev/min</th><th>status</th>"
                "<th>&lt;W&gt; [kN]</th><th>&lt;W<sub>c</sub>&gt; [kN]</th>"
                "<th>&lt;W<sub>f</sub>&gt; [kN]</th><th>&lt;T&gt; [kN m]</th>"
                "<th>efficiency, d = 2&pi;V<sub>0</sub>/&Omega;<sub>0</sub></th>"
                "<th>efficiency, d = n&lt;d<sub>n</sub>&gt;</th><th>axial stick</th>"
                "<th>torsional stick</th><th>simulated, averaged</th></tr>\n");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const ds_scenario *sc = &d->scen[s];
        const ds_sim_stats *st = &d->run[s].stats;
        fprintf(fp, "<tr><td>%s</td><td>%s</td><td class=\"num\">%.0f</td>",
                ds_report_scenario_names[s],
                sc->run.model == DS_MODEL_TOOL ? "with tool" : "benchmark",
                sc->phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
        if (st->status == DS_OK) {
            fprintf(fp, "<td>%s</td>",
                    st->settled ? "ok" : "<span class=\"failed\">not settled</span>");
            const struct {
                ds_average k;
                double scale;
                int decimals;
            } cols[] = {{DS_AVG_WOB, 1e-3, 2},          {DS_AVG_WC, 1e-3, 2},
                        {DS_AVG_WF, 1e-3, 2},           {DS_AVG_TOB, 1e-3, 3},
                        {DS_AVG_EFFICIENCY, 1.0, 3},    {DS_AVG_EFFICIENCY_TA, 1.0, 3},
                        {DS_AVG_AXIAL_STICK, 100.0, 1}, {DS_AVG_TORSIONAL_STICK, 100.0, 1}};
            for (size_t c = 0; c < sizeof cols / sizeof cols[0]; c++) {
                fprintf(fp, "<td class=\"num%s\">",
                        st->unsettled & (1u << cols[c].k) ? " bad" : "");
                num_ci(fp, ds_sim_average(st, cols[c].k) * cols[c].scale,
                       st->ci95[cols[c].k] * cols[c].scale, cols[c].decimals);
                fprintf(fp, "%s</td>", cols[c].scale == 100.0 ? " %" : "");
            }
        } else {
            fprintf(fp, "<td class=\"failed\" colspan=\"9\">failed: ");
            ds_html_text(fp, st->message[0] ? st->message : d->run[s].error);
            fprintf(fp, "</td>");
        }
        fprintf(fp, "<td>%.0f&nbsp;s, from %.0f&nbsp;s</td></tr>\n", sc->run.duration,
                sc->run.average_from);
    }
    fprintf(fp, "</table>\n");
}

/* What the two readings of the E-S diagram mean, with this report's numbers. */
static void html_readings(FILE *fp, const ds_report_data *d) {
    fprintf(fp, "<h2>Two readings of the E-S diagram</h2>\n<p>E = 2&lt;T&gt;/(a<sup>2</sup>d) "
                "and S = &lt;W&gt;/(a d) need a depth of cut per revolution d, and the paper "
                "says only &ldquo;average depth of cut&rdquo;. With the <b>kinematic</b> "
                "d = 2&pi;V<sub>0</sub>/&Omega;<sub>0</sub>, E is the energy spent per volume "
                "of rock removed: the physical mechanical specific energy. With the "
                "<b>time-averaged</b> d = n&lt;d<sub>n</sub>&gt;, every second counts, also "
                "those the bit spends in torsional stick, where the depth of cut stays frozen "
                "while no rock is cut, so this d exceeds the kinematic one by about the share of "
                "time in torsional stick, and the efficiency with it. The paper's Table 2 "
                "matches the time-averaged reading; Table 2 below shows both.</p>\n");
    fprintf(fp, "<table><tr><th>scenario</th><th>torsional stick</th>"
                "<th>n&lt;d<sub>n</sub>&gt; / (2&pi;V<sub>0</sub>/&Omega;<sub>0</sub>)</th>"
                "<th>efficiency, kinematic</th><th>efficiency, time-averaged</th></tr>\n");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const ds_sim_stats *st = &d->run[s].stats;
        if (st->status != DS_OK) continue;
        fprintf(fp,
                "<tr><td>%s</td><td class=\"num\">%.1f %%</td><td class=\"num\">%.3f</td>"
                "<td class=\"num\">",
                ds_report_scenario_names[s], 100.0 * st->torsional_stick_fraction,
                st->efficiency_time_averaged_doc / st->efficiency);
        num_ci(fp, st->efficiency, st->ci95[DS_AVG_EFFICIENCY], 3);
        fprintf(fp, "</td><td class=\"num\">");
        num_ci(fp, st->efficiency_time_averaged_doc, st->ci95[DS_AVG_EFFICIENCY_TA], 3);
        fprintf(fp, "</td></tr>\n");
    }
    fprintf(fp, "</table>\n");
    static const int pairs[2][2] = {{DS_BM_50, DS_AST_50}, {DS_BM_120, DS_AST_120}};
    for (int k = 0; k < 2; k++) {
        const ds_sim_stats *b = &d->run[pairs[k][0]].stats, *t = &d->run[pairs[k][1]].stats;
        if (b->status != DS_OK || t->status != DS_OK) continue;
        const double gain_ta =
            t->efficiency_time_averaged_doc / b->efficiency_time_averaged_doc - 1.0;
        const double gain_kin = t->efficiency / b->efficiency - 1.0;
        fprintf(fp,
                "<p>At %.0f rev/min the tool raises the time-averaged efficiency by %+.1f %% "
                "but the energy per rock volume only by %+.1f %%: %.0f %% of the gain the "
                "time-averaged reading reports comes from averaging over torsional stick "
                "(%.1f %% of the tool's window against the benchmark's %.1f %%), not from "
                "energy saved.</p>\n",
                rpm(d, pairs[k][1]), 100.0 * gain_ta, 100.0 * gain_kin,
                gain_ta != 0.0 ? 100.0 * (gain_ta - gain_kin) / gain_ta : 0.0,
                100.0 * t->torsional_stick_fraction, 100.0 * b->torsional_stick_fraction);
    }
}

static void html_failures(FILE *fp, const ds_report_data *d) {
    int total = 0;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) total += ds_report_failed_points(d, s);
    if (total == 0) return;
    fprintf(fp,
            "<h2>Failed runs</h2>\n<p>%d %s of the V<sub>0</sub> sweeps left the model's "
            "domain. Each is drawn as a cross in Figs. 7 and 8 at the V<sub>0</sub> where it "
            "failed, flagged in the figures' CSV files and listed in summary.json "
            "(<code>failed_points</code>); no average is shown for it.</p>\n<table><tr>"
            "<th>sweep</th><th>V<sub>0</sub> [ft/hr]</th><th>what happened</th></tr>\n",
            total, plural(total, "run", "runs"));
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        for (int p = 0; p < d->points; p++) {
            const ds_sim_stats *st = &d->sweep[s][p].stats;
            if (st->status == DS_OK) continue;
            fprintf(fp, "<tr><td>%s</td><td class=\"num\">%.4g</td><td>",
                    ds_report_scenario_names[s], d->sweep_rop[p] * DS_FT_HR_PER_M_S);
            ds_html_text(fp, st->message);
            fprintf(fp, "</td></tr>\n");
        }
    fprintf(fp, "</table>\n");
}

static void html_comparison(FILE *fp, const ds_report_data *d) {
    ds_comparison rows[DS_REPORT_MAX_COMPARISONS];
    const int n = ds_report_compare(d, rows);
    int disagree = 0, expected = 0;
    for (int i = 0; i < n; i++) {
        disagree += !rows[i].agrees;
        expected += !rows[i].agrees && rows[i].expected;
    }
    fprintf(fp,
            "<h2>The paper's numbers beside drillscope's</h2>\n<p>%d of %d numbers agree "
            "within their tolerance (5 %% for printed values, 5 points for read-off "
            "percentages); the others are shown with the reason this run's own "
            "measurements give. &plusmn; is the run's 95 %% interval; <i>beyond scatter</i> "
            "says whether a deviation is larger than it. Nothing in the model was tuned to "
            "any of them. %d of the deviations are listed as expected in "
            "<code>report.expected_deviations</code>, which <code>--strict</code> "
            "accepts.</p>\n",
            n - disagree, n, expected);
    fprintf(fp, "<table><tr><th>item</th><th>paper</th><th>drillscope</th><th>deviation</th>"
                "<th>beyond scatter</th><th>reason (measured in this run)</th></tr>\n");
    for (int i = 0; i < n; i++) {
        fprintf(fp, "<tr class=\"%s\" id=\"%s\"><td>", rows[i].agrees ? "good" : "bad", rows[i].id);
        ds_html_text(fp, rows[i].item);
        fprintf(fp, "</td><td class=\"num\">");
        ds_html_text(fp, rows[i].paper_text);
        fprintf(fp, "</td><td class=\"num\">");
        ds_html_text(fp, rows[i].ours_text);
        fprintf(fp, "</td><td class=\"num\">%s</td><td>%s</td><td>", rows[i].deviation,
                isfinite(rows[i].ours_ci95) ? (rows[i].beyond_scatter ? "yes" : "no")
                                            : "no interval");
        ds_html_text(fp, rows[i].reason);
        if (!rows[i].agrees)
            fprintf(fp, "%s<code>%s</code>%s", rows[i].reason[0] ? " " : "", rows[i].id,
                    rows[i].expected ? " (expected)" : "");
        fprintf(fp, "</td></tr>\n");
    }
    fprintf(fp, "</table>\n");
}

/* "drillscope COMMAND CONFIG ARGS --set ..." as the reader would type it. */
static void command(FILE *fp, const ds_report_data *d, const char *cmd, const char *args) {
    fprintf(fp, "<code>drillscope %s ", cmd);
    ds_html_text(fp, d->config_name);
    ds_html_text(fp, args);
    ds_html_text(fp, d->set_args);
    fprintf(fp, "</code>");
}

static void html_figures(FILE *fp, const ds_report_data *d, const char *out_dir) {
    fprintf(fp, "<h2>Figures</h2>\n<div class=\"gallery\">\n");
    for (int i = 0; i < d->n_figures; i++) {
        const ds_report_figure *fg = &d->figures[i];
        if (fg->beyond) continue; /* in their own section */
        char png[64], csv[64], thumb[80];
        snprintf(png, sizeof png, "%s.png", fg->stem);
        snprintf(csv, sizeof csv, "%s.csv", fg->stem);
        snprintf(thumb, sizeof thumb, "thumbs/%s.png", fg->stem);
        if (!exists(out_dir, png)) continue;
        fprintf(fp, "<div class=\"fig\"><a href=\"%s\"><img src=\"%s\" alt=\"", png,
                exists(out_dir, thumb) ? thumb : png);
        ds_html_text(fp, fg->title);
        fprintf(fp, "\"></a><div class=\"caption\"><b>");
        ds_html_text(fp, fg->title);
        fprintf(fp, ".</b> ");
        ds_html_text(fp, fg->caption);
        if (exists(out_dir, csv)) fprintf(fp, " <a href=\"%s\">data (CSV)</a>", csv);
        if (strcmp(fg->stem, "fig11") == 0 && exists(out_dir, "fig11_concept.csv"))
            fprintf(fp, ", <a href=\"fig11_concept.csv\">panel (a) (CSV)</a>");
        fprintf(fp, "<br>Made by ");
        command(fp, d, "report", " -o DIR");
        fprintf(fp, "</div></div>\n");
    }
    fprintf(fp, "</div>\n");
}

static void html_stability_table(FILE *fp, const ds_report_data *d) {
    fprintf(fp, "<h3>The rightmost roots of the four scenarios</h3>\n<table><tr><th>scenario</th>"
                "<th>unstable roots</th><th>rightmost root: growth [1/s]</th><th>f [Hz]</th>"
                "<th>mode</th><th>ax/rot</th><th>torsional string's own mode: growth [1/s]</th>"
                "<th>period [s]</th></tr>\n");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        fprintf(fp, "<tr><td>%s</td>", ds_report_scenario_names[s]);
        const ds_stab_result *r = &d->stab[s];
        if (d->stab_rc[s] != DS_OK || r->n_roots < 1) {
            fprintf(fp, "<td colspan=\"7\" class=\"failed\">not resolved</td></tr>\n");
            continue;
        }
        const ds_stab_root *a = &r->roots[0];
        fprintf(fp,
                "<td class=\"num\">%d</td><td class=\"num\">%+.4g</td><td class=\"num\">"
                "%.4g</td><td>%s</td><td class=\"num\">%.3g</td>",
                r->unstable_count, a->growth_per_s, a->frequency_hz, ds_stab_mode_name(a->mode),
                a->bit_axial_over_rotary);
        const int k = ds_report_torsional_root(r);
        if (k >= 0)
            fprintf(fp, "<td class=\"num\">%+.3g</td><td class=\"num\">%.3g</td></tr>\n",
                    r->roots[k].growth_per_s, r->roots[k].period_s);
        else
            fprintf(fp, "<td>&ndash;</td><td>&ndash;</td></tr>\n");
    }
    char words[2048];
    ds_report_stability_findings(d, words, sizeof words);
    fprintf(fp,
            "</table>\n<p>Roots of the linearised model about nominal drilling (docs/model.md, "
            "section 7), counted by the argument principle, a complex pair as two. "
            "<i>ax/rot</i>: the mode's swing of the bit's axial velocity relative to V<sub>0</sub> "
            "over that of its rotary speed relative to &Omega;<sub>0</sub>; well above 1, the bit "
            "stops axially first. ");
    ds_html_text(fp, words);
    fprintf(fp, "</p>\n");
}

static void html_beyond(FILE *fp, const ds_report_data *d, const char *out_dir) {
    fprintf(fp, "<h2>Beyond the paper: where, and with which tool, does it help?</h2>\n<p>The "
                "paper answers at four operating points for one tool. The maps below run the same "
                "models over a grid of two configuration keys; each cell is exactly the run "
                "<code>drillscope simulate --set</code> gives with the cell's values. The words "
                "under each figure are read off its maps by this run.</p>\n");
    for (int i = 0; i < d->n_figures; i++) {
        const ds_report_figure *fg = &d->figures[i];
        char png[64], csv[64], words[4096];
        snprintf(png, sizeof png, "%s.png", fg->stem);
        snprintf(csv, sizeof csv, "%s.csv", fg->stem);
        if (!fg->beyond || !exists(out_dir, png)) continue;
        fprintf(fp, "<div class=\"wide\"><h3>");
        ds_html_text(fp, fg->title);
        fprintf(fp, "</h3><a href=\"%s\"><img src=\"%s\" alt=\"", png, png);
        ds_html_text(fp, fg->title);
        fprintf(fp, "\"></a><p class=\"caption\">");
        ds_html_text(fp, fg->caption);
        if (exists(out_dir, csv)) fprintf(fp, " <a href=\"%s\">data (CSV)</a>", csv);
        fprintf(fp, "</p><p><b>How to read it.</b> ");
        ds_html_text(fp, ds_report_how_to_read(fg->stem));
        ds_report_findings(d, fg->stem, words, sizeof words);
        fprintf(fp, "</p><p><b>What it shows.</b> ");
        ds_html_text(fp, words);
        fprintf(fp, "</p><p>Made by ");
        command(fp, d, "report", " -o DIR");
        fprintf(fp, "; each map alone:");
        for (const char *m = ds_report_figure_maps(fg->stem); *m;) {
            const size_t n = strcspn(m, " ");
            char args[96];
            snprintf(args, sizeof args, " --map %.*s -o DIR", (int)n, m);
            command(fp, d, "map", args);
            m += n + (m[n] == ' ');
        }
        fprintf(fp, "</p></div>\n");
    }
    html_stability_table(fp, d);
}

static void html_animations(FILE *fp, const ds_report_data *d, const char *out_dir) {
    int shown[DS_REPORT_SCENARIOS], any = 0;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        char first[128];
        snprintf(first, sizeof first, "frames/%s/frame_00001.png", ds_report_scenario_names[s]);
        shown[s] = d->frames[s] > 0 && exists(out_dir, first);
        any |= shown[s];
    }
    if (!any) return; /* no empty section */
    fprintf(fp, "<h2>Animations</h2>\n<p>Press play (or focus a player and press space); "
                "&larr;/&rarr; step one frame, Home/End jump, &uarr;/&darr; change the speed. "
                "The frames load as they play: nothing leaves this folder.</p>\n");
    ds_player_page page = {0};
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        if (!shown[s]) continue;
        const char *name = ds_report_scenario_names[s];
        const ds_animation_settings *an = &d->scen[s].animation;
        const double speed = an->speed, fps = d->frame_fps[s];
        const double t1 = an->from + (d->frames[s] - 1) * speed / fps;
        /* shown at most as wide as the poster, its thumbnail */
        const int shown_w = an->width < DS_REPORT_POSTER_WIDTH ? an->width : DS_REPORT_POSTER_WIDTH;
        char pattern[96], poster[96], caption[512];
        snprintf(pattern, sizeof pattern, "frames/%s/frame_%%05d.png", name);
        snprintf(poster, sizeof poster, "thumbs/anim_%s.png", name);
        snprintf(caption, sizeof caption,
                 "%s: %d %s, t = %.2f to %.2f s, %.3g simulated %s per "
                 "second of video",
                 d->scen[s].description[0] ? d->scen[s].description : name, d->frames[s],
                 plural(d->frames[s], "frame", "frames"), an->from, t1, speed,
                 plural(speed, "second", "seconds"));
        const ds_player_spec spec = {.pattern = pattern,
                                     .first = 1,
                                     .count = d->frames[s],
                                     .fps = fps,
                                     .poster = exists(out_dir, poster) ? poster : NULL,
                                     .caption = caption,
                                     .width = shown_w,
                                     .height = an->height * shown_w / an->width,
                                     .t_start = an->from,
                                     .t_step = speed / fps};
        fprintf(fp, "<div class=\"wide\"><h3>%s</h3>\n", name);
        ds_error err;
        if (ds_player_write(fp, &page, &spec, &err) != DS_OK)
            fprintf(fp, "<p><a href=\"frames/%s/frame_00001.png\">first frame</a></p>", name);
        fprintf(fp,
                "<p class=\"caption\">The frames: frames/%s/ (<a href=\"frames/%s/frames.csv\">"
                "their times and states</a>). Made by ",
                name, name);
        char args[96];
        snprintf(args, sizeof args, " --scenario %s -o DIR", name);
        command(fp, d, "animate", args);
        fprintf(fp,
                " (the same frames). A video, run in this report's folder (from elsewhere, "
                "put the folder's path before <code>frames/</code>):<pre>ffmpeg -framerate "
                "%g -i frames/%s/frame_%%05d.png -c:v libx264 -pix_fmt yuv420p %s.mp4</pre>"
                "</p></div>\n",
                fps, name, name);
    }
}

static void html_parameters(FILE *fp, const ds_report_data *d) {
    const ds_scenario *sc = &d->scen[DS_AST_50];
    const ds_groups *g = &d->rec[DS_AST_50].groups;
    fprintf(fp, "<h2>Parameters</h2>\n<table><tr><th>physical (Appendix B)</th><th>symbol</th>"
                "<th>value</th><th>unit</th></tr>\n");
    param_row(fp, "bit radius", "a", sc->phys.bit.radius, "m");
    param_row(fp, "intrinsic specific energy", "&epsilon;", sc->phys.bit.specific_energy / 1e6,
              "MPa");
    param_row(fp, "wearflat length", "l<sub>n</sub>", sc->phys.bit.wearflat_length * 1e3, "mm");
    param_row(fp, "contact strength", "&sigma;", sc->phys.bit.contact_strength / 1e6, "MPa");
    param_row(fp, "cutting-face orientation", "&zeta;", sc->phys.bit.zeta, "");
    param_row(fp, "bit-geometry parameter", "&xi;", sc->phys.bit.xi, "");
    param_row(fp, "friction coefficient", "&mu;", sc->phys.bit.mu, "");
    param_row(fp, "blades", "n", sc->phys.bit.blades, "");
    param_row(fp, "effective mass", "M", sc->phys.string.mass, "kg");
    param_row(fp, "effective inertia", "I", sc->phys.string.inertia, "kg m<sup>2</sup>");
    param_row(fp, "torsional stiffness", "C", sc->phys.string.torsional_stiffness, "N m/rad");
    param_row(fp, "axial stiffness", "K", sc->phys.string.axial_stiffness, "N/m");
    param_row(fp, "axial damping", "D", sc->phys.string.axial_damping, "N s/m");
    param_row(fp, "tool spring stiffness", "K<sub>b</sub>", sc->phys.tool.spring_stiffness, "N/m");
    param_row(fp, "tool damping", "D<sub>b</sub>", sc->phys.tool.damping, "N s/m");
    param_row(fp, "mass below the tool", "M<sub>b</sub>", sc->phys.tool.lower_mass, "kg");
    param_row(fp, "inertia below the tool", "I<sub>b</sub>", sc->phys.tool.lower_inertia,
              "kg m<sup>2</sup>");
    param_row(fp, "helix constant p/(2&pi;)", "&alpha;", g->alpha, "m");
    param_row(fp, "prescribed ROP", "V<sub>0</sub>", sc->phys.drive.rop * DS_FT_HR_PER_M_S,
              "ft/hr");
    fprintf(fp, "</table>\n<table><tr><th>dimensionless (Table 1)</th><th>value</th>"
                "<th>paper</th></tr>\n");
    const struct {
        const char *name;
        double v;
        const char *paper;
    } t1[] = {{"&psi;", g->psi, "129.4"},
              {"&beta;", g->beta, "0.36"},
              {"&lambda;<sub>n</sub>", g->lambda_n, "5.6"},
              {"&eta;", g->eta, "1.59"},
              {"&gamma;", g->gamma, "0.86"},
              {"&eta;<sub>b</sub>", g->eta_b, "4.62"},
              {"&gamma;<sub>b</sub>", g->gamma_b, "0.18"},
              {"m<sub>*</sub>", g->m_star, "0.080"},
              {"i", g->i, "0.082"},
              {"&kappa;", g->kappa, "0.94"},
              {"&nu;", g->nu, "213.0"}};
    for (size_t i = 0; i < sizeof t1 / sizeof t1[0]; i++)
        fprintf(fp, "<tr><td>%s</td><td class=\"num\">%.4f</td><td class=\"num\">%s</td></tr>\n",
                t1[i].name, t1[i].v, t1[i].paper);
    fprintf(fp,
            "<tr><td>t<sub>*</sub> = &radic;(I/C)</td><td class=\"num\">%.4f s</td><td></td></tr>"
            "<tr><td>L<sub>*</sub> = 2C/(&epsilon;a<sup>2</sup>)</td><td class=\"num\">%.4f mm</td>"
            "<td></td></tr><tr><td>W<sub>f,max</sub> = n a l<sub>n</sub> &sigma;</td>"
            "<td class=\"num\">%.2f kN</td><td class=\"num\">69.12 kN</td></tr></table>\n",
            g->t_star, g->L_star * 1e3, g->wf_max / 1e3);
}

static void html_timings(FILE *fp, const ds_report_data *d) {
    int checks = 0;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++)
        checks += d->transient[s] ? d->transient_points : 0;
    fprintf(
        fp,
        "<h2>This run</h2>\n<table><tr><th>work</th><th>seconds</th></tr>"
        "<tr><td>simulations (scenarios and recorded series)</td><td class=\"num\">%.2f</td></tr>"
        "<tr><td>V<sub>0</sub> sweeps and start-up checks (%d simulations)</td>"
        "<td class=\"num\">%.2f</td></tr>"
        "<tr><td>rendering: animation frames (alongside the simulations)</td>"
        "<td class=\"num\">%.2f</td></tr>"
        "<tr><td>rendering: figures%s</td><td class=\"num\">%.2f</td></tr>"
        "<tr><td>PNG encoding (figures)</td><td class=\"num\">%.2f</td></tr>"
        "<tr><td>total</td><td class=\"num\">%.2f</td></tr>"
        "<tr><td>CPU, all processes</td><td class=\"num\">%.2f</td></tr></table>\n",
        d->timings.simulate, DS_REPORT_SCENARIOS * d->points + checks, d->timings.sweep,
        d->timings.frames,
        ds_report_figures_beside_frames(&d->timings) ? " (while the frames rendered)" : "",
        d->timings.figures, d->timings.encode, d->timings.total, d->timings.cpu);
    fprintf(fp, "<p>drillscope %s. Sums over all shards when the report was split.</p>\n",
            DRILLSCOPE_VERSION);
}

int ds_report_html(const ds_report_data *d, const char *out_dir, ds_error *err) {
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/index.html", out_dir);
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    html_head(f.fp, d);
    html_scenarios(f.fp, d);
    html_comparison(f.fp, d);
    html_readings(f.fp, d);
    html_failures(f.fp, d);
    html_figures(f.fp, d, out_dir);
    html_beyond(f.fp, d, out_dir);
    html_animations(f.fp, d, out_dir);
    html_parameters(f.fp, d);
    html_timings(f.fp, d);
    fprintf(f.fp, "</body></html>\n");
    return ds_afile_commit(&f, err);
}
