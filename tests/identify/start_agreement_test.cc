// WarnOnDisagreeingStarts (identify/trace_least_squares.h) on crafted multi-start outcomes:
// a converged start more than 2 σ̂ from the best at a higher cost is a local minimum, one at
// the same cost a flat valley; starts within 2 σ̂, or not converged, raise nothing.
#include <gtest/gtest.h>

#include "identify/trace_least_squares.h"

namespace maglev::identify {
namespace {

StartOutcome Start(double a, double b, double cost, bool converged = true) {
  StartOutcome s;
  s.final = {a, b};
  s.final_cost = cost;
  s.converged = converged;
  return s;
}

std::vector<std::string> Kinds(const FitReport& r) {
  std::vector<std::string> k;
  for (const IdentifiabilityWarning& w : r.identifiability) k.push_back(w.kind);
  return k;
}

TEST(StartAgreement, NamesLocalMinimaAndFlatValleys) {
  FitReport r;
  r.parameters = {{"a", "", 1.0, 1.0, 0.1, false, true, ""}, {"b", "", 2.0, 2.0, 0.5, false, true, ""}};
  // best (0); within 2σ̂ (1); 5σ̂ away in a at +10 in cost (2); 3σ̂ away in b at the same cost (3);
  // far away but not converged (4).
  r.starts = {Start(1.0, 2.0, 100.0), Start(1.15, 2.5, 100.2), Start(1.5, 2.0, 110.0),
              Start(1.0, 3.5, 100.4), Start(9.0, 9.0, 100.0, false)};
  WarnOnDisagreeingStarts(0, &r);
  ASSERT_EQ(Kinds(r), (std::vector<std::string>{"local_minima", "starts_disagree"}));
  EXPECT_EQ(r.identifiability[0].parameters, std::vector<std::string>{"a"});
  EXPECT_NE(r.identifiability[0].message.find("start 2"), std::string::npos) << r.identifiability[0].message;
  EXPECT_NE(r.identifiability[0].message.find("5 standard errors"), std::string::npos) << r.identifiability[0].message;
  EXPECT_EQ(r.identifiability[1].parameters, std::vector<std::string>{"b"});
  EXPECT_NE(r.identifiability[1].message.find("start 3"), std::string::npos) << r.identifiability[1].message;

  FitReport agree = r;
  agree.identifiability.clear();
  agree.starts = {Start(1.0, 2.0, 100.0), Start(1.15, 2.5, 100.2)};
  WarnOnDisagreeingStarts(0, &agree);
  EXPECT_TRUE(agree.identifiability.empty());
}

}  // namespace
}  // namespace maglev::identify
