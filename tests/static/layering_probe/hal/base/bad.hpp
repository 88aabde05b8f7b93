// Probe for check_layering.sh: the base layer must not include project headers.
#pragma once
#include "firmware/common/capacity.hpp"
