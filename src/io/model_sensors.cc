#include "io/model_sensors.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <toml++/toml.h>

#include "common/command_line.h"
#include "common/errors.h"
#include "io/toml_reader.h"

namespace maglev {

void AcceptSensorsTable(TomlSection& root) { (void)root.OptionalSection("sensors"); }

std::map<std::string, double> ReadModelSensors(const std::string& path) {
  std::map<std::string, double> out;
  toml::table doc;
  try {
    doc = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ": " << e.description();
    throw InputError(os.str());
  }
  const toml::node* node = doc.get("sensors");
  if (node == nullptr) return out;
  auto where = [&](const toml::node& n, const std::string& key) {
    return path + ":" + std::to_string(n.source().begin.line) + ": key 'sensors.\"" + key + "\"'";
  };
  if (!node->is_table()) throw InputError(path + ":" + std::to_string(node->source().begin.line) + ": key 'sensors': expected a table [sensors]");
  for (auto&& [k, value] : *node->as_table()) {
    const std::string key(k.str());
    const size_t dot = key.rfind('.');
    const std::string kind = dot == std::string::npos ? "" : key.substr(dot + 1);
    if (dot == std::string::npos || dot == 0 || (kind != "gain" && kind != "offset" && kind != "delay" && kind != "clock"))
      throw InputError(where(value, key) + ": expected \"<channel>.gain\", \".offset\", \".delay\" or \"<file>.clock\" "
                       "(quoted: a bare dotted key is a table)");
    const std::optional<double> v = value.is_integer() ? std::optional<double>(static_cast<double>(*value.value<int64_t>()))
                                                        : value.value<double>();
    if (!v || !std::isfinite(*v) || (kind == "gain" && !(*v > 0.0)))
      throw InputError(where(value, key) + ": expected a finite number" + (kind == "gain" ? " > 0" : ""));
    out[key] = *v;
  }
  return out;
}

std::string FormatSensorsTable(const std::map<std::string, double>& sensors) {
  if (sensors.empty()) return "";
  std::string text = "\n[sensors]  # y_measured = gain y_model(t - delay) + offset; <file>.clock: that file's clock offset, s\n";
  for (const auto& [name, value] : sensors) text += "\"" + name + "\" = " + Exact(value) + "\n";
  return text;
}

}  // namespace maglev
