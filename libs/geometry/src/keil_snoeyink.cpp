// Minimum convex decomposition by diagonals: the dynamic programme of Keil & Snoeyink (2002),
// "On the time bound for convex decomposition of simple polygons", with exact predicates and an
// extension for straight angles.
//
// Vertices 0 … n-1 are counter-clockwise and vertex 0 is reflex. For a chord (i, k), i < k, the
// sub-polygon P(i, k) is v_i … v_k closed by the chord. Its state holds the least number of
// diagonals w(i, k) in a convex decomposition of P(i, k), and, over those minimum
// decompositions, the non-dominated "narrow pairs" (a, b): a follows i and b precedes k in the
// piece that contains the chord (the base piece). A larger a is a smaller angle at i, a smaller
// b a smaller angle at k; only reflex ends need narrowness, since any angle a piece takes at a
// convex vertex is convex. Keeping only minimum-weight decompositions loses nothing: leaving the
// base piece unmerged costs one diagonal and gives the narrowest pair there is.
//
// A base piece is built as a fan from its reflex end: from i (type A, b = j, base(i, j) plus the
// triangle i j k) or from k when only k is reflex (type B, a = j, triangle i j k plus base(j, k)).
// Optimal decompositions need no diagonal between two convex vertices (removing it leaves a
// convex piece), so only chords with a reflex end carry states and the split vertex j is reflex
// or a neighbour of the convex end.
//
// Straight angles. A piece may have a 180° angle at a vertex: at an input vertex that is
// collinear with its neighbours, or at a reflex vertex whose diagonal continues one of its edges.
// A fan chord then runs along the piece's boundary through that vertex and is no diagonal at all.
// Two chord classes beyond proper diagonals keep those pieces reachable:
//   straight: the chord passes only through vertices strictly between i and k, in order; P(i, k)
//     is a chain of lobes P(i, m1), P(m1, m2), … and its "base piece" is the degenerate chain
//     i m1 … k, which must be merged (angle 180° at every m).
//   touch: the chord passes only through vertices outside i … k; P(i, k) is a proper polygon,
//     but the far side of the chord is exterior near those vertices, so the base piece must take
//     them in: type A appends k on the chord (a degenerate triangle, angle 180° at k).
// Every convexity decision is an exact orientation test, so a piece is never non-convex; chords
// are exact too, so pieces never overlap.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "decompose_internal.hpp"
#include "nav/core/error.hpp"

namespace nav::geometry::detail {
namespace {

enum class Chord : std::uint8_t { none = 0, edge, proper, straight, touch };
enum class Kind : std::uint8_t { a_type = 0, b_type = 1, chain = 2 };

constexpr int kInfinite = std::numeric_limits<int>::max() / 4;

struct Entry {
  int a;    // vertex after i in the base piece
  int b;    // vertex before k in the base piece
  int j;    // split vertex (unused by chains)
  int sub;  // entry of the merged sub-state, -1 when that sub-polygon stands alone
  Kind kind;
};

struct State {
  int weight = kInfinite;
  std::vector<Entry> entries;
};

class KeilSnoeyink {
 public:
  explicit KeilSnoeyink(std::span<const Vec2> ccw) : v_(ccw), n_(static_cast<int>(ccw.size())) {}

  std::vector<std::vector<int>> run() {
    reflex_.resize(n_);
    for (int m = 0; m < n_; ++m) reflex_[m] = orient(prev(m), m, next(m)) < 0;
    classify_all();
    for (const auto& [i, k] : by_gap_) solve(i, k);
    return recover();
  }

 private:
  int prev(int m) const { return m == 0 ? n_ - 1 : m - 1; }
  int next(int m) const { return m == n_ - 1 ? 0 : m + 1; }
  int orient(int a, int b, int c) const { return orient_sign(v_[a], v_[b], v_[c]); }
  std::size_t id(int i, int k) const { return static_cast<std::size_t>(i) * n_ + k; }
  State& state(int i, int k) { return states_[id(i, k)]; }
  bool adjacent(int u, int w) const {
    return w - u == 1 || u - w == 1 || (u == 0 && w == n_ - 1) || (w == 0 && u == n_ - 1);
  }
  Chord chord(int i, int k) const { return k - i == 1 ? Chord::edge : chords_[id(i, k)]; }

  // Direction u→w against the interior angle at u: closed (rays along the edges count) or open.
  bool in_cone(int u, int w, bool closed) const {
    const int p = prev(u), q = next(u);
    if (!reflex_[u]) {
      const int s1 = orient(u, q, w), s2 = orient(u, w, p);
      return closed ? (s1 >= 0 && s2 >= 0) : (s1 > 0 && s2 > 0);
    }
    const int s1 = orient(u, p, w), s2 = orient(u, w, q);  // the exterior wedge, < 180°
    return closed ? !(s1 > 0 && s2 > 0) : !(s1 >= 0 && s2 >= 0);
  }

