#include "low/low.h"
#include "good/good.h"
