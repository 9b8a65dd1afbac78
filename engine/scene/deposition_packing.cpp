#include "engine/scene/deposition_packing.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "engine/scene/rng.h"

namespace brisance {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kMaxMoves = 64;          // moves per sphere before it is left where it is
constexpr double kBottomMargin = 3.0;  // diameters of floor-ordered bed below the domain
constexpr double kTopMargin = 2.0;     // diameters of complete bed above the domain
constexpr int kMinCells = 5;  // lateral cells per period, so images never repeat in a query

Vec3 unit(Vec3 v) { return (1.0 / norm(v)) * v; }

/// Laterally periodic cell grid that grows upwards. Cells are at least one largest diameter
/// wide, so a sphere's contacts lie in the neighbouring cells.
class Bed {
 public:
  Bed(double period_x, double period_y, double d_max) : cz_(d_max) {
    nx_ = std::max(kMinCells, static_cast<int>(std::floor(period_x / d_max)));
    ny_ = std::max(kMinCells, static_cast<int>(std::floor(period_y / d_max)));
    px_ = std::max(period_x, nx_ * d_max);
    py_ = std::max(period_y, ny_ * d_max);
    cx_ = px_ / nx_;
    cy_ = py_ / ny_;
    col_top_layer_.assign(static_cast<std::size_t>(nx_) * ny_, -1);
    col_top_z_.assign(static_cast<std::size_t>(nx_) * ny_,
                      -std::numeric_limits<double>::infinity());
  }

  double period_x() const { return px_; }
  double period_y() const { return py_; }
  std::size_t size() const { return pos_.size(); }
  Vec3 position(std::size_t k) const { return pos_[k]; }
  double radius(std::size_t k) const { return rad_[k]; }
  double r_max() const { return r_max_; }
  int layer(double z) const { return static_cast<int>(std::floor(z / cz_)); }

  /// Lowest column top: the bed is complete below this height.
  double min_column_top() const { return *std::min_element(col_top_z_.begin(), col_top_z_.end()); }

  void add(Vec3 p, double r) {
    p.x -= px_ * std::floor(p.x / px_);
    p.y -= py_ * std::floor(p.y / py_);
    const int ix = std::clamp(static_cast<int>(p.x / cx_), 0, nx_ - 1);
    const int iy = std::clamp(static_cast<int>(p.y / cy_), 0, ny_ - 1);
    const int iz = std::max(0, layer(p.z));
    while (nz_ <= iz) {
      head_.resize(head_.size() + static_cast<std::size_t>(nx_) * ny_, -1);
      ++nz_;
    }
    const auto id = static_cast<std::int32_t>(pos_.size());
    pos_.push_back(p);
    rad_.push_back(r);
    r_max_ = std::max(r_max_, r);
    const std::size_t cell = (static_cast<std::size_t>(iz) * ny_ + iy) * nx_ + ix;
    next_.push_back(head_[cell]);
    head_[cell] = id;
    const std::size_t col = static_cast<std::size_t>(iy) * nx_ + ix;
    col_top_layer_[col] = std::max(col_top_layer_[col], iz);
    col_top_z_[col] = std::max(col_top_z_[col], p.z);
  }

  /// Calls f(id, image) for every sphere in the cells overlapping [lo, hi]; `image` is the
  /// periodic image of its centre in the query's frame.
  template <class F>
  void for_each_in_box(Vec3 lo, Vec3 hi, F&& f) const {
    const int iz0 = std::max(0, layer(lo.z)), iz1 = std::min(nz_ - 1, layer(hi.z));
    for (int iz = iz1; iz >= iz0; --iz) for_each_in_layer(lo, hi, iz, f);
  }

