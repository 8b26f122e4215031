// The one reader of measured traces for every rig and command: the CSV of docs/file_formats.md
// (column t; the rig's measured input; any of the rig's measurable outputs; a missing value =
// not sampled) in any of io/csv.h's dialects, with units converted to SI, split into the input
// waveform and the measured channels, its time base checked.
#pragma once

#include <map>
#include <memory>
#include <optional>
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
  // The supply's switch-on time in the file's t [s] for a trace with pre-trigger rows; NaN:
  // detected (SwitchOnTime). Rows before it are dropped and t is counted from it.
  std::optional<double> switch_on;
};

// The switch-on time of `trace` (its times as read): the last quiet row before the first
// sample of the input (or, without one, of the first measured channel) whose magnitude exceeds
// max(5 σ, 2 % of its largest), σ its 4th-difference noise estimate. A supply switched on at a
// non-zero phase is found to one sample; a signal that rises from 0 (a current) is found late
// by the time it takes to cross the threshold. The trace's first row if nothing is quiet
// before the first such sample. `from` gets the column used.
double SwitchOnTime(const TraceData& trace, std::string* from);

// Drops the rows of `trace` before `t_on` [s] (pre-trigger samples: the model starts at rest at
// switch-on) and counts t from t_on, with a row at t = 0 where none is, and the input cut to
// the samples from the last one at or before t_on. InputError naming the file if t_on is
// outside the trace or leaves a channel with fewer than kMinChannelSamples samples.
void StartAtSwitchOn(TraceData& trace, double t_on);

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
