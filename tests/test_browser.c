/* The pages in a real browser: headless Chromium opens (a) the DIFF page of
 * a comparison with one changed image and one changed number, and (b) a
 * page with two inline players over frames made here, and (c) the gallery
 * of a small report (index.html as written, plus a checking script); the
 * DOM each leaves (--dump-dom, after the pages' scripts ran in virtual time)
 * must say that every image loaded, that a player played frames forward,
 * and that the keys and the second player behave on their own.
 *
 * Without Chromium the test prints how to install it and exits 77, which
 * CTest reports as skipped.
 *
 * usage: test_browser DRILLSCOPE WORKDIR REPORT_CONFIG */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "ds_file.h"
#include "ds_json.h"
#include "ds_png.h"
#include "ds_player.h"
#include "ds_test.h"

enum { SKIP = 77 };

static const char *work;

__attribute__((format(printf, 1, 2))) static int sh(const char *fmt, ...) {
    char cmd[4096];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* /usr/bin/chromium, or one of the usual names on PATH. */
static int find_browser(char *out, size_t size) {
    if (access("/usr/bin/chromium", X_OK) == 0) {
        snprintf(out, size, "/usr/bin/chromium");
        return 1;
    }
    static const char *const NAMES[] = {"chromium", "chromium-browser", "google-chrome"};
    const char *path = getenv("PATH");
    for (size_t k = 0; path && k < sizeof NAMES / sizeof NAMES[0]; k++) {
        const char *p = path;
        while (*p) {
            const char *colon = strchr(p, ':');
            size_t n = colon ? (size_t)(colon - p) : strlen(p);
            snprintf(out, size, "%.*s/%s", (int)n, p, NAMES[k]);
            if (n && access(out, X_OK) == 0) return 1;
            p += n + (colon ? 1 : 0);
        }
    }
    return 0;
}

/* Runs the browser on url and returns the DOM it prints (caller frees), or
 * NULL.  A browser that hangs is killed after 120 s. */
static char *dump_dom(const char *browser, const char *url, const char *name) {
    char profile[1024], out[1024];
    snprintf(profile, sizeof profile, "%s/profile-%s", work, name);
    snprintf(out, sizeof out, "%s/%s.dom.html", work, name);
    sh("rm -rf '%s' && mkdir -p '%s'", profile, profile);
    char user_data[1100];
    snprintf(user_data, sizeof user_data, "--user-data-dir=%s", profile);
    pid_t pid = fork();
    if (pid == 0) {
        setpgid(0, 0);
        int fd = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int null = open("/dev/null", O_WRONLY);
        if (fd < 0 || null < 0) _exit(127);
        dup2(fd, 1);
        dup2(null, 2);
        execl(browser, browser, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
              "--no-first-run", "--disable-background-networking", "--disable-component-update",
              "--disable-sync", user_data, "--allow-file-access-from-files",
              "--virtual-time-budget=5000", "--dump-dom", url, (char *)NULL);
        _exit(127);
    }
    if (pid < 0) return NULL;
    int status = 0;
    for (int waited = 0;; waited++) {
        pid_t r = waitpid(pid, &status, WNOHANG);
        if (r == pid) break;
        if (waited == 1200) {
            kill(-pid, SIGKILL);
            waitpid(pid, &status, 0);
            fprintf(stderr, "%s: the browser did not finish in 120 s\n", name);
            return NULL;
        }
        struct timespec ts = {0, 100000000};
        nanosleep(&ts, NULL);
    }
    kill(-pid, SIGKILL); /* helpers it may have left */
    char *text = NULL;
    size_t len;
    if (ds_file_read(out, 64 << 20, &text, &len, NULL) != DS_OK) return NULL;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        fprintf(stderr, "%s: the browser exited with status %d\n", name, status);
    return text;
}

static int has(const char *dom, const char *needle) {
    int ok = dom && strstr(dom, needle) != NULL;
    if (!ok) fprintf(stderr, "  the DOM lacks %s\n", needle);
    return ok;
}

static unsigned char *image(int w, int h, int shade) {
    unsigned char *p = malloc((size_t)w * (size_t)h * 3);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned char *q = p + 3 * ((size_t)y * (size_t)w + (size_t)x);
            q[0] = (unsigned char)(x * 3 + shade);
            q[1] = (unsigned char)(y * 4);
            q[2] = (unsigned char)(shade * 7);
        }
    return p;
}

static void png(const char *rel, int w, int h, int shade) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", work, rel);
    unsigned char *p = image(w, h, shade);
    ds_error err;
    if (ds_png_write_rgb(path, p, w, h, 0, NULL, &err) != DS_OK)
        fprintf(stderr, "%s\n", err.message);
    free(p);
}

