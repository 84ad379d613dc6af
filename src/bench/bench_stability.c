/* bench_stability: a 100 x 100 stability map, timed. */
#include <math.h>
#include <stdlib.h>

#include "ds_bench.h"
#include "ds_clock.h"
#include "ds_constants.h"
#include "ds_stability.h"

enum { MAP_SIZE = 100 };

/* point (i, j): V_0 along i, rotary speed along j */
static void map_point(int i, int j, ds_physical_params *p, void *user) {
    (void)user;
    p->drive.rop = (5.0 + 35.0 * i / (MAP_SIZE - 1)) * DS_M_S_PER_FT_HR;
    p->drive.rotary_speed = (30.0 + 120.0 * j / (MAP_SIZE - 1)) * DS_RAD_S_PER_RPM;
}

int ds_bench_stability(const ds_physical_params *base, ds_model_kind kind, FILE *out,
                       ds_error *err) {
    ds_stab_cell *cells = malloc(MAP_SIZE * MAP_SIZE * sizeof *cells);
    if (!cells) return ds_error_set(err, DS_ERR_NOMEM, "bench: out of memory");
    const int thread_counts[2] = {1, 2};
    int rc = DS_OK;
    for (int k = 0; k < 2 && rc == DS_OK; k++) {
        int failed = 0;
        const double t0 = ds_clock_seconds();
        rc = ds_stab_grid(base, kind, MAP_SIZE, MAP_SIZE, map_point, NULL, thread_counts[k], cells,
                          &failed, err);
        const double t = ds_clock_seconds() - t0;
        if (rc != DS_OK) break;
        if (failed) {
            rc = err->code;
            break;
        }
        int continued = 0, unstable = 0;
        for (int c = 0; c < MAP_SIZE * MAP_SIZE; c++) {
            continued += cells[c].continued;
            unstable += cells[c].unstable_count > 0;
        }
        fprintf(out,
                "  stability map %dx%d (%s model, 30-150 rev/min x 5-40 ft/hr), %d thread%s: "
                "%8.0f cells/s, %.3f s (%d cells by continuation, %d unstable)\n",
                MAP_SIZE, MAP_SIZE, kind == DS_MODEL_TOOL ? "tool" : "benchmark", thread_counts[k],
                thread_counts[k] == 1 ? " " : "s", MAP_SIZE * MAP_SIZE / t, t, continued, unstable);
    }
    free(cells);
    return rc;
}
