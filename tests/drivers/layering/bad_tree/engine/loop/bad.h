// Fixture for the layering check: it must reject this include.
#pragma once
#include "drivers/glove/sim/sim_glove.h"
