#include "ds_b.h"
