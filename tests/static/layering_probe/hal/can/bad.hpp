// Probe for check_layering.sh: hal/ must not include firmware/.
#pragma once
#include "firmware/app/dp_node.hpp"
