#include "io/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <vector>
#include <filesystem>
#include <sstream>
#include <toml++/toml.h>

#include "common/errors.h"

namespace maglev {

TomlSection::TomlSection(std::shared_ptr<const void> document, const toml::table* table,
                         std::shared_ptr<const std::string> file, std::string prefix)
    : document_(std::move(document)), table_(table), file_(std::move(file)),
      prefix_(std::move(prefix)) {}

TomlSection TomlSection::ParseFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path + ": file not found");
  try {
    auto doc = std::make_shared<toml::table>(toml::parse_file(path));
    const toml::table* root = doc.get();
    return TomlSection(std::static_pointer_cast<const void>(doc), root,
                       std::make_shared<const std::string>(path), "");
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << path << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": invalid TOML: " << e.description();
    throw InputError(os.str());
  }
}

std::string TomlSection::Dotted(std::string_view key) const {
  return prefix_ + std::string(key);
}

std::string TomlSection::Where(std::string_view key) const {
  std::ostringstream os;
  os << *file_;
  if (const toml::node* node = table_->get(key)) {
    if (node->source().begin.line > 0) os << ":" << node->source().begin.line;
  }
  os << ": key '" << Dotted(key) << "'";
  return os.str();
}

void TomlSection::Fail(std::string_view key, std::string_view what) const {
  throw InputError(Where(key) + ": " + std::string(what));
}

bool TomlSection::Has(std::string_view key) const { return table_->contains(key); }

std::optional<double> TomlSection::OptionalNumber(std::string_view key) {
  asked_.emplace(key);
  const toml::node* node = table_->get(key);
  if (node == nullptr) return std::nullopt;
  read_.emplace(key);
  if (!node->is_number()) Fail(key, "expected a number");
  // An integer becomes the nearest double (value<double>() refuses one that no double represents
  // exactly, such as 2^63 - 1).
  const double value = node->is_integer() ? static_cast<double>(node->as_integer()->get())
                                          : node->as_floating_point()->get();
  if (!std::isfinite(value)) Fail(key, "must be finite");
  return value;
}

double TomlSection::Number(std::string_view key) {
  auto value = OptionalNumber(key);
  if (!value) FailMissing(key);
  return *value;
}

std::optional<double> TomlSection::OptionalPositive(std::string_view key) {
  auto value = OptionalNumber(key);
  if (value && *value <= 0.0) {
    std::ostringstream os;
    os << "must be > 0 (got " << *value << ")";
    Fail(key, os.str());
  }
  return value;
}

double TomlSection::Positive(std::string_view key) {
  auto value = OptionalPositive(key);
  if (!value) FailMissing(key);
  return *value;
}

std::optional<int64_t> TomlSection::OptionalInteger(std::string_view key) {
  asked_.emplace(key);
  const toml::node* node = table_->get(key);
  if (node == nullptr) return std::nullopt;
  read_.emplace(key);
  if (!node->is_integer()) Fail(key, "expected an integer");
  return node->value<int64_t>().value();
}

int64_t TomlSection::Integer(std::string_view key) {
  auto value = OptionalInteger(key);
  if (!value) FailMissing(key);
  return *value;
}

std::optional<std::string> TomlSection::OptionalString(std::string_view key) {
  asked_.emplace(key);
  const toml::node* node = table_->get(key);
  if (node == nullptr) return std::nullopt;
  read_.emplace(key);
  if (!node->is_string()) Fail(key, "expected a string");
  return node->value<std::string>().value();
}

std::string TomlSection::String(std::string_view key) {
  auto value = OptionalString(key);
  if (!value) FailMissing(key);
  return *value;
}

std::optional<TomlSection> TomlSection::OptionalSection(std::string_view key) {
  asked_.emplace(key);
  const toml::node* node = table_->get(key);
  if (node == nullptr) return std::nullopt;
  read_.emplace(key);
  if (!node->is_table()) Fail(key, "expected a table [" + Dotted(key) + "]");
  return TomlSection(document_, node->as_table(), file_, Dotted(key) + ".");
}

