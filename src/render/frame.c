/* ds_frame: layout and drawing of the composite animation frame. */
#include "ds_frame.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ds_canvas.h"
#include "ds_clock.h"
#include "ds_esdiagram.h"
#include "ds_plot.h"
#include "ds_profile_view.h"
#include "ds_scene.h"
#include "ds_constants.h"

#define MAX_SHADES 256

typedef struct rect {
    float x, y, w, h;
} rect;

struct ds_frame {
    ds_frame_setup setup;
    char name[64];
    ds_physical_params phys;
    ds_groups groups;
    ds_scene *scene;
    ds_gl_layer *view_layer;      /* the 3-D view, multisampled; the rest is not */
    ds_gl_layer *background;      /* the view's background, drawn once, multisampled */
    ds_gl_layer *flat_background; /* the same resolved, copied into every frame */
    ds_gl_rect dirty;             /* where view_layer differs from the background */
    ds_canvas *canvas;
    ds_plot_buffers *buffers;
    ds_frame_profile *prof;     /* NULL: not profiled */
    double mark_wall, mark_cpu; /* when the current stage began */
    float u;                    /* size unit: 1 at 720 px high */
    float ts;                   /* text scale (setup.text_scale) */
    rect caption;               /* the captions' band across the bottom (h 0: no captions) */
    rect title, view, profile, strips, es;
};

static float caption_band(const ds_frame *f, float width);

static rect mk(float x, float y, float w, float h) {
    rect r = {x, y, w, h};
    return r;
}

int ds_frame_create(const ds_frame_setup *setup, ds_frame **out, ds_error *err) {
    *out = NULL;
    if (!setup || !setup->gl || !setup->phys || !setup->name || !setup->groups ||
        setup->width < 480 || setup->height < 270 || setup->width > 8192 || setup->height > 8192 ||
        !(setup->window > 0) || !(setup->trail > 0) ||
        !(setup->text_scale >= 0.5 && setup->text_scale <= 3.0))
        return ds_error_set(err, DS_ERR_RANGE,
                            "frame: size must be 480x270 to 8192x8192 px, window and trail > 0, "
                            "text scale 0.5 to 3");
    ds_frame *f = calloc(1, sizeof *f);
    if (!f) return ds_error_set(err, DS_ERR_NOMEM, "frame: out of memory");
    f->setup = *setup;
    snprintf(f->name, sizeof f->name, "%s", setup->name);
    f->phys = *setup->phys;
    f->groups = *setup->groups;
    f->setup.name = f->name;
    f->setup.phys = &f->phys;
    f->setup.groups = &f->groups;
    float W = (float)setup->width, H = (float)setup->height;
    f->u = H / 720.0f;
    f->ts = (float)setup->text_scale;
    float u = f->u, gap = 8 * u;
    float th = 40 * u * f->ts;
    f->title = mk(0, 0, W, th);
    /* captions: a band across the bottom, like subtitles, over nothing */
    const float band = setup->captions ? ceilf(caption_band(f, W)) : 0.0f;
    const float Hc = H - band;
    f->caption = mk(0, Hc, W, band);
    float vw = floorf(fminf(0.36f * W, 0.66f * H));
    f->view = mk(0, th, vw, Hc - th);
    float rx = vw + gap, rw = W - rx - gap;
    float ph = floorf(0.27f * (Hc - th));
    f->profile = mk(rx, th + 2 * u, rw, ph);
    float below = th + ph + gap;
    float esw = floorf(fminf(0.42f * rw, Hc - below - gap));
    f->strips = mk(rx, below, rw - esw - gap, Hc - below - gap);
    f->es = mk(rx + rw - esw, below, esw, Hc - below - gap);

    ds_scene_setup ss = {0};
    ss.model = f->setup.model;
    ss.blades = f->phys.bit.blades;
    ss.bit_radius = f->phys.bit.radius;
    ss.nominal_contraction = f->groups.nominal_contraction;
    ss.helix_lead = DS_TWO_PI * f->groups.alpha;
    ss.axial_exaggeration = setup->axial_exaggeration;
    ss.tool_exaggeration = setup->tool_exaggeration;
    ss.width = (int)f->view.w;
    ss.height = (int)f->view.h;
    /* the labels as large as in a view without the captions' band */
    ss.text_scale = band > 0 ? (H - th) / (Hc - th) : 1.0f;
    int rc = ds_scene_create(setup->gl, &ss, &f->scene, err);
    if (rc == DS_OK)
        rc = ds_gl_layer_create(setup->gl, ss.width, ss.height, 4, &f->view_layer, err);
    if (rc == DS_OK)
        rc = ds_gl_layer_create(setup->gl, ss.width, ss.height, ds_gl_layer_samples(f->view_layer),
                                &f->background, err);
    if (rc == DS_OK)
        rc = ds_gl_layer_create(setup->gl, ss.width, ss.height, 0, &f->flat_background, err);
    if (rc == DS_OK) {
        ds_gl_layer_bind(f->background);
        ds_scene_draw_background(f->scene, ss.width, ss.height);
        ds_gl_bind(setup->gl);
        f->dirty = ds_gl_layer_rect(f->view_layer); /* not drawn yet */
        rc = ds_gl_layer_copy(f->flat_background, f->background, f->dirty, err);
    }
    /* one thread: a frame's parallelism is its PNG encoders and the workers */
    if (rc == DS_OK) rc = ds_canvas_create(1, &f->canvas, err);
    if (rc == DS_OK) rc = ds_plot_buffers_create(&f->buffers, err);
    if (rc != DS_OK) {
        ds_frame_free(f);
        return rc;
    }
    *out = f;
    return DS_OK;
}

