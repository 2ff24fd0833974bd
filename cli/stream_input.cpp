#include "stream_input.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

namespace scenekb::cli {

std::istream* open_stream(const std::string& path, std::size_t max_bytes, std::ifstream& file,
                          std::istream& stdin_stream, std::ostream& err) {
  if (path == "-") return &stdin_stream;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    err << path << ": error: no such file\n";
    return nullptr;
  }
  if (!std::filesystem::is_regular_file(path, ec)) {
    err << path
        << ": error: not a regular file, so not an observation stream (give - to read "
           "standard input)\n";
    return nullptr;
  }
  if (const auto size = std::filesystem::file_size(path, ec); !ec && size > max_bytes) {
    err << path << ": error: " << size << " bytes, more than --max-input-bytes (" << max_bytes
        << ")\n";
    return nullptr;
  }
  file.open(path, std::ios::binary);
  if (!file) {
    err << path << ": error: cannot read the observation stream\n";
    return nullptr;
  }
  return &file;
}

StreamRun feed_stream(
    kb::WorldModel& model, std::istream& in, const kb::StreamOptions& options,
    std::uint64_t max_bytes, std::ostream& err,
    const std::function<bool(int, const kb::Observation&, const engine::ChangeSet&)>& after,
    std::optional<std::size_t> last_line) {
  // Standard input has no size to check first: every byte read counts against the limit.
  kb::StreamReader reader(in, options, max_bytes);
  StreamRun run;
  const auto report = [&](const rules::Diagnostics& problems) {
    for (rules::Diagnostic d : problems.all()) {
      d.message += " (line skipped)";
      err << rules::format(d, {});
      run.skipped = true;
    }
  };
  for (;;) {
    rules::Diagnostics problems;
    std::optional<kb::StreamEntry> entry = reader.next(problems);
    report(problems);
    if (!entry) {
      if (reader.cut_short()) {
        err << rules::format(*reader.cut_short(), {});
        run.cut_short = true;
      }
      return run;
    }
    if (last_line && static_cast<std::size_t>(entry->line) > *last_line) {
      run.stopped = true;
      return run;
    }
    engine::ChangeSet changes;
    try {
      changes = model.observe(entry->observation);
    } catch (const engine::EngineError& e) {
      rules::Diagnostics refused;
      refused.error({options.file, entry->line, 1}, e.detail());
      report(refused);
      continue;
    }
    if (!after(entry->line, entry->observation, changes)) {
      run.stopped = true;
      return run;
    }
  }
}

StreamOutcome observe_stream(kb::WorldModel& model, const std::string& path,
                             std::optional<std::size_t> at, const Limits& limits, Io& io) {
  std::ifstream file;
  std::istream* in = open_stream(path, limits.max_input_bytes, file, io.in, io.err);
  if (in == nullptr) return {1, false};
  kb::StreamOptions options;
  options.file = path == "-" ? "<stdin>" : path;
  bool reached = !at.has_value();
  const StreamRun run = feed_stream(
      model, *in, options, limits.max_input_bytes, io.err,
      [&](int line, const kb::Observation&, const engine::ChangeSet&) {
        reached = reached || static_cast<std::size_t>(line) == *at;
        return true;
      },
      at);
  if (run.cut_short) return {1, false};
  if (in->bad() || (in == &std::cin && std::ferror(stdin) != 0)) {
    io.err << options.file << ": error: reading failed\n";
    return {1, false};
  }
  if (!reached) {
    io.err << options.file << ": error: --at " << *at
           << ": no observation on that line (nothing is shown)\n";
    return {1, false};
  }
  return {run.skipped ? 1 : 0, true};
}

}  // namespace scenekb::cli
