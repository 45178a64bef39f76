// Fixture for the layering check: engine/app may include drivers/.
#include "drivers/device/factory.h"
