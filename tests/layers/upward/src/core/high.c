#include "ds_high.h"
