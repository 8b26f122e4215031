// The one reader of measured traces for every rig and command: the CSV of docs/file_formats.md
// (column t; the rig's measured input; any of the rig's measurable outputs; a missing value =
// not sampled) in any of io/csv.h's dialects, a LabVIEW .lvm file (io/lvm_file.h) or a MATLAB
// .mat file (io/mat_file.h), or one experiment from several files each on its own clock
// ("daq.csv+camera.csv"); units converted to SI, split into the input waveform and the
// measured channels, its time base and the channels' physical ranges checked.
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

// Where a column of the rig is read from: a header of the file as written or without its unit
// ("Time (ms)", "Time"), a 1-based position ("3"), or a .mat variable, matrix column or struct
// field ("z", "result[2]", "data.z"); with the unit of its values.
struct ColumnSource {
  std::string header;
  std::string unit;  // "" = SI (or the unit in the header)
};

struct TraceFormat {
  CsvDialect dialect;
  std::map<std::string, ColumnSource> columns;  // rig column ("t", "i1") → its source
  // [s] A file without a time column: row k (from 0) is at t = k T.
  std::optional<double> sample_time;
  // One experiment from several files: the clock offsets known or to start a fit from, by file
  // stem ("camera" → 0.3 s: camera.csv's t = the input file's t + 0.3 s); absent: 0. A sample of
  // another file is kept where its time less the offset lies within the input file's span.
  std::map<std::string, double> clocks;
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
// The grammar: entries `column=source[:unit]` separated by ','; the source runs to the last ':'
// whose remainder is a unit (so "t=Time (ms):ms" and "t=Zeit: Messung" both read); a source
// with ',' or ending in ':<unit>' is quoted: t="a,b":ms. InputError naming --columns for a
// malformed or repeated entry or an unknown unit.
std::map<std::string, ColumnSource> ParseColumnSources(const std::string& spec);

// The files of one --trace: "daq.csv+camera.csv" → {daq.csv, camera.csv} (a path that exists
// as it is is one file), "run.lvm#2" → {run.lvm}.
std::vector<std::string> TraceFiles(const std::string& trace);

// One --trace as traces: a LabVIEW file with several segments and none named gives one trace
// per segment ("run.lvm#1", "run.lvm#2", ...); anything else is itself.
std::vector<std::string> ExpandTrace(const std::string& trace);

// A file-name stem for outputs of `trace`: "daq" for "daq.csv+camera.csv", "run_2" for
// "run.lvm#2".
std::string TraceStem(const std::string& trace);

// Reads `path` (one file, a LabVIEW segment "run.lvm#2", or "a.csv+b.csv": one experiment from
// several files) for `rig`. InputError (naming the file, and the line and column where there is
// one, listing the columns found, and naming the option or mapping that reads the file) for: no
// t column (nor --sample-time) or t not strictly increasing, a gap in t (unless bridged), a span
// implausible for the rig (unless forced), a column of another registered rig, a unit that does
// not fit its column, a value outside the channel's physical range (OutputInfo::range), no
// measured channel, fewer than kMinChannelSamples samples in a channel, fewer than 2 samples of
// the input, a channel sampled outside the span of the input (in the input's file), no input
// column where the rig requires one, a channel given by two of the files. Other columns are
// ignored with a note. The input is a natural cubic spline (sim/waveform.h: linear
// interpolation would bias the fitted impedances). Several files: t is the union of the files'
// times (date-time columns aligned on their clocks, others each from its own zero); every file
// but the one with the input (else the first) is a clock of its own (TraceData::clocks), whose
// offset the fit gives as a delay of its channels ("camera.clock").
TraceData ReadTrace(const std::string& path, const RigDescription& rig,
                    const TraceFormat& format = {});

// The samples of one input column (`maglev simulate --supply-trace`), linearly interpolated:
// the rows where it is given. InputError as ReadTrace for t, a missing column or fewer than 2
// samples.
std::shared_ptr<Waveform> ReadInputWaveform(const std::string& path, const std::string& column);

}  // namespace maglev
