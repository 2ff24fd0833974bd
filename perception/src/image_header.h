// The size an image file declares in its header, read before anything is decoded: a few KB
// of PNG, TIFF or JPEG can claim a picture of gigabytes, and OpenCV's own limit is 2^30
// pixels. Pure byte parsing (no OpenCV), so that it can be tested and fuzzed alone. Internal
// to perception/.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace scenekb::perception::detail {

struct ImageHeader {
  std::string format;  // "PNG", "TIFF", "JPEG", "BMP", "PNM"
  std::uint64_t width = 0, height = 0;
};

/// The format and size `bytes` (a file's first bytes, or all of them) declare; an error
/// message if they are not an image of a format scenekb reads, or declare no size within
/// them.
struct ImageHeaderRead {
  std::optional<ImageHeader> header;
  std::string error;
};
ImageHeaderRead read_image_header(std::string_view bytes);

}  // namespace scenekb::perception::detail
