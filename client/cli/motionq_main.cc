// motionq: command-line client of motionq-server. See `motionq --help`.
#include <unistd.h>

#include <iostream>
#include <string>
#include <vector>

#include "client/cli/motionq_cli.h"

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return motionq::cli::RunMotionq(args, std::cout, std::cerr, isatty(STDOUT_FILENO) == 1);
}
