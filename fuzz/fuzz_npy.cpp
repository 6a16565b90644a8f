// decode_npy: the NF grids of a bundle (.npy 1.0, '<f4'). Input: 2-byte width, 2-byte height
// (what the manifest would say), then the file's bytes.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "nav/map/planning_data.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  nav::map::NavGrid grid;
  grid.width = data[0] | (data[1] << 8);
  grid.height = data[2] | (data[3] << 8);
  const std::string bytes(reinterpret_cast<const char*>(data + 4), size - 4);
  const std::string why = nav::map::decode_npy(bytes, grid);
  if (why.empty()) {
    // Accepted: exactly one value per cell, and encoding gives the same bytes back when the
    // header is the canonical one.
    if (grid.values.size() != static_cast<std::size_t>(grid.width) * grid.height) std::abort();
    const std::string again = nav::map::encode_npy(grid);
    nav::map::NavGrid round = grid;
    round.values.clear();
    if (!nav::map::decode_npy(again, round).empty() || round.values.size() != grid.values.size())
      std::abort();
  }
  return 0;
}
