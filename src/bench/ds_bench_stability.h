/* bench_stability: the speed of stability maps (printed, never asserted). */
#ifndef DS_BENCH_STABILITY_H
#define DS_BENCH_STABILITY_H

#include <stdio.h>

#include "drillscope/ds_error.h"
#include "drillscope/ds_params.h"

/* Times a 100 x 100 stability map of `kind` over rotary speed 30-150 rev/min
 * and V_0 5-40 ft/hr, the other parameters from base (resolved), on one
 * thread and on two, and prints cells per second and the wall time of each
 * to out (one line each).  Returns DS_OK, or the first point's error. */
int ds_bench_stability(const ds_physical_params *base, ds_model_kind kind, FILE *out,
                       ds_error *err);

#endif
