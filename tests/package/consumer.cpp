#include <iostream>

#include "nav/map/load.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const nav::map::Map m = nav::map::load_map_file(argv[1]);
  std::cout << m.name << " " << m.obstacles.size() << "\n";
  return m.obstacles.empty() ? 1 : 0;
}