  template <class F>
  void for_each_in_layer(Vec3 lo, Vec3 hi, int iz, F&& f) const {
    if (iz < 0 || iz >= nz_) return;
    const int ix0 = static_cast<int>(std::floor(lo.x / cx_));
    const int ix1 = std::min(static_cast<int>(std::floor(hi.x / cx_)), ix0 + nx_ - 1);
    const int iy0 = static_cast<int>(std::floor(lo.y / cy_));
    const int iy1 = std::min(static_cast<int>(std::floor(hi.y / cy_)), iy0 + ny_ - 1);
    for (int iy = iy0; iy <= iy1; ++iy) {
      const int wy = ((iy % ny_) + ny_) % ny_;
      const double sy = static_cast<double>((iy - wy) / ny_) * py_;
      for (int ix = ix0; ix <= ix1; ++ix) {
        const int wx = ((ix % nx_) + nx_) % nx_;
        const double sx = static_cast<double>((ix - wx) / nx_) * px_;
        const std::size_t cell = (static_cast<std::size_t>(iz) * ny_ + wy) * nx_ + wx;
        for (std::int32_t k = head_[cell]; k >= 0; k = next_[k]) {
          const Vec3 p = pos_[k];
          f(k, Vec3{p.x + sx, p.y + sy, p.z});
        }
      }
    }
  }

  /// Highest occupied layer among the columns overlapping [lo.x, hi.x] × [lo.y, hi.y].
  int top_layer(Vec3 lo, Vec3 hi) const {
    int top = -1;
    const int ix0 = static_cast<int>(std::floor(lo.x / cx_));
    const int ix1 = std::min(static_cast<int>(std::floor(hi.x / cx_)), ix0 + nx_ - 1);
    const int iy0 = static_cast<int>(std::floor(lo.y / cy_));
    const int iy1 = std::min(static_cast<int>(std::floor(hi.y / cy_)), iy0 + ny_ - 1);
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) {
        const int wx = ((ix % nx_) + nx_) % nx_, wy = ((iy % ny_) + ny_) % ny_;
        top = std::max(top, col_top_layer_[static_cast<std::size_t>(wy) * nx_ + wx]);
      }
    return top;
  }

 private:
  double px_, py_, cx_, cy_, cz_;
  int nx_, ny_, nz_ = 0;
  double r_max_ = 0;
  std::vector<std::int32_t> head_, next_;
  std::vector<Vec3> pos_;
  std::vector<double> rad_;
  std::vector<int> col_top_layer_;
  std::vector<double> col_top_z_;
};

/// A support of the moving sphere: a bed sphere, by id and the image of its centre.
struct Support {
  std::int32_t id;
  Vec3 centre;
  double sigma;  ///< contact distance r + r_support
};

/// Circular arc P(s) = c + rho (cos s · a + sin s · b), s in [0, s_end]; a ⊥ b, both unit.
struct Arc {
  Vec3 c, a, b;
  double rho, s_end;
  Vec3 at(double s) const { return c + rho * (std::cos(s) * a + std::sin(s) * b); }
};

struct Hit {
  double s;
  std::int32_t id = -1;  ///< -1: floor or nothing
  bool floor = false;
  Vec3 centre{};
  double sigma = 0;
};

/// Entry parameter of the path into the region p cos s + q sin s > k, or +inf if none within
/// [0, s_end]. The region is one interval of width 2·acos(k/m) on the circle; touching it at
/// s = 0 is an entry if the path moves inwards (q > 0), else the path is leaving it and comes
/// back after going round the rest of the circle (this matters when the interval is wider
/// than a half circle: a sphere near the circle's centre).
double entry(double p, double q, double k, double tol_k, double s_end) {
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const double m2 = p * p + q * q;
  if (k > 0 && m2 <= k * k) return kNever;
  const double m = std::sqrt(m2);
  if (m <= k) return kNever;
  const double delta = std::acos(std::min(1.0, k / m));
  if (p >= k - tol_k) {
    if (q > 0) return 0.0;
    const double back = kTwoPi - 2.0 * delta;
    return back <= s_end ? back : kNever;
  }
  double s = std::atan2(q, p) - delta;
  s -= kTwoPi * std::floor(s / kTwoPi);
  return s <= s_end ? s : kNever;
}

