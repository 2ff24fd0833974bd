// Finding the real captures: ../shared/data (from the project root) or $SCENEKB_DATA.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

namespace scenekb::perception::testing {

/// The data directory, or none (the test then skips, saying where it looked).
inline std::optional<std::filesystem::path> shared_data() {
  if (const char* env = std::getenv("SCENEKB_DATA"); env != nullptr && *env != '\0') {
    if (std::filesystem::is_directory(env)) return std::filesystem::path(env);
    return std::nullopt;
  }
  std::filesystem::path beside =
      std::filesystem::path(SCENEKB_SOURCE_DIR) / ".." / "shared" / "data";
  if (std::filesystem::is_directory(beside)) return beside;
  return std::nullopt;
}

inline constexpr const char* kNoDataMessage =
    "real data not found: set SCENEKB_DATA or put it at ../shared/data (see README.md)";

}  // namespace scenekb::perception::testing
