#include "low/low.h"
#include "low/detail/secret.h"
