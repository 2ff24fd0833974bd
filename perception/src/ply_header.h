// A PLY file's header, read before PCL's reader sees the file: PCL allocates what the
// header's element counts ask for (a header claiming 500 million vertices costs gigabytes
// before anything is refused), so the counts are checked against the bytes the file has.
// Internal to perception/.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace scenekb::perception::detail {

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  /// The fewest bytes one row can take: its fixed-size properties, and for a list its count
  /// (binary), or two characters a value (ascii: a digit and a separator).
  std::uint64_t least_row_bytes = 0;
  int line = 0;  // of its element line
};

struct PlyHeader {
  bool ascii = true;
  std::vector<PlyElement> elements;
  std::uint64_t header_bytes = 0;  // up to and with the end_header line
};

/// Reads the header at the start of `text` (a file's first bytes, at least the whole header:
/// at most 64 KB). @throws PerceptionError at the line of a malformed header, or when the
/// elements need more bytes than `file_bytes` holds after the header.
PlyHeader check_ply_header(const std::string& path, std::string_view text,
                           std::uint64_t file_bytes);

}  // namespace scenekb::perception::detail
