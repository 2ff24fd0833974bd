#include "image_header.h"

#include <cctype>

namespace scenekb::perception::detail {

namespace {

// Reads unsigned integers of a byte order from `bytes`, or reports that they are not there.
class Bytes {
 public:
  Bytes(std::string_view bytes, bool big_endian) : bytes_(bytes), big_(big_endian) {}
  [[nodiscard]] bool has(std::uint64_t at, std::uint64_t n) const {
    return at <= bytes_.size() && n <= bytes_.size() - at;
  }
  [[nodiscard]] std::uint64_t u(std::uint64_t at, int n) const {  // @pre has(at, n)
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) {
      const auto b =
          static_cast<unsigned char>(bytes_[at + static_cast<std::uint64_t>(big_ ? i : n - 1 - i)]);
      v = (v << 8) | b;
    }
    return v;
  }

 private:
  std::string_view bytes_;
  bool big_;
};

ImageHeaderRead ok(const char* format, std::uint64_t width, std::uint64_t height) {
  return {ImageHeader{format, width, height}, {}};
}
ImageHeaderRead bad(std::string message) { return {std::nullopt, std::move(message)}; }

ImageHeaderRead png(std::string_view s) {
  const Bytes b(s, true);
  if (!b.has(12, 12) || s.substr(12, 4) != "IHDR") return bad("a PNG without its IHDR header");
  return ok("PNG", b.u(16, 4), b.u(20, 4));
}

// The first image of the file (what OpenCV reads): its ImageWidth (256) and ImageLength
// (257) entries, each a SHORT (3) or a LONG (4).
ImageHeaderRead tiff(std::string_view s, bool big) {
  const Bytes b(s, big);
  if (!b.has(4, 4)) return bad("a TIFF without the offset of its first directory");
  const std::uint64_t ifd = b.u(4, 4);
  if (!b.has(ifd, 2)) return bad("a TIFF whose first directory is past the end of the file");
  const std::uint64_t entries = b.u(ifd, 2);
  std::optional<std::uint64_t> width, height;
  for (std::uint64_t k = 0; k < entries; ++k) {
    const std::uint64_t at = ifd + 2 + 12 * k;
    if (!b.has(at, 12)) return bad("a TIFF directory cut short");
    const std::uint64_t tag = b.u(at, 2), type = b.u(at + 2, 2), count = b.u(at + 4, 4);
    if (tag != 256 && tag != 257) continue;
    if (count != 1 || (type != 3 && type != 4)) return bad("a TIFF image size that is no number");
    const std::uint64_t value = type == 3 ? b.u(at + 8, 2) : b.u(at + 8, 4);
    (tag == 256 ? width : height) = value;
  }
  if (!width || !height) return bad("a TIFF without its image width and length");
  return ok("TIFF", *width, *height);
}

// The first start-of-frame marker: precision (1 byte), height, width (2 bytes each).
ImageHeaderRead jpeg(std::string_view s) {
  const Bytes b(s, true);
  std::uint64_t at = 2;
  while (b.has(at, 4)) {
    if (static_cast<unsigned char>(s[at]) != 0xFF) return bad("a JPEG whose markers are broken");
    const auto marker = static_cast<unsigned char>(s[at + 1]);
    if (marker == 0xFF) {  // fill bytes
      ++at;
      continue;
    }
    const std::uint64_t length = b.u(at + 2, 2);
    const bool frame =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame) {
      if (!b.has(at + 5, 4)) break;
      return ok("JPEG", b.u(at + 7, 2), b.u(at + 5, 2));
    }
    if (marker == 0xD9 || marker == 0xDA) break;  // the end, or the scan, before any frame
    if (length < 2) return bad("a JPEG whose markers are broken");
    at += 2 + length;
  }
  return bad("a JPEG without a frame header");
}

ImageHeaderRead bmp(std::string_view s) {
  const Bytes b(s, false);
  if (!b.has(18, 8)) return bad("a BMP header cut short");
  const auto width = static_cast<std::int32_t>(b.u(18, 4));
  const auto height = static_cast<std::int32_t>(b.u(22, 4));  // negative: stored top down
  if (width <= 0 || height == 0) return bad("a BMP of no size");
  const std::int64_t rows = height < 0 ? -static_cast<std::int64_t>(height) : height;
  return ok("BMP", static_cast<std::uint64_t>(width), static_cast<std::uint64_t>(rows));
}

// "P1".."P7" (P7 is PAM: WIDTH and HEIGHT lines), then whitespace-separated numbers with
// comments from '#' to the end of a line.
ImageHeaderRead pnm(std::string_view s) {
  std::size_t at = 2;
  auto next_number = [&]() -> std::optional<std::uint64_t> {
    while (at < s.size()) {
      if (s[at] == '#') {
        while (at < s.size() && s[at] != '\n') ++at;
      } else if (std::isspace(static_cast<unsigned char>(s[at])) != 0) {
        ++at;
      } else {
        break;
      }
    }
    std::uint64_t v = 0;
    std::size_t digits = 0;
    while (at < s.size() && std::isdigit(static_cast<unsigned char>(s[at])) != 0 && digits < 19) {
      v = v * 10 + static_cast<std::uint64_t>(s[at] - '0');
      ++at;
      ++digits;
    }
    if (digits == 0) return std::nullopt;
    return v;
  };
  if (s[1] == '7') return bad("a PAM image (P7): give PNG, TIFF, JPEG, BMP or PNM (P1-P6)");
  const std::optional<std::uint64_t> width = next_number(), height = next_number();
  if (!width || !height) return bad("a PNM header without its width and height");
  return ok("PNM", *width, *height);
}

}  // namespace

ImageHeaderRead read_image_header(std::string_view s) {
  if (s.size() >= 8 && s.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return png(s);
  if (s.size() >= 4 && s.substr(0, 4) == std::string_view("II*\0", 4)) return tiff(s, false);
  if (s.size() >= 4 && s.substr(0, 4) == std::string_view("MM\0*", 4)) return tiff(s, true);
  if (s.size() >= 4 && (s.substr(0, 4) == std::string_view("II+\0", 4) ||
                        s.substr(0, 4) == std::string_view("MM\0+", 4)))
    return bad("a BigTIFF: give PNG, TIFF, JPEG, BMP or PNM");
  if (s.size() >= 3 && static_cast<unsigned char>(s[0]) == 0xFF &&
      static_cast<unsigned char>(s[1]) == 0xD8 && static_cast<unsigned char>(s[2]) == 0xFF)
    return jpeg(s);
  if (s.size() >= 2 && s.substr(0, 2) == "BM") return bmp(s);
  if (s.size() >= 3 && s[0] == 'P' && s[1] >= '1' && s[1] <= '7' &&
      std::isspace(static_cast<unsigned char>(s[2])) != 0)
    return pnm(s);
  return bad("not an image of a format scenekb reads (PNG, TIFF, JPEG, BMP, PNM)");
}

}  // namespace scenekb::perception::detail
