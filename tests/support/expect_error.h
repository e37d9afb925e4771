#pragma once
// The one check of a refused input: build() throws an InputError naming `path` whose message holds `rule`.
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "core/errors.h"

namespace nctd::testing {

inline void expect_input_error(const std::function<void()>& build, const std::string& path, const std::string& rule) {
  try {
    build();
    ADD_FAILURE() << "accepted; expected " << path << ": " << rule;
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
    EXPECT_NE(std::string(e.what()).find(rule), std::string::npos) << e.what();
  }
}

}  // namespace nctd::testing
