/* ds_params: Appendix B defaults, geometry -> lumped properties, Table 1.
 *
 * The lumped properties are derived from the geometry rather than taken as
 * the rounded values Table B-2 prints: Table 1 (psi = 129.4, nu = 213.0)
 * follows from M = 1.3874e5 kg, the value of the geometry, and not from the
 * rounded 1.39e5 kg (which gives psi = 129.1, nu = 212.6). */
#include "drillscope/ds_params.h"

#include <math.h>
#include "ds_constants.h"

void ds_params_defaults(ds_physical_params *p) {
    p->bit = (ds_bit_params){
        .radius = 0.16,
        .specific_energy = 60e6,
        .wearflat_length = 1.2e-3,
        .contact_strength = 60e6,
        .zeta = 0.6,
        .xi = 1.0,
        .mu = 0.6,
        .blades = 6,
    };
    p->string = (ds_string_params){
        .steel_density = 8000.0,
        .shear_modulus = 77e9,
        .young_modulus = 200e9,
        .drillpipe_length = 8013.5,
        .heavy_length = 229.2,
        .drillpipe_outer_radius = 0.084,
        .drillpipe_inner_radius = 0.075,
        .heavy_outer_radius = 0.084,
        .heavy_inner_radius = 0.057,
        .mass = (double)NAN,
        .inertia = (double)NAN,
        .torsional_stiffness = (double)NAN,
        .axial_stiffness = (double)NAN,
        .axial_damping = 67.7e3,
    };
    p->tool = (ds_tool_params){
        .lower_length = 44.6,
        .outer_radius = 0.106,
        .inner_radius = 0.036,
        .helix_radius = 0.081,
        .lead_angle = DS_PI / 4.0,
        .spring_stiffness = 9.5e5,
        .damping = 14.3e3,
        .lower_mass = (double)NAN,
        .lower_inertia = (double)NAN,
        .lead = (double)NAN,
    };
    p->drive =
        (ds_drive_params){.rotary_speed = 50.0 * DS_RAD_S_PER_RPM, .rop = 20.0 * DS_M_S_PER_FT_HR};
}

void ds_run_defaults(ds_run_settings *r) {
    *r = (ds_run_settings){
        .model = DS_MODEL_TOOL,
        .duration = 400.0,
        .average_from = 200.0,
        .step = 5e-3,
        .sample_rate = 100.0,
        .bit_rock = 1,
        .initial = {0},
    };
}

/* polar moment of an annulus times pi/2 factor: pi/2 (ro^4 - ri^4) */
static double annulus_j(double ro, double ri) {
    return 0.5 * DS_PI * (ro * ro * ro * ro - ri * ri * ri * ri);
}
static double annulus_area(double ro, double ri) { return DS_PI * (ro * ro - ri * ri); }

void ds_params_resolve(ds_physical_params *p) {
    ds_string_params *s = &p->string;
    /* 4/pi^2: the first axial/torsional mode's modal mass of a uniform pipe */
    const double modal = 4.0 / (DS_PI * DS_PI);
    double a_p = annulus_area(s->drillpipe_outer_radius, s->drillpipe_inner_radius);
    double j_p = annulus_j(s->drillpipe_outer_radius, s->drillpipe_inner_radius);
    double a_hp = annulus_area(s->heavy_outer_radius, s->heavy_inner_radius);
    double j_hp = annulus_j(s->heavy_outer_radius, s->heavy_inner_radius);
    double rho = s->steel_density;
    if (isnan(s->mass))
        s->mass = modal * rho * a_p * s->drillpipe_length + rho * a_hp * s->heavy_length;
    if (isnan(s->inertia))
        s->inertia = modal * rho * s->drillpipe_length * j_p + rho * s->heavy_length * j_hp;
    if (isnan(s->torsional_stiffness))
        s->torsional_stiffness = s->shear_modulus * j_p / s->drillpipe_length;
    if (isnan(s->axial_stiffness))
        s->axial_stiffness = s->young_modulus * a_p / s->drillpipe_length;

    ds_tool_params *t = &p->tool;
    if (isnan(t->lower_mass))
        t->lower_mass = rho * annulus_area(t->outer_radius, t->inner_radius) * t->lower_length;
    if (isnan(t->lower_inertia))
        t->lower_inertia = rho * t->lower_length * annulus_j(t->outer_radius, t->inner_radius);
    if (isnan(t->lead)) t->lead = tan(t->lead_angle) * 2.0 * DS_PI * t->helix_radius;
}

