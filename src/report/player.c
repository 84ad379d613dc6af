/* ds_player: the fragment is markup with data- attributes; one shared
 * script (written with the page's first player) brings every player of the
 * page to life. */
#include "ds_player.h"

#include <math.h>
#include <string.h>
#include "ds_html.h"

/* Writes the n first bytes of s escaped. */
static void esc_n(FILE *fp, const char *s, size_t n) {
    char buf[512];
    while (n) {
        size_t k = n < sizeof buf - 1 ? n : sizeof buf - 1;
        memcpy(buf, s, k);
        buf[k] = '\0';
        ds_html_text(fp, buf);
        s += k;
        n -= k;
    }
}

/* Splits pattern at its one conversion: %d or %0Wd (W 1-9). */
static int split_pattern(const char *pattern, size_t *prefix, size_t *suffix_at, int *pad) {
    const char *pct = strchr(pattern, '%');
    if (!pct || strchr(pct + 1, '%')) return 0;
    const char *p = pct + 1;
    *pad = 0;
    if (*p == '0' && p[1] >= '1' && p[1] <= '9') {
        *pad = p[1] - '0';
        p += 2;
    }
    if (*p != 'd') return 0;
    *prefix = (size_t)(pct - pattern);
    *suffix_at = (size_t)(p + 1 - pattern);
    return 1;
}

static const char STYLE[] =
    "<style>\n"
    ".dsp{display:inline-block;margin:0.5em 0;max-width:100%;outline:none}"
    ".dsp:focus-visible{box-shadow:0 0 0 3px #79b}"
    ".dsp-view{position:relative;background:#000;line-height:0}"
    ".dsp-view img{max-width:100%;height:auto;display:block;margin:0 auto;cursor:pointer}"
    ".dsp.dsp-waiting .dsp-view::after{content:'loading';position:absolute;right:6px;top:6px;"
    "font:12px sans-serif;line-height:1;color:#fff;background:rgba(0,0,0,.6);padding:3px 5px}"
    ".dsp-bar{display:flex;align-items:center;gap:0.5em;padding:0.3em 0;font-size:0.85em}"
    ".dsp-bar button{min-width:2.6em;font-size:1em}"
    ".dsp-slider{flex:1;min-width:6em}"
    ".dsp-counter{font-variant-numeric:tabular-nums;white-space:nowrap;color:#333}"
    ".dsp figcaption{font-size:0.85em}.dsp-keys{color:#666}\n"
    "</style>\n";

