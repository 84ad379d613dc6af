/* ds_esdiagram: the E-S diagram (Detournay & Defourny 1992; paper Fig. 11).
 *
 * Axes: drilling strength S = <W>/(a d) and specific energy E = 2<T>/(a^2 d)
 * in MPa, with d = 2 pi V_0/Omega_0 the nominal depth of cut per
 * revolution.  Drawn: the friction line E = (1 - beta) eps + mu xi S
 * (beta = zeta mu xi), the cutting point (S, E) = (zeta eps, eps) where it
 * starts, the state point of every run (its averages, ds_sim_stats.mse and
 * .drilling_strength) labelled with its efficiency eta = eps/E, and
 * optionally each run's trajectory: INSTANTANEOUS W(t)/(a d), 2 T(t)/(a^2 d)
 * with the nominal d, over a time window, so the trajectory's time average
 * is the state point. */
#ifndef DS_ESDIAGRAM_H
#define DS_ESDIAGRAM_H

#include <stddef.h>

#include "drillscope/ds_error.h"
#include "drillscope/ds_params.h"
#include "ds_plot.h"
#include "drillscope/ds_sim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ds_es_diagram ds_es_diagram;

/* A diagram for one bit (eps, zeta, mu, xi).  *out owned by the caller
 * (ds_es_free).  DS_ERR_NOMEM. */
int ds_es_create(const ds_bit_params *bit, ds_es_diagram **out, ds_error *err);
void ds_es_free(ds_es_diagram *es);

/* Adds a run's state point (S, E) [Pa].  samples (may be NULL) give its
 * trajectory over t_from <= t <= t_to, converted with
 * depth_per_rev = 2 pi V_0/Omega_0 [m] and copied (the samples need not
 * outlive the call).  The label is copied.  DS_ERR_RANGE for a
 * non-positive depth_per_rev, DS_ERR_NOMEM. */
int ds_es_add_run(ds_es_diagram *es, const char *label, double S, double E,
                  const ds_sample *samples, size_t n, double t_from, double t_to,
                  double depth_per_rev, ds_error *err);

/* The same from a run's statistics and samples: S, E from stats, d from the
 * drive, trajectory over the averaging window [average_from, t_end]
 * (samples NULL: no trajectory). */
int ds_es_add_stats(ds_es_diagram *es, const char *label, const ds_sim_stats *stats,
                    const ds_drive_params *drive, double average_from, const ds_sample *samples,
                    size_t n, ds_error *err);

/* Adds to the run added last its state point with the time-averaged depth
 * of cut d = n <d_n> [Pa], drawn hollow beside the kinematic one (filled),
 * with legend entries that say which is which. */
void ds_es_add_time_averaged(ds_es_diagram *es, double S, double E);

/* Puts the diagram into panel i of f: axes, labels, friction line, cutting
 * point, state points, trajectories, legend.  The figure refers to arrays
 * owned by es: keep es alive until f is drawn. */
int ds_es_plot(ds_es_diagram *es, ds_figure *f, int panel, ds_error *err);

/* Calls fn for every point ds_es_plot draws, in drawing order: the
 * friction line's two ends, the cutting point, each state point and each
 * trajectory point, with S and E in Pa and an item naming which ("cutting
 * point", "state point LABEL", "trajectory LABEL"), so a caller can write
 * the figure's data exactly as drawn. */
typedef void (*ds_es_point_fn)(double S, double E, const char *item, void *user);
void ds_es_each_point(const ds_es_diagram *es, ds_es_point_fn fn, void *user);

#ifdef __cplusplus
}
#endif
#endif
