#include "io/fleet_manifest.h"

#include <glob.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "common/errors.h"
#include "io/toml_reader.h"

namespace maglev {
namespace {

namespace fs = std::filesystem;

// Letters, digits, '.', '_', '-' (not starting with '.'): safe as a folder and in a shell line.
bool PlainName(const std::string& s) {
  if (s.empty() || s[0] == '.') return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
}

std::string Name(TomlSection& s, const char* key, std::set<std::string>* seen) {
  const std::string name = s.String(key);
  if (!PlainName(name)) s.Fail(key, "'" + name + "' is no plain name (letters, digits, '.', '_', '-')");
  if (!seen->insert(name).second) s.Fail(key, "'" + name + "' is given twice");
  return name;
}

std::vector<std::string> Expand(TomlSection& s, const std::string& pattern) {
  const std::string resolved = s.ResolvePath(pattern);
  glob_t g{};
  const int rc = glob(resolved.c_str(), 0, nullptr, &g);
  std::vector<std::string> out;
  for (size_t k = 0; rc == 0 && k < g.gl_pathc; ++k) out.push_back(fs::absolute(g.gl_pathv[k]).lexically_normal().string());
  globfree(&g);
  if (out.empty()) s.Fail("traces", "'" + pattern + "' matches no file (looked for " + resolved + ")");
  return out;
}

}  // namespace

FleetManifest ReadFleetManifest(const std::string& path) {
  TomlSection root = TomlSection::ParseFile(path);
  FleetManifest m;
  m.file = path;
  m.out = fs::absolute(root.ResolvePath(root.OptionalString("out").value_or("fleet_results"))).lexically_normal().string();
  std::set<std::string> rig_names;
  for (TomlSection& r : root.Tables("rig")) {
    FleetRig rig;
    rig.name = Name(r, "name", &rig_names);
    rig.model = fs::absolute(r.ResolvePath(r.String("model"))).lexically_normal().string();
    if (!fs::is_regular_file(rig.model)) r.Fail("model", "no such file: " + rig.model);
    std::set<std::string> labels;
    for (TomlSection& run : r.Tables("run")) {
      FleetRun fr;
      fr.label = Name(run, "label", &labels);
      const std::vector<std::string> patterns = run.Strings("traces");
      if (patterns.empty()) run.Fail("traces", "missing: give the run's trace files (globs allowed)");
      for (const std::string& p : patterns)
        for (std::string& f : Expand(run, p)) fr.traces.push_back(std::move(f));
      std::sort(fr.traces.begin(), fr.traces.end());
      fr.traces.erase(std::unique(fr.traces.begin(), fr.traces.end()), fr.traces.end());
      run.Finish();
      rig.runs.push_back(std::move(fr));
    }
    if (rig.runs.empty()) r.Fail("run", "missing: give at least one [[rig.run]] with its traces");
    r.Finish();
    m.rigs.push_back(std::move(rig));
  }
  if (m.rigs.empty()) throw InputError(path + ": no [[rig]]: give at least one rig with its model and runs");
  std::set<std::string> command_names;
  for (TomlSection& c : root.Tables("command")) {
    FleetCommand fc;
    fc.name = Name(c, "name", &command_names);
    if (fc.name != "identify" && fc.name != "validate")
      c.Fail("name", "'" + fc.name + "' cannot run per rig and run (identify or validate)");
    fc.args = c.OptionalString("args").value_or("");
    if (fc.args.find_first_of("\n;&|`$<>") != std::string::npos)
      c.Fail("args", "holds a shell metacharacter (; & | ` $ < > or a newline): give options only");
    c.Finish();
    m.commands.push_back(std::move(fc));
  }
  if (m.commands.empty()) throw InputError(path + ": no [[command]]: name at least one (identify or validate)");
  root.Finish();
  return m;
}

}  // namespace maglev
