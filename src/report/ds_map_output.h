/* ds_map_output: what a map writes (ds_map): DIR/NAME.png, one heatmap panel
 * per metric and model (labelled contours, gain = 1 bold, failed cells
 * hatched, not-settled ones dotted, the growth = 0 boundary of nominal
 * drilling dashed, the marked scenarios as diamonds), DIR/NAME.csv (tidy:
 * one row per cell and model, every metric with its interval and status)
 * and DIR/NAME.json (the axes and every cell). */
#ifndef DS_MAP_OUTPUT_H
#define DS_MAP_OUTPUT_H

#include "ds_map.h"
#include "ds_plot.h"

/* Panels the map's figure needs. */
int ds_map_panel_count(const ds_map_result *r);

/* Fills panels first_panel .. first_panel + ds_map_panel_count - 1 of fig,
 * each title starting with prefix (may be NULL).  The figure reads arrays
 * held by *out: free it (ds_map_plot_free) after the figure is drawn. */
typedef struct ds_map_plot ds_map_plot;
int ds_map_plot_create(const ds_map_result *r, ds_figure *fig, int first_panel, const char *prefix,
                       ds_map_plot **out, ds_error *err);
void ds_map_plot_free(ds_map_plot *p);
/* The figure's note for what its n plots show (hatched, dotted, dashed,
 * diamond and bold marks, only those present), as one sentence. */
void ds_map_plot_note(const ds_map_plot *const *plots, int n, char *buf, size_t size);

/* DIR/NAME.csv, DIR/NAME.json and DIR/NAME.png (renderer NULL: one is made
 * for the call). */
int ds_map_write(const ds_map_result *r, const char *config_name, const char *dir,
                 ds_plot_renderer *renderer, ds_error *err);
int ds_map_write_png(const ds_map_result *r, const char *path, ds_plot_renderer *renderer,
                     ds_error *err);
int ds_map_write_csv(const ds_map_result *r, const char *path, ds_error *err);
int ds_map_write_json(const ds_map_result *r, const char *config_name, const char *path,
                      ds_error *err);

/* Several maps in one long CSV (a figure's data): one row per map, panel
 * and cell: map, the axes' keys, values and units, model, metric, value,
 * ci95, status, reason. */
int ds_map_write_long_csv(const ds_map_result *const *maps, int n, const char *path, ds_error *err);

/* What a map panel holds, for the words beside it: the range of a metric
 * and where it is reached (axis display units), the cells with a value,
 * the not-settled ones, those above threshold and the x range they span. */
typedef struct ds_map_summary {
    int cells, valued, failed, not_settled, above;
    double min, min_x, min_y, max, max_x, max_y;
    double above_x_lo, above_x_hi; /* NaN when no cell is above */
} ds_map_summary;
void ds_map_summarize(const ds_map_result *r, ds_map_metric m, ds_model_kind model,
                      double threshold, ds_map_summary *out);

/* The value of the cell nearest to (x, y) in SI (nearest along each axis,
 * in log10 on a log axis), as ds_map_value gives it. */
double ds_map_value_near(const ds_map_result *r, ds_map_metric m, ds_model_kind model, double x,
                         double y, ds_map_status *status);

#endif
