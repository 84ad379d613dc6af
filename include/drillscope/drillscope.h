/* drillscope: the whole public API in one include.
 *
 *   ds_version.h  DRILLSCOPE_VERSION, ds_version()
 *   ds_error.h    status codes and error messages
 *   ds_params.h   physical parameters, run settings, Table 1 groups
 *   ds_config.h   configuration files, scenarios, --set overrides
 *   ds_sim.h      one simulation: create, advance/run, statistics
 *   ds_record.h   a run's samples and switches kept in memory
 *   ds_batch.h    many simulations on a thread pool
 *   ds_report.h   the paper report, sharded or not, and merge
 *
 * Link with -ldrillscope (pkg-config drillscope) or, from CMake,
 * find_package(drillscope) and drillscope::drillscope. */
#ifndef DRILLSCOPE_H
#define DRILLSCOPE_H

#include "drillscope/ds_version.h"
#include "drillscope/ds_error.h"
#include "drillscope/ds_params.h"
#include "drillscope/ds_config.h"
#include "drillscope/ds_sim.h"
#include "drillscope/ds_record.h"
#include "drillscope/ds_batch.h"
#include "drillscope/ds_report.h"

#endif
