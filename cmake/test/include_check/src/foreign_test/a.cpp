#include "low/low.h"
#include "low/test/helper.h"
