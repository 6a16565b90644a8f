#include "nav/planning/nav_function.hpp"
#include "nav/geometry/box.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

namespace nav::planning {

using geometry::Polygon;
using geometry::Vec2;

namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();
// Cells this far beyond the nearest free cell centre start at their exact straight distance to
// the goal: the point source is where the finite-difference scheme errs most.
constexpr double kSeedCells = 6.0;

// Squared distance from p to a convex ccw polygon, 0 inside.
double distance2_to_convex(std::span<const Vec2> poly, Vec2 p) {
  const std::size_t n = poly.size();
  bool inside = true;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % n], e = b - a, ap = p - a;
    const double c = cross(e, ap);
    if (c < 0) inside = false;
    const double len2 = norm2(e);
    const double t = len2 > 0 ? std::clamp(dot(ap, e) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, norm2(ap - e * t));
  }
  return inside ? 0.0 : best;
}

// The x interval [x0, x1] of the row y within distance r of the segment ab (a capsule, convex):
// the union of the rows of its two end discs and of its band.
bool capsule_row(Vec2 a, Vec2 b, double r, double y, double& x0, double& x1) {
  x0 = std::numeric_limits<double>::infinity();
  x1 = -x0;
  for (const Vec2 c : {a, b}) {
    const double dy = y - c.y;
    if (dy * dy <= r * r) {
      const double half = std::sqrt(r * r - dy * dy);
      x0 = std::min(x0, c.x - half);
      x1 = std::max(x1, c.x + half);
    }
  }
  const double len = distance(a, b);
  if (len > 0) {
    // Along the segment s = ux X + uy dy in [0, len], across it c = ux dy - uy X in [-r, r],
    // with X = x - a.x: each a linear constraint on X.
    const Vec2 u = (b - a) / len;
    const double dy = y - a.y;
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    const auto constrain = [&](double alpha, double beta, double from, double to) {
      if (std::abs(alpha) < 1e-12) {
        if (beta < from || beta > to) hi = -std::numeric_limits<double>::infinity();
        return;
      }
      double p = (from - beta) / alpha, q = (to - beta) / alpha;
      if (p > q) std::swap(p, q);
      lo = std::max(lo, p);
      hi = std::min(hi, q);
    };
    constrain(u.x, u.y * dy, 0.0, len);
    constrain(-u.y, u.x * dy, -r, r);
    if (lo <= hi) {
      x0 = std::min(x0, a.x + lo);
      x1 = std::max(x1, a.x + hi);
    }
  }
  return x0 <= x1;
}

// Cell index range [lo, hi] whose centres may lie in [x0, x1] (clamped to [0, n-1]).
std::pair<int, int> cell_range(double x0, double x1, double origin, double h, int n) {
  const int lo = std::max(0, static_cast<int>(std::floor((x0 - origin) / h - 0.5)));
  const int hi = std::min(n - 1, static_cast<int>(std::ceil((x1 - origin) / h - 0.5)));
  return {lo, hi};
}

// The upwind value along one axis: the smaller neighbour, with the second-order one-sided
// difference (3T - 4T1 + T2) / 2h where the cell beyond it is known and not larger.
inline void axis_term(const float* t, std::size_t i, std::size_t stride, float& value,
                      float& weight) {
  const float lo = t[i - stride], hi = t[i + stride];
  const bool low_side = lo <= hi;
  const float t1 = low_side ? lo : hi;
  const float t2 = low_side ? t[i - 2 * stride] : t[i + 2 * stride];
  if (t2 <= t1 && t1 < std::numeric_limits<float>::max()) {
    value = (4 * t1 - t2) / 3;
    weight = 2.25f;
  } else {
    value = t1;
    weight = 1.0f;
  }
}

// Solves wx (T - vx)^2 + wy (T - vy)^2 = h^2 (the upwind eikonal equation) for T above both
// values, falling back to the one-axis solution where the other axis is not upwind.
inline float update(const float* t, std::size_t i, std::size_t pw, float h, float h2) {
  float vx, wx, vy, wy;
  axis_term(t, i, 1, vx, wx);
  axis_term(t, i, pw, vy, wy);
  if (vx > vy) {
    std::swap(vx, vy);
    std::swap(wx, wy);
  }
  const float one_axis = vx + h / std::sqrt(wx);
  if (!(one_axis > vy)) return one_axis;  // also when vy is +inf
  const float sw = wx + wy;
  const float disc = sw * h2 - wx * wy * (vx - vy) * (vx - vy);
  if (disc < 0) return one_axis;
  return (wx * vx + wy * vy + std::sqrt(disc)) / sw;
}