#define REQUIRE_POSITIVE(value, name)                                                              \
    do {                                                                                           \
        if (!((value) > 0.0) || !isfinite(value))                                                  \
            return ds_error_set(err, DS_ERR_RANGE, "%s must be positive and finite (is %g)", name, \
                                (double)(value));                                                  \
    } while (0)
#define REQUIRE_NONNEGATIVE(value, name)                                                           \
    do {                                                                                           \
        if (!((value) >= 0.0) || !isfinite(value))                                                 \
            return ds_error_set(err, DS_ERR_RANGE, "%s must be non-negative and finite (is %g)",   \
                                name, (double)(value));                                            \
    } while (0)

int ds_params_check(const ds_physical_params *p, const ds_run_settings *r, ds_error *err) {
    const ds_bit_params *b = &p->bit;
    REQUIRE_POSITIVE(b->radius, "bit.radius");
    REQUIRE_POSITIVE(b->specific_energy, "bit.specific_energy");
    REQUIRE_NONNEGATIVE(b->wearflat_length, "bit.wearflat_length");
    REQUIRE_NONNEGATIVE(b->contact_strength, "bit.contact_strength");
    REQUIRE_POSITIVE(b->zeta, "bit.zeta");
    REQUIRE_NONNEGATIVE(b->xi, "bit.xi");
    REQUIRE_NONNEGATIVE(b->mu, "bit.mu");
    if (b->blades < 1 || b->blades > 64)
        return ds_error_set(err, DS_ERR_RANGE, "bit.blades must be between 1 and 64 (is %d)",
                            b->blades);
    const ds_string_params *s = &p->string;
    REQUIRE_POSITIVE(s->mass, "string.mass (check the pipe radii: outer must exceed inner)");
    REQUIRE_POSITIVE(s->inertia, "string.inertia (check the pipe radii)");
    REQUIRE_POSITIVE(s->torsional_stiffness, "string.torsional_stiffness");
    REQUIRE_POSITIVE(s->axial_stiffness, "string.axial_stiffness");
    REQUIRE_NONNEGATIVE(s->axial_damping, "string.axial_damping");
    const ds_tool_params *t = &p->tool;
    if (r->model == DS_MODEL_TOOL) {
        REQUIRE_POSITIVE(t->lower_mass, "tool.lower_mass (check the tool radii)");
        REQUIRE_POSITIVE(t->lower_inertia, "tool.lower_inertia (check the tool radii)");
        REQUIRE_POSITIVE(t->lead, "tool.lead");
        REQUIRE_POSITIVE(t->spring_stiffness, "tool.spring_stiffness");
        REQUIRE_NONNEGATIVE(t->damping, "tool.damping");
    }
    REQUIRE_POSITIVE(p->drive.rotary_speed, "drive.rotary_speed");
    REQUIRE_POSITIVE(p->drive.rop, "drive.rop");
    REQUIRE_POSITIVE(r->duration, "run.duration");
    REQUIRE_POSITIVE(r->step, "run.step");
    REQUIRE_POSITIVE(r->sample_rate, "run.sample_rate");
    if (!(r->average_from >= 0.0 && r->average_from < r->duration))
        return ds_error_set(err, DS_ERR_RANGE,
                            "run.average_from (%g s) must lie inside the run [0, %g s)",
                            r->average_from, r->duration);
    /* the delay is solved from the history: a blade passage must span
     * several steps (at most an eighth of the nominal delay 2 pi/(n Omega_0)) */
    const double delay = DS_TWO_PI / ((double)b->blades * p->drive.rotary_speed);
    if (r->step > delay / 8.0)
        return ds_error_set(err, DS_ERR_RANGE,
                            "run.step = %.4g ms is too long for the blade-to-blade delay "
                            "(%.4g ms at %.4g rev/min with %d blades); use at most %.4g ms",
                            r->step * 1e3, delay * 1e3, p->drive.rotary_speed * DS_RPM_PER_RAD_S,
                            b->blades, delay / 8.0 * 1e3);
    if (r->early_stop_tolerance != 0.0) {
        REQUIRE_POSITIVE(r->early_stop_tolerance, "the early stop's tolerance");
        REQUIRE_NONNEGATIVE(r->early_stop_min_window, "the early stop's minimum window");
        if (r->early_stop_averages == 0)
            return ds_error_set(err, DS_ERR_RANGE, "the early stop judges no average");
    }
    if (!(p->drive.rotary_speed + r->initial.bit_speed > 0.0))
        return ds_error_set(err, DS_ERR_RANGE,
                            "initial.bit_speed (%.4g rev/min) makes the bit start at rest or "
                            "backwards (drive.rotary_speed is %.4g rev/min); the model needs a "
                            "forward-turning bit at t = 0",
                            r->initial.bit_speed * DS_RPM_PER_RAD_S,
                            p->drive.rotary_speed * DS_RPM_PER_RAD_S);
    return DS_OK;
}

