// The one reader of measured traces for every rig and command: the CSV of docs/file_formats.md
// (column t; the rig's measured input; any of the rig's measurable outputs; an empty cell =
// not sampled), split into the input waveform and the measured channels.
#pragma once

#include <memory>
#include <string>

#include "rig/rig.h"
#include "rig/trace.h"

namespace maglev {

// Minimum samples per measured channel (a noise estimate needs a few dozen).
constexpr size_t kMinChannelSamples = 20;

// Reads `path` for `rig`. InputError (naming the file, and the line where there is one) for:
// no t column or t not strictly increasing, a column of another registered rig, no measured
// channel, fewer than kMinChannelSamples samples in a channel, fewer than 2 samples of the
// input, a channel sampled outside the span of the input, no input column where the rig
// requires one. Other columns are ignored with a note. The input is a natural cubic spline
// (sim/waveform.h: linear interpolation would bias the fitted impedances).
TraceData ReadTrace(const std::string& path, const RigDescription& rig);

// The samples of one input column (`maglev simulate --supply-trace`), linearly interpolated:
// the rows where it is given. InputError as ReadTrace for t, a missing column or fewer than 2
// samples.
std::shared_ptr<Waveform> ReadInputWaveform(const std::string& path, const std::string& column);

}  // namespace maglev
