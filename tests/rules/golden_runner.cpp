// Runs one golden case of the rule language: `scenekb <cmd>` in the case's directory, in
// process, and compares exit status, stdout and stderr with the case's `expected` file.
//
//   golden_runner CASE_DIR
//
// CASE_DIR holds `cmd` (the arguments, one line, 'single quotes' group words), the files it
// names, and `expected`. With SCENEKB_UPDATE_GOLDEN=1 the runner writes `expected` instead of
// comparing; a person then reads the result before committing it.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "command_words.h"

namespace {

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: golden_runner CASE_DIR\n";
    return 2;
  }
  const std::filesystem::path dir = std::filesystem::absolute(argv[1]);
  if (!std::filesystem::exists(dir / "cmd")) {
    std::cerr << dir.string() << ": no 'cmd' file\n";
    return 2;
  }
  const std::vector<std::string> args = scenekb::testing::command_words(read(dir / "cmd"));
  std::filesystem::current_path(dir);  // diagnostics then name files as the case does
  std::ostringstream out;
  std::ostringstream err;
  const int status = scenekb::cli::run(args, out, err);
  const std::string actual =
      "exit " + std::to_string(status) + "\n--- stdout\n" + out.str() + "--- stderr\n" + err.str();
  const char* update = std::getenv("SCENEKB_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    std::ofstream(dir / "expected", std::ios::binary) << actual;
    std::cout << actual;
    return 0;
  }
  const std::string expected = read(dir / "expected");
  if (actual == expected) return 0;
  std::cerr << "golden case " << dir.filename().string() << " differs.\n=== expected\n"
            << expected << "=== actual\n"
            << actual;
  return 1;
}