static void summary(const char *dir, double efficiency) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s/summary.json", work, dir);
    FILE *fp = fopen(path, "w");
    ds_json j;
    ds_json_init(&j, fp);
    ds_json_begin_object(&j, NULL);
    ds_json_begin_object(&j, "efficiency");
    ds_json_number(&j, "ast_50", efficiency);
    ds_json_end_object(&j);
    ds_json_end_object(&j);
    fclose(fp);
}

static void diff_page(const char *prog, const char *browser) {
    sh("rm -rf '%s/a' '%s/b' '%s/diff' && mkdir -p '%s/a' '%s/b'", work, work, work, work, work);
    png("a/fig01.png", 320, 200, 0);
    png("b/fig01.png", 320, 200, 9); /* changed */
    png("a/fig02.png", 160, 100, 3);
    png("b/fig02.png", 160, 100, 3);
    summary("a", 0.34);
    summary("b", 0.35);
    CHECK(sh("cd '%s' && '%s' compare a b -o diff --quiet", work, prog) == 1);
    char url[1200];
    snprintf(url, sizeof url, "file://%s/diff/index.html", work);
    char *dom = dump_dom(browser, url, "diff");
    CHECK(has(dom, "data-checked=\"1\""));
    CHECK(has(dom, "data-images=\"3\"")); /* baseline | new | difference */
    CHECK(has(dom, "data-images-broken=\"0\""));
    CHECK(has(dom, "data-status=\"fail\""));
    CHECK(has(dom, "summary.json:efficiency.ast_50"));
    free(dom);
}

/* The player page's own check: it presses play on the first player, keys
 * on the second, and writes what it saw into <body data-result>. */
static const char HARNESS[] =
    "<script>\n"
    "window.addEventListener('load', function () {\n"
    "  var p = document.querySelectorAll('.dsp'), a = p[0], b = p[1], r = [];\n"
    "  function key(el, k) {\n"
    "    el.dispatchEvent(new KeyboardEvent('keydown', {key: k, bubbles: true, cancelable: true}));\n"
    "  }\n"
    "  r.push('players=' + p.length);\n"
    "  b.focus();\n"
    "  key(b, 'End'); r.push('end=' + b.dsPlayer.frame());\n"
    "  key(b, 'ArrowLeft'); r.push('left=' + b.dsPlayer.frame());\n"
    "  key(b, 'Home'); r.push('home=' + b.dsPlayer.frame());\n"
    "  key(b, 'ArrowRight'); key(b, 'ArrowRight'); r.push('right2=' + b.dsPlayer.frame());\n"
    "  a.querySelector('.dsp-play').click();\n"
    "  r.push('playing=' + a.getAttribute('data-playing'));\n"
    "  setTimeout(function () {\n"
    "    r.push('mid=' + a.dsPlayer.frame());\n"
    "  }, 450);\n"
    "  setTimeout(function () {\n"
    "    r.push('a=' + a.dsPlayer.frame(), 'a_playing=' + a.getAttribute('data-playing'),\n"
    "           'b=' + b.dsPlayer.frame());\n"
    "    var bad = 0, imgs = document.images;\n"
    "    for (var i = 0; i < imgs.length; i++)\n"
    "      if (!(imgs[i].complete && imgs[i].naturalWidth > 0)) bad++;\n"
    "    r.push('images=' + imgs.length, 'broken=' + bad);\n"
    "    r.push('counter=' + a.querySelector('.dsp-counter').textContent.replace(/ /g, '_'));\n"
    "    document.body.setAttribute('data-result', ' ' + r.join(' ') + ' ');\n"
    "  }, 2500);\n"
    "});\n"
    "</script>\n";

