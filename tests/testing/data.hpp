// Test-only helper: skip a Catch2 test visibly when a real-data file is absent.
#pragma once
#include <catch2/catch.hpp>
#include <gkc/testing/data_dir.hpp>

/// Declares `path` as the real-data file `rel`, or prints "GKC_SKIP ..." and returns from the
/// test when it is absent. CTest marks such tests "Skipped" (SKIP_REGULAR_EXPRESSION GKC_SKIP).
#define GKC_REQUIRE_DATA_FILE(path, rel)                                                  \
  const std::filesystem::path path = ::gkc::testing::data_file(rel);                      \
  if (path.empty()) {                                                                     \
    WARN("GKC_SKIP: real data '" << (rel) << "' not found under "                        \
                                 << ::gkc::testing::data_dir() << " (set GKC_DATA_DIR)"); \
    return;                                                                               \
  }
