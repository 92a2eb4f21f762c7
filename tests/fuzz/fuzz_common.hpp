// Shared by the fuzz targets: what counts as a finding.
//
// Every input must end in a result or in a granular::Error (a message for the
// user, with its kind); any other exception, a crash, a sanitizer report, a hang
// (libFuzzer's -timeout) or runaway memory (-rss_limit_mb) is a bug.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "granular/error.hpp"

namespace granular::fuzz {

template <class F>
void expect_result_or_error(F&& f) {
  try {
    f();
  } catch (const granular::Error& e) {
    if (std::string(e.what()).empty()) __builtin_trap();  // every error says something
  }
}

}  // namespace granular::fuzz