  // Classifies the chord (p, q), p < q, q - p >= 2; fills on_ with the vertices on it in order.
  Chord classify(int p, int q) {
    if (!in_cone(p, q, true) || !in_cone(q, p, true)) return Chord::none;
    const Vec2 P = v_[p], Q = v_[q];
    const Vec2 lo{std::min(P.x, Q.x), std::min(P.y, Q.y)},
        hi{std::max(P.x, Q.x), std::max(P.y, Q.y)};
    ++stamp_;
    const auto side = [&](int m) {  // orientation of vertex m against the line PQ, cached
      if (stamp_of_[m] != stamp_) {
        stamp_of_[m] = stamp_;
        side_[m] = static_cast<std::int8_t>((m == p || m == q) ? 0 : orient_sign(P, Q, v_[m]));
      }
      return static_cast<int>(side_[m]);
    };
    on_.clear();
    for (int t = 1; t <= n_; ++t) {
      const int m = (p + t) % n_, l = prev(m);
      const Vec2 a = v_[l], b = v_[m];
      // An edge beyond one side of the chord's box can neither cross nor touch the chord.
      if ((a.x < lo.x && b.x < lo.x) || (a.x > hi.x && b.x > hi.x) || (a.y < lo.y && b.y < lo.y) ||
          (a.y > hi.y && b.y > hi.y)) {
        continue;
      }
      const int sa = side(l), sb = side(m);
      if (sa * sb < 0) {  // the edge's ends lie strictly on both sides of the line
        const int s1 = orient(l, m, p), s2 = orient(l, m, q);
        if (s1 * s2 < 0) return Chord::none;
      }
      if (sb == 0 && m != p && m != q && strictly_between_collinear(P, Q, b)) on_.push_back(m);
    }
    if (!on_.empty()) {
      const bool along_x = P.x != Q.x;
      const bool ascending = along_x ? P.x < Q.x : P.y < Q.y;
      std::sort(on_.begin(), on_.end(), [&](int l, int r) {
        const double cl = along_x ? v_[l].x : v_[l].y, cr = along_x ? v_[r].x : v_[r].y;
        return ascending ? cl < cr : cl > cr;
      });
    }
    // Each piece of the chord between consecutive vertices on it is an edge or a diagonal.
    int u = p;
    for (std::size_t s = 0; s <= on_.size(); ++s) {
      const int w = s < on_.size() ? on_[s] : q;
      if (!adjacent(u, w) && !(in_cone(u, w, false) && in_cone(w, u, false))) return Chord::none;
      u = w;
    }
    if (on_.empty()) return Chord::proper;
    bool inside = true, outside = true;
    for (std::size_t s = 0; s < on_.size(); ++s) {
      const int m = on_[s];
      const bool in_range = m > p && m < q;
      inside = inside && in_range && (s == 0 || on_[s - 1] < m);
      outside = outside && !in_range;
    }
    if (inside) return Chord::straight;
    return outside ? Chord::touch : Chord::none;
  }

  void classify_all() {
    chords_.assign(static_cast<std::size_t>(n_) * n_, Chord::none);
    states_.assign(static_cast<std::size_t>(n_) * n_, State{});
    side_.assign(n_, 0);
    stamp_of_.assign(n_, 0);
    forward_.assign(n_, {});
    backward_.assign(n_, {});
    for (int i = 0; i < n_; ++i) {
      for (int k = i + 2; k < n_; ++k) {
        if (!reflex_[i] && !reflex_[k]) continue;
        if (i == 0 && k == n_ - 1) {
          chords_[id(i, k)] = Chord::edge;
          continue;
        }
        const Chord c = classify(i, k);
        chords_[id(i, k)] = c;
        if (c == Chord::straight) chains_[id(i, k)] = on_;
      }
    }
    for (int i = 0; i < n_; ++i) {
      for (int k = i + 1; k < n_; ++k) {
        if (chord(i, k) == Chord::none) continue;
        forward_[i].push_back(k);
        backward_[k].push_back(i);
        if (k - i >= 2) by_gap_.emplace_back(i, k);
      }
    }
    std::stable_sort(by_gap_.begin(), by_gap_.end(),
                     [](auto l, auto r) { return l.second - l.first < r.second - r.first; });
  }