static void player_page(const char *browser) {
    sh("rm -rf '%s/page' && mkdir -p '%s/page/frames/run'", work, work);
    char rel[256];
    for (int i = 1; i <= 12; i++) {
        snprintf(rel, sizeof rel, "page/frames/run/frame_%05d.png", i);
        png(rel, 96, 64, i * 20);
    }
    png("page/poster.png", 48, 32, 200);
    char path[1024];
    snprintf(path, sizeof path, "%s/page/index.html", work);
    FILE *fp = fopen(path, "w");
    fputs(
        "<!DOCTYPE html><html><head><meta charset=\"utf-8\"><title>players</title></head><body>\n",
        fp);
    ds_player_page page = {0};
    ds_error err;
    /* 12 frames at 10 fps: the whole sequence in 1.2 s */
    ds_player_spec a = {.pattern = "frames/run/frame_%05d.png",
                        .first = 1,
                        .count = 12,
                        .fps = 10,
                        .poster = "poster.png",
                        .caption = "run <A> & \"quotes\"",
                        .width = 96,
                        .height = 64,
                        .t_start = 192,
                        .t_step = 0.05};
    ds_player_spec b = a;
    b.caption = "second";
    b.poster = NULL;
    CHECK(ds_player_write(fp, &page, &a, &err) == DS_OK);
    CHECK(ds_player_write(fp, &page, &b, &err) == DS_OK);
    fputs(HARNESS, fp);
    fputs("</body></html>\n", fp);
    fclose(fp);
    char url[1200];
    snprintf(url, sizeof url, "file://%s/page/index.html", work);
    char *dom = dump_dom(browser, url, "player");
    CHECK(has(dom, " players=2 "));
    CHECK(has(dom, " end=12 ") && has(dom, " left=11 ") && has(dom, " home=1 "));
    CHECK(has(dom, " right2=3 "));
    CHECK(has(dom, " playing=1 "));
    /* after 0.45 s it has moved on, but not to the end; after 2.5 s it is at
     * the last frame and has stopped */
    const char *mid = dom ? strstr(dom, " mid=") : NULL;
    int m = mid ? atoi(mid + 5) : 0;
    CHECK(m > 1 && m < 12);
    CHECK(has(dom, " a=12 ") && has(dom, " a_playing=0 "));
    CHECK(has(dom, " b=3 ")); /* the second player did not move with the first */
    CHECK(has(dom, " images=2 ") && has(dom, " broken=0 "));
    CHECK(has(dom, "counter=frame_12_/_12_\xC2\xB7_t_=_192.55_s"));
    free(dom);
}

/* The gallery's own check: every image, the players, and one played. */
static const char GALLERY_HARNESS[] =
    "<script>\n"
    "window.addEventListener('load', function () {\n"
    "  var p = document.querySelectorAll('.dsp'), r = ['players=' + p.length];\n"
    "  var a = p[0];\n"
    "  if (a) { a.querySelector('.dsp-play').click(); r.push('start=' + a.dsPlayer.frame()); }\n"
    "  setTimeout(function () {\n"
    "    if (a) r.push('after=' + a.dsPlayer.frame());\n"
    "    var bad = 0, imgs = document.images;\n"
    "    for (var i = 0; i < imgs.length; i++)\n"
    "      if (!(imgs[i].complete && imgs[i].naturalWidth > 0)) bad++;\n"
    "    r.push('images=' + imgs.length, 'broken=' + bad);\n"
    "    document.body.setAttribute('data-result', ' ' + r.join(' ') + ' ');\n"
    "  }, 2500);\n"
    "});\n"
    "</script>\n";

static void gallery_page(const char *prog, const char *config, const char *browser) {
    CHECK(sh("'%s' report '%s' -o '%s/gallery' --quiet", prog, config, work) == 0);
    char path[1024];
    snprintf(path, sizeof path, "%s/gallery/index.html", work);
    char *html = NULL;
    size_t len = 0;
    CHECK(ds_file_read(path, 16 << 20, &html, &len, NULL) == DS_OK);
    char *end = html ? strstr(html, "</body>") : NULL;
    CHECK(end != NULL);
    if (!end) {
        free(html);
        return;
    }
    snprintf(path, sizeof path, "%s/gallery/check.html", work);
    FILE *fp = fopen(path, "w");
    CHECK(fp != NULL);
    if (fp) {
        fwrite(html, 1, (size_t)(end - html), fp);
        fputs(GALLERY_HARNESS, fp);
        fputs(end, fp);
        fclose(fp);
    }
    free(html);
    char url[1200];
    snprintf(url, sizeof url, "file://%s/gallery/check.html", work);
    char *dom = dump_dom(browser, url, "gallery");
    CHECK(has(dom, " players=4 ") && has(dom, " start=1 "));
    /* 6 frames at 10 fps: played to its end within 2.5 s */
    CHECK(has(dom, " after=6 "));
    CHECK(has(dom, " broken=0 "));
    const char *im = dom ? strstr(dom, " images=") : NULL;
    CHECK(im && atoi(im + 8) >= 15); /* figures, maps and the players' posters */
    free(dom);
}

int main(int argc, char **argv) {
    if (argc != 4) {
        fprintf(stderr, "usage: test_browser DRILLSCOPE WORKDIR REPORT_CONFIG\n");
        return 2;
    }
    work = argv[2];
    char browser[1024];
    if (!find_browser(browser, sizeof browser)) {
        printf("test_browser: SKIPPED: no Chromium (/usr/bin/chromium, or chromium, "
               "chromium-browser or google-chrome on PATH); on Debian: apt-get install chromium\n");
        return SKIP;
    }
    sh("rm -rf '%s' && mkdir -p '%s'", work, work);
    diff_page(argv[1], browser);
    player_page(browser);
    gallery_page(argv[1], argv[3], browser);
    return ds_test_finish();
}