/// Where a drop looked: each vertical fall and each arc it rolled along, up to where it stopped.
/// A bed sphere that lies farther than the contact distance from every piece was never hit, so a
/// drop computed without it comes to rest in the same place as one computed with it.
struct Trace {
  struct Piece {
    bool fall;
    Vec3 c, a, b;   ///< arc: centre and axes; fall: c = (x, y, landing z), a.z = start z
    double rho = 0, s_end = 0;
  };
  std::vector<Piece> pieces;
  double r = 0;
  Vec3 lo, hi;  ///< a box around every piece's centre path

  void clear(double radius) {
    pieces.clear();
    r = radius;
    constexpr double inf = std::numeric_limits<double>::infinity();
    lo = {inf, inf, inf};
    hi = {-inf, -inf, -inf};
  }
  void add(const Piece& k) {
    pieces.push_back(k);
    // A fall runs down its vertical line; an arc stays within rho of its centre.
    const Vec3 a = k.fall ? k.c : k.c - Vec3{k.rho, k.rho, k.rho};
    const Vec3 b = k.fall ? Vec3{k.c.x, k.c.y, k.a.z} : k.c + Vec3{k.rho, k.rho, k.rho};
    lo = {std::min(lo.x, a.x), std::min(lo.y, a.y), std::min(lo.z, a.z)};
    hi = {std::max(hi.x, b.x), std::max(hi.y, b.y), std::max(hi.z, b.z)};
  }

  /// True if a sphere at q of radius rq (any lateral image, periods px, py) comes within
  /// contact distance of the path (with a margin, so a doubt counts as a touch). The box test
  /// first: most drops of a batch fall far from each other.
  bool touches(Vec3 q0, double rq, double px, double py) const {
    const double sigma = (r + rq) * (1 + 1e-6);
    if (q0.z + sigma < lo.z || q0.z - sigma > hi.z) return false;
    for (int ix = -1; ix <= 1; ++ix)
      for (int iy = -1; iy <= 1; ++iy) {
        const Vec3 q{q0.x + ix * px, q0.y + iy * py, q0.z};
        if (q.x + sigma < lo.x || q.x - sigma > hi.x || q.y + sigma < lo.y || q.y - sigma > hi.y)
          continue;
        for (const Piece& k : pieces)
          if (k.fall ? fall_touches(k, q, sigma) : arc_touches(k, q, sigma)) return true;
      }
    return false;
  }

 private:
  static bool fall_touches(const Piece& f, Vec3 q, double sigma) {
    const double h2 = (q.x - f.c.x) * (q.x - f.c.x) + (q.y - f.c.y) * (q.y - f.c.y);
    return h2 < sigma * sigma && q.z + sigma > f.c.z && q.z - sigma < f.a.z;
  }
  static bool arc_touches(const Piece& k, Vec3 q, double sigma) {
    const Vec3 w = q - k.c;
    const double p = dot(k.a, w), t = dot(k.b, w);
    const Vec3 h = w - p * k.a - t * k.b;
    double phi = std::atan2(t, p);
    if (phi < 0) phi += kTwoPi;
    double d2;
    if (phi <= k.s_end) {
      const double in_plane = std::sqrt(p * p + t * t) - k.rho;
      d2 = dot(h, h) + in_plane * in_plane;
    } else {
      const Vec3 e0 = q - (k.c + k.rho * k.a);
      const Vec3 e1 = q - (k.c + k.rho * (std::cos(k.s_end) * k.a + std::sin(k.s_end) * k.b));
      d2 = std::min(dot(e0, e0), dot(e1, e1));
    }
    return d2 < sigma * sigma;
  }
};

/// A direction in [0, 2π) drawn from the drop's own coordinates: a sphere that lands dead on
/// top of another rolls off this way. It does not draw from the packing stream, so a drop is a
/// function of the bed alone and drops can be computed ahead of their turn.
double roll_off_angle(double x, double y) {
  const std::uint64_t h =
      splitmix64(std::bit_cast<std::uint64_t>(x) ^ splitmix64(std::bit_cast<std::uint64_t>(y)));
  return kTwoPi * static_cast<double>(h >> 11) * 0x1.0p-53;
}

class Depositor {
 public:
  Depositor(const Bed& bed, double tol_m) : bed_(bed), tol_(tol_m) {}

