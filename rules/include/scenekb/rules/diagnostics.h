// Errors and warnings about rule and facts files, each pointing at the text it concerns.
#pragma once

#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenekb/engine/source_location.h"

namespace scenekb::rules {

using engine::SourceLocation;

enum class Severity { kError, kWarning, kNote };

/// One finding. `length` is how many characters of the source line the finding spans (the
/// caret and tildes under it); 1 when only a position is known.
struct Diagnostic {
  Severity severity = Severity::kError;
  SourceLocation location;
  std::string message;
  std::size_t length = 1;
  /// Further lines printed after the source excerpt, e.g. "first defined at base.yaml:3:3".
  std::vector<std::string> notes;
};

/// The text of the files read, so that a diagnostic can quote its line. Files are registered
/// by the reader that parsed them; a diagnostic about a file not registered prints no excerpt.
class SourceTexts {
 public:
  void add(const std::string& file, std::string text);
  void remove(const std::string& file);
  /// Line `line` (1-based) of `file` without its newline; empty if unknown.
  [[nodiscard]] std::string line(const std::string& file, int line) const;
  [[nodiscard]] const std::string* text(const std::string& file) const;

 private:
  struct Source {
    std::string text;
    std::vector<std::size_t> line_starts;  // so that each diagnostic finds its line directly
  };
  std::map<std::string, Source> texts_;
};

/// Findings in the order they were made (the checker reports file by file, top to bottom).
class Diagnostics {
 public:
  void error(SourceLocation where, std::string message, std::size_t length = 1);
  void warning(SourceLocation where, std::string message, std::size_t length = 1);
  void add(Diagnostic d);
  /// Adds a note line to the last diagnostic.
  void note(std::string text);
  void append(const Diagnostics& other);

  [[nodiscard]] const std::vector<Diagnostic>& all() const { return items_; }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  [[nodiscard]] std::size_t error_count() const;
  [[nodiscard]] std::size_t warning_count() const;
  [[nodiscard]] bool has_errors() const { return error_count() > 0; }

  /// Sorted by file, line, column (stable), as a compiler prints them.
  void sort();

 private:
  std::vector<Diagnostic> items_;
};

/// `file:line:col: error: message`, then the source line and a caret under the column:
///
///     rules.yaml:7:9: error: unknown predicate 'pos' (did you mean 'pose'?)
///         7 |       - pos(?b, _, _, ?z)
///           |         ^~~
///
/// A line longer than 120 characters is shown as a window of it around the column, with
/// "..." where it is cut.
std::string format(const Diagnostic& d, const SourceTexts& sources);
/// Every diagnostic, then "N errors, M warnings" when there is any.
std::string format(const Diagnostics& ds, const SourceTexts& sources);

/// Errors in a file the program reads, thrown by a reader that cannot go on: every finding,
/// with the files' text to quote. One type for every input (rule files, model files, images,
/// clouds, meshes, template files), so that a caller catches it once and prints what(): the
/// findings formatted, `file:line:col: error: ...`, the source line and a caret where the
/// text is known (no count of errors at the end).
class InputError : public std::runtime_error {
 public:
  explicit InputError(Diagnostics diagnostics, SourceTexts sources = {});
  /// One error at `location` (a file with no line: a binary format, or the file as a whole).
  InputError(SourceLocation location, const std::string& message);
  [[nodiscard]] const Diagnostics& diagnostics() const { return diagnostics_; }
  [[nodiscard]] const SourceTexts& sources() const { return sources_; }

 private:
  Diagnostics diagnostics_;
  SourceTexts sources_;
};

/// `text` cut to at most `limit` characters (with "..." when cut), for quoting input in a
/// message: a 10 MB token must not become a 10 MB message.
std::string brief(const std::string& text, std::size_t limit = 60);

/// The candidate closest to `word` by edit distance, if it is close enough to be a likely typo
/// (at most a third of the word's length, and at least 1), else empty.
std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates);
/// " (did you mean 'x'?)" or empty.
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace scenekb::rules
