// Test-only helper: skip a Catch2 test visibly when a real-data file is absent.
#pragma once
#include <catch2/catch.hpp>
#include <gkc/testing/data_dir.hpp>

/// Declares the variable `var` as the real-data file `rel`, or prints "GKC_SKIP ..." and returns
/// from the test when it is absent. CTest marks such tests "Skipped" (SKIP_REGULAR_EXPRESSION).
#define GKC_REQUIRE_DATA_FILE(var, rel)                                                   \
  const std::filesystem::path var = ::gkc::testing::data_file(rel);                       \
  if (var.empty()) {                                                                      \
    WARN("GKC_SKIP: real data '" << (rel) << "' not found under "                        \
                                 << ::gkc::testing::data_dir() << " (set GKC_DATA_DIR)"); \
    return;                                                                               \
  }
