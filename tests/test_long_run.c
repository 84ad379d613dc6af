/* Memory stays flat however long the run: the history keeps only what the
 * delay can still reach (one blade passage back, more steps of it while the
 * bit turns slowly), so four times the duration on the same stick/slip limit
 * cycle holds the same buffer (both models, 50 rev/min). */
#include "ds_test.h"
#include "sim_fixture.h"

int main(void) {
    for (int model = 0; model < 2; model++) {
        DS_CASE(model == DS_MODEL_TOOL ? "tool: 4x the duration, same history buffer"
                                       : "benchmark: 4x the duration, same history buffer");
        long long bytes[2];
        for (int k = 0; k < 2; k++) {
            fixture f;
            fixture_init(&f, (ds_model_kind)model, 50.0);
            f.run.initial.bit_velocity = 1e-3;
            f.run.duration = k == 0 ? 400.0 : 1600.0;
            CHECK(fixture_run(&f) == DS_OK);
            CHECK(f.stats.events > 100); /* switches, held stretches: not a smooth run */
            bytes[k] = f.stats.history_bytes;
            printf("model %d, %4.0f s: %lld steps, %lld switches, history %lld bytes\n", model,
                   f.run.duration, f.stats.steps, f.stats.events, bytes[k]);
        }
        CHECK(bytes[0] > 0);
        CHECK(bytes[1] == bytes[0]);
    }
    return ds_test_finish();
}