void ds_frame_free(ds_frame *f) {
    if (!f) return;
    ds_scene_free(f->scene);
    ds_gl_layer_free(f->view_layer);
    ds_gl_layer_free(f->background);
    ds_gl_layer_free(f->flat_background);
    ds_canvas_free(f->canvas);
    ds_plot_buffers_free(f->buffers);
    free(f);
}

void ds_frame_set_profile(ds_frame *f, ds_frame_profile *p) { f->prof = p; }

static ds_frame_rect out_rect(rect r) { return (ds_frame_rect){r.x, r.y, r.w, r.h}; }

void ds_frame_get_layout(const ds_frame *f, ds_frame_layout *out) {
    out->title = out_rect(f->title);
    out->view = out_rect(f->view);
    out->profile = out_rect(f->profile);
    out->strips = out_rect(f->strips);
    out->es = out_rect(f->es);
    out->caption = out_rect(f->caption);
}

const char *ds_frame_stage_name(ds_frame_stage s) {
    static const char *const names[DS_FRAME_STAGES] = {"scene", "text", "profile view", "strips",
                                                       "E-S"};
    return s >= 0 && s < DS_FRAME_STAGES ? names[s] : "?";
}

/* Profiling: the stage that began at the last mark ends here. */
static void stage_mark(ds_frame *f) {
    if (!f->prof) return;
    f->mark_wall = ds_clock_seconds();
    f->mark_cpu = ds_clock_cpu_seconds();
}

static int stage_end(ds_frame *f, ds_frame_stage s, int rc, ds_error *err) {
    if (!f->prof || rc != DS_OK) return rc;
    /* what the stage queued on the canvas is drawn in the stage */
    rc = ds_canvas_flush(f->canvas, err);
    if (rc != DS_OK) return rc;
    const double w = ds_clock_seconds(), c = ds_clock_cpu_seconds();
    f->prof->wall[s] += w - f->mark_wall;
    f->prof->cpu[s] += c - f->mark_cpu;
    f->mark_wall = w;
    f->mark_cpu = c;
    return rc;
}

/* [lo, hi] widened to whole ticks, so the axis jumps in steps instead of
 * breathing with every sample. */
static void nice_range(double lo, double hi, double min_span, double *a, double *b) {
    if (!(hi - lo >= min_span)) {
        double m = 0.5 * (lo + hi);
        lo = m - 0.5 * min_span;
        hi = m + 0.5 * min_span;
    }
    ds_ticks t;
    if (ds_plot_ticks(lo, hi, 4, &t) != DS_OK || !(t.step > 0)) {
        *a = lo;
        *b = hi;
        return;
    }
    *a = floor(lo / t.step - 1e-9) * t.step;
    *b = ceil(hi / t.step + 1e-9) * t.step;
}

