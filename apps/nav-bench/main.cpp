#include <iostream>

#include "nav/cli/nav_bench.hpp"

int main(int argc, char** argv) {
  return nav::cli::nav_bench_main(argc, argv, std::cout, std::cerr);
}
