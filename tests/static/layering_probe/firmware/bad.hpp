// Probe for check_layering.sh: firmware/ must not include sim_host/.
#pragma once
#include "sim_host/plant/plant.hpp"