/* Range of field `off` (a double in ds_sample) times scale over h. */
static void field_range(const ds_sample *h, size_t n, size_t off, double scale, double *lo,
                        double *hi) {
    for (size_t i = 0; i < n; i++) {
        double v;
        memcpy(&v, (const char *)&h[i] + off, sizeof v);
        v *= scale;
        if (!isfinite(v)) continue;
        if (v < *lo) *lo = v;
        if (v > *hi) *hi = v;
    }
}

typedef struct strip {
    const char *ylabel;
    size_t off[3];
    const char *names[3];
    int n_series;
    double scale;
    double min_span;
} strip;

static void shade_regimes(ds_panel *p, const ds_sample *h, size_t n, int label) {
    int shades = 0;
    size_t i = 0;
    while (i < n && shades < MAX_SHADES) {
        ds_regime r = h[i].regime;
        size_t j = i;
        while (j + 1 < n && h[j + 1].regime == r) j++;
        if (r != DS_REGIME_DRILLING) {
            ds_rgba c = ds_regime_color(r);
            c.a = 0.22f;
            double t1 = j + 1 < n ? h[j + 1].t : h[j].t;
            ds_panel_shade(p, h[i].t, t1, c, label ? ds_regime_name(r) : NULL);
            shades++;
        }
        i = j + 1;
    }
}

static int draw_strips(ds_frame *f, const ds_frame_input *in, ds_error *err) {
    const ds_sample *h = in->history;
    size_t n = in->n_history;
    int tool = f->setup.model == DS_MODEL_TOOL;
    const strip strips[4] = {
        {"bit axial velocity [mm/s]", {offsetof(ds_sample, bit_velocity)}, {NULL}, 1, 1e3, 2.0},
        {"WOB [kN]",
         {offsetof(ds_sample, wob), offsetof(ds_sample, wc), offsetof(ds_sample, wf)},
         {"W", "W_c", "W_f"},
         3,
         1e-3,
         10.0},
        {"TOB [kN m]", {offsetof(ds_sample, tob)}, {NULL}, 1, 1e-3, 0.5},
        tool ? (strip){"tool contraction [mm]",
                       {offsetof(ds_sample, tool_contraction)},
                       {NULL},
                       1,
                       1e3,
                       2.0}
             : (strip){"bit speed [rev/min]",
                       {offsetof(ds_sample, bit_speed)},
                       {NULL},
                       1,
                       DS_RPM_PER_RAD_S,
                       10.0},
    };
    ds_figure *fig = NULL;
    int rc = ds_figure_create((int)f->strips.w, (int)f->strips.h, 4, 1, &fig, err);
    if (rc != DS_OK) return rc;
    ds_figure_scale(fig, 0.8f * f->u);
    ds_figure_text_scale(fig, f->ts);
    ds_figure_on_white(fig); /* ds_frame_draw cleared the frame */
    double t = in->now->t, x0 = t - f->setup.window * 0.92, x1 = t + f->setup.window * 0.08;
    for (int k = 0; k < 4; k++) {
        ds_panel *p = ds_figure_panel(fig, k);
        const strip *s = &strips[k];
        ds_panel_letter(p, NULL);
        /* the quantity as a title above its strip: a rotated label is taller
         * than the strip, and the title row takes the legend beside it, off
         * the data */
        ds_panel_title(p, s->ylabel);
        ds_panel_xrange(p, x0, x1);
        ds_panel_xtick_labels(p, k == 3);
        if (k == 3) ds_panel_xlabel(p, "t [s]");
        double lo = HUGE_VAL, hi = -HUGE_VAL;
        for (int i = 0; i < s->n_series; i++) field_range(h, n, s->off[i], s->scale, &lo, &hi);
        if (k == 1) {
            lo = fmin(lo, 0.0);
            hi = fmax(hi, f->groups.wf_max * 1e-3);
        }
        if (!(lo <= hi)) lo = hi = 0;
        double a, b;
        nice_range(lo, hi, s->min_span, &a, &b);
        ds_panel_yrange(p, a, b);
        shade_regimes(p, h, n, k == 0);
        for (int i = 0; i < s->n_series; i++) {
            ds_series_style st = ds_series_style_default(i);
            st.width = 1.6f;
            const double *y = (const double *)((const char *)&h[0] + s->off[i]);
            ds_panel_series(p, s->names[i],
                            ds_xy_strided(&h[0].t, y, n, sizeof(ds_sample), 1.0, s->scale), &st);
        }
        if (k == 1) {
            ds_series_style hs = ds_series_style_default(6);
            hs.width = 1.0f;
            hs.line = DS_PLOT_DASHED;
            ds_panel_hline(p, f->groups.wf_max * 1e-3, "W_{f,max}", &hs);
        }
        ds_panel_legend(p, k == 0 || k == 1 ? DS_LEGEND_ABOVE : DS_LEGEND_NONE);
        ds_panel_cursor(p, t, NULL);
    }
    rc = ds_figure_draw(fig, f->canvas, f->buffers, f->strips.x, f->strips.y, err);
    ds_figure_free(fig);
    return rc;
}