// A zero-initialised-on-demand array for the march's per-cell state. Grids at 1 mm are tens of
// megabytes: with 4 KiB pages, faulting them in cost as much as the march itself, so the memory
// is 2 MiB aligned and the kernel is asked for transparent huge pages.
template <class T>
class LargeArray {
 public:
  LargeArray(std::size_t n, T value) : n_(n) {
    if (n == 0) return;
    constexpr std::size_t kHuge = std::size_t{2} << 20;
    const std::size_t bytes = (n * sizeof(T) + kHuge - 1) / kHuge * kHuge;
    void* p = nullptr;
    if (::posix_memalign(&p, kHuge, bytes) != 0) throw std::bad_alloc();
    ::madvise(p, bytes, MADV_HUGEPAGE);  // a hint: fine when refused
    data_ = static_cast<T*>(p);
    std::fill_n(data_, n, value);
  }
  ~LargeArray() { std::free(data_); }
  LargeArray(const LargeArray&) = delete;
  LargeArray& operator=(const LargeArray&) = delete;
  T& operator[](std::size_t i) { return data_[i]; }
  const T& operator[](std::size_t i) const { return data_[i]; }
  T* data() { return data_; }
  bool empty() const { return n_ == 0; }

 private:
  T* data_ = nullptr;
  std::size_t n_ = 0;
};

}  // namespace

FreeMask make_free_mask(double table_width_mm, double table_height_mm,
                        std::span<const Polygon> pieces, double clearance_mm,
                        double resolution_mm) {
  FreeMask m;
  m.origin_mm = {0.0, 0.0};
  m.resolution_mm = resolution_mm;
  m.clearance_mm = clearance_mm;
  m.width = std::max(1, static_cast<int>(std::ceil(table_width_mm / resolution_mm - 1e-9)));
  m.height = std::max(1, static_cast<int>(std::ceil(table_height_mm / resolution_mm - 1e-9)));
  m.free.assign(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height), 1);
  const double h = resolution_mm, c2 = clearance_mm * clearance_mm;
  for (const Polygon& piece : pieces) {
    const geometry::Box box = geometry::bounding_box(piece).inflated(clearance_mm);
    const auto [ix0, ix1] = cell_range(box.min.x, box.max.x, m.origin_mm.x, h, m.width);
    const auto [iy0, iy1] = cell_range(box.min.y, box.max.y, m.origin_mm.y, h, m.height);
    for (int iy = iy0; iy <= iy1; ++iy) {
      // The blocked cells of a row form one run (the expanded piece is convex): find its ends.
      int lo = ix0;
      while (lo <= ix1 && distance2_to_convex(piece, m.center(lo, iy)) > c2) ++lo;
      if (lo > ix1) continue;
      int hi = ix1;
      while (hi > lo && distance2_to_convex(piece, m.center(hi, iy)) > c2) --hi;
      std::fill_n(m.free.begin() + static_cast<std::ptrdiff_t>(iy) * m.width + lo, hi - lo + 1,
                  std::uint8_t{0});
    }
  }
  return m;
}

