/// @file
/// MOCAP_DATA(var, "relative/path"): a staged data file or a visible skip, for the mocap tests.
#pragma once

#include <filesystem>

#include "testing/data.hpp"

// GKC_REQUIRE_DATA_FILE's parameter is called `path`, which also rewrites `std::filesystem::path`
// unless the variable is named path; this local form takes any name.
#define MOCAP_DATA(var, rel)                                                                         \
  const std::filesystem::path var = ::gkc::testing::data_file(rel);                                 \
  if (var.empty()) {                                                                                \
    WARN("GKC_SKIP: real data '" << (rel) << "' not found under " << ::gkc::testing::data_dir()); \
    return;                                                                                         \
  }