  void solve(int i, int k) {
    if (!reflex_[i] && !reflex_[k]) return;
    const Chord c = chord(i, k);
    if (c == Chord::straight) return solve_chain(i, k);
    if (c != Chord::proper && c != Chord::touch && c != Chord::edge) return;
    // Split vertices j need usable chords (i, j) and (j, k): walk both sorted lists.
    const std::vector<int>& from_i = forward_[i];
    const std::vector<int>& to_k = backward_[k];
    std::size_t s = 0, t = 0;
    while (s < from_i.size() && t < to_k.size()) {
      const int j = from_i[s], other = to_k[t];
      if (j >= k || other <= i) {
        if (j >= k) break;
        ++t;
        continue;
      }
      if (j < other) {
        ++s;
      } else if (other < j) {
        ++t;
      } else {
        if (reflex_[i]) {
          if (reflex_[k] || reflex_[j] || j == k - 1) type_a(i, j, k);
        } else if (reflex_[j] || j == i + 1) {
          type_b(i, j, k);
        }
        ++s;
        ++t;
      }
    }
  }

  // A straight chord: the lobes between consecutive vertices on it stand alone.
  void solve_chain(int i, int k) {
    const std::vector<int>& on = chains_[id(i, k)];
    int weight = 0;
    int u = i;
    for (std::size_t s = 0; s <= on.size(); ++s) {
      const int w = s < on.size() ? on[s] : k;
      if (w - u > 1) {
        if (chord(u, w) != Chord::proper || state(u, w).weight >= kInfinite) return;
        weight += state(u, w).weight + 1;
      }
      u = w;
    }
    insert(i, k, Entry{on.front(), on.back(), -1, -1, Kind::chain}, weight);
  }

  // Base piece of (i, k) = base piece of (i, j) (merged or closed off) + triangle i j k;
  // P(j, k) stands alone behind the piece edge (j, k).
  void type_a(int i, int j, int k) {
    const int turn = orient(i, j, k);
    if (turn < 0) return;
    int weight = 0;
    if (k - j > 1) {
      if (chord(j, k) != Chord::proper || state(j, k).weight >= kInfinite) return;
      weight += state(j, k).weight + 1;
    }
    if (j - i == 1) {
      if (turn > 0) insert(i, k, Entry{j, j, j, -1, Kind::a_type}, weight);
      return;
    }
    const Chord c = chord(i, j);
    const State& sub = state(i, j);
    if (sub.weight >= kInfinite) return;
    if (c == Chord::touch) {
      // Only the degenerate triangle: k lies on the chord, the piece gets a 180° angle at k.
      if (turn != 0 || !strictly_between_collinear(v_[i], v_[j], v_[k])) return;
    } else if (c != Chord::proper && c != Chord::straight) {
      return;
    } else if (turn == 0) {
      return;
    }
    int best = -1;
    for (std::size_t e = 0; e < sub.entries.size(); ++e) {
      const Entry& x = sub.entries[e];
      if (orient(x.b, j, k) < 0 || orient(k, i, x.a) < 0) continue;  // must stay convex at j, i
      if (best < 0 || x.a > sub.entries[best].a) best = static_cast<int>(e);
    }
    if (best >= 0) {
      insert(i, k, Entry{sub.entries[best].a, j, j, best, Kind::a_type}, weight + sub.weight);
    } else if (c == Chord::proper) {
      insert(i, k, Entry{j, j, j, -1, Kind::a_type}, weight + sub.weight + 1);
    }
  }

  // Only k reflex: base piece of (i, k) = triangle i j k + base piece of (j, k); P(i, j) stands
  // alone behind the piece edge (i, j).
  void type_b(int i, int j, int k) {
    if (orient(i, j, k) <= 0) return;
    int weight = 0;
    if (j - i > 1) {
      if (chord(i, j) != Chord::proper || state(i, j).weight >= kInfinite) return;
      weight += state(i, j).weight + 1;
    }
    if (k - j == 1) {
      insert(i, k, Entry{j, j, j, -1, Kind::b_type}, weight);
      return;
    }
    const Chord c = chord(j, k);
    if (c != Chord::proper && c != Chord::straight) return;
    const State& sub = state(j, k);
    if (sub.weight >= kInfinite) return;
    int best = -1;
    for (std::size_t e = 0; e < sub.entries.size(); ++e) {
      const Entry& x = sub.entries[e];
      if (orient(i, j, x.a) < 0 || orient(x.b, k, i) < 0) continue;  // must stay convex at j, k
      if (best < 0 || x.b < sub.entries[best].b) best = static_cast<int>(e);
    }
    if (best >= 0) {
      insert(i, k, Entry{j, sub.entries[best].b, j, best, Kind::b_type}, weight + sub.weight);
    } else if (c == Chord::proper) {
      insert(i, k, Entry{j, j, j, -1, Kind::b_type}, weight + sub.weight + 1);
    }
  }

