#include "io/toml_reader.h"

#include <gtest/gtest.h>

#include "common/errors.h"
#include "test_support.h"

namespace maglev {
namespace {

using testing::TempDir;

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

TEST(TomlReader, MalformedFileNamesLine) {
  TempDir dir;
  const auto path = dir.File("bad.toml", "system = \"thomson_ring\"\n[circuit\nR1 = 1\n");
  const std::string msg = MessageOf([&] { TomlSection::ParseFile(path); });
  EXPECT_NE(msg.find(path + ":2"), std::string::npos) << msg;  // the broken header is line 2
}

TEST(TomlReader, MissingUnknownWrongTypeAndNonPositive) {
  TempDir dir;
  const auto path = dir.File("m.toml", "[circuit]\nR1 = -1.0\nl1 = \"x\"\nextra = 3\n");
  TomlSection root = TomlSection::ParseFile(path);
  TomlSection c = root.Section("circuit");
  EXPECT_NE(MessageOf([&] { c.Positive("R1"); }).find("key 'circuit.R1': must be > 0"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { c.Number("l1"); }).find(path + ":3: key 'circuit.l1': expected a number"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { c.Number("R2"); }).find("key 'circuit.R2': missing"), std::string::npos);
  EXPECT_NE(MessageOf([&] { c.Finish(); }).find("key 'circuit.extra': unknown key"),
            std::string::npos);
  EXPECT_NE(MessageOf([&] { root.Section("mechanics"); }).find("missing section [mechanics]"),
            std::string::npos);
}

TEST(TomlReader, IntegersReadAsNumbersAndPathsResolveBesideFile) {
  TempDir dir;
  const auto path = dir.File("m.toml", "f = 60\ncurve = \"c.csv\"\n");
  TomlSection root = TomlSection::ParseFile(path);
  EXPECT_EQ(root.Number("f"), 60.0);  // TOML integer 60 is accepted where a number is expected
  EXPECT_EQ(root.ResolvePath(root.String("curve")), dir.path() + "/c.csv");
  EXPECT_NO_THROW(root.Finish());
}

}  // namespace
}  // namespace maglev
