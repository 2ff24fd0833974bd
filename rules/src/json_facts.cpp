// JSON facts read with nlohmann/json's SAX parser: it rejects what is not JSON (NaN, trailing
// text, bad UTF-8) with the byte where it stopped, and hands over numbers exactly (an integer
// too big for 64 bits arrives as a double with its raw text, which tells it apart).
//
// The SAX interface reports no positions, so the reader counts the characters the parser
// has consumed (CountingIterator): a value starts at the first character after the previous
// event's end that is not whitespace, ',' or ':'. Every error then has its exact column.
#include "json_facts.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <iterator>
#include <limits>
#include <optional>

#include "scenekb/engine/engine.h"
#include "scenekb/engine/syntax.h"
#include "syntax.h"

namespace scenekb::rules::internal {

using Json = nlohmann::json;

namespace {

// A pointer into the line that counts how far the parser has read.
class CountingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator(const char* p, std::size_t* read) : p_(p), read_(read) {}
  reference operator*() const { return *p_; }
  CountingIterator& operator++() {
    ++p_;
    ++*read_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++*this;
    return old;
  }
  friend bool operator==(const CountingIterator& a, const CountingIterator& b) {
    return a.p_ == b.p_;
  }

 private:
  const char* p_;
  std::size_t* read_;
};

class FactHandler : public nlohmann::json_sax<Json> {
 public:
  FactHandler(const std::string& path, int line, std::string_view text, Diagnostics& d)
      : path_(path), line_(line), text_(text), d_(d) {}

  std::size_t read = 0;  // characters consumed by the parser so far

  bool null() override { return wrong_value("null"); }
  bool boolean(bool) override { return wrong_value("true or false"); }
  bool binary(binary_t&) override { return wrong_value("binary data"); }

  bool number_integer(number_integer_t v) override {
    const std::size_t at = start();
    return number(engine::Constant(static_cast<std::int64_t>(v)), at);
  }
  bool number_unsigned(number_unsigned_t v) override {
    const std::size_t at = start();
    if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      return fail(at, "integer out of range (integers have 64 bits)");
    }
    return number(engine::Constant(static_cast<std::int64_t>(v)), at);
  }
  bool number_float(number_float_t v, const string_t& raw) override {
    const std::size_t at = start();
    // Digits only, yet a double: the integer did not fit in 64 bits.
    if (raw.find_first_of(".eE") == std::string::npos) {
      return fail(at, "integer out of range (integers have 64 bits)");
    }
    if (!std::isfinite(v)) return fail(at, "number out of range (beyond a double's range)");
    return number(engine::Constant(v), at);
  }

  bool string(string_t& s) override {
    const std::size_t at = start();
    if (depth_ == 2 && in_args_) {
      if (!room(at)) return false;
      entry_.args.push_back(engine::Constant::symbol(s));
      return true;
    }
    if (depth_ == 1 && (key_ == "pred" || key_ == "event")) {
      if (std::string problem = engine::predicate_name_problem(s); !problem.empty()) {
        return fail(at, problem, s.size() + 2);
      }
      entry_.predicate = s;
      entry_.location = where(at + 1);
      event_ = key_ == "event";
      named_ = true;
      return true;
    }
    return wrong_value("a string");
  }