/* Every .dsp element of the page, each with its own state. */
static const char SCRIPT[] =
    "<script>\n"
    "(function () {\n"
    "  'use strict';\n"
    "  var AHEAD = 8; /* frames fetched ahead of the one shown while playing */\n"
    "  function pad(n, w) { var s = String(n); while (s.length < w) s = '0' + s; return s; }\n"
    "  function setup(root) {\n"
    "    if (root.dsPlayer) return;\n"
    "    var d = root.dataset, prefix = d.prefix, suffix = d.suffix, width = +d.pad;\n"
    "    var first = +d.first, count = +d.count, fps = +d.fps, t0 = +d.t0, dt = +d.dt;\n"
    "    var img = root.querySelector('.dsp-view img'), btn = root.querySelector('.dsp-play');\n"
    "    var slider = root.querySelector('.dsp-slider'), speed = root.querySelector('.dsp-speed');\n"
    "    var counter = root.querySelector('.dsp-counter');\n"
    "    var index = 0, playing = false, timer = null, cache = {};\n"
    "    function url(i) { return prefix + pad(first + i, width) + suffix; }\n"
    "    function load(i) {\n"
    "      var im = cache[i];\n"
    "      if (!im) { im = new Image(); im.src = url(i); cache[i] = im; }\n"
    "      return im;\n"
    "    }\n"
    "    function label() {\n"
    "      var t = dt > 0 ? t0 + index * dt : index / fps;\n"
    "      var digits = dt > 0 && dt < 0.01 ? 3 : 2;\n"
    "      counter.textContent = 'frame ' + (index + 1) + ' / ' + count + ' \\u00b7 t = ' +\n"
    "        t.toFixed(digits) + ' s';\n"
    "    }\n"
    "    function show(i) {\n"
    "      index = Math.max(0, Math.min(count - 1, i));\n"
    "      img.src = url(index);\n"
    "      slider.value = String(index + 1);\n"
    "      label();\n"
    "      root.setAttribute('data-frame', String(index + 1));\n"
    "      for (var k in cache) if (k < index - 1 || k > index + AHEAD) delete cache[k];\n"
    "      if (playing) for (var j = 1; j <= AHEAD && index + j < count; j++) load(index + j);\n"
    "    }\n"
    "    function schedule() { timer = setTimeout(tick, 1000 / (fps * +speed.value)); }\n"
    "    function tick() {\n"
    "      timer = null;\n"
    "      if (!playing) return;\n"
    "      if (index + 1 >= count) { pause(); return; }\n"
    "      var next = load(index + 1);\n"
    "      if (next.complete) { show(index + 1); schedule(); return; }\n"
    "      root.classList.add('dsp-waiting');\n"
    "      next.onload = next.onerror = function () {\n"
    "        root.classList.remove('dsp-waiting');\n"
    "        if (playing && !timer) { show(index + 1); schedule(); }\n"
    "      };\n"
    "    }\n"
    "    function play() {\n"
    "      if (playing) return;\n"
    "      playing = true;\n"
    "      show(index + 1 >= count ? 0 : index);\n"
    "      btn.textContent = '\\u275a\\u275a';\n"
    "      btn.setAttribute('aria-label', 'Pause');\n"
    "      root.setAttribute('data-playing', '1');\n"
    "      schedule();\n"
    "    }\n"
    "    function pause() {\n"
    "      playing = false;\n"
    "      if (timer) clearTimeout(timer);\n"
    "      timer = null;\n"
    "      btn.textContent = '\\u25b6';\n"
    "      btn.setAttribute('aria-label', 'Play');\n"
    "      root.setAttribute('data-playing', '0');\n"
    "    }\n"
    "    function toggle() { if (playing) pause(); else play(); }\n"
    "    btn.addEventListener('click', toggle);\n"
    "    img.addEventListener('click', function () { root.focus(); toggle(); });\n"
    "    slider.addEventListener('input', function () { pause(); show(+slider.value - 1); });\n"
    "    speed.addEventListener('change', function () {\n"
    "      if (playing) { clearTimeout(timer); schedule(); }\n"
    "    });\n"
    "    root.addEventListener('keydown', function (e) {\n"
    "      var t = e.target, k = e.key;\n"
    "      /* the controls' own keys stay theirs */\n"
    "      if (t === slider && /^(Arrow|Home|End|Page)/.test(k)) return;\n"
    "      if ((t === btn || t === speed) && (k === ' ' || k === 'Enter')) return;\n"
    "      if (t === speed && /^Arrow/.test(k)) return;\n"
    "      if (k === ' ') toggle();\n"
    "      else if (k === 'ArrowRight') { pause(); show(index + 1); }\n"
    "      else if (k === 'ArrowLeft') { pause(); show(index - 1); }\n"
    "      else if (k === 'Home') { pause(); show(0); }\n"
    "      else if (k === 'End') { pause(); show(count - 1); }\n"
    "      else if (k === 'ArrowUp' || k === 'ArrowDown') {\n"
    "        var s = speed.selectedIndex + (k === 'ArrowUp' ? 1 : -1);\n"
    "        if (s < 0 || s >= speed.options.length) return;\n"
    "        speed.selectedIndex = s;\n"
    "        speed.dispatchEvent(new Event('change'));\n"
    "      } else return;\n"
    "      e.preventDefault();\n"
    "    });\n"
    "    label();\n"
    "    root.dsPlayer = { play: play, pause: pause, show: show,\n"
    "                      frame: function () { return index + 1; } };\n"
    "  }\n"
    "  function init() {\n"
    "    var all = document.querySelectorAll('.dsp');\n"
    "    for (var i = 0; i < all.length; i++) setup(all[i]);\n"
    "  }\n"
    "  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', init);\n"
    "  else init();\n"
    "})();\n"
    "</script>\n";

