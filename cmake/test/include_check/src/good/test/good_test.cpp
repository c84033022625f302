#include "good/good.h"
#include "low/low.h"
#include "test_support/plants.h"
