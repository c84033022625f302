#include "good/good.h"

#include <vector>

#include "low/low.h"
#include "vendor/thing.h"
