/* ds_version: the library's version string. */
#include "drillscope/ds_version.h"

const char *ds_version(void) { return DRILLSCOPE_VERSION; }
