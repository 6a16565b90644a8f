#include <iostream>

#include "nav/cli/nav_render.hpp"

int main(int argc, char** argv) {
  return nav::cli::nav_render_main(argc, argv, std::cout, std::cerr);
}