TomlSection TomlSection::Section(std::string_view key) {
  auto section = OptionalSection(key);
  if (!section) throw InputError(*file_ + ": missing section [" + Dotted(key) + "]");
  return std::move(*section);
}

std::vector<TomlSection> TomlSection::Tables(std::string_view key) {
  std::vector<TomlSection> out;
  const toml::node* node = table_->get(key);
  if (node == nullptr) return out;
  read_.emplace(key);
  const toml::array* array = node->as_array();
  if (array == nullptr) Fail(key, "expected an array of tables [[" + Dotted(key) + "]]");
  for (size_t k = 0; k < array->size(); ++k) {
    const toml::table* table = (*array)[k].as_table();
    if (table == nullptr) Fail(key, "expected an array of tables [[" + Dotted(key) + "]]");
    out.push_back(TomlSection(document_, table, file_, Dotted(key) + "[" + std::to_string(k + 1) + "]."));
  }
  return out;
}

std::vector<std::string> TomlSection::Strings(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node == nullptr) return {};
  read_.emplace(key);
  if (node->is_string()) return {std::string(*node->value<std::string>())};
  const toml::array* array = node->as_array();
  std::vector<std::string> out;
  if (array == nullptr) Fail(key, "expected a string or an array of strings");
  for (const toml::node& item : *array) {
    if (!item.is_string()) Fail(key, "expected an array of strings");
    out.push_back(*item.value<std::string>());
  }
  return out;
}

std::vector<double> TomlSection::Numbers(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node == nullptr) return {};
  read_.emplace(key);
  auto number = [&](const toml::node& n) {
    if (!n.is_number()) Fail(key, "expected a number or an array of numbers");
    const double v = *n.value<double>();
    if (!std::isfinite(v)) Fail(key, "must be finite");
    return v;
  };
  if (!node->is_array()) return {number(*node)};
  std::vector<double> out;
  for (const toml::node& item : *node->as_array()) out.push_back(number(item));
  return out;
}

double TomlSection::InRange(std::string_view key, double lo, double hi, std::string_view unit) {
  auto value = OptionalInRange(key, lo, hi, unit);
  if (!value) FailMissing(key);
  return *value;
}

std::optional<double> TomlSection::OptionalInRange(std::string_view key, double lo, double hi,
                                                   std::string_view unit) {
  auto value = OptionalNumber(key);
  if (value && !(*value >= lo && *value <= hi)) {
    std::ostringstream os;
    os << "must be in [" << lo << ", " << hi << "]" << (unit.empty() ? "" : " ") << unit
       << " (got " << *value << ")";
    Fail(key, os.str());
  }
  return value;
}

namespace {

// Levenshtein distance of two short keys.
size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::optional<std::string> TomlSection::Closest(std::string_view key,
                                                const std::set<std::string, std::less<>>& candidates) {
  // A misspelling: at most 2 edits, and fewer than half the longer key's letters.
  std::optional<std::string> best;
  size_t best_distance = 3;
  for (const std::string& c : candidates) {
    const size_t d = EditDistance(key, c);
    if (d < best_distance && 2 * d < std::max(key.size(), c.size())) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

void TomlSection::FailMissing(std::string_view key) const {
  std::set<std::string, std::less<>> unread;
  for (auto&& [k, node] : *table_)
    if (read_.count(k.str()) == 0) unread.emplace(k.str());
  for (const std::string& u : unread)
    if (Closest(u, {std::string(key)}))
      Fail(u, "unknown key (did you mean '" + Dotted(key) + "'?)");
  Fail(key, "missing (required)");
}

void TomlSection::Finish() const {
  for (auto&& [key, node] : *table_) {
    if (read_.count(key.str()) != 0) continue;
    std::set<std::string, std::less<>> absent;  // keys asked for that the table lacks
    for (const std::string& a : asked_)
      if (!table_->contains(a)) absent.insert(a);
    const auto closest = Closest(key.str(), absent);
    Fail(key.str(), closest ? "unknown key (did you mean '" + Dotted(*closest) + "'?)" : "unknown key");
  }
}

std::string TomlSection::ResolvePath(const std::string& relative) const {
  std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(*file_).parent_path() / p).lexically_normal().string();
}

}  // namespace maglev
