#pragma once
// Renamed: sim/visiting_route.hpp. Kept for the explorer's tests until their includes move.
#include "semex/sim/visiting_route.hpp"
