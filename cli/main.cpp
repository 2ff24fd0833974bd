// scenekb: check, evaluate and explain rule files from the command line.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  int status = scenekb::cli::run(args, std::cout, std::cerr, nullptr, &std::cin);
  // What run() wrote may still sit in stdio's buffer: a full disk or a closed stdout shows
  // only now, and must not end in exit status 0.
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout) != 0) {
    const int error = errno;
    if (status == 0) {
      std::cerr << "scenekb: error: cannot write the output"
                << (error != 0 ? std::string(": ") + std::strerror(error) : std::string()) << "\n";
      status = 1;
    }
  }
  return status;
}
