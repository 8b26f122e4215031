#include "cli/trace_options.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <sstream>

#include "cli/validators.h"
#include "io/trace_reader.h"
#include "rig/registry.h"

namespace maglev::cli {

void AddTraceOptions(CLI::App* cmd, TraceCliOptions* o, const std::string& model_help,
                     const std::string& trace_help) {
  cmd->add_option("--model", o->model, model_help)->required()->check(CLI::ExistingFile);
  cmd->add_option("--trace", o->traces,
                  trace_help + "\nA CSV, LabVIEW .lvm (run.lvm: a trace per segment; run.lvm#2: the\n"
                  "second) or MATLAB .mat file (v4, v5, v7.3); one experiment from several files,\n"
                  "each on its own clock: daq.csv+camera.csv (the clock offset of camera.csv is\n"
                  "camera.clock, s, for --sensors or --free). Columns:" + RigColumnsHelp())
      ->required()->check(TraceFilesExist());
  cmd->add_option("--noise", o->noise,
                  "noise sd per channel, e.g. i1=0.05,z=0.001 (A, m); unlisted channels are\n"
                  "estimated from 4th differences of the data and reported");
  cmd->add_option("--sensors", o->sensors,
                  "known sensor parameters of measured channels, e.g. z.delay=0.004,z.offset=0.002\n"
                  "(X.gain, X.offset in X's unit, X.delay in s: y = gain y_model(t - delay) + offset);\n"
                  "one also in --free starts there");
  std::string rtols;
  for (const RigEntry& e : RegisteredRigs()) {
    std::ostringstream os;
    os << e.description.system << " " << e.description.rtol;
    rtols += (rtols.empty() ? "" : ", ") + os.str();
  }
  cmd->add_option("--rtol", o->rtol, "relative tolerance of the rig's integrator (thomson_ring, ball_levitator: DOP853; tuned_lc:\n"
                  "CVODES, on states and sensitivities); default " + rtols)
      ->check(Within(1e-12, 1e-3));
  for (const RigEntry& e : RegisteredRigs()) {
    for (const RigOptionInfo& info : e.description.options) {
      if (o->rig_options.count(info.name)) continue;  // an option two rigs share
      CLI::Option* opt = cmd->add_option("--" + info.name, o->rig_options[info.name],
                                         e.description.system + ": " + info.help)
                             ->check(Within(info.lower, info.upper));
      if (info.per_trace) opt->delimiter(',');
      else opt->expected(1);
    }
  }
  cmd->add_option("--delimiter", o->delimiter,
                  "cell separator of the trace files (auto: the most frequent of , ; tab in the header)")
      ->check(CLI::IsMember({"auto", "comma", "semicolon", "tab"}))->capture_default_str();
  cmd->add_flag("--decimal-comma", o->decimal_comma, "numbers in the trace files are written 3,14");
  cmd->add_option("--columns", o->columns,
                  "read a column from another header, with its unit: t=Time:ms,i1=I_coil,z=height:mm;\n"
                  "by 1-based position in a file without a header: t=1,i1=3:mA,z=4:mm; a .mat variable,\n"
                  "matrix column or struct field: z=result[1]:mm,v=data.u. The header runs to the last ':'\n"
                  "that a unit follows (\"t=Time (ms):ms\"); quote one with ',' or such a ':' (t=\"a:b\":s).\n"
                  "Headers may also carry units themselves ('t [ms]', 'i1 (mA)'), or a units row under them");
  cmd->add_flag("--no-header", o->no_header,
                "the trace files have no header row (detected when the first row is numbers): map\n"
                "their columns by position with --columns t=1,...");
  cmd->add_option("--sample-time", o->sample_time,
                  "s: the files have no time column; row k (from 0) is at t = k * T")
      ->check(PositiveUpTo(1e6));
  cmd->add_option("--encoding", o->encoding,
                  "text encoding of the trace files (auto: UTF-8, UTF-16 with a byte-order mark, else\n"
                  "Latin-1 with a note)")
      ->check(CLI::IsMember({"auto", "utf-8", "latin-1"}))->capture_default_str();
  cmd->add_option("--thousands-separator", o->thousands,
                  "digit grouping in the numbers (auto: only where unambiguous, 1,234.5 and with\n"
                  "--decimal-comma 1.234,5; 1'234 and 1 234 always)")
      ->check(CLI::IsMember({"auto", "comma", "point", "apostrophe", "space"}))->capture_default_str();
  cmd->add_flag("--bridge-gaps", o->bridge_gaps,
                "interpolate the measured input across gaps in t (missing rows) instead of\n"
                "refusing the trace; residuals are only where measured");
  cmd->add_flag("--force", o->force, "accept a trace whose time span is implausible for the rig");
  cmd->add_option("--switch-on", o->switch_on,
                  "the supply's switch-on time in each trace's t, s, for traces with pre-trigger rows\n"
                  "(one for all or one per --trace; 'auto': the last quiet row before the input, or\n"
                  "without one the first measured channel, exceeds max(5 sigma, 2 % of its peak));\n"
                  "earlier rows are not fitted and t is counted from it")
      ->delimiter(',');
}

CLI::Validator TraceFilesExist() {
  return CLI::Validator(
      [](std::string& value) -> std::string {
        for (const std::string& file : TraceFiles(value))
          if (!std::filesystem::is_regular_file(file))
            return "File does not exist: " + file + (file == value ? "" : " (of --trace " + value + ")");
        return "";
      },
      "FILE[+FILE...]");
}

void ExpectPerTraceOutputs(OutputSet* outputs, const std::string& option, const std::string& dir,
                           const std::vector<std::string>& paths) {
  if (dir.empty()) return;
  outputs->Expect(option, dir, OutputSet::Kind::kFolder);
  for (const std::string& path : paths) outputs->Expect(option, path, OutputSet::Kind::kFileInFolder);
}

std::string RigColumnsHelp() {
  std::string s;
  for (const RigEntry& e : RegisteredRigs()) {
    s += "\n  " + e.description.system + ": " + e.description.input + " (drives the model)";
    for (const OutputInfo& out : e.description.outputs)
      if (out.measurable) s += ", " + out.name;
  }
  return s;
}

std::string RigParametersHelp() {
  std::string s;
  for (const RigEntry& e : RegisteredRigs()) s += "\n  " + e.description.system + ": " + e.description.parameters_help;
  return s;
}

std::string RigOutputColumnsHelp() {
  std::string s;
  for (const RigEntry& e : RegisteredRigs()) {
    s += "\n  " + e.description.system + ": t";
    for (const OutputInfo& out : e.description.outputs) s += "," + out.name;
  }
  return s;
}

}  // namespace maglev::cli
