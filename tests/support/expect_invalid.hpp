// Expects a call to throw std::invalid_argument whose message names every given part: how the
// tests of in-memory inputs check that an error names the argument, the field and what was
// expected.
#pragma once

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace dmg::test {

template <class F>
void expectInvalid(F&& f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument naming " << ::testing::PrintToString(parts);
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message lacks '" << p << "': " << msg;
  }
}

}  // namespace dmg::test