  bool start_object(std::size_t) override {
    const std::size_t at = start();
    if (depth_ == 0) {
      depth_ = 1;
      object_at_ = at;
      return true;
    }
    return fail(at, in_args_ ? "an argument is a string or a number, not an object"
                             : "expected a string or a list here, not an object");
  }
  bool key(string_t& k) override {
    const std::size_t at = start();
    if (k != "pred" && k != "event" && k != "args" && k != "t") {
      return fail(at,
                  "unknown key '" + brief(k) + "'" + suggestion(k, {"pred", "event", "args", "t"}),
                  k.size() + 2);
    }
    if (k == "t" && entry_.time) return fail(at, "\"t\" appears twice", 3);
    if ((k == "args" && seen_args_) || ((k == "pred" || k == "event") && named_)) {
      return fail(at, k == "args" ? "\"args\" appears twice" : "the fact is named twice",
                  k.size() + 2);
    }
    key_ = k;
    return true;
  }
  bool end_object() override {
    mark();
    depth_ = 0;
    done_ = true;
    return true;
  }
  bool start_array(std::size_t) override {
    const std::size_t at = start();
    if (depth_ == 1 && key_ == "args") {
      depth_ = 2;
      in_args_ = true;
      seen_args_ = true;
      return true;
    }
    return fail(at, in_args_ ? "an argument is a string or a number, not a list"
                             : (depth_ == 0 ? "a fact is an object {\"pred\": ..., \"args\": [...]}"
                                            : "'" + key_ + "' is a predicate name, not a list"));
  }
  bool end_array() override {
    mark();
    depth_ = 1;
    in_args_ = false;
    return true;
  }

  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& e) override {
    const std::size_t at = position == 0 ? 0 : position - 1;  // position: 1-based, last read
    if (e.id == 406) {  // a number too large for a double, e.g. 1e400
      const std::size_t begin = at + 1 >= last_token.size() ? at + 1 - last_token.size() : 0;
      return fail(begin, "number out of range (beyond a double's range)", last_token.size());
    }
    // "[json.exception.parse_error.101] parse error at line 1, column 7: syntax error while
    // parsing value - invalid literal; last read: '1} x'; expected end of input"
    std::string message = e.what();
    if (auto colon = message.find(": ", message.find("column")); colon != std::string::npos) {
      message = message.substr(colon + 2);
    }
    if (auto last = message.find("; last read:"); last != std::string::npos) {
      const auto expected = message.rfind("; expected ");
      message = message.substr(0, last) +
                (expected != std::string::npos && expected > last ? message.substr(expected) : "");
    }
    d_.error(where(at), "JSON syntax: " + brief(message, 120));
    failed_ = true;
    return false;
  }

  // After a successful parse: the entry, if the object was complete and nothing failed.
  std::optional<FactEntry> finish(bool& event) {
    if (failed_ || !done_) return std::nullopt;
    if (!named_) {
      d_.error(where(object_at_), "missing \"pred\" (or \"event\")");
      return std::nullopt;
    }
    if (!event_ && entry_.time) {
      d_.error(where(object_at_),
               "only an event has a time (\"t\"): a fact holds until it is "
               "retracted");
      return std::nullopt;
    }
    event = event_;
    return std::move(entry_);
  }

 private:
  SourceLocation where(std::size_t offset) const {
    return {path_, line_, static_cast<int>(offset) + 1};
  }

  // Where the value just reported begins: see the file comment.
  std::size_t start() {
    std::size_t i = previous_end_;
    while (i < text_.size() && (text_[i] == ' ' || text_[i] == '\t' || text_[i] == '\r' ||
                                text_[i] == ',' || text_[i] == ':')) {
      ++i;
    }
    mark();
    return i;
  }
  void mark() { previous_end_ = read; }

  // A fact has at most Engine::kMaxArity arguments: a 10 MB line stops at the 65th.
  bool room(std::size_t at) {
    if (entry_.args.size() < static_cast<std::size_t>(engine::Engine::kMaxArity)) return true;
    return fail(at, "more than " + std::to_string(engine::Engine::kMaxArity) +
                        " arguments: no predicate takes that many");
  }

  bool number(engine::Constant c, std::size_t at) {
    if (depth_ == 2 && in_args_) {
      if (!room(at)) return false;
      entry_.args.push_back(std::move(c));
      return true;
    }
    if (depth_ == 1 && key_ == "t") {
      entry_.time = c.is_int() ? static_cast<double>(c.int_value()) : c.float_value();
      return true;
    }
    return fail(at, depth_ == 1 && key_ != "args" ? "'" + key_ + "' is a predicate name"
                                                  : "expected an object here");
  }

  bool wrong_value(const char* what) {
    const std::size_t at = start();
    if (in_args_) return fail(at, std::string("an argument is a string or a number, not ") + what);
    if (depth_ == 1)
      return fail(at, "'" + key_ + "' takes " + (key_ == "args" ? "a list" : "a predicate name") +
                          ", not " + what);
    return fail(at, "a fact is an object {\"pred\": ..., \"args\": [...]}");
  }

  bool fail(std::size_t at, const std::string& message, std::size_t length = 1) {
    d_.error(where(at), message, length);
    failed_ = true;
    return false;
  }

  const std::string& path_;
  int line_;
  std::string_view text_;
  Diagnostics& d_;
  FactEntry entry_;
  std::string key_;
  int depth_ = 0;
  bool in_args_ = false;
  bool seen_args_ = false;
  bool named_ = false;
  bool event_ = false;
  bool done_ = false;
  bool failed_ = false;
  std::size_t object_at_ = 0;
  std::size_t previous_end_ = 0;
};

}  // namespace

void read_json_fact(const std::string& path, int line, std::string_view text, FactsFile& out,
                    Diagnostics& diagnostics) {
  FactHandler handler(path, line, text, diagnostics);
  // The parse stops at `end`, data() + size(): no terminator is needed.
  // NOLINTNEXTLINE(bugprone-suspicious-stringview-data-usage)
  const CountingIterator begin(text.data(), &handler.read);
  const CountingIterator end(text.data() + text.size(), &handler.read);
  Json::sax_parse(begin, end, &handler, nlohmann::detail::input_format_t::json, true, false);
  bool event = false;
  if (auto entry = handler.finish(event)) {
    (event ? out.events : out.facts).push_back(std::move(*entry));
  }
}

}  // namespace scenekb::rules::internal

namespace scenekb::rules {

// The object is laid out here (a fixed key order and spacing, the form the docs show); every
// value is written by nlohmann/json: strings escaped as JSON wants, doubles in the shortest
// form that reads back to the same bits and always with a '.' or an exponent. A symbol that
// is not UTF-8 (only the C++ API can make one) has its bad bytes replaced by U+FFFD.
std::string to_json_line(const engine::Engine& engine, engine::AtomView atom) {
  auto text = [](const internal::Json& j) {
    return j.dump(-1, ' ', false, internal::Json::error_handler_t::replace);
  };
  std::string out = "{\"pred\": " + text(engine.predicate_name(atom.predicate)) + ", \"args\": [";
  for (std::size_t i = 0; i < atom.args.size(); ++i) {
    const engine::Term& t = atom.args[i];
    if (i > 0) out += ", ";
    if (t.is_symbol()) {
      out += text(engine.symbols().name(t.as_symbol()));
    } else if (t.is_int()) {
      out += text(t.as_int());
    } else {
      out += text(t.as_float());
    }
  }
  return out + "]}";
}

}  // namespace scenekb::rules
