// A strict check of a PCD file before PCL reads it. PCL's reader carries on past what it
// cannot parse: a negative COUNT drops the field and then crashes, a compressed body whose
// sizes disagree with the header is read out of bounds, a header that lies about the point
// count gives a garbage cloud, and non-numbers in an ascii body are read as zeros. Here
// every header line is parsed to the letter, and the body is measured against it.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace scenekb::perception::detail {

struct PcdField {
  std::string name;
  int size = 4;     // bytes per value: 1, 2, 4 or 8
  char type = 'F';  // I, U or F
  int count = 1;    // values
};

struct PcdLayout {
  std::vector<PcdField> fields;
  long width = 0, height = 0, points = 0;
  enum class Data { kAscii, kBinary, kBinaryCompressed } data = Data::kAscii;
  std::size_t data_offset = 0;                   // the first byte after the DATA line
  [[nodiscard]] std::size_t point_step() const;  // bytes per point in a binary body
};

/// The most points a cloud may have: 2^25, fifty 640x480 frames.
inline constexpr long kMostPcdPoints = 1L << 25;

/// Reads and checks the header and measures the body against it (the byte count of a
/// binary body, the sizes of a compressed one, every line and number of an ascii one).
/// @throws PerceptionError naming the file, and the line for a header or ascii mistake.
PcdLayout check_pcd_file(const std::string& path);

}  // namespace scenekb::perception::detail
