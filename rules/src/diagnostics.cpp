#include "scenekb/rules/diagnostics.h"

#include <algorithm>
#include <numeric>

namespace scenekb::rules {

void SourceTexts::add(const std::string& file, std::string text) {
  Source source;
  source.text = std::move(text);
  source.line_starts.push_back(0);
  for (std::size_t i = 0; i < source.text.size(); ++i) {
    if (source.text[i] == '\n') source.line_starts.push_back(i + 1);
  }
  texts_[file] = std::move(source);
}

void SourceTexts::remove(const std::string& file) { texts_.erase(file); }

const std::string* SourceTexts::text(const std::string& file) const {
  auto it = texts_.find(file);
  return it == texts_.end() ? nullptr : &it->second.text;
}

std::string SourceTexts::line(const std::string& file, int line) const {
  auto it = texts_.find(file);
  if (it == texts_.end() || line < 1) return {};
  const Source& s = it->second;
  if (static_cast<std::size_t>(line) > s.line_starts.size()) return {};
  const std::size_t begin = s.line_starts[static_cast<std::size_t>(line) - 1];
  std::size_t end = s.text.find('\n', begin);
  if (end == std::string::npos) end = s.text.size();
  if (end > begin && s.text[end - 1] == '\r') --end;
  return s.text.substr(begin, end - begin);
}

void Diagnostics::error(SourceLocation where, std::string message, std::size_t length) {
  add({Severity::kError, std::move(where), std::move(message), length, {}});
}

void Diagnostics::warning(SourceLocation where, std::string message, std::size_t length) {
  add({Severity::kWarning, std::move(where), std::move(message), length, {}});
}

void Diagnostics::add(Diagnostic d) { items_.push_back(std::move(d)); }

void Diagnostics::note(std::string text) {
  if (!items_.empty()) items_.back().notes.push_back(std::move(text));
}

void Diagnostics::append(const Diagnostics& other) {
  items_.insert(items_.end(), other.items_.begin(), other.items_.end());
}

std::size_t Diagnostics::error_count() const {
  return static_cast<std::size_t>(
      std::count_if(items_.begin(), items_.end(),
                    [](const Diagnostic& d) { return d.severity == Severity::kError; }));
}

std::size_t Diagnostics::warning_count() const {
  return static_cast<std::size_t>(
      std::count_if(items_.begin(), items_.end(),
                    [](const Diagnostic& d) { return d.severity == Severity::kWarning; }));
}

void Diagnostics::sort() {
  std::stable_sort(items_.begin(), items_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    const SourceLocation& x = a.location;
    const SourceLocation& y = b.location;
    if (x.file != y.file) return x.file < y.file;
    if (x.line != y.line) return x.line < y.line;
    return x.column < y.column;
  });
}

namespace {

const char* severity_name(Severity s) {
  switch (s) {
    case Severity::kError:
      return "error";
    case Severity::kWarning:
      return "warning";
    case Severity::kNote:
      return "note";
  }
  return "error";
}

constexpr std::size_t kMaxQuoted = 120;

// Tabs would misplace the caret: show them as single spaces, which keeps columns aligned.
std::string detab(std::string s) {
  std::replace(s.begin(), s.end(), '\t', ' ');
  return s;
}

}  // namespace

std::string format(const Diagnostic& d, const SourceTexts& sources) {
  std::string out;
  const std::string where = d.location.to_string();
  if (!where.empty()) out += where + ": ";
  out += severity_name(d.severity);
  out += ": " + d.message + "\n";
  std::string line =
      d.location.line > 0 ? sources.line(d.location.file, d.location.line) : std::string();
  if (!line.empty()) {
    const std::string number = std::to_string(d.location.line);
    const std::string gutter(number.size(), ' ');
    std::size_t column = d.location.column > 0 ? static_cast<std::size_t>(d.location.column) : 0;
    // A column past the end of its line (a value YAML folded from several lines) points just
    // after the line's end, so the line is still quoted, not dropped.
    column = std::min(column, line.size() + 1);
    // A long line (a 10 MB JSON line, say) is quoted as a window around the column.
    if (line.size() > kMaxQuoted) {
      const std::size_t at = column > 0 ? column - 1 : 0;
      const std::size_t begin = at > kMaxQuoted / 2 ? at - kMaxQuoted / 2 : 0;
      const std::size_t end = std::min(line.size(), begin + kMaxQuoted);
      std::string window = (begin > 0 ? "..." : "") + line.substr(begin, end - begin) +
                           (end < line.size() ? "..." : "");
      if (column > 0) column = column - begin + (begin > 0 ? 3 : 0);
      line = std::move(window);
    }
    out += " " + number + " | " + detab(line) + "\n";
    if (column > 0) {
      const std::size_t room = line.size() >= column ? line.size() - column + 1 : 1;
      const std::size_t span = std::clamp<std::size_t>(d.length, 1, room);
      out += " " + gutter + " | " + std::string(column - 1, ' ') + "^" +
             std::string(span - 1, '~') + "\n";
    }
  }
  for (const std::string& n : d.notes) out += "  note: " + n + "\n";
  return out;
}

std::string format(const Diagnostics& ds, const SourceTexts& sources) {
  std::string out;
  for (const Diagnostic& d : ds.all()) out += format(d, sources);
  const std::size_t errors = ds.error_count();
  const std::size_t warnings = ds.warning_count();
  if (errors + warnings > 0) {
    out += std::to_string(errors) + (errors == 1 ? " error" : " errors") + ", " +
           std::to_string(warnings) + (warnings == 1 ? " warning" : " warnings") + "\n";
  }
  return out;
}

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  std::iota(row.begin(), row.end(), std::size_t{0});
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      const std::size_t substitute = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      row[j] = std::min({above + 1, row[j - 1] + 1, substitute});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

namespace {

std::string each_formatted(const Diagnostics& ds, const SourceTexts& sources) {
  std::string out;
  for (const Diagnostic& d : ds.all()) out += format(d, sources);
  return out;
}

Diagnostics one_error(SourceLocation location, const std::string& message) {
  Diagnostics d;
  d.error(std::move(location), message);
  return d;
}

}  // namespace

InputError::InputError(Diagnostics diagnostics, SourceTexts sources)
    : std::runtime_error(each_formatted(diagnostics, sources)),
      diagnostics_(std::move(diagnostics)),
      sources_(std::move(sources)) {}

InputError::InputError(SourceLocation location, const std::string& message)
    : InputError(one_error(std::move(location), message)) {}

std::string brief(const std::string& text, std::size_t limit) {
  if (text.size() <= limit) return text;
  return text.substr(0, limit) + "...";
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  const std::size_t limit = std::max<std::size_t>(1, word.size() / 3);
  std::string best;
  std::size_t best_distance = limit + 1;
  for (const std::string& c : candidates) {
    if (c == word) continue;
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const std::string best = did_you_mean(word, candidates);
  return best.empty() ? std::string() : " (did you mean '" + best + "'?)";
}

}  // namespace scenekb::rules
