// scenekb: check, evaluate and explain rule files from the command line.
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return scenekb::cli::run(args, std::cout, std::cerr);
}
