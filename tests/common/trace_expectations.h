// Expectations shared by the trace-reader tests: two traces equal to 1e-12 relative (times,
// input samples, channel rows and values), and an InputError whose message holds fragments.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <string>

#include "common/errors.h"
#include "rig/trace.h"

namespace maglev::testing {

inline void ExpectSameTrace(const TraceData& a, const TraceData& b) {
  auto near = [](double x, double y) { return std::fabs(x - y) <= 1e-12 * std::max(std::fabs(x), 1e-300); };
  ASSERT_EQ(a.t.size(), b.t.size());
  for (size_t k = 0; k < a.t.size(); ++k) EXPECT_TRUE(near(a.t[k], b.t[k])) << k << ": " << a.t[k] << " vs " << b.t[k];
  ASSERT_TRUE(a.input && b.input);
  ASSERT_EQ(a.input->v.size(), b.input->v.size());
  for (size_t k = 0; k < a.input->v.size(); ++k) EXPECT_TRUE(near(a.input->v[k], b.input->v[k])) << k;
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (size_t c = 0; c < a.channels.size(); ++c) {
    EXPECT_EQ(a.channels[c].name, b.channels[c].name);
    EXPECT_EQ(a.channels[c].rows, b.channels[c].rows);
    ASSERT_EQ(a.channels[c].values.size(), b.channels[c].values.size());
    for (size_t k = 0; k < a.channels[c].values.size(); ++k)
      EXPECT_TRUE(near(a.channels[c].values[k], b.channels[c].values[k])) << a.channels[c].name << k;
  }
}

// An InputError whose message holds every fragment.
inline void ExpectInputError(const std::function<void()>& f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& frag : fragments)
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << "'" << e.what() << "' lacks '" << frag << "'";
  }
}

}  // namespace maglev::testing
