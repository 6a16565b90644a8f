#include <iostream>

#include "nav/cli/nav_bench.hpp"

#if defined(__SANITIZE_ADDRESS__)
// Fontconfig (through Cairo's text in the scaling plots) keeps its caches until the process
// ends, by design; LeakSanitizer would report them (nav::render does the same for nav-render).
extern "C" const char* __lsan_default_suppressions() { return "leak:libfontconfig.so\n"; }
#endif

int main(int argc, char** argv) {
  return nav::cli::nav_bench_main(argc, argv, std::cout, std::cerr);
}
