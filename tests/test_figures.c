/* ds_figures end to end on a short run of the paper's tool scenario: the
 * time-series figure and E-S diagram are written as PNG + CSV, the files
 * parse, the PNGs have the requested size and are not blank, the CSV has a
 * row per sample. */
#define _POSIX_C_SOURCE 200809L
#include <stdlib.h>
#include <string.h>

#include "drillscope/ds_config.h"
#include "ds_figures.h"
#include "ds_png.h"
#include "drillscope/ds_record.h"
#include "ds_test.h"

static long count_lines(const char *path, char *first, size_t n) {
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    long lines = 0;
    int c, prev = '\n';
    size_t k = 0;
    while ((c = fgetc(fp)) != EOF) {
        if (lines == 0 && c != '\n' && k + 1 < n) first[k++] = (char)c;
        if (c == '\n') lines++;
        prev = c;
    }
    if (prev != '\n') lines++;
    first[k] = 0;
    fclose(fp);
    return lines;
}

static void check_png(const char *path, int w, int h) {
    unsigned char *rgb = NULL;
    int pw = 0, ph = 0;
    ds_error err;
    CHECK(ds_png_read(path, &rgb, &pw, &ph, &err) == DS_OK);
    CHECK(pw == w && ph == h);
    if (rgb && pw == w && ph == h) {
        long ink = 0, colour = 0;
        for (long i = 0; i < (long)w * h; i++) {
            const unsigned char *p = rgb + 3 * i;
            if (p[0] + p[1] + p[2] < 600) ink++;
            if (abs(p[0] - p[2]) > 60) colour++; /* series and markers, not just grey */
        }
        CHECK(ink > (long)w * h / 100);
        CHECK(colour > 200);
    }
    free(rgb);
}

int main(void) {
    DS_CASE("ast_50 figures and their CSVs");
    const char *src = getenv("DS_SOURCE_DIR"), *bin = getenv("DS_BINARY_DIR");
    char cfg_path[512], dir[512], path[700], first[256];
    snprintf(cfg_path, sizeof cfg_path, "%s/configs/paper.ini", src ? src : "..");
    snprintf(dir, sizeof dir, "%s/test_figures_out", bin ? bin : ".");
    ds_error err;
    ds_config *cfg = NULL;
    ds_scenario sc;
    const char *sets[2] = {"run.duration=6 s", "run.average_from=2 s"};
    int rc = ds_config_load(cfg_path, &cfg, &err);
    if (rc == DS_OK) rc = ds_config_resolve(cfg, "ast_50", sets, 2, &sc, &err);
    if (rc != DS_OK) fprintf(stderr, "%s\n", err.message);
    CHECK(rc == DS_OK);
    ds_config_free(cfg);
    if (rc != DS_OK) return ds_test_finish();
    ds_record rec;
    ds_record_init(&rec);
    rc = ds_record_run(&sc.phys, &sc.run, NULL, &rec, &err);
    CHECK(rc >= 0 && rec.n_samples > 100);
    rc = ds_figures_write_run(NULL, &rec, &sc, dir, 960, 720, 640, 480, &err);
    if (rc != DS_OK) fprintf(stderr, "%s\n", err.message);
    CHECK(rc == DS_OK);
    snprintf(path, sizeof path, "%s/ast_50_timeseries.png", dir);
    check_png(path, 960, 720);
    snprintf(path, sizeof path, "%s/ast_50_es.png", dir);
    check_png(path, 640, 480);
    snprintf(path, sizeof path, "%s/ast_50_timeseries.csv", dir);
    CHECK(count_lines(path, first, sizeof first) == (long)rec.n_samples + 1);
    CHECK(strncmp(first, "t [s],dU_b/dt [mm/s],W [kN]", 27) == 0);
    CHECK(strstr(first, "U - U_b [mm]") != NULL); /* the tool model's contraction */
    snprintf(path, sizeof path, "%s/ast_50_es.csv", dir);
    long es_lines = count_lines(path, first, sizeof first);
    CHECK(strcmp(first, "S [MPa],E [MPa],item") == 0);
    CHECK(es_lines > 5); /* friction line, cutting point, state point, trajectory */
    /* a figure too small for five panels is refused, not drawn overlapping */
    DS_CASE("a figure too small for five panels is refused, not drawn overlapping");
    ds_figure *f = NULL;
    CHECK(ds_figures_timeseries(&rec, &sc, 200, 120, &f, &err) == DS_OK);
    if (f) CHECK(ds_figure_layout(f, &err) == DS_ERR_RANGE);
    ds_figure_free(f);
    ds_record_free(&rec);
    return ds_test_finish();
}
