// A layer that includes low without declaring it.

#include "low/low.h"
