#include "ds_a.h"