static int draw_es(ds_frame *f, const ds_frame_input *in, ds_error *err) {
    const ds_physical_params *ph = &f->phys;
    double d = DS_TWO_PI * ph->drive.rop / ph->drive.rotary_speed;
    double a = ph->bit.radius;
    const ds_sample *now = in->now;
    double S = now->wob / (a * d), E = 2.0 * now->tob / (a * a * d);
    ds_es_diagram *es = NULL;
    ds_figure *fig = NULL;
    int rc = ds_es_create(&ph->bit, &es, err);
    if (rc == DS_OK)
        rc = ds_es_add_run(es, "now", S, E, in->history, in->n_history, now->t - f->setup.trail,
                           now->t, d, err);
    if (rc == DS_OK) rc = ds_figure_create((int)f->es.w, (int)f->es.h, 1, 1, &fig, err);
    if (rc == DS_OK) {
        ds_figure_scale(fig, 0.8f * f->u);
        ds_figure_text_scale(fig, f->ts);
        ds_figure_on_white(fig); /* ds_frame_draw cleared the frame */
        rc = ds_es_plot(es, fig, 0, err);
    }
    if (rc == DS_OK) {
        ds_panel *p = ds_figure_panel(fig, 0);
        ds_panel_letter(p, NULL);
        ds_panel_title(p, "E-S diagram: state now, trail");
        /* the corner no state reaches (above the friction line, at small S):
         * clear of the trail and of the cutting point's label */
        ds_panel_legend(p, DS_LEGEND_UPPER_LEFT);
        /* axes in whole ticks from the trail, so they do not breathe */
        double smax = ph->bit.zeta * ph->bit.specific_energy, emax = ph->bit.specific_energy;
        for (size_t i = 0; i < in->n_history; i++) {
            if (in->history[i].t < now->t - f->setup.trail) continue;
            smax = fmax(smax, in->history[i].wob / (a * d));
            emax = fmax(emax, 2.0 * in->history[i].tob / (a * a * d));
        }
        double lo, hi;
        nice_range(0, smax * 1.1e-6, 10, &lo, &hi);
        ds_panel_xrange(p, 0, hi);
        nice_range(0, emax * 1.1e-6, 10, &lo, &hi);
        ds_panel_yrange(p, 0, hi);
        rc = ds_figure_draw(fig, f->canvas, f->buffers, f->es.x, f->es.y, err);
    }
    ds_figure_free(fig);
    ds_es_free(es);
    return rc;
}

/* Teaching captions: what the bit, the tool and the weight do right now,
 * in a few sentences, wrapped across a band at the bottom of the frame
 * (subtitles): the band is the frame's own, so the captions cover nothing
 * of the 3-D view or the charts. */
