/* Every regime entered and left in a purpose-built case; the switch times
 * converge as the step shrinks; the regime invariants hold at every sample;
 * runs that leave the model's domain stop with the right code. */
#include <math.h>
#include <string.h>

#include "ds_test.h"
#include "sim_fixture.h"

typedef struct invariants {
    double wf_max;
    int violations, samples;
    int seen[DS_REGIME_COUNT];
} invariants;

static void check_sample(const ds_sample *s, void *user) {
    invariants *iv = user;
    const double tiny = 1e-12;
    int ok = 1;
    switch (s->regime) {
    case DS_REGIME_DRILLING:
        ok = s->bit_velocity >= -1e-9 && fabs(s->wf - iv->wf_max) < 1e-6;
        break;
    case DS_REGIME_AXIAL_STICK:
        ok = fabs(s->bit_velocity) < tiny && s->wf >= -1e-6 && s->wf <= iv->wf_max + 1e-6;
        break;
    case DS_REGIME_LIFT_OFF: ok = s->bit_velocity <= 1e-9 && fabs(s->wf) < 1e-6; break;
    case DS_REGIME_TORSIONAL_STICK:
        ok = fabs(s->bit_velocity) < tiny && fabs(s->bit_speed) < tiny && s->w_hold >= 0.0;
        break;
    }
    /* the wearflat never carries more than W_f,max; W adds up */
    ok = ok && s->doc >= -1e-9 && s->bit_speed >= -1e-9 && s->wf <= iv->wf_max + 1e-6 &&
         fabs(s->wob - (s->wc + s->wf + s->w_hold)) < 1e-6 * s->wob;
    if (s->regime != DS_REGIME_TORSIONAL_STICK) ok = ok && s->w_hold == 0.0;
    iv->seen[s->regime] = 1;
    iv->samples++;
    if (!ok) {
        if (iv->violations < 5)
            fprintf(stderr, "t = %.6f %s: v = %g, rpm speed = %g, wf = %g, doc = %g\n", s->t,
                    ds_regime_name(s->regime), s->bit_velocity, s->bit_speed, s->wf, s->doc);
        iv->violations++;
    }
}

typedef struct scenario {
    const char *name;
    ds_model_kind model;
    double duration;
    ds_initial_state initial;
    ds_regime from[4], to[4];
    int n_switches;
    int expect_rc;
} scenario;

/* runs a case at step h, recording events and checking the invariants */
static int run_case(const scenario *sc, double h, fixture *f, invariants *iv) {
    fixture_init(f, sc->model, 50.0);
    f->run.duration = sc->duration;
    f->run.average_from = 0.0;
    f->run.step = h;
    f->run.sample_rate = 5000.0;
    f->run.initial = sc->initial;
    ds_params_resolve(&f->phys);
    ds_groups g;
    ds_groups_compute(&f->phys, &g);
    memset(iv, 0, sizeof *iv);
    iv->wf_max = g.wf_max;
    ds_sim_options opt = {.on_sample = check_sample,
                          .sample_user = iv,
                          .on_event = fixture_on_event,
                          .event_user = f};
    ds_sim *sim;
    ds_error err;
    if (ds_sim_create(&f->phys, &f->run, &opt, &sim, &err) != DS_OK) {
        fprintf(stderr, "%s: %s\n", sc->name, err.message);
        return -100;
    }
    int rc = ds_sim_run(sim, &err);
    ds_sim_get_stats(sim, &f->stats);
    ds_sim_free(sim);
    return rc;
}