  /// Drops a sphere of radius r at (x, y) and returns where it comes to rest; records where it
  /// looked in `trace` when given.
  Vec3 drop(double x, double y, double r, Trace* trace = nullptr) {
    r_ = r;
    x0_ = x;
    y0_ = y;
    trace_ = trace;
    if (trace_) trace_->clear(r);
    Vec3 p{x, y, std::numeric_limits<double>::infinity()};
    std::array<Support, 3> sup{};
    int n = 0;
    std::int32_t exclude = -1;
    for (int move = 0; move < kMaxMoves; ++move) {
      if (n == 0) {
        if (fall(p, exclude, sup[0])) return p;
        n = 1;
      } else if (n == 1) {
        n = roll_on_one(p, sup, exclude);
        if (n < 0) return p;
      } else if (n == 2) {
        n = roll_on_two(p, sup);
        if (n < 0) return p;
      } else {
        n = resolve_three(p, sup);
        if (n < 0) return p;
      }
    }
    return p;  // out of moves: the sphere stays put (it overlaps nothing)
  }

 private:
  /// Vertical fall from p to the first contact. Returns true if it lands on the floor.
  bool fall(Vec3& p, std::int32_t exclude, Support& hit) {
    const double reach = r_ + bed_.r_max();
    const Vec3 lo{p.x - reach, p.y - reach, 0}, hi{p.x + reach, p.y + reach, 0};
    int start = bed_.top_layer(lo, hi);
    if (std::isfinite(p.z)) start = std::min(start, bed_.layer(p.z));
    double best_z = r_;  // the floor
    std::int32_t best = -1;
    int found_layer = -1;
    for (int iz = start; iz >= 0; --iz) {
      // A contact found in layer L rests at z >= L·cell; spheres two layers lower cannot reach
      // above L·cell (cell >= contact distance), so one more layer settles it.
      if (found_layer >= 0 && iz < found_layer - 1) break;
      bed_.for_each_in_layer(lo, hi, iz, [&](std::int32_t k, Vec3 q) {
        if (k == exclude) return;
        const double sigma = r_ + bed_.radius(k);
        const double h2 = (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
        if (h2 >= sigma * sigma * (1.0 - 1e-10)) return;  // grazing contacts carry nothing
        const double zc = q.z + std::sqrt(sigma * sigma - h2);
        if (zc > p.z + tol_ || zc <= best_z) return;
        best_z = zc;
        best = k;
        hit = {k, q, sigma};
      });
      if (best >= 0 && found_layer < 0) found_layer = iz;
    }
    if (trace_) trace_->add({true, Vec3{p.x, p.y, best_z}, Vec3{0, 0, p.z}, {}});
    p.z = best_z;
    return best < 0;
  }

  /// First contact along an arc with a bed sphere (other than the supports) or the floor.
  Hit first_hit(const Arc& arc, const std::array<Support, 3>& sup, int n_sup) const {
    // The arc (at most a half circle) stays within its sagitta of the chord between its ends.
    const Vec3 p0 = arc.at(0), p1 = arc.at(arc.s_end);
    const double sagitta = arc.rho * (1.0 - std::cos(0.5 * arc.s_end));
    Vec3 lo{std::min(p0.x, p1.x) - sagitta, std::min(p0.y, p1.y) - sagitta,
            std::min(p0.z, p1.z) - sagitta};
    Vec3 hi{std::max(p0.x, p1.x) + sagitta, std::max(p0.y, p1.y) + sagitta,
            std::max(p0.z, p1.z) + sagitta};
    const double reach = r_ + bed_.r_max();
    lo = lo - Vec3{reach, reach, reach};
    hi = hi + Vec3{reach, reach, reach};

    Hit best{std::numeric_limits<double>::infinity()};
    bed_.for_each_in_box(lo, hi, [&](std::int32_t k, Vec3 q) {
      for (int i = 0; i < n_sup; ++i)
        if (sup[i].id == k) return;
      const double sigma = r_ + bed_.radius(k);
      const Vec3 w = q - arc.c;
      // Spheres out of reach of the whole circle are most of the box: reject them cheaply.
      const double w2 = dot(w, w);
      if (w2 >= (arc.rho + sigma) * (arc.rho + sigma)) return;
      const double kk = (arc.rho * arc.rho + w2 - sigma * sigma) / (2.0 * arc.rho);
      const double s = entry(dot(arc.a, w), dot(arc.b, w), kk, tol_ * sigma / arc.rho, arc.s_end);
      if (s < best.s) best = {s, k, false, q, sigma};
    });
    // Floor: z(s) < r  ⇔  (−a_z) cos s + (−b_z) sin s > (arc.c.z − r)/rho.
    const double s_floor =
        entry(-arc.a.z, -arc.b.z, (arc.c.z - r_) / arc.rho, tol_ / arc.rho, arc.s_end);
    if (s_floor < best.s) best = {s_floor, -1, true, {}, 0};
    if (trace_)
      trace_->add({false, arc.c, arc.a, arc.b, arc.rho, std::min(best.s, arc.s_end)});
    return best;
  }

  /// Roll down over sup[0]. Returns the new support count, or −1 when at rest.
  int roll_on_one(Vec3& p, std::array<Support, 3>& sup, std::int32_t& exclude) {
    const Support s0 = sup[0];
    const Vec3 a = unit(p - s0.centre);
    p = s0.centre + s0.sigma * a;
    if (a.z <= 1e-12) {  // at or below the equator: nothing holds it
      exclude = s0.id;
      return 0;
    }
    Vec3 b = a.z * a - Vec3{0, 0, 1};
    const double nb = norm(b);
    if (nb < 1e-12) {  // dead on top: roll off in a random direction
      const double phi = roll_off_angle(x0_, y0_);
      b = {std::cos(phi), std::sin(phi), 0};
    } else {
      b = (1.0 / nb) * b;
    }
    const Arc arc{s0.centre, a, b, s0.sigma, std::asin(std::min(1.0, a.z))};
    const Hit hit = first_hit(arc, sup, 1);
    if (hit.floor) {
      p = arc.at(hit.s);
      return -1;
    }
    if (hit.id >= 0) {
      p = arc.at(hit.s);
      sup[1] = {hit.id, hit.centre, hit.sigma};
      return 2;
    }
    p = arc.at(arc.s_end);
    exclude = s0.id;
    return 0;
  }

  /// The groove of two supports: its circle, and the descending direction from p.
  struct Groove {
    bool ok = false;  ///< false if degenerate (no circle or no descent possible)
    Arc arc;
  };

  static Groove groove(Vec3 p, const Support& s0, const Support& s1) {
    Groove g;
    const Vec3 d = s1.centre - s0.centre;
    const double len = norm(d);
    if (len < 1e-300) return g;
    const Vec3 n = (1.0 / len) * d;
    const double t = (len * len + s0.sigma * s0.sigma - s1.sigma * s1.sigma) / (2.0 * len);
    const double rho2 = s0.sigma * s0.sigma - t * t;
    if (rho2 <= 0) return g;
    const Vec3 c = s0.centre + t * n;
    Vec3 a = p - c;
    a = a - dot(a, n) * n;
    if (norm(a) < 1e-300) return g;
    a = unit(a);
    Vec3 b = cross(n, a);
    if (b.z > 0) b = -b;
    Vec3 e1 = Vec3{0, 0, -1} + n.z * n;  // lowest point of the circle
    const double ne1 = norm(e1);
    g.arc = {c, a, b, std::sqrt(rho2), 0.0};
    if (ne1 < 1e-12) {  // horizontal circle: no descent along it
      g.ok = true;
      return g;
    }
    e1 = (1.0 / ne1) * e1;
    g.arc.s_end = std::acos(std::clamp(dot(a, e1), -1.0, 1.0));
    g.ok = true;
    return g;
  }

  /// Support forces (per unit weight) of two contacts with normals u0, u1 holding against
  /// gravity within their plane; false if degenerate.
  static bool pair_forces(Vec3 u0, Vec3 u1, double& l0, double& l1) {
    const double g = dot(u0, u1);
    const double det = 1.0 - g * g;
    if (det < 1e-12) return false;
    l0 = (u0.z - g * u1.z) / det;
    l1 = (u1.z - g * u0.z) / det;
    return true;
  }

  int roll_on_two(Vec3& p, std::array<Support, 3>& sup) {
    const Vec3 u0 = unit(p - sup[0].centre), u1 = unit(p - sup[1].centre);
    double l0, l1;
    if (!pair_forces(u0, u1, l0, l1)) {
      if (u1.z > u0.z) sup[0] = sup[1];
      return 1;
    }
    if (l0 < 0 || l1 < 0) {  // one support pulls: let go of it
      if (l0 < l1) sup[0] = sup[1];
      return 1;
    }
    const Groove g = groove(p, sup[0], sup[1]);
    if (!g.ok) return -1;
    p = g.arc.at(0);
    if (g.arc.s_end < 1e-12) return -1;  // at the bottom of the groove
    const Hit hit = first_hit(g.arc, sup, 2);
    if (hit.floor) {
      p = g.arc.at(hit.s);
      return -1;
    }
    if (hit.id >= 0) {
      p = g.arc.at(hit.s);
      sup[2] = {hit.id, hit.centre, hit.sigma};
      return 3;
    }
    p = g.arc.at(g.arc.s_end);
    return -1;  // rests in the groove
  }

  /// Three supports: at rest if gravity lies in the cone of their normals; otherwise roll on
  /// the pair (or single) that pushes and that the motion does not drive into the third.
  int resolve_three(Vec3& p, std::array<Support, 3>& sup) {
    Vec3 u[3];
    for (int k = 0; k < 3; ++k) u[k] = unit(p - sup[k].centre);
    const double det = dot(u[0], cross(u[1], u[2]));
    double lambda[3] = {0, 0, 0};
    const Vec3 up{0, 0, 1};
    if (std::fabs(det) > 1e-12) {
      lambda[0] = dot(up, cross(u[1], u[2])) / det;
      lambda[1] = dot(u[0], cross(up, u[2])) / det;
      lambda[2] = dot(u[0], cross(u[1], up)) / det;
      if (lambda[0] >= -1e-12 && lambda[1] >= -1e-12 && lambda[2] >= -1e-12) return -1;
    }
    int order[3] = {0, 1, 2};  // drop the most negative support first
    std::sort(order, order + 3, [&](int x, int y) { return lambda[x] < lambda[y]; });
    for (int m : order) {
      const int k = (m + 1) % 3, l = (m + 2) % 3;
      double lk, ll;
      if (!pair_forces(u[k], u[l], lk, ll) || lk < 0 || ll < 0) continue;
      const Groove g = groove(p, sup[k], sup[l]);
      if (!g.ok) continue;
      if (g.arc.s_end < 1e-12) return -1;        // held at the bottom of this groove
      if (dot(g.arc.b, u[m]) < -1e-9) continue;  // would push into the dropped support
      const Support a = sup[k], b = sup[l];
      sup[0] = a;
      sup[1] = b;
      return 2;
    }
    for (int k = 0; k < 3; ++k) {
      if (u[k].z <= 1e-12) continue;
      Vec3 b = u[k].z * u[k] - up;
      if (norm(b) < 1e-12) continue;
      b = unit(b);
      const int o1 = (k + 1) % 3, o2 = (k + 2) % 3;
      if (dot(b, u[o1]) < -1e-9 || dot(b, u[o2]) < -1e-9) continue;
      sup[0] = sup[k];
      return 1;
    }
    return -1;  // jammed: nothing it could roll on
  }

  const Bed& bed_;
  double tol_;
  double r_ = 0, x0_ = 0, y0_ = 0;
  Trace* trace_ = nullptr;
};

}  // namespace