int ds_player_write(FILE *fp, ds_player_page *page, const ds_player_spec *spec, ds_error *err) {
    size_t prefix, suffix_at;
    int pad;
    if (!spec->pattern || !split_pattern(spec->pattern, &prefix, &suffix_at, &pad))
        return ds_error_set(err, DS_ERR_RANGE,
                            "player: frame pattern '%s' needs exactly one %%d or %%0Wd",
                            spec->pattern ? spec->pattern : "(none)");
    if (spec->count < 1 || spec->first < 0 || !(spec->fps > 0) || !isfinite(spec->fps) ||
        !isfinite(spec->t_start) || !isfinite(spec->t_step) || spec->t_step < 0)
        return ds_error_set(err, DS_ERR_RANGE,
                            "player: %d frames from %d at %g fps: needs at least one frame, a "
                            "first number >= 0 and fps > 0",
                            spec->count, spec->first, spec->fps);
    if (page->players == 0) {
        fputs(STYLE, fp);
        fputs(SCRIPT, fp);
    }
    int id = ++page->players;
    fprintf(fp, "<figure class=\"dsp\" id=\"dsp-%d\" tabindex=\"0\"", id);
    /* as wide as a frame (the controls take what is left of that) */
    if (spec->width > 0)
        fprintf(fp, " style=\"width:%dpx\"", spec->width < 360 ? 360 : spec->width);
    fputs(" data-prefix=\"", fp);
    esc_n(fp, spec->pattern, prefix);
    fputs("\" data-suffix=\"", fp);
    ds_html_text(fp, spec->pattern + suffix_at);
    fprintf(fp,
            "\" data-pad=\"%d\" data-first=\"%d\" data-count=\"%d\" data-fps=\"%.17g\" "
            "data-t0=\"%.17g\" data-dt=\"%.17g\" data-frame=\"1\" data-playing=\"0\" "
            "aria-label=\"animation",
            pad, spec->first, spec->count, spec->fps, spec->t_start, spec->t_step);
    if (spec->caption) {
        fputs(": ", fp);
        ds_html_text(fp, spec->caption);
    }
    fputs("\">\n<div class=\"dsp-view\"><img src=\"", fp);
    if (spec->poster) {
        ds_html_text(fp, spec->poster);
    } else {
        char first[64];
        snprintf(first, sizeof first, "%0*d", pad, spec->first);
        esc_n(fp, spec->pattern, prefix);
        ds_html_text(fp, first);
        ds_html_text(fp, spec->pattern + suffix_at);
    }
    fputs("\" alt=\"", fp);
    ds_html_text(fp, spec->caption ? spec->caption : "animation");
    fputs(" (press play)\"", fp);
    if (spec->width > 0 && spec->height > 0)
        fprintf(fp, " width=\"%d\" height=\"%d\"", spec->width, spec->height);
    fprintf(fp,
            "></div>\n<div class=\"dsp-bar\">"
            "<button type=\"button\" class=\"dsp-play\" aria-label=\"Play\">&#9654;</button>"
            "<input type=\"range\" class=\"dsp-slider\" min=\"1\" max=\"%d\" value=\"1\" "
            "aria-label=\"frame\">"
            "<select class=\"dsp-speed\" aria-label=\"speed\">"
            "<option value=\"0.1\">0.1&times;</option><option value=\"0.25\">0.25&times;</option>"
            "<option value=\"0.5\">0.5&times;</option><option value=\"1\" selected>1&times;"
            "</option><option value=\"2\">2&times;</option><option value=\"4\">4&times;</option>"
            "</select><span class=\"dsp-counter\">%d frame%s</span></div>\n<figcaption>",
            spec->count, spec->count, spec->count == 1 ? "" : "s");
    if (spec->caption) {
        ds_html_text(fp, spec->caption);
        fputc(' ', fp);
    }
    fputs("<span class=\"dsp-keys\">(space: play/pause, &larr;/&rarr;: one frame, Home/End: "
          "first/last, &uarr;/&darr;: speed)</span></figcaption>\n</figure>\n",
          fp);
    return ferror(fp) ? ds_error_set(err, DS_ERR_IO, "player: write failed") : DS_OK;
}
