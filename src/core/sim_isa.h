/* sim_isa: which compiled instance of the integrator's step a simulation
 * uses.  ds_sim_create picks the AVX2 one where the CPU has it; the two give
 * the same results to the bit, which test_step_isa checks through this. */
#ifndef DS_CORE_SIM_ISA_H
#define DS_CORE_SIM_ISA_H

#include "drillscope/ds_sim.h"

/* Selects the AVX2 step (on != 0, when the CPU supports it) or the baseline
 * x86-64 one.  Returns 1 when the AVX2 step is in use, else 0. */
int ds_sim_use_avx2(ds_sim *s, int on);

#endif
