#include "pcd_header.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "scenekb/perception/errors.h"

namespace scenekb::perception::detail {

namespace {

// Words split as PCL's reader splits them: at spaces, tabs and carriage returns only. Any
// other byte (a vertical tab, say) is part of a word, so that a line PCL would skip is a
// bad word here, not a good line.
std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start < line.size()) {
    const std::size_t begin = line.find_first_not_of(" \t\r", start);
    if (begin == std::string::npos) break;
    const std::size_t end = std::min(line.find_first_of(" \t\r", begin), line.size());
    out.push_back(line.substr(begin, end - begin));
    start = end;
  }
  return out;
}

// A word as a message may quote it: control bytes (a vertical tab, say) as \xNN, and at
// most 40 bytes of it.
std::string quoted(const std::string& word) {
  std::string out;
  for (const char c : word.substr(0, 40)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      constexpr char kHex[] = "0123456789abcdef";
      out += "\\x";
      out += kHex[byte >> 4];
      out += kHex[byte & 0xf];
    } else {
      out += c;
    }
  }
  if (word.size() > 40) out += "...";
  return "'" + out + "'";
}

class HeaderReader {
 public:
  explicit HeaderReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw PerceptionError(engine::SourceLocation{path_, line, 1}, message);
  }

  long integer(const std::string& word, int line, const char* what, long low, long high) const {
    long value = 0;
    const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
    if (error != std::errc() || end != word.data() + word.size())
      fail(line, std::string(what) + " must be a whole number, not '" + word + "'");
    if (value < low || value > high)
      fail(line, std::string(what) + " must be within " + std::to_string(low) + ".." +
                     std::to_string(high) + ", not " + word);
    return value;
  }

  PcdLayout read() const {
    std::ifstream in(path_, std::ios::binary);
    if (!in) throw PerceptionError(path_, "cannot read it");
    PcdLayout layout;
    std::map<std::string, std::vector<std::string>> values;
    std::map<std::string, int> lines;
    int line = 0;
    std::string text;
    while (true) {
      if (!std::getline(in, text)) throw PerceptionError(path_, "the header has no DATA line");
      ++line;
      if (text.size() > 65536) fail(line, "a header line longer than 64 KiB");
      if (!text.empty() && text.back() == '\r') text.pop_back();
      if (text.find('\0') != std::string::npos) fail(line, "a NUL byte in the header");
      const std::vector<std::string> w = words(text);
      if (w.empty() || w[0][0] == '#') continue;
      static const char* const kKeys[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                          "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
      if (std::none_of(std::begin(kKeys), std::end(kKeys),
                       [&](const char* k) { return w[0] == k; }))
        fail(line, "unknown header line " + quoted(w[0]));
      if (values.count(w[0]) != 0) fail(line, "a second " + w[0] + " line");
      values[w[0]].assign(w.begin() + 1, w.end());
      lines[w[0]] = line;
      if (w[0] == "DATA") break;
    }
    // A DATA line that ends the file without a newline leaves the stream at its end, where
    // tellg() answers -1: the data (none) starts at the file's end.
    layout.data_offset = in.eof() ? static_cast<std::size_t>(std::filesystem::file_size(path_))
                                  : static_cast<std::size_t>(in.tellg());

    for (const char* key : {"FIELDS", "SIZE", "TYPE", "WIDTH", "HEIGHT", "POINTS"})
      if (values.count(key) == 0) fail(line, std::string("the header has no ") + key + " line");
    const std::vector<std::string>& names = values["FIELDS"];
    if (names.empty()) fail(lines["FIELDS"], "no fields");
    for (const char* key : {"SIZE", "TYPE", "COUNT"}) {
      if (values.count(key) != 0 && values[key].size() != names.size())
        fail(lines[key], std::string(key) + " has " + std::to_string(values[key].size()) +
                             " values for " + std::to_string(names.size()) + " fields");
    }
    for (std::size_t k = 0; k < names.size(); ++k) {
      PcdField f;
      f.name = names[k];
      f.size = static_cast<int>(integer(values["SIZE"][k], lines["SIZE"], "SIZE", 1, 8));
      if (f.size != 1 && f.size != 2 && f.size != 4 && f.size != 8)
        fail(lines["SIZE"], "SIZE must be 1, 2, 4 or 8");
      const std::string& type = values["TYPE"][k];
      if (type != "I" && type != "U" && type != "F") fail(lines["TYPE"], "TYPE must be I, U or F");
      f.type = type[0];
      if (f.type == 'F' && f.size != 4 && f.size != 8)
        fail(lines["TYPE"], "a float field (" + f.name + ") must have SIZE 4 or 8");
      if (values.count("COUNT") != 0)
        f.count =
            static_cast<int>(integer(values["COUNT"][k], lines["COUNT"], "COUNT", 1, 1 << 20));
      for (const PcdField& g : layout.fields)
        if (g.name == f.name && f.name != "_")
          fail(lines["FIELDS"], "field '" + f.name + "' twice");
      layout.fields.push_back(f);
    }
    // What read_pcd converts: float coordinates, 4-byte colours and labels.
    for (const PcdField& f : layout.fields) {
      const bool coordinate = f.name == "x" || f.name == "y" || f.name == "z";
      if (coordinate && (f.type != 'F' || f.size != 4 || f.count != 1))
        fail(lines["FIELDS"],
             "field '" + f.name + "' must be one 4-byte float (TYPE F, SIZE 4, COUNT 1)");
      if ((f.name == "rgb" || f.name == "rgba" || f.name == "label") &&
          (f.size != 4 || f.count != 1))
        fail(lines["FIELDS"], "field '" + f.name + "' must be one 4-byte value");
      // PCL takes a colour only of these types; of another it drops the colour with a
      // warning, and every point would be black.
      if (f.name == "rgb" && f.type != 'F' && f.type != 'U')
        fail(lines["TYPE"], "field 'rgb' must be of TYPE F or U, not " + std::string(1, f.type));
      if (f.name == "rgba" && f.type != 'U')
        fail(lines["TYPE"], "field 'rgba' must be of TYPE U, not " + std::string(1, f.type));
    }
    for (const char* axis : {"x", "y", "z"})
      if (std::none_of(layout.fields.begin(), layout.fields.end(),
                       [&](const PcdField& f) { return f.name == axis; }))
        fail(lines["FIELDS"], "the cloud has no x, y, z fields");

    auto single = [&](const char* key) -> const std::string& {
      if (values[key].size() != 1) fail(lines[key], std::string(key) + " takes one value");
      return values[key][0];
    };
    layout.width = integer(single("WIDTH"), lines["WIDTH"], "WIDTH", 1, kMostPcdPoints);
    layout.height = integer(single("HEIGHT"), lines["HEIGHT"], "HEIGHT", 1, kMostPcdPoints);
    layout.points = integer(single("POINTS"), lines["POINTS"], "POINTS", 1, kMostPcdPoints);
    if (layout.width * layout.height != layout.points)
      fail(lines["POINTS"], "POINTS is " + std::to_string(layout.points) + ", WIDTH x HEIGHT " +
                                std::to_string(layout.width * layout.height));
    if (values.count("VIEWPOINT") != 0) {
      if (values["VIEWPOINT"].size() != 7) fail(lines["VIEWPOINT"], "VIEWPOINT takes 7 numbers");
      for (const std::string& v : values["VIEWPOINT"]) {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        if (*end != '\0' || !std::isfinite(x))
          fail(lines["VIEWPOINT"], "VIEWPOINT takes 7 numbers");
      }
    }
    const std::string& data = single("DATA");
    if (data == "ascii") {
      layout.data = PcdLayout::Data::kAscii;
    } else if (data == "binary") {
      layout.data = PcdLayout::Data::kBinary;
    } else if (data == "binary_compressed") {
      layout.data = PcdLayout::Data::kBinaryCompressed;
    } else {
      fail(lines["DATA"], "DATA must be ascii, binary or binary_compressed, not '" + data + "'");
    }
    check_body(in, layout, line);
    return layout;
  }

 private:
  void check_body(std::ifstream& in, const PcdLayout& layout, int header_lines) const {
    const auto file_size = static_cast<std::size_t>(std::filesystem::file_size(path_));
    const std::size_t expected = static_cast<std::size_t>(layout.points) * layout.point_step();
    if (layout.data == PcdLayout::Data::kBinary) {
      if (file_size - layout.data_offset != expected)
        throw PerceptionError(
            path_, "the binary body has " + std::to_string(file_size - layout.data_offset) +
                       " bytes, the header describes " + std::to_string(expected));
    } else if (layout.data == PcdLayout::Data::kBinaryCompressed) {
      std::uint32_t sizes[2] = {0, 0};
      if (file_size - layout.data_offset < sizeof sizes ||
          !in.read(reinterpret_cast<char*>(sizes), sizeof sizes))  // NOLINT: raw bytes
        throw PerceptionError(path_, "the compressed body has no sizes");
      if (sizes[1] != expected)
        throw PerceptionError(path_, "the compressed body unpacks to " + std::to_string(sizes[1]) +
                                         " bytes, the header describes " +
                                         std::to_string(expected));
      if (sizes[0] == 0 || layout.data_offset + sizeof sizes + sizes[0] > file_size)
        throw PerceptionError(path_,
                              "the compressed body is " + std::to_string(sizes[0]) +
                                  " bytes by its own count, the file has " +
                                  std::to_string(file_size - layout.data_offset - sizeof sizes));
    } else {
      check_ascii(in, layout, header_lines);
    }
  }

  void check_ascii(std::ifstream& in, const PcdLayout& layout, int line) const {
    std::size_t values_per_point = 0;
    for (const PcdField& f : layout.fields) values_per_point += static_cast<std::size_t>(f.count);
    long points = 0;
    std::string text;
    while (std::getline(in, text)) {
      ++line;
      const std::vector<std::string> w = words(text);
      if (w.empty()) continue;
      if (points == layout.points)
        fail(line, "more points than POINTS (" + std::to_string(layout.points) + ")");
      if (w.size() != values_per_point)
        fail(line, std::to_string(w.size()) + " values, the fields take " +
                       std::to_string(values_per_point));
      for (const std::string& v : w) {
        char* end = nullptr;
        (void)std::strtod(v.c_str(), &end);
        if (end == v.c_str() || *end != '\0') fail(line, quoted(v) + " is not a number");
      }
      ++points;
    }
    if (points != layout.points)
      throw PerceptionError(path_, "the ascii body has " + std::to_string(points) +
                                       " points, POINTS says " + std::to_string(layout.points));
  }

  std::string path_;
};

}  // namespace

std::size_t PcdLayout::point_step() const {
  std::size_t step = 0;
  for (const PcdField& f : fields) step += static_cast<std::size_t>(f.size) * f.count;
  return step;
}

PcdLayout check_pcd_file(const std::string& path) { return HeaderReader(path).read(); }

}  // namespace scenekb::perception::detail
