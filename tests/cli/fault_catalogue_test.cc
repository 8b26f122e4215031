// The fault catalogue (issue 14): one row per kind of bad input, across every subcommand and
// file type. Each row writes a small mutation of a bundled file into a fresh folder, runs the
// command, and asserts the exit status (docs/failure_policy.md), that the message names the
// file, line, key or option (a substring chosen per row), and that no output file appears in
// the folder. Every row fails before any long computation, so the whole table runs in seconds.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace maglev {
namespace {

using testing::ReadFile;
using testing::RunMaglev;
using testing::SourcePath;
using testing::TempDir;

const std::string kRing = SourcePath("datasets/thomson_ring/maximov2020.toml");
const std::string kLc = SourcePath("datasets/tuned_lc/jin_higuchi1996.toml");
const std::string kBall = SourcePath("datasets/ball_levitator/quanser_maglev.toml");
const std::string kGeometry = SourcePath("datasets/thomson_ring/maximov2020_geometry.toml");
const std::string kHeights = SourcePath("datasets/thomson_ring/heights_synthetic.csv");
const std::string kGap = SourcePath("datasets/tuned_lc/inductance_gap.csv");
const std::string kTrace = SourcePath("datasets/thomson_ring/traces/switch_on_120V.csv");
const std::string kCurve = SourcePath("tests/reports/fixtures/mz_curve.csv");
const std::string kFitJson = SourcePath("tests/reports/fixtures/exponential_fit.json");

using Mutation = std::function<std::string(const std::string&)>;

// `text` with the first occurrence of `from` at the start of a line (else anywhere) replaced
// by `to`: "sign = -1" is the key, not the comment that mentions it.
Mutation Replace(const std::string& from, const std::string& to) {
  return [from, to](const std::string& text) {
    size_t at = text.compare(0, from.size(), from) == 0 ? 0 : text.find("\n" + from);
    at = at == std::string::npos ? text.find(from) : at == 0 ? 0 : at + 1;
    if (at == std::string::npos) return std::string("<mutation target '" + from + "' not found>");
    return text.substr(0, at) + to + text.substr(at + from.size());
  };
}

// The lines of `text` after `f` has edited them one by one (numbered from 1).
Mutation EditLines(std::function<std::string(size_t, const std::string&)> f) {
  return [f](const std::string& text) {
    std::istringstream in(text);
    std::ostringstream out;
    size_t n = 0;
    for (std::string line; std::getline(in, line);) {
      const std::string edited = f(++n, line);
      if (edited != "\x7f") out << edited << "\n";  // "\x7f": drop the line
    }
    return out.str();
  };
}

// The first `rows` lines (header and comments included): a short trace reads fast.
Mutation Head(size_t rows, Mutation then = nullptr) {
  return [rows, then](const std::string& text) {
    const std::string head = EditLines([rows](size_t n, const std::string& l) { return n <= rows ? l : "\x7f"; })(text);
    return then ? then(head) : head;
  };
}

Mutation Constant(const std::string& content) {
  return [content](const std::string&) { return content; };
}

struct Fault {
  std::string name;
  std::string base;     // the bundled file the input starts from ("" for none)
  Mutation mutate;      // applied to it, written as `input` in the row's folder
  std::string input;    // file name of the mutated input, e.g. "m.toml"
  std::string args;     // "{in}": the input, "{d}": the row's folder
  int status;           // expected exit status
  std::string message;  // a substring the output must contain ("{in}" expands as above)
};

std::string Expand(std::string s, const std::string& in, const std::string& d) {
  for (auto [key, value] : {std::pair<std::string, std::string>{"{in}", in}, {"{d}", d}})
    for (size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), value);
  return s;
}

