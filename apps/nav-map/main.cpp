#include <iostream>

#include "nav/cli/nav_map.hpp"

int main(int argc, char** argv) { return nav::cli::nav_map_main(argc, argv, std::cout, std::cerr); }