enum { CAPTION_SENTENCES = 4, CAPTION_LINES = 12, CAPTION_CHARS = 640 };
static const float CAPTION_PAD = 8, CAPTION_LINE = 19, CAPTION_FONT = 14.5f; /* [px at 720] */

/* The sentences for a state, in ds_font markup; returns their count.
 * dc: the tool's contraction over the last half second [m]. */
static int caption_sentences(ds_regime regime, double wc, double wf, double wf_max, int tool,
                             double dc, char out[CAPTION_SENTENCES][CAPTION_CHARS]) {
    int n = 0;
    const size_t z = CAPTION_CHARS;
    switch (regime) {
    case DS_REGIME_DRILLING:
        snprintf(out[n++], z, "Drilling: the bit turns and moves down, cutting rock.");
        snprintf(out[n++], z, "The wearflats carry all they can, W_f = W_{f,max} = %.0f kN;",
                 wf_max / 1e3);
        snprintf(out[n++], z, "the cutters take the rest, W_c = %.1f kN.", wc / 1e3);
        break;
    case DS_REGIME_AXIAL_STICK:
        snprintf(out[n++], z, "Axial stick: the bit has stopped moving down, still turning.");
        snprintf(out[n++], z, "The wearflats now carry less, W_f = %.1f kN < %.0f kN;", wf / 1e3,
                 wf_max / 1e3);
        snprintf(out[n++], z, "the cutters carry W_c = %.1f kN.", wc / 1e3);
        break;
    case DS_REGIME_TORSIONAL_STICK:
        snprintf(out[n++], z, "Torsional stick: the bit stands still.");
        snprintf(out[n++], z, "The string winds up until its torque beats the cutting");
        snprintf(out[n++], z, "and wearflat resistance; then the bit slips.");
        break;
    case DS_REGIME_LIFT_OFF:
        snprintf(out[n++], z, "Lift-off: the bit moves up, off the rock face;");
        snprintf(out[n++], z, "no wearflat contact, W_f = 0.");
        break;
    }
    if (tool && fabs(dc) > 0.2e-3)
        snprintf(out[n++], z, "The tool %s along its helix (%+.1f mm in 0.5 s).",
                 dc > 0 ? "contracts" : "extends again", dc * 1e3);
    return n;
}

/* Breaks text into lines at most `width` px wide at font `size` (at
 * spaces outside markup braces; a word wider than that gets a line of its
 * own); returns the line count (at most CAPTION_LINES). */
static int caption_wrap(const char *text, float size, float width,
                        char out[CAPTION_LINES][CAPTION_CHARS]) {
    int lines = 0;
    {
        const char *p = text;
        while (*p && lines < CAPTION_LINES) {
            /* the longest prefix of whole words that fits (at least one word) */
            size_t best = 0, k = 0;
            int depth = 0;
            char buf[CAPTION_CHARS];
            for (;; k++) {
                const char ch = p[k];
                if ((ch == ' ' && depth == 0) || ch == '\0') {
                    memcpy(buf, p, k);
                    buf[k] = '\0';
                    if (best > 0 && ds_font_measure(buf, size).width > width) break;
                    best = k;
                    if (ch == '\0') break;
                }
                if (ch == '{') depth++;
                if (ch == '}' && depth > 0) depth--;
            }
            memcpy(out[lines], p, best);
            out[lines++][best] = '\0';
            p += best;
            while (*p == ' ') p++;
        }
    }
    return lines;
}

static float caption_font(const ds_frame *f) { return CAPTION_FONT * f->u * f->ts; }
static float caption_pad(const ds_frame *f) { return CAPTION_PAD * f->u * f->ts; }

/* The sentences as one paragraph, wrapped to `width` px. */
static int caption_lines(const ds_frame *f, char sent[CAPTION_SENTENCES][CAPTION_CHARS], int n,
                         float width, char out[CAPTION_LINES][CAPTION_CHARS]) {
    char para[CAPTION_CHARS];
    size_t at = 0;
    para[0] = '\0';
    for (int i = 0; i < n && at < sizeof para; i++)
        at += (size_t)snprintf(para + at, sizeof para - at, "%s%s", i ? " " : "", sent[i]);
    return caption_wrap(para, caption_font(f), width, out);
}

