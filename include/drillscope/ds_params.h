/* ds_params: physical parameters (SI units), run settings, and the
 * dimensionless groups of the paper's Table 1 derived from them.
 *
 * Data flow: config -> ds_physical_params/ds_run_settings -> ds_groups ->
 * simulation.  Derived string and tool properties (M, I, C, K, M_b, I_b,
 * alpha) are NaN until ds_params_resolve() computes them from the geometry of
 * Appendix B; a value set explicitly (not NaN) is kept as given. */
#ifndef DS_PARAMS_H
#define DS_PARAMS_H

#include "drillscope/ds_error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum ds_model_kind { DS_MODEL_BENCHMARK = 0, DS_MODEL_TOOL = 1 } ds_model_kind;

/* Bit/rock interaction (Table B-1). */
typedef struct ds_bit_params {
    double radius;           /* a [m] */
    double specific_energy;  /* epsilon, intrinsic specific energy [Pa] */
    double wearflat_length;  /* l_n [m] */
    double contact_strength; /* sigma bar [Pa] */
    double zeta;             /* cutting-face orientation [-] */
    double xi;               /* bit-geometry parameter [-] */
    double mu;               /* friction coefficient [-] */
    int blades;              /* n [-] */
} ds_bit_params;

/* Drillstring above the tool (Table B-2). */
typedef struct ds_string_params {
    double steel_density;          /* rho_s [kg/m^3] */
    double shear_modulus;          /* G [Pa] */
    double young_modulus;          /* E [Pa] */
    double drillpipe_length;       /* L_p [m] */
    double heavy_length;           /* L_hp, BHA above the tool [m] */
    double drillpipe_outer_radius; /* r_po [m] */
    double drillpipe_inner_radius; /* r_pi [m] */
    double heavy_outer_radius;     /* r_hpo [m] (0.084: the seed's 0.84 is a typo) */
    double heavy_inner_radius;     /* r_hpi [m] */
    double mass;                   /* M = 4/pi^2 M_p + M_hp [kg]; NaN: derive */
    double inertia;                /* I = 4/pi^2 I_p + I_hp [kg m^2]; NaN: derive */
    double torsional_stiffness;    /* C = G J_p / L_p [N m/rad]; NaN: derive */
    double axial_stiffness;        /* K = E A_p / L_p [N/m]; NaN: derive */
    double axial_damping;          /* D [N s/m] */
} ds_string_params;

/* Antistall tool and the BHA below it (Table B-2). */
typedef struct ds_tool_params {
    double lower_length;     /* L_b, BHA below the tool [m] */
    double outer_radius;     /* r_bo [m] */
    double inner_radius;     /* r_bi [m] */
    double helix_radius;     /* r_h [m] */
    double lead_angle;       /* theta [rad] */
    double spring_stiffness; /* K_b [N/m] */
    double damping;          /* D_b [N s/m] */
    double lower_mass;       /* M_b [kg]; NaN: derive */
    double lower_inertia;    /* I_b [kg m^2]; NaN: derive */
    double lead;             /* p = tan(theta) 2 pi r_h [m]; NaN: derive */
} ds_tool_params;

/* Conditions imposed at the rig. */
typedef struct ds_drive_params {
    double rotary_speed; /* Omega_0 [rad/s] */
    double rop;          /* V_0 [m/s] */
} ds_drive_params;

typedef struct ds_physical_params {
    ds_bit_params bit;
    ds_string_params string;
    ds_tool_params tool;
    ds_drive_params drive;
} ds_physical_params;

/* Initial perturbation of the nominal solution at t = 0 (the history before
 * t = 0 is the nominal motion).  Positive depth is downwards. */
typedef struct ds_initial_state {
    double bit_depth;             /* U_b - U_b0 [m] */
    double bit_velocity;          /* dU_b/dt - V_0 [m/s] */
    double bit_angle;             /* Phi_b - Phi_b0 [rad] */
    double bit_speed;             /* dPhi_b/dt - Omega_0 [rad/s] */
    double tool_contraction;      /* (U - U_b) - (U_0 - U_b0) [m], tool model only */
    double tool_contraction_rate; /* d(U - U_b)/dt [m/s], tool model only */
} ds_initial_state;

typedef struct ds_run_settings {
    ds_model_kind model;
    double duration;     /* simulated time [s] */
    double average_from; /* start of the averaging window [s] */
    double step;         /* integrator step [s] */
    double sample_rate;  /* output samples per second [Hz] */
    int bit_rock;        /* 0: no bit/rock interaction (free linear string) */
    ds_initial_state initial;
    /* Early stop, an approximation (off while early_stop_tolerance is 0;
     * a map's early_stop option sets it): the run ends at the first check,
     * every 1/16 of the averaging window, after early_stop_min_window
     * seconds of the window at which every average of early_stop_averages
     * (bits 1u << DS_AVG_*, ds_sim.h) has a 95 % half-width of at most
     * early_stop_tolerance times its magnitude (the stick fractions: times
     * 1, the whole window) and agrees between the two halves of the window
     * so far. */
    double early_stop_tolerance;
    double early_stop_min_window; /* [s] */
    unsigned early_stop_averages;
} ds_run_settings;

/* Dimensionless groups (Table 1) and scales, derived by ds_groups_compute. */
typedef struct ds_groups {
    double t_star; /* sqrt(I/C) [s] */
    double L_star; /* 2C/(eps a^2) [m] */
    double psi, beta, lambda_n, lambda, eta, gamma;
    double eta_b, gamma_b, m_star, i, kappa, nu;
    double v0, omega0;     /* V_0 t_star / L_star, Omega_0 t_star */
    double tau_n0, delta0; /* nominal delay 2 pi/(n omega_0), DOC v0 tau_n0 */
    int n;                 /* blades */
    /* physical values that recur downstream */
    double wf_max;              /* n a l_n sigma [N] */
    double wob_nominal;         /* B [N] */
    double tob_nominal;         /* A [N m] */
    double force_scale;         /* force per unit of Eqs. 21-22: M L_star / t_star^2 [N] */
    double alpha;               /* p/(2 pi) [m] */
    double nominal_contraction; /* U_0 - U_b0 = A/(alpha K_b) + B/K_b [m] */
} ds_groups;

/* Fills every field with the values of Appendix B (typos corrected), drive
 * 50 rev/min and 20 ft/hr; derived properties NaN. */
void ds_params_defaults(ds_physical_params *p);
void ds_run_defaults(ds_run_settings *r);

/* Computes the NaN (derived) properties from the geometry. */
void ds_params_resolve(ds_physical_params *p);

/* Checks physical ranges of a resolved parameter set and what the
 * integrator needs of the run (a step of at most an eighth of the nominal
 * blade-to-blade delay, a bit turning forward at t = 0); DS_ERR_RANGE with
 * a message that starts with the parameter's key otherwise. */
int ds_params_check(const ds_physical_params *p, const ds_run_settings *r, ds_error *err);

/* Derives Table 1 groups and scales from resolved parameters. */
void ds_groups_compute(const ds_physical_params *p, ds_groups *g);

#ifdef __cplusplus
}
#endif
#endif
