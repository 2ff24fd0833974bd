// Runs every example of a Markdown document as a golden test, so the docs cannot drift.
//
//   doc_examples FILE.md [--copy FILE]...
//
// An example is a set of code blocks, each announced by an HTML comment on the line before:
//
//   <!-- example NAME file F -->   the block is file F of example NAME
//   <!-- example NAME run ARGS -->  the block is what `scenekb ARGS` prints (stdout, then
//                                   stderr, then "exit N" if N is not 0), run in NAME's files
//
// `--copy FILE` puts a copy of FILE into every example's directory (docs/extending.md's
// examples include rules/tabletop.yaml as `include: tabletop.yaml`).
//
// Every ```yaml and ```json block must belong to an example: a block nobody runs could drift.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "command_words.h"

namespace {

struct Step {
  bool run = false;    // else: a file
  std::string target;  // file name, or the arguments
  std::string text;
  int line = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> copies;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (std::string(argv[i]) != "--copy") argc = 0;
    copies.emplace_back(argv[i + 1]);
  }
  if (argc < 2 || argc % 2 != 0) {
    std::cerr << "usage: doc_examples FILE.md [--copy FILE]...\n";
    return 2;
  }
  const std::string doc = argv[1];
  std::ifstream in(doc);
  if (!in) {
    std::cerr << doc << ": cannot read\n";
    return 2;
  }
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);

  std::map<std::string, std::vector<Step>> examples;
  std::vector<std::string> order;
  int failures = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (!l.starts_with("```") || l == "```") continue;
    const std::string lang = l.substr(3);
    std::string marker = i > 0 ? lines[i - 1] : "";
    std::size_t end = i + 1;
    std::string text;
    while (end < lines.size() && lines[end] != "```") text += lines[end++] + "\n";
    const int line = static_cast<int>(i + 1);
    i = end;
    if (!marker.starts_with("<!-- example ") || !marker.ends_with(" -->")) {
      if (lang == "yaml" || lang == "json") {
        std::cerr << doc << ":" << line << ": a ```" << lang
                  << " block that is not part of an example (<!-- example NAME file F -->)\n";
        ++failures;
      }
      continue;
    }
    std::istringstream m(marker.substr(13, marker.size() - 13 - 4));
    std::string name;
    std::string kind;
    m >> name >> kind;
    std::string rest;
    std::getline(m, rest);
    if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
    if ((kind != "file" && kind != "run") || rest.empty()) {
      std::cerr << doc << ":" << line - 1 << ": expected <!-- example NAME file F --> or "
                << "<!-- example NAME run ARGS -->\n";
      ++failures;
      continue;
    }
    if (examples.count(name) == 0) order.push_back(name);
    examples[name].push_back({kind == "run", rest, text, line});
  }

  const std::filesystem::path root = std::filesystem::temp_directory_path() /
                                     ("scenekb_doc_examples_" + std::to_string(::getpid()));
  std::size_t runs = 0;
  for (const std::string& name : order) {
    const std::filesystem::path dir = root / name;
    std::filesystem::create_directories(dir);
    for (const std::filesystem::path& c : copies) {
      std::filesystem::copy_file(c, dir / c.filename(),
                                 std::filesystem::copy_options::overwrite_existing);
    }
    for (const Step& s : examples[name]) {
      if (!s.run) {
        std::ofstream(dir / s.target) << s.text;
        continue;
      }
      ++runs;
      const auto previous = std::filesystem::current_path();
      std::filesystem::current_path(dir);
      std::ostringstream out;
      std::ostringstream err;
      const int status = scenekb::cli::run(scenekb::testing::command_words(s.target), out, err);
      std::filesystem::current_path(previous);
      std::string actual = out.str() + err.str();
      if (status != 0) actual += "exit " + std::to_string(status) + "\n";
      if (actual != s.text) {
        std::cerr << doc << ":" << s.line << ": example '" << name << "', scenekb " << s.target
                  << "\n=== the document says\n"
                  << s.text << "=== scenekb prints\n"
                  << actual;
        ++failures;
      }
    }
  }
  std::filesystem::remove_all(root);
  std::cout << doc << ": " << order.size() << " examples, " << runs << " runs, " << failures
            << " failures\n";
  return failures == 0 ? 0 : 1;
}