std::set<std::string> FilesIn(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

// --- rows generated per key of a TOML file -------------------------------------------------

struct Key {
  std::string section, name, line;  // the key's line in the bundled file (a unique prefix)
  bool required = true;
};

// For each key: an absurd magnitude, NaN, a string, the key misspelled, and (if required) the
// key removed. Each must be exit 2 naming the dotted key.
void AddKeyRows(std::vector<Fault>& rows, const std::string& what, const std::string& base,
                const std::vector<Key>& keys, const std::string& args) {
  for (const Key& k : keys) {
    const std::string dotted = k.section + "." + k.name;
    const std::string value_at = k.line.substr(0, k.line.find('=') + 1);
    auto row = [&](const std::string& kind, Mutation m) {
      rows.push_back({what + " " + dotted + " " + kind, base, m, "m.toml", args, 2, dotted});
    };
    row("= 1e308", Replace(k.line, value_at + " 1e308"));
    row("= -1e308", Replace(k.line, value_at + " -1e308"));
    row("= nan", Replace(k.line, value_at + " nan"));
    row("= string", Replace(k.line, value_at + " \"12\""));
    row("misspelled", Replace(k.line, k.name + "x" + k.line.substr(k.name.size())));
    if (k.required) row("missing", Replace(k.line, "# removed"));
  }
}

// `roots_json`: the output of `maglev roots --json` on the bundled tuned-LC model.
std::vector<Fault> Catalogue(const std::string& roots_json) {
  std::vector<Fault> rows;
  const std::string sim = "simulate --model {in} --duration 0.01 --out {d}/out.csv";
  AddKeyRows(rows, "ring model", kRing,
             {{"circuit", "R1", "R1 = 10.2"}, {"circuit", "l1", "l1 = 36.303e-3"},
              {"circuit", "R2", "R2 = 61.277e-6"}, {"circuit", "l2", "l2 = 58.2e-6"},
              {"mechanics", "m", "m = 0.053"}, {"mechanics", "beta", "beta = 0.404"},
              {"mechanics", "g", "g = 9.81", false}, {"supply", "V_rms", "V_rms = 120.0"},
              {"supply", "f", "f = 60.0"}, {"mutual_inductance", "alpha1", "alpha1 = 464e-6"},
              {"mutual_inductance", "alpha2", "alpha2 = 88e-6"},
              {"mutual_inductance", "beta1", "beta1 = 4.77562"},
              {"mutual_inductance", "beta2", "beta2 = 22.74612"}},
             sim);
  AddKeyRows(rows, "tuned-LC model", kLc,
             {{"circuit", "C", "C = 9.54e-6"}, {"circuit", "R", "R = 16.4"}, {"circuit", "E", "E = 42.4"},
              {"circuit", "f", "f = 400.0"}, {"inductance", "L_e", "L_e = 19.2e-3"},
              {"inductance", "K_x", "K_x = -5.75"}, {"inductance", "K_2x", "K_2x = 5000.0"},
              {"inductance", "x_e", "x_e = 1.4e-3"}, {"mechanics", "m", "m = 1.07"},
              {"mechanics", "K_s", "K_s = 13435.1105"}, {"controller", "Kp", "Kp = 0.94"},
              {"controller", "T", "T = 0.01"}, {"controller", "n", "n = 5"},
              {"controller", "sign", "sign = -1"}},
             "design --model {in} --json {d}/out.json");
  AddKeyRows(rows, "geometry", kGeometry,
             {{"coil", "a", "a = 0.051"}, {"coil", "h_a", "h_a = 0.0125"}, {"coil", "w_a", "w_a = 0.06"},
              {"coil", "N_a", "N_a = 1140"}, {"ring", "b", "b = 0.0505"}, {"ring", "h_b", "h_b = 0.004"},
              {"ring", "w_b", "w_b = 0.015"}, {"core", "R", "R = 0.05"}, {"core", "mu_r", "mu_r = 24.0"},
              {"core", "sigma", "sigma = 0.0", false}},
             "inductance --geometry {in} --z 0.01 --out {d}/out.csv");

  // Model files: whole-file faults.
  auto model = [&](const std::string& name, const std::string& base, Mutation m, const std::string& args,
                   const std::string& message) { rows.push_back({name, base, m, "m.toml", args, 2, message}); };
  model("ring: not TOML", kRing, Replace("[circuit]", "[circuit"), sim, "m.toml:");
  model("ring: unknown system", kRing, Replace("\"thomson_ring\"", "\"thomson\""), sim, "system");
  model("ring: no system key", kRing, Replace("system = \"thomson_ring\"", ""), sim, "system");
  model("ring: missing section", kRing, Replace("[supply]", "[supplies]"), sim, "supply");
  model("ring: unknown section", kRing, Replace("[mechanics]", "[extra]\nx = 1\n[mechanics]"), sim, "extra");
  model("ring: unknown M(z) model", kRing, Replace("\"exponential\"", "\"cubic\""), sim,
        "mutual_inductance.model");
  model("ring: beta misspelled bta (the issue's case)", kRing, Replace("beta = 0.404", "bta = 0.404"), sim,
        "did you mean 'mechanics.beta'");
  model("ring: negative beta", kRing, Replace("beta = 0.404", "beta = -0.4"), sim, "mechanics.beta");
  model("ring: m = 1e308 in equilibrium (the issue's NaN case)", kRing, Replace("m = 0.053", "m = 1e308"),
        "equilibrium --model {in} --json {d}/out.json", "mechanics.m");
  model("ring: table M(z) without its file", kRing,
        Replace("model = \"exponential\"", "model = \"table\"\ncurve = \"missing.csv\"\n#"), sim, "curve");
  model("ring: geometry M(z) without its file", kRing,
        Replace("model = \"exponential\"", "model = \"geometry\"\ngeometry = \"missing.toml\"\n#"), sim,
        "geometry");
  model("ring: duplicate key", kRing, Replace("R1 = 10.2", "R1 = 10.2\nR1 = 10.3"), sim, "m.toml:");
  model("ring: model given to roots", kRing, nullptr, "roots --model {in}", "tuned_lc");
  model("ring: model given to design", kRing, nullptr, "design --model {in} --json {d}/out.json", "tuned_lc");
  const std::string ball_sim = "simulate --model {in} --out {d}/out.csv";
  model("ball: amplifier kind unknown", kBall, Replace("kind = \"current\"", "kind = \"magnet\""), ball_sim,
        "amplifier.kind");
  model("ball: sensor delay of a whole sample", kBall, Replace("delay = 0.0 ", "delay = 0.001 "), ball_sim,
        "sensor.delay");
  model("ball: current source without its bandwidth", kBall, Replace("tau_a = 0.0005", "tau_a = 0.0"), ball_sim,
        "amplifier.tau_a");
  model("ball: reference below the post", kBall, Replace("r0 = 0.006", "r0 = 0.02"), ball_sim, "experiment.r0");
  model("ball: one level for two step times", kBall, Replace("step_levels = [0.0065, 0.0055]", "step_levels = [0.0065]"),
        ball_sim, "experiment.step_levels");
  model("ball: a rest point beyond the DAC", kBall, Replace("u_max = 8.0", "u_max = 1.0"), ball_sim, "[0, 1] V");
  model("tuned-LC: restoring unknown", kLc, Replace("\"spring\"", "\"magnet\""), "roots --model {in}",
        "mechanics.restoring");
  model("tuned-LC: K_x positive", kLc, Replace("K_x = -5.75", "K_x = 5.75"), "roots --model {in}", "K_x");
  model("tuned-LC: K_2x gives k2 < 0", kLc, Replace("K_2x = 5000.0", "K_2x = 50000.0"), "roots --model {in}",
        "K_2x");
  model("tuned-LC: n = 0", kLc, Replace("n = 5", "n = 0"), "roots --model {in}", "controller.n");
  model("tuned-LC: sign = 2", kLc, Replace("sign = -1", "sign = 2"), "roots --model {in}", "controller.sign");
  model("tuned-LC: f = 1e308 (the issue's roots case)", kLc, Replace("f = 400.0", "f = 1e308"),
        "roots --model {in}", "circuit.f");
  model("tuned-LC: both inductance forms", kLc, Replace("x_e = 1.4e-3", "x_e = 1.4e-3\nk1 = 1e-5"),
        "roots --model {in}", "inductance.");
  model("tuned-LC: E under gravity", kLc, Replace("restoring = \"spring\"", "restoring = \"gravity\""),
        "roots --model {in}", "K_s");
  model("tuned-LC: design bounds reversed", kLc, Replace("[controller]", "[design]\nKp_min = 5\nKp_max = 1\n[controller]"),
        "design --model {in} --json {d}/out.json", "design.Kp_max");
  model("tuned-LC: design min_damping 1", kLc, Replace("[controller]", "[design]\nmin_damping = 1.0\n[controller]"),
        "design --model {in} --json {d}/out.json", "design.min_damping");
  model("tuned-LC: robust set gap in numbering", kLc,
        [](const std::string& t) { return t + "\n[robust.sets.1]\nR = 17.0\n[robust.sets.3]\nR = 18.0\n"; },
        "design --model {in} --json {d}/out.json", "robust.sets.3");
  model("tuned-LC: robust set R = 1e308", kLc,
        [](const std::string& t) { return t + "\n[robust.sets.1]\nR = 1e308\n"; },
        "design --model {in} --json {d}/out.json", "robust.sets.1.R");
  model("tuned-LC: robust set unknown key", kLc,
        [](const std::string& t) { return t + "\n[robust.sets.1]\nRR = 17.0\n"; },
        "design --model {in} --json {d}/out.json", "robust.sets.1.RR");
  model("tuned-LC: max_gain below Kp_min + n_min", kLc, Replace("[controller]", "[design]\nmax_gain = 1e-9\n[controller]"),
        "design --model {in} --json {d}/out.json", "max gain");
  model("tuned-LC model given to inductance", kLc, nullptr, "inductance --geometry {in} --z 0.01 --out {d}/out.csv",
        "coil");
  model("geometry: core wider than the coil bore", kGeometry, Replace("R = 0.05", "R = 0.06"),
        "inductance --geometry {in} --z 0.01 --out {d}/out.csv", "core.R");
  model("geometry: sigma > 0 without f", kGeometry, Replace("sigma = 0.0", "sigma = 1e6"),
        "inductance --geometry {in} --z 0.01 --out {d}/out.csv", "core.f");
  model("geometry: mu_r = 1e308 (the issue's Boost overflow)", kGeometry, Replace("mu_r = 24.0", "mu_r = 1e308"),
        "inductance --geometry {in} --z 0.01 --out {d}/out.csv", "core.mu_r");
  model("geometry: h_a = 1e308 (the issue's Boost overflow)", kGeometry, Replace("h_a = 0.0125", "h_a = 1e308"),
        "inductance --geometry {in} --z 0.01 --out {d}/out.csv", "coil.h_a");
  model("geometry: missing [coil]", kGeometry, Replace("[coil]", "[coils]"),
        "inductance --geometry {in} --z 0.01 --out {d}/out.csv", "coil");
  model("geometry: bad --z", kGeometry, nullptr, "inductance --geometry {in} --z 1:0:0.1 --out {d}/out.csv", "--z");

  // Trace CSVs, read by identify (and simulate --supply-trace, validate).
  const std::string id = "identify --model " + kRing + " --trace {in} --free R1 --json {d}/out.json";
  auto trace = [&](const std::string& name, Mutation m, const std::string& message,
                   const std::string& args = "") {
    rows.push_back({"trace: " + name, kTrace, m, "t.csv", args.empty() ? id : args, 2, message});
  };
  auto cell = [](size_t line, size_t column, const std::string& value) {
    return EditLines([=](size_t n, const std::string& l) {
      if (n != line) return l;
      std::vector<std::string> f;
      std::stringstream ss(l);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      while (f.size() < 4) f.push_back("");
      f[column] = value;
      return f[0] + "," + f[1] + "," + f[2] + "," + f[3];
    });
  };
  trace("i1 = 1e308 (the issue's NaN case)", Head(2000, cell(50, 2, "1e308")), "t.csv:50");
  trace("v = 1e308", Head(2000, cell(60, 1, "1e308")), "t.csv:60");
  trace("z = -1e308", Head(2000, cell(40, 3, "-1e308")), "t.csv:40");
  trace("text in i1", Head(2000, cell(70, 2, "abc")), "t.csv:70");
  trace("inf in v", Head(2000, cell(80, 1, "inf")), "t.csv:80");
  trace("t repeated", Head(2000, cell(90, 0, "0")), "t.csv:90");
  trace("t empty", Head(2000, cell(91, 0, "")), "t.csv:91");
  trace("missing t column", Head(2000, Replace("t,v,i1,z", "time_s,v,i1,z")), "'t'");
  trace("no measured channel", Head(2000, Replace("t,v,i1,z", "t,v,a,b")), "t.csv");
  trace("column of the other rig", Head(2000, Replace("t,v,i1,z", "t,v,i1,x")), "'x'");
  trace("duplicate column", Head(2000, Replace("t,v,i1,z", "t,v,i1,i1")), "i1");
  trace("wrong unit of z", Head(2000, Replace("t,v,i1,z", "t,v,i1,z [kg]")), "z");
  trace("unknown unit", Head(2000, Replace("t,v,i1,z", "t,v [furlong],i1,z")), "furlong");
  trace("t in ms read as s (the issue's 2.5 s read as 2500 s)", EditLines([](size_t n, const std::string& l) {
          if (n <= 3) return l;
          const size_t comma = l.find(',');
          return std::to_string(std::stod(l.substr(0, comma)) * 1e6) + l.substr(comma);
        }), "--force");
  trace("a gap of 500 rows", EditLines([](size_t n, const std::string& l) {
          return (n > 1000 && n < 1500) || n > 3000 ? std::string("\x7f") : l;
        }), "gap");
  trace("too few rows", Head(6), "t.csv");
  trace("header only", Head(3), "t.csv");
  trace("empty file", Constant(""), "t.csv");
  trace("row with too many fields", Head(2000, cell(100, 3, "0.1,7")), "t.csv:100");
  trace("binary garbage", Constant(std::string("\x01\x02\xff\xfe,\x00\n", 7)), "t.csv");
  trace("missing file", nullptr, "nowhere.csv",
        "identify --model " + kRing + " --trace {d}/nowhere.csv --free R1 --json {d}/out.json");
  trace("supply trace v = 1e308", Head(2000, cell(60, 1, "1e308")), "t.csv:60",
        "simulate --model " + kRing + " --supply-trace {in} --duration 0.01 --out {d}/out.csv");
  trace("supply trace without v", Head(2000, Replace("t,v,i1,z", "t,u,i1,z")), "'v'",
        "simulate --model " + kRing + " --supply-trace {in} --duration 0.01 --out {d}/out.csv");
  trace("validate: i1 = 1e308", Head(2000, cell(50, 2, "1e308")), "t.csv:50",
        "validate --model " + kRing + " --trace {in} --json {d}/out.json");
  trace("validate: t decreasing", Head(2000, cell(30, 0, "-1")), "t.csv:30",
        "validate --model " + kRing + " --trace {in} --json {d}/out.json");

  // Heights CSV (fit semi-empirical), curve CSV (fit exponential), gap data (fit inductance-gap).
  const std::string se = "fit semi-empirical --model " + kRing + " --heights {in} --json {d}/out.json";
  auto csv = [&](const std::string& name, const std::string& base, Mutation m, const std::string& args,
                 const std::string& message) { rows.push_back({name, base, m, "c.csv", args, 2, message}); };
  csv("heights: V_rms = 1e308 (the issue's NaN case)", kHeights, Replace("118.776,", "1e308,"), se, "c.csv:");
  csv("heights: negative z", kHeights, Replace(",0.06000", ",-0.06"), se, "'z'");
  csv("heights: text", kHeights, Replace("118.776,", "abc,"), se, "c.csv:");
  csv("heights: empty cell", kHeights, Replace("118.776,", ","), se, "V_rms");
  csv("heights: missing column z", kHeights, Replace("V_rms,z", "V_rms,height"), se, "'z'");
  csv("heights: nan", kHeights, Replace("118.776,", "nan,"), se, "c.csv:");
  csv("heights: empty file", kHeights, Constant(""), se, "c.csv");
  const std::string ex = "fit exponential --curve {in} --json {d}/out.json";
  csv("curve: z unsorted (the issue's accepted garbage)", kCurve, [](const std::string& text) {
        // swap the third and fourth data rows
        std::vector<std::string> lines;
        std::istringstream in(text);
        for (std::string l; std::getline(in, l);) lines.push_back(l);
        size_t first = 0;
        while (first < lines.size() && (lines[first].empty() || lines[first][0] == '#')) ++first;
        std::swap(lines.at(first + 2), lines.at(first + 3));
        std::string out;
        for (const std::string& l : lines) out += l + "\n";
        return out;
      }, ex, "strictly increasing");
  csv("curve: M negative", kCurve, EditLines([](size_t n, const std::string& l) {
        return n == 8 && l.find(',') != std::string::npos ? l.substr(0, l.find(',')) + ",-1e-4" : l;
      }), ex, "'M'");
  csv("curve: M = 1e308", kCurve, EditLines([](size_t n, const std::string& l) {
        return n == 8 && l.find(',') != std::string::npos ? l.substr(0, l.find(',')) + ",1e308" : l;
      }), ex, "'M'");
  csv("curve: missing M", kCurve, Constant("z,L\n0,1\n0.1,2\n"), ex, "'M'");
  csv("curve: one row", kCurve, Constant("z,M\n0,1e-4\n"), ex, "c.csv");
  const std::string gap = "fit inductance-gap --data {in} --json {d}/out.json";
  csv("gap data: negative x", kGap, Replace("x,L\n", "x,L\n-0.001,0.02\n"), gap, "'x'");
  csv("gap data: L = 1e308", kGap, Replace("x,L\n", "x,L\n0.0001,1e308\n"), gap, "'L'");
  csv("gap data: missing L", kGap, Replace("x,L\n", "x,H\n"), gap, "'L'");
  csv("gap data: text", kGap, Replace("x,L\n", "x,L\nabc,0.02\n"), gap, "c.csv:");

  // Results JSON, read by report and design --robust-from.
  const std::string rep = "report --results {in} --out {d}/out.html";
  auto result = [&](const std::string& name, Mutation m, const std::string& message,
                    const std::string& args = "") {
    rows.push_back({"results JSON: " + name, kFitJson, m, "r.json", args.empty() ? rep : args, 2, message});
  };
  result("command \"maglev bogus\"",
         Replace("\"command\": \"maglev fit exponential", "\"command\": \"maglev bogus"), "command");
  result("parameter value a string", Replace("\"value\": 0.00046", "\"value\": \"x\""), "parameters.alpha1.value");
  result("parameter value null", Replace("\"value\": 0.00046", "\"value\": null"), "parameters.alpha1.value");
  result("not JSON", Constant("{ not json"), "r.json");
  result("truncated", [](const std::string& t) { return t.substr(0, t.size() / 2); }, "r.json");
  result("an array of numbers", Constant("[1, 2, 3]"), "r.json");
  result("an empty object", Constant("{}"), "r.json");
  result("empty file", Constant(""), "r.json");
  auto roots = [&](const std::string& name, Mutation m, const std::string& message) {
    rows.push_back({"results JSON: " + name, roots_json, m, "r.json", rep, 2, message});
  };
  roots("roots garbled into a string (the issue's case)", Replace("  \"roots\": [", "  \"roots\": \"garbled\", \"was\": ["),
        "roots: expected an array");
  roots("a root that is not [re, im] (the issue's case)", Replace("  \"roots\": [\n    [", "  \"roots\": [\n    [1], ["),
        "roots[0]");
  roots("command \"bogus\" (the issue's accepted garbage)", Replace("  \"command\": \"maglev roots", "  \"command\": \"bogus"),
        "key 'command'");
  roots("gains missing", Replace("  \"gains\": {", "  \"gain\": {"), "gains");
  roots("spectral abscissa a string", Replace("  \"spectral_abscissa\": ", "  \"spectral_abscissa\": \"x\", \"was\": "),
        "spectral_abscissa");
  result("a foreign maglev command as the baseline",
         Replace("\"command\": \"maglev fit exponential", "\"command\": \"maglev fitt"),
         "r.json",
         "report --results " + kFitJson + " --baseline {d}/r.json --out {d}/out.html");
  result("design --robust-from a fit of another kind", nullptr, "r.json",
         "design --model " + kLc + " --robust-from {in} --json {d}/out.json");

  // Tolerances TOML (report --tolerances).
  auto tolerances = [&](const std::string& name, const std::string& content, const std::string& message) {
    rows.push_back({"tolerances: " + name, "", Constant(content), "tol.toml",
                    "report --results " + kFitJson + " --baseline " + kFitJson + " --tolerances {in} --out {d}/out.html",
                    2, message});
  };
  tolerances("unknown key", "[[rule]]\nmatch = \"*\"\nrelativ = 1e-3\n", "relativ");
  tolerances("negative tolerance", "[[rule]]\nmatch = \"*\"\nrelative = -1\n", "relative");
  tolerances("rule without match", "[[rule]]\nrelative = 1e-3\n", "match");
  tolerances("not TOML", "[[rule\n", "tol.toml");
  tolerances("match not a string", "[[rule]]\nmatch = 3\n", "match");

  // Command-line options.
  auto option = [&](const std::string& name, const std::string& args, const std::string& message, int status = 2) {
    rows.push_back({"option: " + name, "", nullptr, "", args, status, message});
  };
  option("unknown command (the issue's case)", "bogus", "unknown command 'bogus'");
  option("no command", "", "subcommand");
  option("unknown option", "roots --model " + kLc + " --bogus", "--bogus");
  option("roots --Kp nan (the issue's NaN case)", "roots --model " + kLc + " --Kp nan", "--Kp");
  option("roots --Kp -1", "roots --model " + kLc + " --Kp -1", "--Kp");
  option("roots --Kp 1e308", "roots --model " + kLc + " --Kp 1e308", "--Kp");
  option("roots --T 0 (the issue's 310-digit bound)", "roots --model " + kLc + " --T 0", "[1e-09, 1000]");
  option("roots --T inf", "roots --model " + kLc + " --T inf", "--T");
  option("roots --n 0", "roots --model " + kLc + " --n 0", "--n");
  option("roots --sign 2", "roots --model " + kLc + " --sign 2", "--sign");
  option("roots --uncontrolled with --Kp", "roots --model " + kLc + " --uncontrolled --Kp 1", "--Kp");
  option("roots missing model", "roots --model {d}/none.toml", "none.toml");
  option("simulate --rtol 0 (the issue's 0.000000 bound)", "simulate --model " + kRing + " --rtol 0 --out {d}/out.csv",
         "[1e-14, 0.01]");
  option("simulate --rtol nan", "simulate --model " + kRing + " --rtol nan --out {d}/out.csv", "--rtol");
  option("simulate --atol 0", "simulate --model " + kRing + " --atol 0 --out {d}/out.csv", "--atol");
  option("simulate --duration 2500 (runaway)", "simulate --model " + kRing + " --duration 2500 --out {d}/out.csv",
         "--force");
  option("simulate --duration x --rate: too many samples",
         "simulate --model " + kRing + " --duration 50 --rate 1e6 --out {d}/out.csv", "--force");
  option("simulate --duration -1", "simulate --model " + kRing + " --duration -1 --out {d}/out.csv", "--duration");
  option("simulate --rate 0", "simulate --model " + kRing + " --rate 0 --out {d}/out.csv", "--rate");
  option("simulate --V-rms 1e308", "simulate --model " + kRing + " --V-rms 1e308 --out {d}/out.csv", "--V-rms");
  option("simulate --method rk4", "simulate --model " + kRing + " --method rk4 --out {d}/out.csv", "--method");
  option("simulate --noise garbage", "simulate --model " + kRing + " --duration 0.01 --noise i1 --out {d}/out.csv",
         "--noise");
  option("simulate --noise unknown channel",
         "simulate --model " + kRing + " --duration 0.01 --noise q=1 --out {d}/out.csv", "q");
  option("simulate --gap-offset on a ring", "simulate --model " + kRing + " --gap-offset 1e-4 --out {d}/out.csv",
         "--gap-offset");
  option("simulate tuned-LC --rate not a multiple of f",
         "simulate --model " + kLc + " --rate 16001 --out {d}/out.csv", "--rate");
  option("simulate tuned-LC --duration 2500", "simulate --model " + kLc + " --duration 2500 --out {d}/out.csv",
         "--force");
  option("equilibrium --V-rms nan", "equilibrium --model " + kRing + " --V-rms nan", "--V-rms");
  option("equilibrium --waveform with two voltages",
         "equilibrium --model " + kRing + " --V-rms 120 130 --waveform {d}/out.csv", "--waveform");
  option("design --max-gain 1e-9 (the issue's invented T = 0)",
         "design --model " + kLc + " --max-gain 1e-9 --json {d}/out.json", "max gain");
  option("design --max-gain nan", "design --model " + kLc + " --max-gain nan --json {d}/out.json", "--max-gain");
  option("design --min-damping 1", "design --model " + kLc + " --min-damping 1 --json {d}/out.json", "--min-damping");
  option("design --Kp 5:1", "design --model " + kLc + " --Kp 5:1 --json {d}/out.json", "--Kp");
  option("design --n a:b", "design --model " + kLc + " --n a:b --json {d}/out.json", "--n");
  option("design --T 0:1", "design --model " + kLc + " --T 0:1 --json {d}/out.json", "T");
  option("design --sign 0", "design --model " + kLc + " --sign 0 --json {d}/out.json", "--sign");
  option("design without --json", "design --model " + kLc, "--json");
  option("inductance --z a:b:c", "inductance --geometry " + kGeometry + " --z a:b:c --out {d}/out.csv", "--z");
  option("inductance --rel-tol 0", "inductance --geometry " + kGeometry + " --z 0.01 --rel-tol 0 --out {d}/out.csv",
         "--rel-tol");
  option("fit semi-empirical --z bad", "fit semi-empirical --heights " + kHeights + " --model " + kRing +
         " --z 0:0:0 --curve-out {d}/out.csv", "--z");
  option("fit --noise-model bogus", "fit exponential --curve " + kCurve + " --noise-model bogus", "--noise-model");
  option("fit --sigma -1", "fit exponential --curve " + kCurve + " --sigma -1", "--sigma");
  option("fit inductance-gap --x-e 2", "fit inductance-gap --data " + kGap + " --x-e 2", "--x-e");
  option("fit without a kind", "fit", "subcommand");
  const std::string id_ring = "identify --model " + kRing + " --trace " + kTrace;
  option("identify --free unknown", id_ring + " --free R9 --json {d}/out.json", "R9");
  option("identify --free empty", id_ring + " --free , --json {d}/out.json", "--free");
  option("identify --starts 0", id_ring + " --free R1 --starts 0 --json {d}/out.json", "--starts");
  option("identify --threads 0", id_ring + " --free R1 --threads 0 --json {d}/out.json", "--threads");
  option("identify --loss bogus", id_ring + " --free R1 --loss bogus --json {d}/out.json", "--loss");
  option("identify --rtol 1", id_ring + " --free R1 --rtol 1 --json {d}/out.json", "--rtol");
  option("identify --noise bad", id_ring + " --free R1 --noise i1=-1 --json {d}/out.json", "i1");
  option("identify --sensors bad", id_ring + " --free R1 --sensors z.gain --json {d}/out.json", "--sensors");
  option("identify --bounds bad", id_ring + " --free R1 --bounds R1=5:1 --json {d}/out.json", "R1");
  option("identify --columns bad", id_ring + " --free R1 --columns t --json {d}/out.json", "--columns");
  option("identify --switch-on bad", id_ring + " --free R1 --switch-on soon --json {d}/out.json", "--switch-on");
  option("identify without a trace", "identify --model " + kRing + " --free R1 --json {d}/out.json", "--trace");
  option("identify tuned-LC on a ring trace", "identify --model " + kLc + " --trace " + kTrace +
         " --free R --json {d}/out.json", "column 'v' is a thomson_ring channel");
  option("validate without a trace", "validate --model " + kRing, "--trace");
  option("report without results", "report --out {d}/out.html", "--results");
  option("report missing results file", "report --results {d}/none.json --out {d}/out.html", "none.json");

  // Output paths (cli/output_paths.h): checked before the work, never replacing an input.
  option("simulate --out equal to --model (the issue's overwrite)", "simulate --model " + kRing + " --out " + kRing,
         "--out");
  option("report --out equal to --results (the issue's overwrite)", "report --results " + kFitJson + " --out " + kFitJson,
         "--out");
  option("identify --out-model equal to --model (the issue's overwrite)",
         id_ring + " --free R1 --json {d}/out.json --out-model " + kRing, "--out-model");
  option("identify --json equal to --trace", id_ring + " --free R1 --json " + kTrace, "--json");
  option("fit semi-empirical: two outputs on one path (the issue's case)",
         "fit semi-empirical --heights " + kHeights + " --model " + kRing + " --json {d}/out.json --curve-out {d}/out.json",
         "--curve-out");
  option("identify --out-model unwritable (the issue's left-over JSON)",
         id_ring + " --free R1 --json {d}/out.json --out-model /proc/nowhere/m.toml", "--out-model");
  option("report --write-baseline into a missing folder (the issue's left-over report)",
         "report --results " + kFitJson + " --out {d}/out.html --write-baseline {d}/missing/b.json", "--write-baseline");
  option("equilibrium --json into a missing folder", "equilibrium --model " + kRing + " --json {d}/no/e.json", "--json");
  option("inductance --out a folder", "inductance --geometry " + kGeometry + " --z 0.01 --out {d}", "--out");
  option("validate --json equal to --model", "validate --model " + kRing + " --trace " + kTrace + " --json " + kRing,
         "--json");

  // maglev plan (issue 17): the candidates file, the search file and --from.
  const std::string truth = SourcePath("datasets/thomson_ring/traces/truth.toml");
  const std::string candidates = SourcePath("datasets/thomson_ring/plans/candidates.toml");
  const std::string search = SourcePath("datasets/thomson_ring/plans/search.toml");
  const std::string plan_c = "plan --model " + truth + " --candidates {in} --json {d}/out.json";
  const std::string plan_s = "plan --model " + truth + " --search {in} --json {d}/out.json";
  auto plan = [&](const std::string& name, const std::string& base, Mutation m, const std::string& args,
                  const std::string& message) { rows.push_back({"plan: " + name, base, m, "p.toml", args, 2, message}); };
  plan("unknown channel", candidates, Replace("noise = \"i1=0.05,i2=2,z=0.001\"", "noise = \"i1=0.05,i3=2,z=0.001\""),
       plan_c, "p.toml:19: key 'candidate[2].noise': the thomson_ring rig has no measurable channel 'i3'");
  plan("unknown free parameter", candidates, Replace("free = [\"R1\"", "free = [\"R9\""), plan_c,
       "key 'free': unknown parameter 'R9'");
  plan("negative noise", candidates, Replace("noise = \"i1=0.05,z=0.001\"", "noise = \"i1=-0.05,z=0.001\""), plan_c,
       "key 'candidate[1].noise': the noise sd of i1 must be > 0");
  plan("rate above the row rate", candidates, Replace("rates = \"z=120\"", "rates = \"z=12000\""), plan_c,
       "key 'candidate[1].rates'");
  plan("channels without --from", candidates, Replace("noise = \"i1=0.05,z=0.001\"", "channels = [\"i1\", \"z\"]"),
       plan_c, "key 'candidate[1].channels'");
  plan("malformed candidates TOML", candidates, Replace("[[candidate]]", "[[candidate]"), plan_c, "p.toml:");
  plan("no free and no --from", candidates, Replace("free = [", "# free = ["), plan_c, "key 'free'");
  plan("limit violated by the nominal experiment", search, Replace("max_height = 0.25", "max_height = 0.2"), plan_s,
       "key 'limits.max_height': the nominal experiment already violates it");
  plan("search duration above max_duration", search, Replace("duration = [0.2, 0.5]", "duration = [0.2, 0.9]"), plan_s,
       "key 'duration'");
  plan("malformed limits TOML", search, Replace("[limits]", "[limits"), plan_s, "p.toml:");
  plan("missing [limits]", search, Replace("[limits]", "[limit]"), plan_s, "limits");
  plan("unknown optional channel", search, Replace("optional = \"i2=2\"", "optional = \"q=2\""), plan_s,
       "key 'optional'");
  plan("criterion not D, A or E", search, Replace("criterion = \"D\"", "criterion = \"F\""), plan_s, "key 'criterion'");
  plan("camera rate above the row rate", search, Replace("camera_rates = [60, 120]", "camera_rates = [60, 1e5]"), plan_s,
       "key 'camera_rates'");
  plan("max_runs below the fewest traces", search, Replace("max_runs = 2", "max_runs = 0"), plan_s,
       "key 'limits.max_runs'");
  // The tuned-LC rig's plans: candidates with an excitation on its supply, a gap-range limit.
  const std::string lc = SourcePath("datasets/tuned_lc/jin_higuchi1996.toml");
  const std::string lc_candidates = SourcePath("datasets/tuned_lc/plans/candidates.toml");
  const std::string lc_search = SourcePath("datasets/tuned_lc/plans/search.toml");
  const std::string lc_c = "plan --model " + lc + " --candidates {in} --json {d}/out.json";
  const std::string lc_s = "plan --model " + lc + " --search {in} --json {d}/out.json";
  plan("tuned-LC channel the rig does not have", lc_candidates,
       Replace("noise = \"i=0.01,x=1e-6\"", "noise = \"i=0.01,z=1e-6\""), lc_c,
       "key 'candidate[1].noise': the tuned_lc rig has no measurable channel 'z' (it has i, x)");
  plan("tuned-LC gap limit violated by the nominal experiment", lc_search,
       Replace("amplitude = [0]\nexcitation = \"step\"", "amplitude = [1]\nexcitation = \"chirp\"\nband = [5, 50]"), lc_s,
       "key 'limits.min_gap': the nominal experiment already violates it: nominal closes the gap x to 0.001248 m, below "
       "0.0013 m");
  plan("tuned-LC V_rms instead of an excitation", lc_candidates, Replace("amplitude = [0]", "V_rms = [120]"), lc_c,
       "key 'candidate[1].V_rms': the tuned_lc rig is driven by its measured e");
  plan("tuned-LC rate not a multiple of the supply frequency", lc_candidates, Replace("rate = 8000", "rate = 7000"), lc_c,
       "key 'candidate[1].rate': the rate 7000 Hz must be an integer multiple of the supply frequency f = 400 Hz");
  plan("tuned-LC unknown excitation", lc_candidates, Replace("excitation = \"step\"", "excitation = \"ramp\""), lc_c,
       "key 'candidate[1].excitation': 'ramp' is not step, chirp or multisine");
  plan("tuned-LC height limit instead of the gap range", lc_search, Replace("min_gap = 1.3e-3", "max_height = 1.3e-3"),
       lc_s, "key 'limits.max_height': the tuned_lc rig's position is its gap x");
  option("plan --from a non-identify JSON", "plan --model " + truth + " --candidates " + candidates + " --from " +
         kFitJson + " --json {d}/out.json", "--from: " + kFitJson + ": not the results of `maglev identify`");
  rows.push_back({"plan: --from whose free parameters differ", "",
                  Constant("{\"command\": \"maglev identify --model m.toml\", \"parameters\": {\"R1\": "
                           "{\"value\": 10.6, \"std_error\": 0.01, \"unit\": \"Ohm\", \"fixed\": false}}}"),
                  "r.json", "plan --model " + truth + " --candidates " + candidates + " --from {in} --json {d}/out.json",
                  2, "key 'free': [R1, l1, R2, beta] differs from the free parameters of --from"});
  option("plan without candidates or search", "plan --model " + truth + " --json {d}/out.json", "--candidates");
  return rows;
}

TEST(FaultCatalogue, EveryBadInputIsExitTwoNamingWhereAndWritesNothing) {
  TempDir top;
  const std::string roots_json = top.path() + "/roots.json";
  ASSERT_EQ(RunMaglev("roots --model " + kLc + " --json > " + roots_json).status, 0);
  const std::vector<Fault> rows = Catalogue(roots_json);
  // The issue's catalogue has 270 kinds; this table must not silently shrink below 200.
  EXPECT_GE(rows.size(), 200u);
  std::set<std::string> names;
  for (size_t k = 0; k < rows.size(); ++k) {
    const Fault& f = rows[k];
    EXPECT_TRUE(names.insert(f.name).second) << "duplicate row name: " << f.name;
    const std::string dir = top.path() + "/row" + std::to_string(k);
    std::filesystem::create_directory(dir);
    std::string in;
    if (!f.input.empty()) {
      in = dir + "/" + f.input;
      const std::string content = f.mutate ? f.mutate(f.base.empty() ? "" : ReadFile(f.base)) : ReadFile(f.base);
      ASSERT_EQ(content.find("<mutation target"), std::string::npos) << f.name << ": " << content.substr(0, 80);
      if (f.mutate && !f.base.empty()) {
        ASSERT_NE(content, ReadFile(f.base)) << f.name << ": the mutation changed nothing";
      }
      std::ofstream(in, std::ios::binary) << content;
    }
    const std::set<std::string> before = FilesIn(dir);
    const auto r = RunMaglev(Expand(f.args, in, dir));
    EXPECT_EQ(r.status, f.status) << f.name << "\n  maglev " << Expand(f.args, in, dir) << "\n" << r.output;
    EXPECT_NE(r.output.find(Expand(f.message, in, dir)), std::string::npos)
        << f.name << ": the message does not name '" << f.message << "'\n" << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << f.name << "\n" << r.output;
    EXPECT_EQ(FilesIn(dir), before) << f.name << ": an output file appeared";
  }
  std::cout << "fault catalogue: " << rows.size() << " rows\n";
}

}  // namespace
}  // namespace maglev