SphereList deposition_packing(const Domain& domain, const DepositionParams& params,
                              std::uint64_t seed, DepositionStats* stats,
                              const StageMonitor& monitor) {
  const bool bi = params.diameter_2_m > 0 && params.diameter_2_m != params.diameter_m;
  const double d_max = bi ? std::max(params.diameter_m, params.diameter_2_m) : params.diameter_m;
  const double d_min = bi ? std::min(params.diameter_m, params.diameter_2_m) : params.diameter_m;
  const Vec3 lo = domain.lo(), hi = domain.hi();
  const double bottom = kBottomMargin * d_max;
  const double target_z = bottom + (hi.z - lo.z) + kTopMargin * d_max;

  Bed bed(hi.x - lo.x, hi.y - lo.y, d_max);
  SceneRng rng(seed, RngStream::packing);
  const double tol = 1e-9 * d_min;

  // Safety stop far above any packing fraction a deposition can reach.
  const double v_min = std::numbers::pi * d_min * d_min * d_min / 6.0;
  const auto max_count = static_cast<std::size_t>(0.75 * bed.period_x() * bed.period_y() *
                                                  (target_z + 4 * d_max) / v_min) +
                         1000;
  // Drops are computed in parallel a batch at a time against the bed as it was, then placed in
  // their serial order; a drop whose path came within reach of a sphere placed earlier in its
  // batch is computed again on the spot. The packing is thus exactly the serial one, for any
  // thread count and batch size. Batches are small against the bed's area, so few drops are
  // redone (about one in twenty); the bed is checked every 256 drops, between batches.
  const double columns = bed.period_x() * bed.period_y() / (d_max * d_max);
  const std::size_t batch_size =
      params.batch > 0 ? params.batch
                       : std::clamp<std::size_t>(static_cast<std::size_t>(columns / 64), 1, 64);
  struct Drop {
    double x, y, r;
    Vec3 at;
    Trace trace;
  };
  std::vector<Drop> drops(batch_size);
  std::size_t redone = 0;
  for (std::size_t k = 0; bed.size() < max_count;) {
    // The serial loop's check before every 256th drop.
    if ((k + 1) % 256 == 0) {
      const double top = bed.min_column_top();
      if (top >= target_z) break;
      monitor.poll("packing", std::clamp(top / target_z, 0.0, 1.0));
    }
    const std::size_t next_check = (k + 1) / 256 * 256 + 255;  // the next drop checked before
    const std::size_t n = std::min({batch_size, next_check - k, max_count - bed.size()});
    for (std::size_t b = 0; b < n; ++b) {
      const double u = rng.uniform();
      const double d = bi && u < params.fraction_2 ? params.diameter_2_m : params.diameter_m;
      drops[b].x = rng.uniform() * bed.period_x();
      drops[b].y = rng.uniform() * bed.period_y();
      drops[b].r = 0.5 * d;
    }
    if (n == 1) {
      drops[0].at = Depositor(bed, tol).drop(drops[0].x, drops[0].y, drops[0].r);
      bed.add(drops[0].at, drops[0].r);
    } else {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 1),
                        [&](const tbb::blocked_range<std::size_t>& range) {
                          for (std::size_t b = range.begin(); b < range.end(); ++b) {
                            Drop& q = drops[b];
                            q.at = Depositor(bed, tol).drop(q.x, q.y, q.r, &q.trace);
                          }
                        });
      for (std::size_t b = 0; b < n; ++b) {
        Drop& q = drops[b];
        for (std::size_t e = 0; e < b; ++e)
          if (q.trace.touches(drops[e].at, drops[e].r, bed.period_x(), bed.period_y())) {
            q.at = Depositor(bed, tol).drop(q.x, q.y, q.r);
            ++redone;
            break;
          }
        bed.add(q.at, q.r);
      }
    }
    k += n;
  }

  SphereList out;
  for (std::size_t k = 0; k < bed.size(); ++k) {
    const Vec3 q = bed.position(k);
    const Vec3 c{lo.x + q.x, lo.y + q.y, lo.z + q.z - bottom};
    const double r = bed.radius(k);
    if (domain.depth(c) >= r) out.push_back({c, r});
  }
  if (stats) *stats = {bed.size(), out.size(), redone};
  return out;
}

}  // namespace brisance