/* The band's height [px] for a frame `width` px wide: room for the most
 * lines any state's caption wraps to (numbers at their widest). */
static float caption_band(const ds_frame *f, float width) {
    const float u = f->u * f->ts, pad = caption_pad(f);
    int most = 1;
    for (int r = 0; r < DS_REGIME_COUNT; r++) {
        char sent[CAPTION_SENTENCES][CAPTION_CHARS], lines[CAPTION_LINES][CAPTION_CHARS];
        int n = caption_sentences((ds_regime)r, -888.8e3, -888.8e3, 888e3,
                                  f->setup.model == DS_MODEL_TOOL, -88.8e-3, sent);
        int k = caption_lines(f, sent, n, width - 4 * pad, lines);
        if (k > most) most = k;
    }
    return (float)most * CAPTION_LINE * u + 2 * pad;
}

static void draw_caption(ds_frame *f, const ds_frame_input *in) {
    const ds_sample *now = in->now;
    /* how the tool moved over the last half second */
    double dc = 0.0;
    for (size_t i = 0; i < in->n_history; i++)
        if (in->history[i].t >= now->t - 0.5) {
            dc = now->tool_contraction - in->history[i].tool_contraction;
            break;
        }
    char sent[CAPTION_SENTENCES][CAPTION_CHARS], l[CAPTION_LINES][CAPTION_CHARS];
    const int ns = caption_sentences(now->regime, now->wc, now->wf, f->groups.wf_max,
                                     f->setup.model == DS_MODEL_TOOL, dc, sent);
    const rect *b = &f->caption;
    const float u = f->u * f->ts, pad = caption_pad(f), line = CAPTION_LINE * u;
    const int n = caption_lines(f, sent, ns, b->w - 4 * pad, l);
    ds_canvas *c = f->canvas;
    ds_canvas_fill_rect(c, b->x, b->y, b->w, b->h, ds_rgb_hex(0x1d2733, 1));
    ds_text_style ts = {caption_font(f), DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f};
    for (int i = 0; i < n; i++)
        ds_canvas_text(c, l[i], b->x + 2 * pad, b->y + pad + line * ((float)i + 0.5f), &ts,
                       ds_rgb_hex(0xffffff, 1));
}

