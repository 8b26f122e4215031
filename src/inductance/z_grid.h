// The z grid of `maglev inductance --z`: "START:STOP:STEP" (inclusive of STOP when it falls
// on the grid to within 1e-9 of a step) or a single "VALUE", in m.
#pragma once

#include <string>
#include <vector>

namespace maglev {

// Throws InputError (message starts with "--z") for anything else: non-numbers, STEP <= 0,
// STOP < START, more than 1e6 points.
std::vector<double> ParseZGrid(const std::string& spec);

}  // namespace maglev