int main(void) {
    const scenario cases[] = {
        {"torsional stick (benchmark, bit slowed to 0.3 rev/min)",
         DS_MODEL_BENCHMARK,
         1.5,
         {.bit_speed = -5.2},
         {DS_REGIME_DRILLING, DS_REGIME_AXIAL_STICK, DS_REGIME_TORSIONAL_STICK,
          DS_REGIME_AXIAL_STICK},
         {DS_REGIME_AXIAL_STICK, DS_REGIME_TORSIONAL_STICK, DS_REGIME_AXIAL_STICK,
          DS_REGIME_DRILLING},
         4,
         DS_OK},
        {"lift-off (benchmark, bit kicked down at 5 cm/s)",
         DS_MODEL_BENCHMARK,
         0.31,
         {.bit_velocity = 0.05},
         {DS_REGIME_DRILLING, DS_REGIME_LIFT_OFF, DS_REGIME_AXIAL_STICK},
         {DS_REGIME_LIFT_OFF, DS_REGIME_AXIAL_STICK, DS_REGIME_DRILLING},
         3,
         DS_OK},
        {"lift-off from the start (benchmark, bit moving up)",
         DS_MODEL_BENCHMARK,
         0.5,
         {.bit_velocity = -0.003},
         {DS_REGIME_LIFT_OFF, DS_REGIME_DRILLING},
         {DS_REGIME_DRILLING, DS_REGIME_AXIAL_STICK},
         2,
         DS_OK},
        {"axial stick (tool, bit slowed)",
         DS_MODEL_TOOL,
         0.6,
         {.bit_velocity = -0.001},
         {DS_REGIME_DRILLING, DS_REGIME_AXIAL_STICK, DS_REGIME_DRILLING, DS_REGIME_AXIAL_STICK},
         {DS_REGIME_AXIAL_STICK, DS_REGIME_DRILLING, DS_REGIME_AXIAL_STICK, DS_REGIME_DRILLING},
         4,
         DS_OK},
        {"bit bounce (benchmark, bit kicked down at 10 cm/s)",
         DS_MODEL_BENCHMARK,
         1.0,
         {.bit_velocity = 0.1},
         {DS_REGIME_DRILLING},
         {DS_REGIME_LIFT_OFF},
         1,
         DS_STOP_BIT_BOUNCE},
        {"backward rotation (tool contracting at 0.5 m/s)",
         DS_MODEL_TOOL,
         2.0,
         {.tool_contraction_rate = 0.5},
         {DS_REGIME_DRILLING},
         {DS_REGIME_AXIAL_STICK},
         1,
         DS_STOP_BACKWARD_ROTATION},
    };
    const double steps[] = {2e-3, 1e-3, 5e-4, 2.5e-4};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const scenario *sc = &cases[c];
        DS_CASE(sc->name);
        double times[4][4];
        for (int k = 0; k < 4; k++) {
            fixture f;
            invariants iv;
            int rc = run_case(sc, steps[k], &f, &iv);
            CHECK(rc == sc->expect_rc);
            CHECK(iv.violations == 0);
            CHECK(iv.samples > 10);
            if (sc->expect_rc != DS_OK) {
                CHECK(f.stats.status == sc->expect_rc);
                CHECK(strstr(f.stats.message, "t = ") != NULL);
            }
            /* the k-th listed switch is the k-th switch of the run */
            for (int j = 0; j < sc->n_switches; j++) {
                int ok = j < f.n_events && f.events[j].from == sc->from[j] &&
                         f.events[j].to == sc->to[j];
                if (!ok)
                    fprintf(stderr, "%s, h = %g: switch %d is not %s -> %s\n", sc->name, steps[k],
                            j, ds_regime_name(sc->from[j]), ds_regime_name(sc->to[j]));
                CHECK(ok);
                times[k][j] = ok ? f.events[j].t : (double)NAN;
            }
        }
        /* switch times converge: differences to the finest run shrink and
         * are small at the default step */
        for (int j = 0; j < sc->n_switches; j++) {
            double d0 = fabs(times[0][j] - times[3][j]), d2 = fabs(times[2][j] - times[3][j]);
            printf("%s: switch %d at %.6f s, step-to-step differences %.2e .. %.2e s\n", sc->name,
                   j, times[3][j], d0, d2);
            CHECK(d0 < 1e-3);
            CHECK(d2 <= d0 + 1e-9);
        }
    }
    return ds_test_finish();
}