int ds_frame_draw(ds_frame *f, const ds_frame_input *in, ds_error *err) {
    const ds_sample *now = in->now;
    int W = f->setup.width, H = f->setup.height;
    float u = f->u;
    ds_canvas *c = f->canvas;
    stage_mark(f);
    ds_canvas_begin(c, W, H);
    ds_canvas_clear(c, ds_rgb_hex(0xffffff, 1));

    ds_scene_state st = {0};
    st.bit_angle = now->bit_angle;
    st.bha_angle = now->bha_angle;
    /* the bit's depth drifts off nominal by centimetres over a run (a
     * constant offset, exaggerated off the screen): show it about its mean
     * over the window */
    double mean = 0;
    for (size_t i = 0; i < in->n_history; i++) mean += in->history[i].bit_depth;
    st.bit_depth = now->bit_depth - (in->n_history ? mean / (double)in->n_history : now->bit_depth);
    st.tool_contraction = now->tool_contraction;
    st.doc = now->doc;
    st.regime = now->regime;
    st.profile = in->sector;
    st.n_profile = in->n_sector;
    const int vw = (int)f->view.w, vh = (int)f->view.h;
    /* the view layer is the background but where the last frame drew; the
     * frame gets the resolved background and over it the part drawn now */
    int rc = ds_gl_layer_copy(f->view_layer, f->background, f->dirty, err);
    ds_gl_rect drawn = ds_gl_layer_rect(f->view_layer);
    f->dirty = drawn; /* until the draw succeeds, all of it is in doubt */
    ds_gl_layer_bind(f->view_layer);
    if (rc == DS_OK) rc = ds_scene_draw_objects(f->scene, &st, vw, vh, &drawn, err);
    if (rc == DS_OK)
        rc = ds_gl_layer_resolve(f->flat_background, ds_gl_layer_rect(f->flat_background),
                                 (int)f->view.x, (int)f->view.y, err);
    if (rc == DS_OK)
        rc = ds_gl_layer_resolve(f->view_layer, drawn, (int)f->view.x, (int)f->view.y, err);
    if (rc != DS_OK) return rc;
    f->dirty = drawn;
    /* the view, drawn by GL, into the canvas's image; the rest is 2-D */
    rc = ds_gl_read_rgba(f->setup.gl, (int)f->view.x, (int)f->view.y, vw, vh,
                         ds_canvas_pixels(c) +
                             ((size_t)f->view.y * (size_t)W + (size_t)f->view.x) * 4,
                         (size_t)W * 4, err);
    if (rc != DS_OK) return rc;
    /* the scene was drawn at the layer's origin: its annotations move with
     * the view to where the layer was resolved */
    ds_transform at_view = {1, 1, (double)f->view.x, (double)f->view.y};
    ds_canvas_set_transform(c, at_view);
    ds_scene_annotate(f->scene, &st, c);
    ds_canvas_set_transform(c, ds_transform_identity());
    rc = stage_end(f, DS_FRAME_STAGE_SCENE, rc, err);
    if (rc != DS_OK) return rc;
    if (f->setup.captions) draw_caption(f, in);

    /* title */
    char title[512], name[160];
    size_t k = 0;
    for (const char *p = f->name; *p && k + 2 < sizeof name; p++) {
        if (strchr("_^{}\\$%#&", *p)) name[k++] = '\\';
        name[k++] = *p;
    }
    name[k] = '\0';
    const char *model =
        f->setup.model == DS_MODEL_TOOL ? "antistall tool model" : "benchmark model (no tool)";
    snprintf(title, sizeof title, "%s: %s,  %.0f rev/min,  ROP V_0 = %.3g ft/hr", name, model,
             f->phys.drive.rotary_speed * DS_RPM_PER_RAD_S, f->phys.drive.rop * DS_FT_HR_PER_M_S);
    ds_canvas_fill_rect(c, 0, 0, (float)W, f->title.h, ds_rgb_hex(0x1d2733, 1));
    ds_text_style ts = {20 * u * f->ts, DS_ALIGN_LEFT, DS_VALIGN_MIDDLE, 0.0f};
    ds_canvas_text(c, title, 14 * u, 0.5f * f->title.h, &ts, ds_rgb_hex(0xffffff, 1));
    char tt[96];
    snprintf(tt, sizeof tt, "t = %.2f s   bit speed %5.1f rev/min", now->t,
             now->bit_speed * DS_RPM_PER_RAD_S);
    ts.halign = DS_ALIGN_RIGHT;
    ds_canvas_text(c, tt, (float)W - 14 * u, 0.5f * f->title.h, &ts, ds_rgb_hex(0xffffff, 1));
    rc = stage_end(f, DS_FRAME_STAGE_TEXT, rc, err);
    if (rc != DS_OK) return rc;

    ds_profile_view_data pd = {in->revolution,     in->n_revolution, now->bit_angle,
                               f->phys.bit.blades, now->doc,         now->regime};
    ds_profile_view_draw(c, f->profile.x, f->profile.y, f->profile.w, f->profile.h, &pd,
                         1.5 * f->groups.delta0 * f->groups.L_star, 13 * u * f->ts);
    rc = ds_canvas_flush(c, err);
    rc = stage_end(f, DS_FRAME_STAGE_PROFILE, rc, err);
    if (rc == DS_OK) rc = draw_strips(f, in, err);
    rc = stage_end(f, DS_FRAME_STAGE_STRIPS, rc, err);
    if (rc == DS_OK) rc = draw_es(f, in, err);
    rc = stage_end(f, DS_FRAME_STAGE_ES, rc, err);
    if (rc == DS_OK) rc = ds_canvas_flush(c, err);
    if (rc == DS_OK && f->prof) f->prof->frames++;
    return rc;
}

void ds_frame_read_rgb(ds_frame *f, unsigned char *rgb) { ds_canvas_read_rgb(f->canvas, rgb); }
