// regrasp: command-line planner (see `regrasp --help`).
#include <iostream>

#include "cli.h"

int main(int argc, char** argv) { return regrasp::cli::run(argc, argv, std::cout, std::cerr); }