map::NavGrid compute_nav_function(const FreeMask& mask, Vec2 goal,
                                  const NavFunctionOptions& options) {
  const int w = mask.width, hgt = mask.height;
  // Two blocked cells of padding on every side (the second-order stencil reaches two cells):
  // no bounds checks.
  const int pw = w + 4;
  const std::size_t cells = static_cast<std::size_t>(pw) * static_cast<std::size_t>(hgt + 4);
  const auto h = static_cast<float>(mask.resolution_mm);
  // Seeds keep their exact values: from `blocked` on, no update touches a cell.
  enum : std::uint8_t {
    far = 0,
    queued = 1,
    done = 2,
    blocked = 3,
    seed_queued = 4,
    seed_done = 5
  };
  LargeArray<float> t(cells, kInfF);
  LargeArray<std::uint8_t> state(cells, blocked);
  const auto padded = [pw](int ix, int iy) {
    return static_cast<std::size_t>(iy + 2) * static_cast<std::size_t>(pw) +
           static_cast<std::size_t>(ix + 2);
  };

  LargeArray<std::uint8_t> corridor(
      options.corridor_mm > 0.0 ? static_cast<std::size_t>(w) * static_cast<std::size_t>(hgt) : 0,
      0);
  if (options.corridor_mm > 0.0) {
    const double half = options.corridor_mm / 2;
    for (const auto& path : options.corridor_paths) {
      for (std::size_t k = 0; k + 1 < path.size() || (path.size() == 1 && k == 0); ++k) {
        const Vec2 a = path[k], b = path.size() == 1 ? path[k] : path[k + 1];
        const auto [ix0, ix1] = cell_range(std::min(a.x, b.x) - half, std::max(a.x, b.x) + half,
                                           mask.origin_mm.x, mask.resolution_mm, w);
        const auto [iy0, iy1] = cell_range(std::min(a.y, b.y) - half, std::max(a.y, b.y) + half,
                                           mask.origin_mm.y, mask.resolution_mm, hgt);
        for (int iy = iy0; iy <= iy1; ++iy) {
          double x0 = 0, x1 = 0;
          if (!capsule_row(a, b, half, mask.center(0, iy).y, x0, x1)) continue;
          // Cells whose centre lies in [x0, x1].
          const int c0 = std::max(
              ix0, static_cast<int>(std::ceil((x0 - mask.origin_mm.x) / mask.resolution_mm - 0.5)));
          const int c1 = std::min(
              ix1,
              static_cast<int>(std::floor((x1 - mask.origin_mm.x) / mask.resolution_mm - 0.5)));
          if (c1 < c0) continue;
          std::fill_n(corridor.data() + static_cast<std::ptrdiff_t>(iy) * w + c0, c1 - c0 + 1,
                      std::uint8_t{1});
        }
      }
    }
  }
  std::size_t free_cells = 0;
  for (int iy = 0; iy < hgt; ++iy) {
    const std::size_t row = static_cast<std::size_t>(iy) * static_cast<std::size_t>(w);
    for (int ix = 0; ix < w; ++ix) {
      const bool ok = mask.free[row + static_cast<std::size_t>(ix)] != 0 &&
                      (corridor.empty() || corridor[row + static_cast<std::size_t>(ix)] != 0);
      if (ok) {
        state[padded(ix, iy)] = far;
        ++free_cells;
      }
    }
  }

  // Ring of buckets half a cell wide: an update is at most one cell more than the value it comes
  // from, so every push lands within three buckets of the one being drained.
  constexpr std::size_t kBuckets = 8;
  const double bucket_mm = mask.resolution_mm / 2;
  std::array<std::vector<std::uint32_t>, kBuckets> buckets;
  std::size_t pending = 0;
  std::uint64_t current = 0;
  const auto push = [&](std::size_t idx, float value) {
    const auto b = std::max(current, static_cast<std::uint64_t>(value / bucket_mm));
    buckets[b % kBuckets].push_back(static_cast<std::uint32_t>(idx));
    ++pending;
  };

  // True when the straight line from c to target crosses no blocked cell (sampled at a quarter
  // cell), ignoring the part within exempt_mm of the target.
  const auto sees = [&](Vec2 c, Vec2 target, double exempt_mm) {
    const double len = distance(c, target);
    const int steps = static_cast<int>(std::ceil(4 * len / mask.resolution_mm));
    for (int k = 1; k < steps; ++k) {
      const Vec2 p = c + (target - c) * (static_cast<double>(k) / steps);
      if (distance(p, target) < exempt_mm) break;
      const int ix = static_cast<int>(std::floor((p.x - mask.origin_mm.x) / mask.resolution_mm));
      const int iy = static_cast<int>(std::floor((p.y - mask.origin_mm.y) / mask.resolution_mm));
      if (ix < 0 || iy < 0 || ix >= w || iy >= hgt || state[padded(ix, iy)] == blocked) {
        return false;
      }
    }
    return true;
  };

  // Seeds: the free cells within two cells of the nearest free cell centre to the goal, at their
  // straight distance (exact near the source, where first-order FMM is least accurate).
  const double gx = (goal.x - mask.origin_mm.x) / mask.resolution_mm - 0.5;
  const double gy = (goal.y - mask.origin_mm.y) / mask.resolution_mm - 0.5;
  const int cx = static_cast<int>(std::lround(gx)), cy = static_cast<int>(std::lround(gy));
  double nearest_mm = std::numeric_limits<double>::infinity();
  const int max_ring = std::max(w, hgt) + std::abs(cx) + std::abs(cy);
  for (int ring = 0; ring <= max_ring; ++ring) {
    // Every cell of this ring is at least (ring - 1) cells from the goal.
    if (std::isfinite(nearest_mm) &&
        (ring - 1) * mask.resolution_mm > nearest_mm + kSeedCells * mask.resolution_mm) {
      break;
    }
    for (int iy = cy - ring; iy <= cy + ring; ++iy) {
      if (iy < 0 || iy >= hgt) continue;
      const int step = (iy == cy - ring || iy == cy + ring) ? 1 : 2 * ring;
      for (int ix = cx - ring; ix <= cx + ring; ix += std::max(step, 1)) {
        if (ix < 0 || ix >= w || state[padded(ix, iy)] != far) continue;
        nearest_mm = std::min(nearest_mm, distance(mask.center(ix, iy), goal));
      }
    }
  }
  if (std::isfinite(nearest_mm)) {
    const double reach = nearest_mm + kSeedCells * mask.resolution_mm;
    // A seed must see the goal: no blocked cell on the way, except round a goal that is itself
    // in a blocked cell.
    const auto sees_goal = [&](Vec2 c) { return sees(c, goal, nearest_mm); };

    const auto [ix0, ix1] =
        cell_range(goal.x - reach, goal.x + reach, mask.origin_mm.x, mask.resolution_mm, w);
    const auto [iy0, iy1] =
        cell_range(goal.y - reach, goal.y + reach, mask.origin_mm.y, mask.resolution_mm, hgt);
    double lowest = std::numeric_limits<double>::infinity();
    std::vector<std::size_t> seeds;
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const double d = distance(mask.center(ix, iy), goal);
        if (state[padded(ix, iy)] == far && d <= reach) {
          if (sees_goal(mask.center(ix, iy))) {
            seeds.push_back(padded(ix, iy));
            lowest = std::min(lowest, d);
          }
        }
      }
    }
    current = static_cast<std::uint64_t>(lowest / bucket_mm);
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const std::size_t idx = padded(ix, iy);
        if (std::find(seeds.begin(), seeds.end(), idx) == seeds.end()) continue;
        t[idx] = static_cast<float>(distance(mask.center(ix, iy), goal));
        state[idx] = seed_queued;
        push(idx, t[idx]);
      }
    }
  }

  // Secondary sources, queued when the front reaches their value (the bucket ring only holds
  // values close to the front).
  std::vector<std::pair<float, std::size_t>> secondary;
  for (const KnownDistance& k : options.known) {
    if (!std::isfinite(k.distance_mm)) continue;
    const double reach = kSeedCells * mask.resolution_mm;
    const auto [ix0, ix1] =
        cell_range(k.point.x - reach, k.point.x + reach, mask.origin_mm.x, mask.resolution_mm, w);
    const auto [iy0, iy1] =
        cell_range(k.point.y - reach, k.point.y + reach, mask.origin_mm.y, mask.resolution_mm, hgt);
    for (int iy = iy0; iy <= iy1; ++iy) {
      for (int ix = ix0; ix <= ix1; ++ix) {
        const std::size_t idx = padded(ix, iy);
        const Vec2 c = mask.center(ix, iy);
        if (state[idx] != far || distance(c, k.point) > reach ||
            !sees(c, k.point, mask.resolution_mm))
          continue;
        secondary.emplace_back(static_cast<float>(k.distance_mm + distance(c, k.point)), idx);
      }
    }
  }
  std::sort(secondary.begin(), secondary.end());
  std::size_t next_secondary = 0;
  const auto inject = [&] {
    while (next_secondary < secondary.size() &&
           static_cast<std::uint64_t>(secondary[next_secondary].first / bucket_mm) <= current + 1) {
      const auto [value, idx] = secondary[next_secondary++];
      if (state[idx] == far || ((state[idx] == queued || state[idx] == done) && value < t[idx])) {
        t[idx] = value;
        state[idx] = queued;
        push(idx, value);
      }
    }
  };

  const float h2 = h * h;
  const float min_gain = 1e-4f * h;  // float round-off must not re-queue cells forever
  std::size_t finished = 0;
  const std::array<std::ptrdiff_t, 4> offsets = {-1, 1, -static_cast<std::ptrdiff_t>(pw),
                                                 static_cast<std::ptrdiff_t>(pw)};
  while (pending > 0 || next_secondary < secondary.size()) {
    if (pending == 0) {
      current = std::max(current,
                         static_cast<std::uint64_t>(secondary[next_secondary].first / bucket_mm));
    }
    inject();
    std::vector<std::uint32_t>& bucket = buckets[current % kBuckets];
    for (std::size_t k = 0; k < bucket.size(); ++k) {
      --pending;
      const std::size_t idx = bucket[k];
      if (state[idx] == queued) {
        state[idx] = done;
      } else if (state[idx] == seed_queued) {
        state[idx] = seed_done;
      } else {
        continue;  // a stale entry of a cell queued again
      }
      ++finished;
      if (options.progress && (finished & 0xffff) == 0) {
        options.progress(static_cast<double>(finished) / static_cast<double>(free_cells));
      }
      const float ti = t[idx];
      for (const std::ptrdiff_t off : offsets) {
        const std::size_t nb = static_cast<std::size_t>(static_cast<std::ptrdiff_t>(idx) + off);
        if (state[nb] >= blocked || t[nb] <= ti) continue;
        const float value = update(t.data(), nb, static_cast<std::size_t>(pw), h, h2);
        if (value < t[nb] - min_gain) {
          t[nb] = value;
          state[nb] = queued;
          push(nb, value);
        }
      }
    }
    bucket.clear();
    ++current;
  }
  if (options.progress) options.progress(1.0);

  map::NavGrid grid;
  grid.origin_mm = mask.origin_mm;
  grid.resolution_mm = mask.resolution_mm;
  grid.width = w;
  grid.height = hgt;
  grid.clearance_mm = mask.clearance_mm;
  grid.corridor_mm = options.corridor_mm;
  grid.values.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(hgt));
  for (int iy = 0; iy < hgt; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      const std::size_t idx = padded(ix, iy);
      grid.values[static_cast<std::size_t>(iy) * static_cast<std::size_t>(w) +
                  static_cast<std::size_t>(ix)] =
          (state[idx] == done || state[idx] == seed_done) ? t[idx] : kInfF;
    }
  }
  return grid;
}

double nav_value(const map::NavGrid& grid, Vec2 p) {
  const double fx = (p.x - grid.origin_mm.x) / grid.resolution_mm - 0.5;
  const double fy = (p.y - grid.origin_mm.y) / grid.resolution_mm - 0.5;
  if (!(fx > -1.0 && fy > -1.0 && fx < grid.width && fy < grid.height)) {
    return std::numeric_limits<double>::infinity();
  }
  const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  const double tx = fx - ix, ty = fy - iy;
  double sum = 0.0, weight = 0.0;
  for (int dy = 0; dy <= 1; ++dy) {
    for (int dx = 0; dx <= 1; ++dx) {
      const int x = ix + dx, y = iy + dy;
      if (x < 0 || y < 0 || x >= grid.width || y >= grid.height) continue;
      const double v = grid.at(x, y);
      const double wgt = (dx ? tx : 1 - tx) * (dy ? ty : 1 - ty);
      if (!std::isfinite(v) || wgt <= 0.0) continue;
      sum += wgt * v;
      weight += wgt;
    }
  }
  return weight > 0.0 ? sum / weight : std::numeric_limits<double>::infinity();
}

}  // namespace nav::planning
