#include "nav/bench/nf_reference.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace nav::bench {

std::vector<float> dijkstra8_nav_function(const planning::FreeMask& mask, geometry::Vec2 goal) {
  const int w = mask.width, h = mask.height;
  const auto cells = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  std::vector<double> d(cells, std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const auto index = [w](int ix, int iy) {
    return static_cast<std::uint32_t>(iy) * static_cast<std::uint32_t>(w) +
           static_cast<std::uint32_t>(ix);
  };
  const auto seed = [&](int ix, int iy) {
    if (ix < 0 || iy < 0 || ix >= w || iy >= h || !mask.free[index(ix, iy)]) return;
    const double s = distance(mask.center(ix, iy), goal);
    if (s < d[index(ix, iy)]) {
      d[index(ix, iy)] = s;
      open.emplace(s, index(ix, iy));
    }
  };
  const int gx = static_cast<int>(std::floor((goal.x - mask.origin_mm.x) / mask.resolution_mm));
  const int gy = static_cast<int>(std::floor((goal.y - mask.origin_mm.y) / mask.resolution_mm));
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) seed(gx + dx, gy + dy);
  }
  const double straight = mask.resolution_mm, diagonal = mask.resolution_mm * std::sqrt(2.0);
  while (!open.empty()) {
    const auto [du, u] = open.top();
    open.pop();
    if (du > d[u]) continue;
    const int ux = static_cast<int>(u % static_cast<std::uint32_t>(w));
    const int uy = static_cast<int>(u / static_cast<std::uint32_t>(w));
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int vx = ux + dx, vy = uy + dy;
        if ((dx == 0 && dy == 0) || vx < 0 || vy < 0 || vx >= w || vy >= h) continue;
        const std::uint32_t v = index(vx, vy);
        if (!mask.free[v]) continue;
        const double dv = du + (dx != 0 && dy != 0 ? diagonal : straight);
        if (dv < d[v]) {
          d[v] = dv;
          open.emplace(dv, v);
        }
      }
    }
  }
  return {d.begin(), d.end()};
}

}  // namespace nav::bench
