#include "io/toml_reader.h"

#include <cmath>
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
  if (!value) Fail(key, "missing (required)");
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
  if (!value) Fail(key, "missing (required)");
  return *value;
}

std::optional<int64_t> TomlSection::OptionalInteger(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node == nullptr) return std::nullopt;
  read_.emplace(key);
  if (!node->is_integer()) Fail(key, "expected an integer");
  return node->value<int64_t>().value();
}

int64_t TomlSection::Integer(std::string_view key) {
  auto value = OptionalInteger(key);
  if (!value) Fail(key, "missing (required)");
  return *value;
}

std::optional<std::string> TomlSection::OptionalString(std::string_view key) {
  const toml::node* node = table_->get(key);
  if (node == nullptr) return std::nullopt;
  read_.emplace(key);
  if (!node->is_string()) Fail(key, "expected a string");
  return node->value<std::string>().value();
}

std::string TomlSection::String(std::string_view key) {
  auto value = OptionalString(key);
  if (!value) Fail(key, "missing (required)");
  return *value;
}

std::optional<TomlSection> TomlSection::OptionalSection(std::string_view key) {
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

void TomlSection::Finish() const {
  for (auto&& [key, node] : *table_) {
    if (read_.count(key.str()) == 0) Fail(key.str(), "unknown key");
  }
}

std::string TomlSection::ResolvePath(const std::string& relative) const {
  std::filesystem::path p(relative);
  if (p.is_absolute()) return relative;
  return (std::filesystem::path(*file_).parent_path() / p).lexically_normal().string();
}

}  // namespace maglev
