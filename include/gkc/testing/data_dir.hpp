/// @file
/// Where the real data lives: $GKC_DATA_DIR, else ../shared/data beside the source tree.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace gkc {
namespace testing {

/// The real-data folder: the environment variable GKC_DATA_DIR if set and non-empty, else the
/// compile-time default GKC_DEFAULT_DATA_DIR (the build sets it to <source>/../shared/data),
/// else "../shared/data" relative to the working directory.
inline std::filesystem::path data_dir() {
  if (const char* env = std::getenv("GKC_DATA_DIR"); env != nullptr && *env != '\0') return env;
#ifdef GKC_DEFAULT_DATA_DIR
  return GKC_DEFAULT_DATA_DIR;
#else
  return "../shared/data";
#endif
}

/// Path of a file under data_dir(), e.g. data_file("cmu/35/35.asf"); empty if it does not exist.
inline std::filesystem::path data_file(const std::string& relative) {
  const std::filesystem::path p = data_dir() / relative;
  return std::filesystem::exists(p) ? p : std::filesystem::path{};
}

}  // namespace testing
}  // namespace gkc
