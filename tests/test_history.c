/* The delay lookup: its inline common case gives exactly what the general
 * search gives, and both solve the delay equation on the Hermite
 * interpolant to the interpolation's accuracy; a held stretch (theta
 * constant) and an event's zero-length interval are looked up correctly. */
#include <math.h>

#include "history.h"
#include "ds_test.h"

static const double OMEGA0 = 9.0, V0 = 0.5;

/* a smooth perturbed motion: phi_b = A sin(t), u_b = B cos(2 t) */
static ds_hist_sample motion(double t) {
    ds_hist_sample s = {t, 0.3 * cos(2.0 * t), -0.6 * sin(2.0 * t), 0.4 * sin(t), 0.4 * cos(t)};
    return s;
}

int main(void) {
    DS_CASE("lookups against the exact motion");
    ds_history h;
    ds_hist_sample start = motion(0.0);
    CHECK(ds_history_init(&h, OMEGA0, V0, 3.0, &start) == 0);
    const double dt = 0.003, vw = V0 / OMEGA0;
    double worst_z = 0.0, worst_t = 0.0;
    int compared = 0;
    for (int k = 1; k <= 4000; k++) {
        const double t = k * dt;
        ds_hist_sample s = motion(t);
        CHECK(ds_history_push(&h, &s, 0) == 0);
        if (t < 0.5) continue;
        /* a target a little behind, as the integrator asks */
        const double target = OMEGA0 * (t - 0.3) + 0.4 * sin(t - 0.3) + 1e-3 * sin(7.0 * t);
        ds_history copy = h; /* shares the buffer; only the cursor differs */
        ds_delayed fast, slow;
        CHECK(ds_history_delay(&h, target, &fast) == 0);
        CHECK(ds_history_delay_search(&copy, target, &slow) == 0);
        /* the same interval, the same arithmetic: identical to the bit */
        CHECK(fast.t == slow.t && fast.z == slow.z && fast.dz_dtheta == slow.dz_dtheta);
        CHECK(h.cursor == copy.cursor);
        /* against the exact motion: theta(t_d) = target to rounding of the
         * cubic, z(t_d) to the interpolation error O(dt^4) */
        const ds_hist_sample e = motion(fast.t);
        worst_t = fmax(worst_t, fabs(OMEGA0 * fast.t + e.phi - target));
        worst_z = fmax(worst_z, fabs(e.ub - vw * e.phi - fast.z));
        compared++;
    }
    printf("%d lookups: |theta error| <= %.3g, |z error| <= %.3g\n", compared, worst_t, worst_z);
    CHECK(compared > 3000);
    CHECK(worst_t < 1e-9);
    CHECK(worst_z < 1e-9);

    /* a held stretch: theta constant from t1 to t2; then a zero-length
     * interval (an event's left and right limits); then motion again */
    DS_CASE("a held stretch");
    const double t1 = 4000 * dt, theta1 = OMEGA0 * t1 + 0.4 * sin(t1);
    ds_hist_sample held = motion(t1);
    held.dphi = -OMEGA0;
    held.dub = -V0;
    CHECK(ds_history_push(&h, &held, 0) == 0); /* right limit at t1 */
    ds_hist_sample held_end = held;
    held_end.t = t1 + 0.5;
    held_end.ub = held.ub - V0 * 0.5;
    held_end.phi = held.phi - OMEGA0 * 0.5;
    CHECK(ds_history_push(&h, &held_end, 0) == 0);
    ds_hist_sample slip = held_end; /* slips again with a velocity jump */
    slip.dphi = 0.0;
    slip.dub = 0.0;
    CHECK(ds_history_push(&h, &slip, 0) == 0);
    ds_hist_sample after = slip;
    after.t += dt; /* theta' = omega0 over this interval, z constant */
    CHECK(ds_history_push(&h, &after, 0) == 0);
    ds_delayed d;
    CHECK(ds_history_delay(&h, theta1 + 0.5 * OMEGA0 * dt, &d) == 0);
    CHECK(d.t > held_end.t && d.t < after.t); /* past the held stretch */
    CHECK(ds_history_delay(&h, theta1, &d) == 0);
    CHECK(d.t >= t1 && d.t <= held_end.t);           /* some point of the held stretch */
    CHECK_NEAR(d.z, held.ub - vw * held.phi, 1e-12); /* z is constant while held */
    ds_history_free(&h);
    return ds_test_finish();
}
