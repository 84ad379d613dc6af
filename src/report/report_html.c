/* report_html: index.html, an offline gallery (no scripts, no fonts, no
 * links outside the report directory). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "ds_file.h"
#include "report_impl.h"
#include "ds_constants.h"
#include "drillscope/ds_version.h"


static void esc(FILE *fp, const char *s) {
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", fp); break;
        case '>': fputs("&gt;", fp); break;
        case '&': fputs("&amp;", fp); break;
        case '"': fputs("&quot;", fp); break;
        default: fputc(*s, fp);
        }
    }
}

static int exists(const char *dir, const char *name) {
    char path[4096];
    struct stat st;
    ds_path_printf(path, sizeof path, NULL, "%s/%s", dir, name);
    return stat(path, &st) == 0;
}

static const char STYLE[] =
    "body{font-family:sans-serif;margin:2em auto;max-width:1200px;color:#222;line-height:1.4}"
    "h1{font-size:1.6em}h2{margin-top:2em;border-bottom:1px solid #ccc}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:4px 8px;"
    "vertical-align:top;font-size:0.9em}th{background:#f2f2f2;text-align:left}"
    ".num{text-align:right;font-variant-numeric:tabular-nums}.bad{background:#fff0e8}"
    ".good{background:#eef8ee}.failed{color:#b00;font-weight:bold}"
    ".gallery{display:flex;flex-wrap:wrap;gap:1.5em}.fig{width:360px}"
    ".fig img{width:360px;border:1px solid #ddd}.caption{font-size:0.85em}"
    "code,pre{background:#f6f6f6;padding:2px 4px;font-size:0.85em}pre{padding:0.6em;"
    "white-space:pre-wrap}";

static void param_row(FILE *fp, const char *name, const char *symbol, double value,
                      const char *unit) {
    fprintf(fp, "<tr><td>%s</td><td>%s</td><td class=\"num\">%.6g</td><td>%s</td></tr>\n", name,
            symbol, value, unit);
}

int ds_report_html(const ds_report_data *d, const char *out_dir, ds_error *err) {
    char path[4096];
    ds_path_printf(path, sizeof path, NULL, "%s/index.html", out_dir);
    ds_afile f;
    int rc = ds_afile_open(&f, path, err);
    if (rc != DS_OK) return rc;
    FILE *fp = f.fp;
    fprintf(fp, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                "<title>drillscope report</title><style>%s</style></head><body>\n",
            STYLE);
    fprintf(fp, "<h1>Drillstring dynamics with an antistall tool: the paper reproduced</h1>\n");
    fprintf(fp, "<p>Vromen, Detournay, Nijmeijer and van de Wouw, <i>Dynamics of Drilling "
                "Systems With an Antistall Tool: Effect on Rate of Penetration and Mechanical "
                "Specific Energy</i>, recomputed by drillscope %s from <code>",
            DRILLSCOPE_VERSION);
    esc(fp, d->config_name);
    fprintf(fp, "</code> (configuration hash %s). Every figure links to its PNG and to a CSV "
                "of exactly the data it plots; <a href=\"summary.json\">summary.json</a> holds "
                "every number on this page.</p>\n",
            d->config_hash);

    fprintf(fp, "<h2>Scenarios</h2>\n<table><tr><th>scenario</th><th>model</th>"
                "<th>rev/min</th><th>status</th><th>&lt;W&gt; [kN]</th><th>&lt;W<sub>c</sub>&gt; "
                "[kN]</th><th>&lt;W<sub>f</sub>&gt; [kN]</th><th>&lt;T&gt; [kN m]</th>"
                "<th>efficiency</th><th>axial stick</th><th>torsional stick</th>"
                "<th>simulated</th></tr>\n");
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        const ds_scenario *sc = &d->scen[s];
        const ds_sim_stats *st = &d->run[s].stats;
        const int good = st->status == DS_OK;
        fprintf(fp, "<tr><td>%s</td><td>%s</td><td class=\"num\">%.0f</td>",
                ds_report_scenario_names[s], sc->run.model == DS_MODEL_TOOL ? "with tool" : "benchmark",
                sc->phys.drive.rotary_speed * DS_RPM_PER_RAD_S);
        if (good) {
            fprintf(fp, "<td>ok</td><td class=\"num\">%.2f</td><td class=\"num\">%.2f</td>"
                        "<td class=\"num\">%.2f</td><td class=\"num\">%.3f</td>"
                        "<td class=\"num\">%.3f</td><td class=\"num\">%.0f %%</td>"
                        "<td class=\"num\">%.0f %%</td>",
                    st->wob_mean / 1e3, st->wc_mean / 1e3, st->wf_mean / 1e3, st->tob_mean / 1e3,
                    st->efficiency, 100 * st->axial_stick_fraction,
                    100 * st->torsional_stick_fraction);
        } else {
            fprintf(fp, "<td class=\"failed\" colspan=\"8\">failed: ");
            esc(fp, st->message[0] ? st->message : d->run[s].error);
            fprintf(fp, "</td>");
        }
        fprintf(fp, "<td class=\"num\">%.0f s, averaged from %.0f s, step %.3g ms</td></tr>\n",
                sc->run.duration, sc->run.average_from, sc->run.step * 1e3);
    }
    fprintf(fp, "</table>\n");

    ds_comparison rows[DS_REPORT_MAX_COMPARISONS];
    int n = ds_report_compare(d, rows);
    int disagree = 0;
    for (int i = 0; i < n; i++) disagree += !rows[i].agrees;
    fprintf(fp, "<h2>The paper's numbers beside drillscope's</h2>\n<p>%d of %d numbers agree "
                "within the tolerance given in summary.json (5 %% for printed values, 5 points "
                "for read-off percentages); the others are shown with the most likely reason. "
                "Nothing in the model was tuned to any of them.</p>\n",
            n - disagree, n);
    fprintf(fp, "<table><tr><th>item</th><th>paper</th><th>drillscope</th><th>deviation</th>"
                "<th>most likely reason</th></tr>\n");
    for (int i = 0; i < n; i++) {
        fprintf(fp, "<tr class=\"%s\"><td>", rows[i].agrees ? "good" : "bad");
        esc(fp, rows[i].item);
        fprintf(fp, "</td><td class=\"num\">");
        esc(fp, rows[i].paper_text);
        fprintf(fp, "</td><td class=\"num\">");
        esc(fp, rows[i].ours_text);
        fprintf(fp, "</td><td class=\"num\">%s</td><td>", rows[i].deviation);
        esc(fp, rows[i].reason);
        fprintf(fp, "</td></tr>\n");
    }
    fprintf(fp, "</table>\n");

    fprintf(fp, "<h2>Figures</h2>\n<div class=\"gallery\">\n");
    for (int i = 0; i < d->n_figures; i++) {
        const ds_report_figure *fg = &d->figures[i];
        char png[64], csv[64], thumb[80];
        snprintf(png, sizeof png, "%s.png", fg->stem);
        snprintf(csv, sizeof csv, "%s.csv", fg->stem);
        snprintf(thumb, sizeof thumb, "thumbs/%s.png", fg->stem);
        if (!exists(out_dir, png)) continue;
        fprintf(fp, "<div class=\"fig\"><a href=\"%s\"><img src=\"%s\" alt=\"", png,
                exists(out_dir, thumb) ? thumb : png);
        esc(fp, fg->title);
        fprintf(fp, "\"></a><div class=\"caption\"><b>");
        esc(fp, fg->title);
        fprintf(fp, ".</b> ");
        esc(fp, fg->caption);
        if (exists(out_dir, csv)) fprintf(fp, " <a href=\"%s\">data (CSV)</a>", csv);
        fprintf(fp, "</div></div>\n");
    }
    fprintf(fp, "</div>\n");

    fprintf(fp, "<h2>Animations</h2>\n");
    int any = 0;
    for (int s = 0; s < DS_REPORT_SCENARIOS; s++) {
        if (d->frames[s] <= 0) continue;
        char first[128];
        snprintf(first, sizeof first, "frames/%s/frame_00001.png", ds_report_scenario_names[s]);
        if (!exists(out_dir, first)) continue;
        any = 1;
        fprintf(fp, "<div class=\"fig\"><a href=\"%s\"><img src=\"%s\" alt=\"first frame of %s\">"
                    "</a><div class=\"caption\"><b>%s</b>: %d frames in frames/%s/ "
                    "(<a href=\"frames/%s/frames.csv\">frame times and states</a>), "
                    "t = %.2f to %.2f s at %.3g simulated seconds per video second. To make a "
                    "video:<pre>ffmpeg -framerate %g -i frames/%s/frame_%%05d.png -c:v libx264 "
                    "-pix_fmt yuv420p %s.mp4</pre></div></div>\n",
                first, first, ds_report_scenario_names[s], ds_report_scenario_names[s],
                d->frames[s], ds_report_scenario_names[s], ds_report_scenario_names[s],
                d->scen[s].animation.from,
                d->scen[s].animation.from +
                    (d->frames[s] - 1) * d->scen[s].animation.speed / d->frame_fps[s],
                d->scen[s].animation.speed, d->frame_fps[s], ds_report_scenario_names[s],
                ds_report_scenario_names[s]);
    }
    if (!any) fprintf(fp, "<p>No frame sequences in this report.</p>\n");

    const ds_scenario *sc = &d->scen[DS_AST_50];
    const ds_groups *g = &d->rec[DS_AST_50].groups;
    fprintf(fp, "<h2>Parameters</h2>\n<table><tr><th>physical (Appendix B)</th><th>symbol</th>"
                "<th>value</th><th>unit</th></tr>\n");
    param_row(fp, "bit radius", "a", sc->phys.bit.radius, "m");
    param_row(fp, "intrinsic specific energy", "&epsilon;", sc->phys.bit.specific_energy / 1e6, "MPa");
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
    param_row(fp, "inertia below the tool", "I<sub>b</sub>", sc->phys.tool.lower_inertia, "kg m<sup>2</sup>");
    param_row(fp, "helix constant p/(2&pi;)", "&alpha;", g->alpha, "m");
    param_row(fp, "prescribed ROP", "V<sub>0</sub>", sc->phys.drive.rop * DS_FT_HR_PER_M_S, "ft/hr");
    fprintf(fp, "</table>\n<table><tr><th>dimensionless (Table 1)</th><th>value</th>"
                "<th>paper</th></tr>\n");
    const struct {
        const char *name;
        double v;
        const char *paper;
    } t1[] = {{"&psi;", g->psi, "129.4"},     {"&beta;", g->beta, "0.36"},
              {"&lambda;<sub>n</sub>", g->lambda_n, "5.6"}, {"&eta;", g->eta, "1.59"},
              {"&gamma;", g->gamma, "0.86"},  {"&eta;<sub>b</sub>", g->eta_b, "4.62"},
              {"&gamma;<sub>b</sub>", g->gamma_b, "0.18"}, {"m<sub>*</sub>", g->m_star, "0.080"},
              {"i", g->i, "0.082"},           {"&kappa;", g->kappa, "0.94"},
              {"&nu;", g->nu, "213.0"}};
    for (size_t i = 0; i < sizeof t1 / sizeof t1[0]; i++)
        fprintf(fp, "<tr><td>%s</td><td class=\"num\">%.4f</td><td class=\"num\">%s</td></tr>\n",
                t1[i].name, t1[i].v, t1[i].paper);
    fprintf(fp, "<tr><td>t<sub>*</sub> = &radic;(I/C)</td><td class=\"num\">%.4f s</td><td></td></tr>"
                "<tr><td>L<sub>*</sub> = 2C/(&epsilon;a<sup>2</sup>)</td><td class=\"num\">%.4f mm</td>"
                "<td></td></tr><tr><td>W<sub>f,max</sub> = n a l<sub>n</sub> &sigma;</td>"
                "<td class=\"num\">%.2f kN</td><td class=\"num\">69.12 kN</td></tr></table>\n",
            g->t_star, g->L_star * 1e3, g->wf_max / 1e3);

    fprintf(fp, "<h2>This run</h2>\n<table><tr><th>work</th><th>seconds</th></tr>"
                "<tr><td>simulations (scenarios and recorded series)</td><td class=\"num\">%.2f</td></tr>"
                "<tr><td>V<sub>0</sub> sweeps (%d simulations)</td><td class=\"num\">%.2f</td></tr>"
                "<tr><td>rendering</td><td class=\"num\">%.2f</td></tr>"
                "<tr><td>PNG encoding</td><td class=\"num\">%.2f</td></tr>"
                "<tr><td>total</td><td class=\"num\">%.2f</td></tr></table>\n",
            d->timings.simulate, DS_REPORT_SCENARIOS * d->points, d->timings.sweep,
            d->timings.render, d->timings.encode, d->timings.total);
    fprintf(fp, "<p>drillscope %s. Sums over all shards when the report was split.</p>\n",
            DRILLSCOPE_VERSION);
    fprintf(fp, "</body></html>\n");
    return ds_afile_commit(&f, err);
}