  // Keeps the minimum weight and, at that weight, the pairs no other pair dominates.
  void insert(int i, int k, const Entry& entry, int weight) {
    State& s = state(i, k);
    if (weight > s.weight) return;
    if (weight < s.weight) {
      s.weight = weight;
      s.entries.clear();
    }
    const bool by_a = reflex_[i], by_b = reflex_[k];
    const auto dominates = [&](const Entry& x, const Entry& y) {
      return (!by_a || x.a >= y.a) && (!by_b || x.b <= y.b);
    };
    for (const Entry& x : s.entries) {
      if (dominates(x, entry)) return;
    }
    std::erase_if(s.entries, [&](const Entry& x) { return dominates(entry, x); });
    s.entries.push_back(entry);
  }

  // Appends the base piece of (i, k) from i up to, not including, k.
  void emit(int i, int k, int index, std::vector<int>& piece,
            std::vector<std::pair<int, int>>& alone) {
    const Entry e = state(i, k).entries[index];
    if (e.kind == Kind::chain) {
      const std::vector<int>& on = chains_[id(i, k)];
      int u = i;
      for (std::size_t s = 0; s <= on.size(); ++s) {
        const int w = s < on.size() ? on[s] : k;
        piece.push_back(u);
        if (w - u > 1) alone.emplace_back(u, w);
        u = w;
      }
      return;
    }
    if (e.kind == Kind::a_type) {
      if (e.sub >= 0) {
        emit(i, e.j, e.sub, piece, alone);
      } else {
        piece.push_back(i);
        if (e.j - i > 1) alone.emplace_back(i, e.j);
      }
      piece.push_back(e.j);
      if (k - e.j > 1) alone.emplace_back(e.j, k);
      return;
    }
    piece.push_back(i);
    if (e.j - i > 1) alone.emplace_back(i, e.j);
    if (e.sub >= 0) {
      emit(e.j, k, e.sub, piece, alone);
    } else {
      piece.push_back(e.j);
      if (k - e.j > 1) alone.emplace_back(e.j, k);
    }
  }

  std::vector<std::vector<int>> recover() {
    if (state(0, n_ - 1).entries.empty()) {
      throw Error("decompose_convex: internal error, no decomposition found");
    }
    std::vector<std::vector<int>> pieces;
    std::vector<std::pair<int, int>> alone{{0, n_ - 1}};
    while (!alone.empty()) {
      const auto [i, k] = alone.back();
      alone.pop_back();
      std::vector<int> piece;
      emit(i, k, 0, piece, alone);
      piece.push_back(k);
      pieces.push_back(std::move(piece));
    }
    return pieces;
  }

  std::span<const Vec2> v_;
  int n_;
  std::vector<bool> reflex_;
  std::vector<Chord> chords_;
  std::vector<State> states_;
  std::unordered_map<std::size_t, std::vector<int>> chains_;
  std::vector<int> on_;
  std::vector<std::int8_t> side_;
  std::vector<unsigned> stamp_of_;
  unsigned stamp_ = 0;
  std::vector<std::vector<int>> forward_;    // forward_[i]: j > i with a usable chord (i, j)
  std::vector<std::vector<int>> backward_;   // backward_[k]: j < k with a usable chord (j, k)
  std::vector<std::pair<int, int>> by_gap_;  // usable chords with a reflex end, by k - i
};

}  // namespace

std::vector<std::vector<int>> keil_snoeyink(std::span<const Vec2> ccw) {
  const int n = static_cast<int>(ccw.size());
  int start = -1;
  for (int m = 0; m < n && start < 0; ++m) {
    if (orient_sign(ccw[(m + n - 1) % n], ccw[m], ccw[(m + 1) % n]) < 0) start = m;
  }
  if (start < 0)
    return {[n] {
      std::vector<int> all(n);
      for (int m = 0; m < n; ++m) all[m] = m;
      return all;
    }()};
  // The programme's root is the edge (n-1, 0), whose end 0 must be reflex.
  std::vector<Vec2> rotated(n);
  for (int t = 0; t < n; ++t) rotated[t] = ccw[(start + t) % n];
  std::vector<std::vector<int>> pieces = KeilSnoeyink(rotated).run();
  for (auto& piece : pieces) {
    for (int& m : piece) m = (m + start) % n;
  }
  return pieces;
}

}  // namespace nav::geometry::detail