void ds_groups_compute(const ds_physical_params *p, ds_groups *g) {
    const ds_bit_params *b = &p->bit;
    const double M = p->string.mass, I = p->string.inertia;
    const double C = p->string.torsional_stiffness, K = p->string.axial_stiffness;
    const double D = p->string.axial_damping;
    const double a = b->radius, eps = b->specific_energy;
    const double n = (double)b->blades;

    g->n = b->blades;
    g->t_star = sqrt(I / C);
    g->L_star = 2.0 * C / (eps * a * a);
    g->psi = b->zeta * eps * a * I / (M * C);
    g->beta = b->zeta * b->mu * b->xi;
    g->lambda_n = a * a * b->wearflat_length * b->contact_strength / (2.0 * b->zeta * C);
    g->lambda = n * g->lambda_n;
    g->eta = sqrt(K * I / (M * C));
    g->gamma = D / M * g->t_star;
    g->eta_b = sqrt(p->tool.spring_stiffness * I / (M * C));
    g->gamma_b = p->tool.damping / M * g->t_star;
    g->m_star = p->tool.lower_mass / M;
    g->i = p->tool.lower_inertia / I;
    g->alpha = p->tool.lead / (2.0 * DS_PI);
    g->kappa = I / (M * g->alpha * g->alpha);
    g->nu = g->kappa * g->alpha / g->L_star;
    g->v0 = p->drive.rop * g->t_star / g->L_star;
    g->omega0 = p->drive.rotary_speed * g->t_star;
    g->tau_n0 = 2.0 * DS_PI / (g->omega0 * n);
    g->delta0 = g->v0 * g->tau_n0;

    const double d_n0 = p->drive.rop * 2.0 * DS_PI / (n * p->drive.rotary_speed);
    g->wf_max = n * a * b->wearflat_length * b->contact_strength;
    g->wob_nominal = n * a * b->zeta * eps * d_n0 + g->wf_max;
    g->tob_nominal = 0.5 * n * a * a * eps * d_n0 + 0.5 * b->mu * b->xi * a * g->wf_max;
    g->force_scale = M * g->L_star / (g->t_star * g->t_star);
    g->nominal_contraction = g->tob_nominal / (g->alpha * p->tool.spring_stiffness) +
                             g->wob_nominal / p->tool.spring_stiffness;
}
