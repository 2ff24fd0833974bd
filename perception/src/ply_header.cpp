#include "ply_header.h"

#include <charconv>
#include <map>
#include <sstream>

#include "scenekb/perception/errors.h"

namespace scenekb::perception::detail {

namespace {

// The bytes of each scalar type PLY names (both spellings).
const std::map<std::string, std::uint64_t, std::less<>> kScalarBytes = {
    {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
    {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
    {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};

std::vector<std::string> words(std::string_view line) {
  std::istringstream in{std::string(line)};
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

PlyHeader check_ply_header(const std::string& path, std::string_view text,
                           std::uint64_t file_bytes) {
  PlyHeader header;
  int line_number = 0;
  std::size_t at = 0;
  const auto fail = [&](const std::string& message) {
    throw PerceptionError(engine::SourceLocation{path, line_number, 1}, message);
  };
  bool ended = false, formatted = false;
  while (!ended) {
    ++line_number;
    const std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) fail("the header has no end_header line in its first 64 KB");
    std::string_view line = text.substr(at, end - at);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    at = end + 1;
    const std::vector<std::string> w = words(line);
    if (line_number == 1) {
      if (w.size() != 1 || w[0] != "ply") fail("a PLY file starts with the line 'ply'");
      continue;
    }
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "format") {
      if (w.size() != 3 ||
          (w[1] != "ascii" && w[1] != "binary_little_endian" && w[1] != "binary_big_endian"))
        fail("the format must be ascii, binary_little_endian or binary_big_endian");
      header.ascii = w[1] == "ascii";
      formatted = true;
    } else if (w[0] == "element") {
      PlyElement e;
      e.line = line_number;
      if (w.size() != 3) fail("an element line is 'element NAME COUNT'");
      e.name = w[1];
      const auto [end_count, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || end_count != w[2].data() + w[2].size())
        fail("the count of '" + e.name + "' is not a whole number: '" + w[2] + "'");
      header.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (header.elements.empty()) fail("a property before any element");
      PlyElement& e = header.elements.back();
      const bool list = w.size() == 5 && w[1] == "list";
      if (!list && w.size() != 3)
        fail("a property line is 'property TYPE NAME' or 'property list COUNT-TYPE TYPE NAME'");
      const auto count_type = kScalarBytes.find(w[list ? 2 : 1]);
      if (count_type == kScalarBytes.end() || (list && kScalarBytes.count(w[3]) == 0))
        fail("an unknown property type in '" + std::string(line) + "'");
      e.least_row_bytes += header.ascii ? 2 : count_type->second;
    } else if (w[0] == "end_header") {
      ended = true;
    } else {
      fail("an unknown header line '" + std::string(line.substr(0, 60)) + "'");
    }
  }
  if (!formatted) fail("the header has no format line");
  header.header_bytes = at;
  // Every row of every element takes at least its least bytes: counts that need more than the
  // file has are refused before any reader allocates for them.
  const std::uint64_t body = file_bytes > at ? file_bytes - at : 0;
  std::uint64_t needed = 0;
  for (const PlyElement& e : header.elements) {
    const std::uint64_t row = std::max<std::uint64_t>(e.least_row_bytes, 1);
    if (e.count > body / row || needed > body - e.count * row) {
      line_number = e.line;
      fail("the header's " + std::to_string(e.count) + " " + e.name + " rows need more than the " +
           std::to_string(body) + " bytes the file has after it");
    }
    needed += e.count * row;
  }
  return header;
}

}  // namespace scenekb::perception::detail
