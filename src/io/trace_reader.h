// The one reader of measured traces for every rig and command: the CSV of docs/file_formats.md
// (column t; the rig's measured input; any of the rig's measurable outputs; a missing value =
// not sampled) in any of io/csv.h's dialects, with units converted to SI, split into the input
// waveform and the measured channels, its time base checked.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "io/csv.h"
#include "rig/rig.h"
#include "rig/trace.h"

namespace maglev {

// Minimum samples per measured channel (a noise estimate needs a few dozen).
constexpr size_t kMinChannelSamples = 20;

// Where a column of the rig is read from: a header of the file, with the unit of its values.
struct ColumnSource {
  std::string header;
  std::string unit;  // "" = SI (or the unit in the header)
};

struct TraceFormat {
  CsvDialect dialect;
  std::map<std::string, ColumnSource> columns;  // rig column ("t", "i1") → its source
  // A gap in t (an interval > 10× the median) is an error when the trace has the input, which is
  // unknown across it; true: the input is interpolated across, residuals only where measured.
  bool bridge_gaps = false;
  bool force = false;  // accept a time span implausible for the rig
};

// "t=Time:ms,i1=I_coil,z=height:mm" → {t: (Time, ms), i1: (I_coil, ""), z: (height, mm)}.
// InputError naming --columns for a malformed or repeated entry or an unknown unit.
std::map<std::string, ColumnSource> ParseColumnSources(const std::string& spec);

// Reads `path` for `rig`. InputError (naming the file, and the line and column where there is
// one, and listing the columns found) for: no t column or t not strictly increasing, a gap in t
// (unless bridged), a span implausible for the rig (unless forced), a column of another
// registered rig, a unit that does not fit its column, no measured channel, fewer than
// kMinChannelSamples samples in a channel, fewer than 2 samples of the input, a channel sampled
// outside the span of the input, no input column where the rig requires one. Other columns are
// ignored with a note. The input is a natural cubic spline (sim/waveform.h: linear
// interpolation would bias the fitted impedances).
TraceData ReadTrace(const std::string& path, const RigDescription& rig,
                    const TraceFormat& format = {});

// The samples of one input column (`maglev simulate --supply-trace`), linearly interpolated:
// the rows where it is given. InputError as ReadTrace for t, a missing column or fewer than 2
// samples.
std::shared_ptr<Waveform> ReadInputWaveform(const std::string& path, const std::string& column);

}  // namespace maglev
