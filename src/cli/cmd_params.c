/* drillscope params: physical parameters, scales, Table 1, W_f,max. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "ds_json.h"
#include "drillscope/ds_params.h"
#include "ds_constants.h"

static void help(void) {
    printf("usage: drillscope params CONFIG [--scenario NAME] [--set section.key=value]... "
           "[--json]\n\n"
           "Prints the physical parameters (SI and engineering units), the scales t* and L*,\n"
           "W_f,max and every dimensionless group of Table 1.  --json prints one object.\n");
}

static void print_json(const ds_scenario *s, const ds_groups *g) {
    const ds_physical_params *p = &s->phys;
    ds_json j;
    ds_json_init(&j, stdout);
    ds_json_begin_object(&j, NULL);
    ds_json_string(&j, "scenario", s->name);
    ds_json_string(&j, "model", s->run.model == DS_MODEL_TOOL ? "tool" : "benchmark");
    ds_json_number(&j, "psi", g->psi);
    ds_json_number(&j, "beta", g->beta);
    ds_json_number(&j, "lambda_n", g->lambda_n);
    ds_json_number(&j, "lambda", g->lambda);
    ds_json_number(&j, "eta", g->eta);
    ds_json_number(&j, "gamma", g->gamma);
    ds_json_number(&j, "eta_b", g->eta_b);
    ds_json_number(&j, "gamma_b", g->gamma_b);
    ds_json_number(&j, "m_star", g->m_star);
    ds_json_number(&j, "i", g->i);
    ds_json_number(&j, "kappa", g->kappa);
    ds_json_number(&j, "nu", g->nu);
    ds_json_number(&j, "t_star_s", g->t_star);
    ds_json_number(&j, "L_star_m", g->L_star);
    ds_json_number(&j, "wf_max_kN", g->wf_max / 1e3);
    ds_json_number(&j, "v0", g->v0);
    ds_json_number(&j, "omega0", g->omega0);
    ds_json_number(&j, "tau_n0", g->tau_n0);
    ds_json_number(&j, "delta0", g->delta0);
    ds_json_number(&j, "nominal_wob_kN", g->wob_nominal / 1e3);
    ds_json_number(&j, "nominal_tob_kNm", g->tob_nominal / 1e3);
    ds_json_number(&j, "nominal_delay_s", g->tau_n0 * g->t_star);
    ds_json_number(&j, "nominal_doc_mm", g->delta0 * g->L_star * 1e3);
    ds_json_number(&j, "nominal_tool_compression_mm", g->nominal_contraction * 1e3);
    ds_json_begin_object(&j, "physical");
    ds_json_number(&j, "a_m", p->bit.radius);
    ds_json_number(&j, "epsilon_Pa", p->bit.specific_energy);
    ds_json_number(&j, "l_n_m", p->bit.wearflat_length);
    ds_json_number(&j, "sigma_Pa", p->bit.contact_strength);
    ds_json_number(&j, "zeta", p->bit.zeta);
    ds_json_number(&j, "xi", p->bit.xi);
    ds_json_number(&j, "mu", p->bit.mu);
    ds_json_integer(&j, "n", p->bit.blades);
    ds_json_number(&j, "M_kg", p->string.mass);
    ds_json_number(&j, "I_kg_m2", p->string.inertia);
    ds_json_number(&j, "C_N_m_per_rad", p->string.torsional_stiffness);
    ds_json_number(&j, "K_N_per_m", p->string.axial_stiffness);
    ds_json_number(&j, "D_N_s_per_m", p->string.axial_damping);
    ds_json_number(&j, "K_b_N_per_m", p->tool.spring_stiffness);
    ds_json_number(&j, "D_b_N_s_per_m", p->tool.damping);
    ds_json_number(&j, "M_b_kg", p->tool.lower_mass);
    ds_json_number(&j, "I_b_kg_m2", p->tool.lower_inertia);
    ds_json_number(&j, "alpha_m", g->alpha);
    ds_json_number(&j, "Omega_0_rad_per_s", p->drive.rotary_speed);
    ds_json_number(&j, "V_0_m_per_s", p->drive.rop);
    ds_json_end_object(&j);
    ds_json_end_object(&j);
}

static void print_text(const ds_scenario *s, const ds_groups *g) {
    const ds_physical_params *p = &s->phys;
    printf("scenario %s%s%s (%s model)\n", s->name[0] ? s->name : "(base)",
           s->description[0] ? ": " : "", s->description,
           s->run.model == DS_MODEL_TOOL ? "antistall-tool" : "benchmark");
    printf("\nbit\n");
    printf("  a      = %-12.6g m        bit radius\n", p->bit.radius);
    printf("  eps    = %-12.6g MPa      intrinsic specific energy\n", p->bit.specific_energy / 1e6);
    printf("  l_n    = %-12.6g mm       wearflat length\n", p->bit.wearflat_length * 1e3);
    printf("  sigma  = %-12.6g MPa      contact strength\n", p->bit.contact_strength / 1e6);
    printf("  zeta   = %-12.6g          cutting-face orientation\n", p->bit.zeta);
    printf("  xi     = %-12.6g          bit-geometry parameter\n", p->bit.xi);
    printf("  mu     = %-12.6g          friction coefficient\n", p->bit.mu);
    printf("  n      = %-12d          blades\n", p->bit.blades);
    printf("\nstring (lumped, from the geometry unless set)\n");
    printf("  M      = %-12.6g kg       effective mass\n", p->string.mass);
    printf("  I      = %-12.6g kg m^2   effective inertia\n", p->string.inertia);
    printf("  C      = %-12.6g N m/rad  torsional stiffness\n", p->string.torsional_stiffness);
    printf("  K      = %-12.6g N/m      axial stiffness\n", p->string.axial_stiffness);
    printf("  D      = %-12.6g N s/m    axial damping\n", p->string.axial_damping);
    printf("\nantistall tool\n");
    printf("  K_b    = %-12.6g N/m      spring stiffness\n", p->tool.spring_stiffness);
    printf("  D_b    = %-12.6g N s/m    damping\n", p->tool.damping);
    printf("  M_b    = %-12.6g kg       mass below the tool\n", p->tool.lower_mass);
    printf("  I_b    = %-12.6g kg m^2   inertia below the tool\n", p->tool.lower_inertia);
    printf("  p      = %-12.6g m        lead\n", p->tool.lead);
    printf("  alpha  = %-12.6g m        p / (2 pi)\n", g->alpha);
    printf("\ndrive\n");
    printf("  Omega0 = %-12.6g rev/min  (%.6g rad/s)\n", p->drive.rotary_speed * DS_RPM_PER_RAD_S,
           p->drive.rotary_speed);
    printf("  V0     = %-12.6g ft/hr    (%.6g m/s)\n", p->drive.rop * DS_FT_HR_PER_M_S,
           p->drive.rop);
    printf("\nscales and nominal solution\n");
    printf("  t*     = %-12.6g s        sqrt(I/C)\n", g->t_star);
    printf("  L*     = %-12.6g mm       2C/(eps a^2)\n", g->L_star * 1e3);
    printf("  Wf,max = %-12.6g kN       n a l_n sigma\n", g->wf_max / 1e3);
    printf("  t_n0   = %-12.6g s        nominal delay 2 pi/(n Omega0)\n", g->tau_n0 * g->t_star);
    printf("  d_n0   = %-12.6g mm       nominal depth of cut per blade\n",
           g->delta0 * g->L_star * 1e3);
    printf("  B      = %-12.6g kN       nominal WOB\n", g->wob_nominal / 1e3);
    printf("  A      = %-12.6g kN m     nominal TOB\n", g->tob_nominal / 1e3);
    printf("  U0-Ub0 = %-12.6g mm       nominal tool compression A/(alpha K_b) + B/K_b\n",
           g->nominal_contraction * 1e3);
    printf("\nTable 1 (dimensionless)\n");
    printf("  psi    = %-10.4f  zeta eps a I/(M C)\n", g->psi);
    printf("  beta   = %-10.4f  zeta mu xi\n", g->beta);
    printf("  lam_n  = %-10.4f  a^2 l_n sigma/(2 zeta C)   (lambda = n lambda_n = %.4f)\n",
           g->lambda_n, g->lambda);
    printf("  eta    = %-10.4f  sqrt(K I/(M C))\n", g->eta);
    printf("  gamma  = %-10.4f  D t*/M\n", g->gamma);
    printf("  eta_b  = %-10.4f  sqrt(K_b I/(M C))\n", g->eta_b);
    printf("  gamma_b= %-10.4f  D_b t*/M\n", g->gamma_b);
    printf("  m*     = %-10.4f  M_b/M\n", g->m_star);
    printf("  i      = %-10.4f  I_b/I\n", g->i);
    printf("  kappa  = %-10.4f  I/(M alpha^2)\n", g->kappa);
    printf("  nu     = %-10.4f  kappa alpha/L*\n", g->nu);
    printf("  v0     = %-10.4f  V0 t*/L*\n", g->v0);
    printf("  omega0 = %-10.4f  Omega0 t*\n", g->omega0);
}

int ds_cmd_params(int argc, char **argv) {
    ds_cli_common c = {0};
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0) {
            help();
            return DS_EXIT_OK;
        }
        if (strcmp(argv[i], "--json") == 0) {
            json = 1;
            continue;
        }
        int r = ds_cli_common_arg(&c, argc, argv, &i, "params");
        if (r < 0) return DS_EXIT_USAGE;
        if (r == 0) {
            ds_cli_error("params", "unknown option '%s' (see --help)", argv[i]);
            return DS_EXIT_USAGE;
        }
    }
    if (!c.config) {
        ds_cli_error("params", "missing CONFIG (see --help)");
        return DS_EXIT_USAGE;
    }
    ds_scenario s;
    int rc = ds_cli_load_scenario(&c, &s);
    if (rc) return rc;
    ds_groups g;
    ds_groups_compute(&s.phys, &g);
    if (json)
        print_json(&s, &g);
    else
        print_text(&s, &g);
    return DS_EXIT_OK;
}
