// t2s-head-v1: a procedural head.
//
// The skin is one closed surface, a grid of rows (top of the skull down to the base of the neck)
// by columns (azimuth around a vertical axis), capped by a pole at each end. A point of the grid
// is a horizontal ray from the axis; its length is a cross-section (superellipse through
// anatomical half-width, front and back depth profiles) plus localized relief (brow ridge, nose,
// cheeks, lips, chin, jaw line). Two pairs of adjacent rows that nearly coincide are the lid
// margins and the lip margins: the quads between them are removed over the width of each eye and
// of the mouth, the grid is warped apart there (the palpebral fissure), and each opening is closed
// behind by a pocket (a cone behind the eyeball, a mouth cavity with teeth), so every edge has two
// faces. Eyeballs are separate closed spheres. Everything is computed for the subject's left half
// and mirrored, so the head is exactly left/right symmetric.
#include "think2sing/head/builtin-head.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <tuple>

#include "think2sing/core/error.h"

namespace t2s {
namespace {

using Vec = Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---- dimensions, metres (FLAME-like frame: y up, z toward the viewer, +x the subject's left) ----
constexpr double kAxisZ = -0.008;        // the vertical axis of the parametrisation
constexpr double kTopY = 0.128;          // vertex of the skull
constexpr double kDomeY = 0.060;         // below: profiles; above: an elliptic dome
constexpr double kNeckBottomY = -0.200;
constexpr double kEyeSlitY = 0.026;      // lid margins meet here at the canthi
constexpr double kEyeInnerX = 0.0185;    // canthi (palpebral fissure ~27 mm wide)
constexpr double kEyeOuterX = 0.0455;
constexpr double kEyeballRadius = 0.0121;
constexpr double kStomionY = -0.047;     // lip margins
constexpr double kMouthCornerX = 0.025;
constexpr double kSlitHalf = 0.0003;     // half the rest distance of a margin pair
constexpr double kNeutralEyeGap = 0.0095;  // between iBUG 37/41 and 38/40 (issue 4)
// Lid shell: an ellipsoid around the eyeball centre that the lids lie on.
const Vec kLidRadii(0.0168, 0.0150, 0.0134);

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

double gauss(double x, double y, double cx, double cy, double sx, double sy) {
  const double dx = (x - cx) / sx, dy = (y - cy) / sy;
  return std::exp(-(dx * dx + dy * dy));
}

// A Gaussian with different vertical spreads above and below its centre.
double gauss_ud(double x, double y, double cx, double cy, double sx, double sy_up, double sy_down) {
  return gauss(x, y, cx, cy, sx, y >= cy ? sy_up : sy_down);
}

// Monotone cubic interpolation (Fritsch-Carlson): C1 and without overshoot.
class Pchip {
 public:
  Pchip(std::vector<double> x, std::vector<double> y) : x_(std::move(x)), y_(std::move(y)), m_(x_.size(), 0.0) {
    const std::size_t n = x_.size();
    std::vector<double> d(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) d[i] = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
    m_[0] = d[0];
    m_[n - 1] = d[n - 2];
    for (std::size_t i = 1; i + 1 < n; ++i) {
      if (d[i - 1] * d[i] <= 0.0) continue;
      const double h0 = x_[i] - x_[i - 1], h1 = x_[i + 1] - x_[i];
      m_[i] = 3.0 * (h0 + h1) / ((2.0 * h1 + h0) / d[i - 1] + (h1 + 2.0 * h0) / d[i]);
    }
  }
  double operator()(double x) const {
    if (x <= x_.front()) return y_.front();
    if (x >= x_.back()) return y_.back();
    const std::size_t i = static_cast<std::size_t>(std::upper_bound(x_.begin(), x_.end(), x) - x_.begin()) - 1;
    const double h = x_[i + 1] - x_[i], t = (x - x_[i]) / h, t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * y_[i] + (t3 - 2 * t2 + t) * h * m_[i] + (-2 * t3 + 3 * t2) * y_[i + 1] +
           (t3 - t2) * h * m_[i + 1];
  }

 private:
  std::vector<double> x_, y_, m_;
};

// Cross-section profiles below the dome, by height y (ascending knots): half-width, front and back
// depth from the axis, and the superellipse exponent of the front half.
struct Profiles {
  std::vector<double> y{-0.200, -0.150, -0.130, -0.115, -0.105, -0.095, -0.080, -0.060, -0.040, -0.020, 0.000, 0.020, 0.040, 0.060};
  Pchip width{y, {0.056, 0.054, 0.053, 0.051, 0.051, 0.055, 0.061, 0.066, 0.069, 0.072, 0.074, 0.075, 0.076, 0.076}};
  Pchip front{y, {0.052, 0.050, 0.052, 0.058, 0.068, 0.077, 0.080, 0.081, 0.082, 0.083, 0.084, 0.086, 0.090, 0.092}};
  Pchip back{y, {0.064, 0.062, 0.062, 0.062, 0.062, 0.062, 0.064, 0.070, 0.080, 0.090, 0.098, 0.104, 0.107, 0.108}};
  Pchip exponent{y, {2.0, 2.0, 2.0, 1.9, 1.75, 1.7, 1.8, 1.95, 2.15, 2.3, 2.4, 2.4, 2.4, 2.4}};
};

// Radius of the superellipse |x/w|^n + |z/d|^n = 1 in the direction of azimuth `a` (0 = front).
double superellipse(double a, double w, double d, double n) {
  const double s = std::abs(std::sin(a)) / w, c = std::abs(std::cos(a)) / d;
  return 1.0 / std::pow(std::pow(s, n) + std::pow(c, n), 1.0 / n);
}

class HeadBuilder {
 public:
  HeadBuilder();
  LinearHeadModelData build();

 private:
  enum class Kind { kSkin, kEyeball, kEyePocket, kMouthPocket };
  struct VertexInfo {
    Kind kind = Kind::kSkin;
    int row = -1, col = -1;   // grid vertices
    int source = -1;          // pockets: the rim vertex they follow
    double follow = 0.0;      // pockets: fraction of the rim's expression displacement
    int eye = -1;             // eyeballs: 0 right, 1 left
  };

  // ---- geometry ----
  int grid_index(int row, int col) const { return 1 + row * cols_ + col; }
  int column_of(double phi) const;
  double base_radius(double abs_phi, double y, int row) const;
  double relief(double ax, double y, double abs_phi) const;
  double surface_radius(double abs_phi, double y, int row, double* lid_weight = nullptr) const;
  double eye_warp(int row, double abs_phi) const;
  double mouth_warp(int row, double abs_phi) const;
  void place_grid();
  void make_faces();
  void close_openings();
  void add_eyeballs();
  void symmetrize();

  // ---- attributes ----
  void make_landmarks(LinearHeadModelData& d) const;
  void make_regions(LinearHeadModelData& d) const;
  void make_colors(LinearHeadModelData& d) const;
  void make_skinning(LinearHeadModelData& d) const;
  void make_blendshapes(LinearHeadModelData& d) const;
  double jaw_weight(const Vec& p) const;
  int mirror(int v) const { return mirror_[static_cast<std::size_t>(v)]; }

  Profiles prof_;
  std::vector<double> col_phi_;           // ascending, (-pi, pi]
  std::vector<double> row_y_, row_dome_;  // dome rows: sin of the dome angle, else 0
  int rows_ = 0, cols_ = 0;
  int eye_row_ = 0, mouth_row_ = 0;       // upper margin rows; lower margin = row + 1
  double eye_phi_in_ = 0, eye_phi_out_ = 0, mouth_phi_ = 0;
  double lid_up_ = 0.0055, lid_down_ = 0.0042;  // fissure half-openings, calibrated in build()
  Vec eye_centre_{0, 0, 0};               // left eye (+x)
  std::vector<Vec> pos_;
  std::vector<VertexInfo> info_;
  std::vector<std::array<int, 3>> faces_;
  std::vector<int> mirror_;
  int num_skin_ = 0;                      // grid + poles
};

HeadBuilder::HeadBuilder() {
  // Columns: 2 degrees over the face (|phi| <= 50), 5 degrees over the sides, 14 behind.
  std::vector<double> half;
  for (int d = 0; d <= 50; d += 2) half.push_back(d * kDeg);
  for (int d = 55; d <= 110; d += 5) half.push_back(d * kDeg);
  for (int d = 124; d <= 180; d += 14) half.push_back(d * kDeg);
  const int m = static_cast<int>(half.size()) - 1;
  for (int k = m - 1; k >= 1; --k) col_phi_.push_back(-half[static_cast<std::size_t>(k)]);
  for (int k = 0; k <= m; ++k) col_phi_.push_back(half[static_cast<std::size_t>(k)]);
  cols_ = static_cast<int>(col_phi_.size());

  // Rows, top to bottom: the dome by angle, then segments dense where the face needs detail.
  const int dome_rows = 12;
  for (int k = 1; k <= dome_rows; ++k) {
    const double alpha = 0.5 * kPi * std::pow(static_cast<double>(k) / dome_rows, 0.8);
    row_y_.push_back(kDomeY + (kTopY - kDomeY) * std::cos(alpha));
    row_dome_.push_back(k == dome_rows ? 0.0 : std::sin(alpha));
  }
  auto segment = [&](double from, double to, int steps) {  // (from, to], excluding from
    for (int k = 1; k <= steps; ++k) {
      row_y_.push_back(from + (to - from) * k / steps);
      row_dome_.push_back(0.0);
    }
  };
  segment(kDomeY, kEyeSlitY + kSlitHalf, 13);
  eye_row_ = static_cast<int>(row_y_.size()) - 1;
  segment(kEyeSlitY + kSlitHalf, kEyeSlitY - kSlitHalf, 1);
  segment(kEyeSlitY - kSlitHalf, -0.030, 19);
  segment(-0.030, kStomionY + kSlitHalf, 8);
  mouth_row_ = static_cast<int>(row_y_.size()) - 1;
  segment(kStomionY + kSlitHalf, kStomionY - kSlitHalf, 1);
  segment(kStomionY - kSlitHalf, -0.075, 12);
  segment(-0.075, -0.130, 14);
  segment(-0.130, kNeckBottomY, 7);
  rows_ = static_cast<int>(row_y_.size());
}

int HeadBuilder::column_of(double phi) const {
  int best = 0;
  for (int j = 1; j < cols_; ++j) {
    if (std::abs(col_phi_[j] - phi) < std::abs(col_phi_[best] - phi)) best = j;
  }
  return best;
}

double HeadBuilder::base_radius(double a, double y, int row) const {
  const double dome = row >= 0 ? row_dome_[static_cast<std::size_t>(row)] : 0.0;
  if (dome > 0.0) {
    const double w = prof_.width(kDomeY) * dome, f = prof_.front(kDomeY) * dome, b = prof_.back(kDomeY) * dome;
    const bool front = std::cos(a) >= 0.0;
    return superellipse(a, w, front ? f : b, front ? prof_.exponent(kDomeY) : 2.2);
  }
  const bool front = std::cos(a) >= 0.0;
  return superellipse(a, prof_.width(y), front ? prof_.front(y) : prof_.back(y), front ? prof_.exponent(y) : 2.2);
}

// Radial relief in metres at |x| = ax, height y, azimuth |phi|.
double HeadBuilder::relief(double ax, double y, double a) const {
  const double front = smoothstep(0.25, 0.6, std::cos(a));
  double r = 0.0;
  // Nose: a ridge from the nasion growing to the tip, narrow bridge, rounder tip, alae.
  static const Pchip ridge({-0.032, -0.027, -0.023, -0.018, -0.012, 0.000, 0.020, 0.036, 0.050},
                           {0.000, 0.004, 0.016, 0.027, 0.030, 0.022, 0.011, 0.004, 0.000});
  static const Pchip ridge_width({-0.030, -0.012, 0.005, 0.020, 0.040}, {0.010, 0.0095, 0.0075, 0.0062, 0.0080});
  const double sx = ridge_width(y);
  r += ridge(y) * std::exp(-(ax / sx) * (ax / sx));
  r += 0.0085 * gauss(ax, y, 0.0155, -0.0185, 0.0062, 0.0058);
  // Brow ridge, glabella, eye sockets.
  r += 0.0055 * gauss_ud(ax, y, 0.026, 0.046, 0.030, 0.010, 0.007);
  r += 0.0020 * gauss(ax, y, 0.0, 0.042, 0.010, 0.008);
  r -= 0.0100 * gauss(ax, y, 0.032, 0.025, 0.016, 0.012);
  // Cheekbones, cheeks and the fullness beside the mouth.
  r += 0.0060 * gauss(ax, y, 0.047, 0.000, 0.014, 0.013);
  r += 0.0040 * gauss(ax, y, 0.034, -0.028, 0.012, 0.012);
  // Lips: vermilion bulges that roll in toward the margins; philtrum groove; chin.
  const double lip_env = std::exp(-std::pow(ax / 0.021, 4.0));
  r += 0.0068 * lip_env * gauss(0.0, y, 0.0, kStomionY + 0.0050, 1.0, 0.0050);
  r += 0.0062 * lip_env * gauss(0.0, y, 0.0, kStomionY - 0.0060, 1.0, 0.0060);
  r -= 0.0013 * gauss(ax, y, 0.0, -0.034, 0.0032, 0.005);
  r -= 0.0030 * gauss(ax, y, 0.0, -0.066, 0.020, 0.0045);
  r += 0.0065 * gauss(ax, y, 0.0, -0.086, 0.017, 0.010);
  r *= front;
  // Jaw line: the mandible's lower border, with the softer under-jaw set back below it.
  const double deg = a / kDeg;
  const double jaw_y = -0.103 + 0.033 * smoothstep(0.0, 80.0, deg);
  const double jaw_depth = 0.007 * smoothstep(8.0, 35.0, deg) * (1.0 - smoothstep(95.0, 125.0, deg));
  r -= jaw_depth * (1.0 - smoothstep(jaw_y - 0.016, jaw_y + 0.004, y)) * smoothstep(jaw_y - 0.060, jaw_y - 0.026, y);
  // Ears: a flat, rimmed plate on each side.
  const double ear_phi = 97.0, ear_y = 0.008;
  const double du = (deg - ear_phi) / 14.0, dv = (y - ear_y) / 0.030;
  const double e = std::sqrt(du * du + dv * dv);
  r += 0.011 * (1.0 - smoothstep(0.75, 1.0, e)) * (0.75 + 0.25 * smoothstep(0.45, 0.8, e));
  return r;
}

double HeadBuilder::eye_warp(int row, double a) const {
  if (a <= eye_phi_in_ || a >= eye_phi_out_) return 0.0;
  const double u = 2.0 * (a - eye_phi_in_) / (eye_phi_out_ - eye_phi_in_) - 1.0;  // -1 inner, +1 outer canthus
  const double y = row_y_[static_cast<std::size_t>(row)];
  if (row <= eye_row_) {
    // The upper lid arches highest slightly medially.
    const double amp = lid_up_ * std::pow(1.0 - u * u, 0.7) * (1.0 - 0.12 * u);
    return amp * std::exp(-(y - (kEyeSlitY + kSlitHalf)) / 0.0075);
  }
  const double amp = lid_down_ * std::pow(1.0 - u * u, 0.9) * (1.0 + 0.12 * u);
  return -amp * std::exp(-((kEyeSlitY - kSlitHalf) - y) / 0.0065);
}

double HeadBuilder::mouth_warp(int row, double a) const {
  if (a >= mouth_phi_) return 0.0;
  const double u = a / mouth_phi_;
  const double y = row_y_[static_cast<std::size_t>(row)];
  // A hint of parting in the middle.
  const double amp = 0.00025 * (1.0 - u * u);
  if (row <= mouth_row_) return amp * std::exp(-(y - (kStomionY + kSlitHalf)) / 0.004);
  return -amp * std::exp(-((kStomionY - kSlitHalf) - y) / 0.004);
}

double HeadBuilder::surface_radius(double a, double y, int row, double* lid_weight) const {
  double r = base_radius(a, y, row);
  if (r <= 0.0) return 0.0;
  const double ax = r * std::sin(a);
  r += relief(ax, y, a);
  if (lid_weight) *lid_weight = 0.0;
  if (std::cos(a) <= 0.0 || eye_centre_.z() == 0.0) return r;
  // Lids: blend onto the lid shell in front of the eyeball.
  const Vec o(0.0, y, kAxisZ), dir(std::sin(a), 0.0, std::cos(a));
  const Vec q = o - eye_centre_;
  const double qa = (dir.array() / kLidRadii.array()).square().sum();
  const double qb = 2.0 * (q.array() * dir.array() / kLidRadii.array().square()).sum();
  const double qc = (q.array() / kLidRadii.array()).square().sum() - 1.0;
  const double disc = qb * qb - 4.0 * qa * qc;
  if (disc <= 0.0) return r;
  const double t = (-qb + std::sqrt(disc)) / (2.0 * qa);
  const double rho = std::hypot((ax - eye_centre_.x()) / kLidRadii.x(), (y - eye_centre_.y()) / kLidRadii.y());
  const double w = 1.0 - smoothstep(0.55, 0.97, rho);
  if (lid_weight) *lid_weight = w;
  return r + w * (t - r);
}

void HeadBuilder::place_grid() {
  pos_.assign(static_cast<std::size_t>(num_skin_), Vec::Zero());
  info_.assign(static_cast<std::size_t>(num_skin_), VertexInfo{});
  pos_[0] = Vec(0.0, kTopY, kAxisZ);
  const double neck_front = prof_.front(kNeckBottomY), neck_back = prof_.back(kNeckBottomY);
  pos_[static_cast<std::size_t>(num_skin_ - 1)] = Vec(0.0, kNeckBottomY, kAxisZ + 0.5 * (neck_front - neck_back));
  for (int i = 0; i < rows_; ++i) {
    for (int j = 0; j < cols_; ++j) {
      const double phi = col_phi_[static_cast<std::size_t>(j)], a = std::abs(phi), s = phi < 0.0 ? -1.0 : 1.0;
      const double y = row_y_[static_cast<std::size_t>(i)] + eye_warp(i, a) + mouth_warp(i, a);
      const double r = surface_radius(a, y, i);
      const int v = grid_index(i, j);
      pos_[static_cast<std::size_t>(v)] = Vec(s * r * std::sin(a), y, kAxisZ + r * std::cos(a));
      info_[static_cast<std::size_t>(v)].row = i;
      info_[static_cast<std::size_t>(v)].col = j;
    }
  }
}

void HeadBuilder::make_faces() {
  faces_.clear();
  const int top = 0, bottom = num_skin_ - 1;
  const int right_eye_a = column_of(-eye_phi_out_), right_eye_b = column_of(-eye_phi_in_);
  const int left_eye_a = column_of(eye_phi_in_), left_eye_b = column_of(eye_phi_out_);
  const int mouth_a = column_of(-mouth_phi_), mouth_b = column_of(mouth_phi_);
  auto opening = [&](int i, int j) {
    if (i == eye_row_) return (j >= right_eye_a && j < right_eye_b) || (j >= left_eye_a && j < left_eye_b);
    if (i == mouth_row_) return j >= mouth_a && j < mouth_b;
    return false;
  };
  for (int j = 0; j < cols_; ++j) {
    const int jn = (j + 1) % cols_;
    faces_.push_back({top, grid_index(0, j), grid_index(0, jn)});
    for (int i = 0; i + 1 < rows_; ++i) {
      if (opening(i, j)) continue;
      const int tl = grid_index(i, j), tr = grid_index(i, jn), bl = grid_index(i + 1, j), br = grid_index(i + 1, jn);
      faces_.push_back({tl, bl, br});
      faces_.push_back({tl, br, tr});
    }
    faces_.push_back({grid_index(rows_ - 1, j), bottom, grid_index(rows_ - 1, jn)});
  }
}

// Walks each hole's rim (directed edges without a twin) and closes it with a pocket.
void HeadBuilder::close_openings() {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : faces_) {
    for (int k = 0; k < 3; ++k) directed[{f[k], f[(k + 1) % 3]}]++;
  }
  std::map<int, int> next;  // rim in the pocket's orientation: b -> a for a boundary edge a -> b
  for (const auto& [e, n] : directed) {
    if (!directed.count({e.second, e.first})) next[e.second] = e.first;
  }
  while (!next.empty()) {
    std::vector<int> loop;
    int v = next.begin()->first;
    while (next.count(v)) {
      loop.push_back(v);
      const int w = next[v];
      next.erase(v);
      v = w;
    }
    Vec c = Vec::Zero();
    for (int u : loop) c += pos_[static_cast<std::size_t>(u)];
    c /= static_cast<double>(loop.size());
    const std::size_t n = loop.size();
    auto add_vertex = [&](const Vec& p, Kind kind, int source, double follow) {
      pos_.push_back(p);
      VertexInfo inf;
      inf.kind = kind;
      inf.source = source;
      inf.follow = follow;
      info_.push_back(inf);
      return static_cast<int>(pos_.size()) - 1;
    };
    if (c.y() > 0.0) {
      // Eye: a cone to a point behind the eyeball centre; only its rim shows, as the lash line.
      const Vec centre(c.x() > 0 ? eye_centre_.x() : -eye_centre_.x(), eye_centre_.y(), eye_centre_.z() - 0.004);
      const int apex = add_vertex(centre, Kind::kEyePocket, -1, 0.0);
      for (std::size_t k = 0; k < n; ++k) faces_.push_back({loop[k], loop[(k + 1) % n], apex});
    } else {
      // Mouth: two rings (teeth, then the cavity) and the back of the throat.
      std::vector<int> ring1, ring2;
      for (int u : loop) {
        const Vec p = pos_[static_cast<std::size_t>(u)];
        const double up = p.y() >= kStomionY ? 1.0 : -1.0;
        ring1.push_back(add_vertex(Vec(p.x() * 0.92, p.y() + up * 0.0005, p.z() - 0.0075), Kind::kMouthPocket, u, 1.0));
      }
      for (int u : loop) {
        const Vec p = pos_[static_cast<std::size_t>(u)];
        const double up = p.y() >= kStomionY ? 1.0 : -1.0;
        ring2.push_back(add_vertex(Vec(p.x() * 0.75, p.y() + up * 0.004, p.z() - 0.018), Kind::kMouthPocket, u, 0.6));
      }
      const int back = add_vertex(Vec(0.0, c.y() - 0.004, c.z() - 0.040), Kind::kMouthPocket, -1, 0.0);
      auto strip = [&](const std::vector<int>& a, const std::vector<int>& b) {
        for (std::size_t k = 0; k < n; ++k) {
          const std::size_t kn = (k + 1) % n;
          faces_.push_back({a[k], a[kn], b[kn]});
          faces_.push_back({a[k], b[kn], b[k]});
        }
      };
      strip(loop, ring1);
      strip(ring1, ring2);
      for (std::size_t k = 0; k < n; ++k) faces_.push_back({ring2[k], ring2[(k + 1) % n], back});
    }
  }
}

void HeadBuilder::add_eyeballs() {
  // Latitudes from the front pole: rings crowd at the pupil and limbus so the colours stay crisp.
  std::vector<double> lat{0.10, 0.20, 0.24, 0.34, 0.44, 0.49, 0.53, 0.65};
  for (int k = 1; k <= 9; ++k) lat.push_back(0.65 + (kPi - 0.65) * k / 10.0);
  const int lon = 20;
  for (int eye = 1; eye >= 0; --eye) {
    const double s = eye == 1 ? 1.0 : -1.0;
    const Vec c(s * eye_centre_.x(), eye_centre_.y(), eye_centre_.z());
    const int first = static_cast<int>(pos_.size());
    auto add = [&](const Vec& p) {
      pos_.push_back(p);
      VertexInfo inf;
      inf.kind = Kind::kEyeball;
      inf.eye = eye;
      info_.push_back(inf);
    };
    add(c + Vec(0, 0, kEyeballRadius));
    for (double t : lat) {
      for (int k = 0; k < lon; ++k) {
        const double psi = 2.0 * kPi * k / lon;
        // Mirror the azimuth for the right eye so the two spheres are exact mirror images.
        add(c + kEyeballRadius * Vec(s * std::sin(t) * std::cos(psi), std::sin(t) * std::sin(psi), std::cos(t)));
      }
    }
    add(c - Vec(0, 0, kEyeballRadius));
    const int nr = static_cast<int>(lat.size());
    auto ring = [&](int r, int k) { return first + 1 + r * lon + (k % lon); };
    const int back = first + 1 + nr * lon;
    auto tri = [&](int a, int b, int c2) {
      if (eye == 1) faces_.push_back({a, b, c2});
      else faces_.push_back({a, c2, b});  // mirrored winding
    };
    for (int k = 0; k < lon; ++k) {
      tri(first, ring(0, k), ring(0, k + 1));
      for (int r = 0; r + 1 < nr; ++r) {
        tri(ring(r, k), ring(r + 1, k), ring(r + 1, k + 1));
        tri(ring(r, k), ring(r + 1, k + 1), ring(r, k + 1));
      }
      tri(back, ring(nr - 1, k + 1), ring(nr - 1, k));
    }
  }
}

// Pairs every vertex with its mirror image (x -> -x) and makes the pair exactly symmetric.
void HeadBuilder::symmetrize() {
  const double cell = 1e-5;
  auto key = [&](const Vec& p) {
    return std::make_tuple(std::llround(p.x() / cell), std::llround(p.y() / cell), std::llround(p.z() / cell));
  };
  std::map<std::tuple<long long, long long, long long>, std::vector<int>> buckets;
  for (std::size_t v = 0; v < pos_.size(); ++v) buckets[key(pos_[v])].push_back(static_cast<int>(v));
  mirror_.assign(pos_.size(), -1);
  for (std::size_t v = 0; v < pos_.size(); ++v) {
    const Vec m(-pos_[v].x(), pos_[v].y(), pos_[v].z());
    const auto [kx, ky, kz] = key(m);
    double best = 1e-6;
    for (long long dx = -1; dx <= 1; ++dx) {
      for (long long dy = -1; dy <= 1; ++dy) {
        for (long long dz = -1; dz <= 1; ++dz) {
          auto it = buckets.find({kx + dx, ky + dy, kz + dz});
          if (it == buckets.end()) continue;
          for (int u : it->second) {
            const double dist = (pos_[static_cast<std::size_t>(u)] - m).norm();
            if (dist < best) {
              best = dist;
              mirror_[v] = u;
            }
          }
        }
      }
    }
    if (mirror_[v] < 0) throw InternalError("t2s-head-v1: vertex " + std::to_string(v) + " has no mirror image");
  }
  std::vector<Vec> sym(pos_.size());
  for (std::size_t v = 0; v < pos_.size(); ++v) {
    const Vec& m = pos_[static_cast<std::size_t>(mirror_[v])];
    sym[v] = 0.5 * (pos_[v] + Vec(-m.x(), m.y(), m.z()));
    if (mirror_[v] == static_cast<int>(v)) sym[v].x() = 0.0;
  }
  pos_ = std::move(sym);
}

// ---------------------------------------------------------------------------------------------
// Landmarks (iBUG-68), snapped to vertices: the subject's right side is chosen, the left mirrored.

void HeadBuilder::make_landmarks(LinearHeadModelData& d) const {
  std::array<int, kNumLandmarks> vert{};
  vert.fill(-1);
  // Nearest grid vertex to (x, y) among front-facing columns.
  auto nearest = [&](double x, double y) {
    int best = -1;
    double bd = 1e9;
    for (int i = 0; i < rows_; ++i) {
      for (int j = 0; j < cols_; ++j) {
        const Vec& p = pos_[static_cast<std::size_t>(grid_index(i, j))];
        if (std::cos(col_phi_[static_cast<std::size_t>(j)]) < 0.0) continue;
        const double dd = std::hypot(p.x() - x, p.y() - y);
        if (dd < bd) {
          bd = dd;
          best = grid_index(i, j);
        }
      }
    }
    return best;
  };
  // Jaw outline 0-8: the mandible's border from the cheek in front of the ear to the menton.
  int chin_row = rows_;
  for (int k = 8; k >= 0; --k) {
    const double deg = 80.0 - 10.0 * k;
    const int j = column_of(-deg * kDeg);
    static const Pchip outline({0, 10, 20, 30, 40, 50, 60, 70, 80},
                               {-0.104, -0.1015, -0.0985, -0.094, -0.087, -0.077, -0.060, -0.035, -0.008});
    const double y = outline(deg);
    // The menton is the lowest point of the outline: the others stay on rows above it.
    int best = 0;
    for (int i = 0; i < chin_row; ++i) {
      if (std::abs(pos_[static_cast<std::size_t>(grid_index(i, j))].y() - y) <
          std::abs(pos_[static_cast<std::size_t>(grid_index(best, j))].y() - y)) best = i;
    }
    if (k == 8) chin_row = best;
    vert[static_cast<std::size_t>(k)] = grid_index(best, j);
  }
  // Brows 17-21, outer to inner, along the brow arch.
  for (int k = 0; k < 5; ++k) {
    const double ax = 0.056 - 0.0105 * k;
    vert[static_cast<std::size_t>(17 + k)] = nearest(-ax, 0.043 + 0.007 * std::sin(kPi * (ax - 0.012) / 0.05));
  }
  // Nose: bridge 27-29, tip 30 (the most forward midline vertex), base 31-33.
  vert[27] = nearest(0.0, 0.036);
  vert[28] = nearest(0.0, 0.022);
  vert[29] = nearest(0.0, 0.008);
  {
    const int j0 = column_of(0.0);
    int best = grid_index(0, j0);
    for (int i = 0; i < rows_; ++i) {
      if (pos_[static_cast<std::size_t>(grid_index(i, j0))].z() > pos_[static_cast<std::size_t>(best)].z()) best = grid_index(i, j0);
    }
    vert[30] = best;
  }
  vert[31] = nearest(-0.0125, -0.0215);
  vert[32] = nearest(-0.0065, -0.0245);
  vert[33] = nearest(0.0, -0.0265);
  // Right eye 36-41 on the lid margins: corners, and the thirds of the fissure.
  {
    const int outer = column_of(-eye_phi_out_), inner = column_of(-eye_phi_in_);
    const int third_outer = column_of(-(eye_phi_out_ - (eye_phi_out_ - eye_phi_in_) / 3.0));
    const int third_inner = column_of(-(eye_phi_in_ + (eye_phi_out_ - eye_phi_in_) / 3.0));
    vert[36] = grid_index(eye_row_, outer);
    vert[37] = grid_index(eye_row_, third_outer);
    vert[38] = grid_index(eye_row_, third_inner);
    vert[39] = grid_index(eye_row_, inner);
    vert[40] = grid_index(eye_row_ + 1, third_inner);
    vert[41] = grid_index(eye_row_ + 1, third_outer);
  }
  // Mouth: outer lip on the vermilion border, inner lip on the margins.
  {
    const int corner = column_of(-mouth_phi_);
    vert[48] = grid_index(mouth_row_, corner);
    vert[49] = nearest(-0.0155, kStomionY + 0.0075);
    vert[50] = nearest(-0.0065, kStomionY + 0.0105);
    vert[51] = nearest(0.0, kStomionY + 0.0095);
    vert[57] = nearest(0.0, kStomionY - 0.0115);
    vert[58] = nearest(-0.0075, kStomionY - 0.0110);
    vert[59] = nearest(-0.0160, kStomionY - 0.0080);
    vert[60] = grid_index(mouth_row_, corner + 1);
    auto margin = [&](int row, double x) {
      int best = corner;
      for (int j = corner; j < cols_ / 2 + 1; ++j) {
        if (std::abs(pos_[static_cast<std::size_t>(grid_index(row, j))].x() - x) <
            std::abs(pos_[static_cast<std::size_t>(grid_index(row, best))].x() - x)) best = j;
      }
      return grid_index(row, best);
    };
    vert[61] = margin(mouth_row_, -0.0100);
    vert[62] = margin(mouth_row_, 0.0);
    vert[66] = margin(mouth_row_ + 1, 0.0);
    vert[67] = margin(mouth_row_ + 1, -0.0100);
  }
  // Mirror pairs (iBUG): the subject's left side from the right.
  const std::vector<std::pair<int, int>> pairs = {
      {0, 16}, {1, 15}, {2, 14}, {3, 13}, {4, 12}, {5, 11}, {6, 10}, {7, 9}, {17, 26}, {18, 25}, {19, 24},
      {20, 23}, {21, 22}, {31, 35}, {32, 34}, {36, 45}, {37, 44}, {38, 43}, {39, 42}, {41, 46}, {40, 47},
      {48, 54}, {49, 53}, {50, 52}, {59, 55}, {58, 56}, {60, 64}, {61, 63}, {67, 65}};
  for (auto [r, l] : pairs) vert[static_cast<std::size_t>(l)] = mirror(vert[static_cast<std::size_t>(r)]);
  // Each landmark is its vertex's corner of a face that uses it.
  std::vector<int> face_of(pos_.size(), -1);
  std::vector<int> slot_of(pos_.size(), 0);
  for (std::size_t f = 0; f < faces_.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<std::size_t>(faces_[f][k]);
      if (face_of[v] < 0) {
        face_of[v] = static_cast<int>(f);
        slot_of[v] = k;
      }
    }
  }
  for (std::size_t l = 0; l < kNumLandmarks; ++l) {
    const int v = vert[l];
    if (v < 0 || face_of[static_cast<std::size_t>(v)] < 0) throw InternalError("t2s-head-v1: landmark " + std::to_string(l) + " unplaced");
    d.landmarks.face[l] = face_of[static_cast<std::size_t>(v)];
    d.landmarks.barycentric[l] = {0.0f, 0.0f, 0.0f};
    d.landmarks.barycentric[l][static_cast<std::size_t>(slot_of[static_cast<std::size_t>(v)])] = 1.0f;
  }
}

// ---------------------------------------------------------------------------------------------
// Regions and colours, as functions of the neutral position.

namespace zones {
double lip_upper_border(double ax) {  // vermilion border above the stomion, with a Cupid's bow
  const double t = std::clamp(ax / (kMouthCornerX + 0.001), 0.0, 1.0);
  return kStomionY + 0.0100 * std::pow(1.0 - t * t, 0.55) - 0.0014 * std::exp(-std::pow(ax / 0.0035, 2.0));
}
double lip_lower_border(double ax) {
  const double t = std::clamp(ax / (kMouthCornerX + 0.001), 0.0, 1.0);
  return kStomionY - 0.0118 * std::pow(1.0 - t * t, 0.6);
}
double lips(const Vec& p) {  // 1 on the vermilion, soft edge
  const double ax = std::abs(p.x());
  if (ax > kMouthCornerX + 0.002 || p.z() < 0.03) return 0.0;
  const double up = lip_upper_border(ax), lo = lip_lower_border(ax);
  return smoothstep(lo - 0.0006, lo + 0.0006, p.y()) * (1.0 - smoothstep(up - 0.0006, up + 0.0006, p.y()));
}
double brow_centre_y(double ax) { return 0.043 + 0.007 * std::sin(kPi * std::clamp((ax - 0.012) / 0.05, 0.0, 1.0)); }
double eyebrows(const Vec& p) {
  const double ax = std::abs(p.x());
  if (p.z() < 0.02 || ax < 0.010 || ax > 0.062) return 0.0;
  const double half = 0.0045 - 0.0025 * smoothstep(0.015, 0.06, ax);  // thicker medially
  const double dy = std::abs(p.y() - brow_centre_y(ax));
  return (1.0 - smoothstep(half - 0.0012, half + 0.0008, dy)) * smoothstep(0.010, 0.016, ax) * (1.0 - smoothstep(0.055, 0.062, ax));
}
double hairline_y(double azimuth) {  // |azimuth| from the front, radians
  const double deg = std::abs(azimuth) / kDeg;
  static const Pchip h({0, 30, 55, 80, 95, 110, 140, 180}, {0.090, 0.084, 0.072, 0.048, 0.042, 0.040, -0.020, -0.055});
  return h(deg);
}
}  // namespace zones

void HeadBuilder::make_regions(LinearHeadModelData& d) const {
  std::array<std::vector<int>, kAllHeadRegions.size()> r;
  auto put = [&](HeadRegion region, int v) { r[static_cast<std::size_t>(region)].push_back(v); };
  const double eye_x = eye_centre_.x(), eye_y = eye_centre_.y();
  for (std::size_t v = 0; v < pos_.size(); ++v) {
    const Vec& p = pos_[v];
    const VertexInfo& inf = info_[v];
    const int vi = static_cast<int>(v);
    const double ax = std::abs(p.x());
    if (inf.kind == Kind::kEyeball) continue;
    if (inf.kind == Kind::kMouthPocket) {
      put(HeadRegion::kMouth, vi);
      continue;
    }
    if (inf.kind == Kind::kEyePocket) {
      put(HeadRegion::kEyeRegion, vi);
      put(HeadRegion::kFace, vi);
      continue;
    }
    const double az = std::atan2(p.x(), p.z() - kAxisZ);
    const bool front = std::cos(az) > 0.45;
    const bool lips = zones::lips(p) > 0.5 || ((inf.row == mouth_row_ || inf.row == mouth_row_ + 1) && ax < kMouthCornerX + 0.0005 && p.z() > 0.03);
    if (lips) put(HeadRegion::kLips, vi);
    const bool mouth = lips || (front && ax < 0.036 && p.y() > -0.074 && p.y() < -0.027 && p.z() > 0.03);
    if (mouth) put(HeadRegion::kMouth, vi);
    if (front && ax < 0.022 && p.y() > -0.030 && p.y() < 0.038 && p.z() > 0.062 + 0.3 * ax) put(HeadRegion::kNose, vi);
    if (zones::eyebrows(p) > 0.3) put(HeadRegion::kEyebrows, vi);
    if (front && std::hypot((ax - eye_x) / 0.024, (p.y() - eye_y) / 0.017) < 1.0) put(HeadRegion::kEyeRegion, vi);
    if (front && ax < 0.056 && p.y() > zones::brow_centre_y(ax) + 0.007 && p.y() < zones::hairline_y(az)) put(HeadRegion::kForehead, vi);
    const double chin_y = -0.106 + 0.5 * ax;
    if (std::cos(az) > 0.30 && p.y() < zones::hairline_y(az) && p.y() > chin_y) put(HeadRegion::kFace, vi);
    if (p.y() < -0.118 || (p.y() < -0.100 && p.z() < 0.045 && std::cos(az) > -0.2 && p.y() < chin_y - 0.004)) put(HeadRegion::kNeck, vi);
  }
  d.regions = std::move(r);
}

void HeadBuilder::make_colors(LinearHeadModelData& d) const {
  const Vec skin(0.66, 0.40, 0.30), blush(0.62, 0.30, 0.24), lip(0.46, 0.15, 0.14), brow(0.055, 0.035, 0.025);
  const Vec hair(0.045, 0.030, 0.022), sclera(0.78, 0.76, 0.72), iris(0.16, 0.085, 0.035), pupil(0.01, 0.01, 0.012);
  const Vec teeth(0.78, 0.74, 0.64), cavity(0.12, 0.025, 0.025), lash(0.03, 0.018, 0.015), nostril(0.10, 0.035, 0.03);
  d.vertex_colors.resize(pos_.size() * 3);
  for (std::size_t v = 0; v < pos_.size(); ++v) {
    const Vec& p = pos_[v];
    const VertexInfo& inf = info_[v];
    Vec c = skin;
    if (inf.kind == Kind::kEyeball) {
      const Vec centre(inf.eye == 1 ? eye_centre_.x() : -eye_centre_.x(), eye_centre_.y(), eye_centre_.z());
      const double t = std::acos(std::clamp((p.z() - centre.z()) / kEyeballRadius, -1.0, 1.0));
      c = t <= 0.205 ? pupil : (t <= 0.495 ? iris : sclera);
    } else if (inf.kind == Kind::kEyePocket) {
      c = lash;
    } else if (inf.kind == Kind::kMouthPocket) {
      const bool ring1 = inf.follow == 1.0;
      c = ring1 && std::abs(p.x()) < 0.019 ? teeth : cavity;
    } else {
      const double ax = std::abs(p.x());
      const double az = std::atan2(p.x(), p.z() - kAxisZ);
      const double cheeks = 0.5 * gauss(ax, p.y(), 0.040, -0.012, 0.016, 0.014) + 0.35 * gauss(ax, p.y(), 0.0, -0.012, 0.010, 0.012);
      c = skin + std::min(1.0, cheeks) * (blush - skin);
      const double hl = zones::hairline_y(az);
      const double h = smoothstep(hl - 0.004, hl + 0.012, p.y());
      c += h * (hair - c);
      c += zones::eyebrows(p) * (brow - c);
      c += zones::lips(p) * (lip - c);
      if ((inf.row == mouth_row_ || inf.row == mouth_row_ + 1) && ax < kMouthCornerX) c = lip;
      if (inf.row == eye_row_ || inf.row == eye_row_ + 1) {
        const double a = std::abs(col_phi_[static_cast<std::size_t>(inf.col)]);
        if (a > eye_phi_in_ && a < eye_phi_out_ && p.z() > 0.0) c = lash;
      }
      const double n = gauss(ax, p.y(), 0.0085, -0.0215, 0.0035, 0.0022);
      if (p.z() > 0.07) c += std::min(1.0, 1.4 * n) * (nostril - c);
    }
    for (int k = 0; k < 3; ++k) d.vertex_colors[v * 3 + static_cast<std::size_t>(k)] = static_cast<float>(c[k]);
  }
}

// ---------------------------------------------------------------------------------------------
// Skinning: root (global) at the base of the neck, neck at the atlas, jaw at the temporomandibular
// joints, eyes at the eyeball centres.

const Vec kRootJoint(0.0, -0.190, -0.016);
const Vec kNeckJoint(0.0, -0.062, -0.022);
const Vec kJawJoint(0.0, -0.006, -0.006);

double HeadBuilder::jaw_weight(const Vec& p) const {
  // Below a line through the lip margins that rises behind the mouth corners toward the ears;
  // a hard split between the lips, soft across the cheeks, fading on the neck and behind the TMJ.
  const double ax = std::abs(p.x());
  const double beyond = std::max(0.0, ax - kMouthCornerX + 0.002);
  const double line = kStomionY + 0.55 * std::max(0.0, ax - kMouthCornerX);
  const double tau = 0.0002 + 0.5 * beyond;
  const double w = smoothstep(-tau, tau, line - p.y());
  return w * smoothstep(-0.030, 0.012, p.z()) * smoothstep(-0.160, -0.106, p.y());
}

void HeadBuilder::make_skinning(LinearHeadModelData& d) const {
  const std::size_t v = pos_.size();
  d.weights.assign(v * kNumJoints, 0.0f);
  std::vector<double> jaw(v, 0.0);
  for (std::size_t i = 0; i < v; ++i) {
    const VertexInfo& inf = info_[i];
    if (inf.kind == Kind::kSkin) jaw[i] = jaw_weight(pos_[i]);
  }
  for (std::size_t i = 0; i < v; ++i) {
    const VertexInfo& inf = info_[i];
    if (inf.kind == Kind::kMouthPocket) jaw[i] = inf.source >= 0 ? jaw[static_cast<std::size_t>(inf.source)] : 0.5;
  }
  for (std::size_t i = 0; i < v; ++i) {
    float* w = d.weights.data() + i * kNumJoints;
    const VertexInfo& inf = info_[i];
    if (inf.kind == Kind::kEyeball) {
      w[inf.eye == 1 ? 3 : 4] = 1.0f;
      continue;
    }
    const double head = smoothstep(-0.180, -0.115, pos_[i].y());
    const double rest = 1.0 - jaw[i];
    w[0] = static_cast<float>(rest * (1.0 - head));
    w[1] = static_cast<float>(rest * head);
    w[2] = static_cast<float>(jaw[i]);
  }

  // J_regressor: each joint an affine combination of four vertices no expression moves (two
  // poles and a left/right pair behind the ears), so the joints stay put for every psi.
  const int top = 0, bottom = num_skin_ - 1;
  int side = grid_index(0, 0);
  for (int i = 0; i < rows_; ++i) {
    const int g = grid_index(i, column_of(120.0 * kDeg));
    if (std::abs(pos_[static_cast<std::size_t>(g)].y()) < std::abs(pos_[static_cast<std::size_t>(side)].y())) side = g;
  }
  auto regress = [&](std::array<int, 4> ids, const Vec& target, float* row) {
    Eigen::Matrix4d a;
    Eigen::Vector4d b(target.x(), target.y(), target.z(), 1.0);
    for (int k = 0; k < 4; ++k) {
      a.block<3, 1>(0, k) = pos_[static_cast<std::size_t>(ids[static_cast<std::size_t>(k)])];
      a(3, k) = 1.0;
    }
    const Eigen::Vector4d w = a.fullPivLu().solve(b);
    for (int k = 0; k < 4; ++k) row[ids[static_cast<std::size_t>(k)]] += static_cast<float>(w[k]);
  };
  d.j_regressor.assign(kNumJoints * v, 0.0f);
  const std::array<int, 4> frame{top, bottom, side, mirror(side)};
  regress(frame, kRootJoint, d.j_regressor.data());
  regress(frame, kNeckJoint, d.j_regressor.data() + v);
  regress(frame, kJawJoint, d.j_regressor.data() + 2 * v);
  // Eyes: front pole, back pole and two equator points of each eyeball.
  for (int eye = 1; eye >= 0; --eye) {
    std::vector<int> ids;
    for (std::size_t i = 0; i < v; ++i) {
      if (info_[i].kind == Kind::kEyeball && info_[i].eye == eye) ids.push_back(static_cast<int>(i));
    }
    const Vec c(eye == 1 ? eye_centre_.x() : -eye_centre_.x(), eye_centre_.y(), eye_centre_.z());
    regress({ids.front(), ids.back(), ids[1 + 8 * 20], ids[1 + 8 * 20 + 5]}, c,
            d.j_regressor.data() + (eye == 1 ? 3 : 4) * v);
  }
}

// ---------------------------------------------------------------------------------------------
// ARKit blendshapes: displacement fields on the neutral mesh, weight 1 = the full pose.

void HeadBuilder::make_blendshapes(LinearHeadModelData& d) const {
  const std::size_t nv = pos_.size();
  using Field = std::vector<Vec>;
  auto zero = [&] { return Field(nv, Vec::Zero()); };

  // Lid margin angles about the left eye's horizontal axis, per column.
  std::map<int, std::pair<double, double>> margin;  // col -> (upper, lower) elevation angle
  const int left_a = column_of(eye_phi_in_), left_b = column_of(eye_phi_out_);
  auto elevation = [&](const Vec& p) { return std::atan2(p.y() - eye_centre_.y(), p.z() - eye_centre_.z()); };
  for (int j = left_a; j <= left_b; ++j) {
    margin[j] = {elevation(pos_[static_cast<std::size_t>(grid_index(eye_row_, j))]),
                 elevation(pos_[static_cast<std::size_t>(grid_index(eye_row_ + 1, j))])};
  }
  double max_opening = 0.0;
  for (const auto& [j, m] : margin) max_opening = std::max(max_opening, m.first - m.second);

  // Rotates the left lids about the eyeball's horizontal axis: the upper lid by up(col) and the
  // lower by down(col) radians at the margin, fading over the lid toward the brow and cheek.
  auto lids = [&](const std::function<double(double, double)>& up, const std::function<double(double, double)>& down) {
    Field f = zero();
    for (int i = 0; i < rows_; ++i) {
      for (const auto& [j, m] : margin) {
        const int v = grid_index(i, j);
        const Vec& p = pos_[static_cast<std::size_t>(v)];
        if (p.z() < eye_centre_.z() - 0.004) continue;
        const double beta = elevation(p);
        double angle = 0.0;
        // Only the lids themselves: near the lid shell, fading with angle from the margin.
        const double near = 1.0 - smoothstep(0.0170, 0.0235, (p - eye_centre_).norm());
        if (i <= eye_row_) angle = near * up(m.first, m.second) * (1.0 - smoothstep(0.30, 0.85, beta - m.first));
        else angle = near * down(m.first, m.second) * (1.0 - smoothstep(0.25, 0.65, m.second - beta));
        const Vec q = p - eye_centre_;
        const double c = std::cos(angle), s = std::sin(angle);
        const Vec rotated(q.x(), c * q.y() + s * q.z(), -s * q.y() + c * q.z());
        f[static_cast<std::size_t>(v)] = rotated - q;
      }
    }
    return f;
  };
  // A smooth field: weight(p) * displacement, on the skin only.
  auto field = [&](const std::function<Vec(const Vec&, const VertexInfo&)>& fn) {
    Field f = zero();
    for (std::size_t v = 0; v < nv; ++v) {
      if (info_[v].kind == Kind::kSkin) f[v] = fn(pos_[v], info_[v]);
    }
    return f;
  };
  const double kc = kMouthCornerX;
  auto front = [](const Vec& p) { return smoothstep(-0.01, 0.03, p.z()); };
  auto lip_env = [&](const Vec& p) {
    const double t = std::abs(p.x()) / (kc + 0.004);
    return t >= 1.0 ? 0.0 : (1.0 - t * t) * (1.0 - t * t);
  };
  auto upper_lip = [&](const Vec& p, const VertexInfo& inf) -> double {
    if (inf.row < 0 || inf.row > mouth_row_) return 0.0;
    return lip_env(p) * front(p) * (1.0 - smoothstep(kStomionY + 0.006, kStomionY + 0.022, p.y()));
  };
  auto lower_lip = [&](const Vec& p, const VertexInfo& inf) -> double {
    if (inf.row <= mouth_row_) return 0.0;
    return lip_env(p) * front(p) * smoothstep(kStomionY - 0.026, kStomionY - 0.008, p.y());
  };
  auto corner = [&](const Vec& p, double sx, double sy) { return front(p) * gauss(p.x(), p.y(), kc, kStomionY, sx, sy); };
  auto left_half = [](const Vec& p) { return smoothstep(-0.006, 0.008, p.x()); };

  struct Shape {
    std::string name;
    Field field;
    std::string mirror_of;  // Right shapes: the Left one mirrored
  };
  std::vector<Shape> shapes;
  auto add = [&](std::string name, Field f) { shapes.push_back({std::move(name), std::move(f), ""}); };
  auto add_pair = [&](const std::string& base, Field left) {
    shapes.push_back({base + "Left", std::move(left), ""});
    shapes.push_back({base + "Right", {}, base + "Left"});
  };

  // Eyes.
  add_pair("eyeBlink", lids([](double u, double l) { return -0.86 * (u - l); }, [](double u, double l) { return 0.12 * (u - l); }));
  add_pair("eyeSquint", [&] {
    Field f = lids([&](double u, double l) { return -0.08 * (u - l) / max_opening * 1.0; },
                   [&](double u, double l) { return 0.30 * (u - l) / max_opening; });
    Field cheek = field([&](const Vec& p, const VertexInfo&) -> Vec {
      return front(p) * gauss(p.x(), p.y(), eye_centre_.x() + 0.004, eye_centre_.y() - 0.024, 0.018, 0.010) * Vec(0.0, 0.0025, 0.001);
    });
    for (std::size_t v = 0; v < nv; ++v) f[v] += cheek[v];
    return f;
  }());
  add_pair("eyeWide", lids([&](double u, double l) { return 0.24 * (u - l) / max_opening; },
                           [&](double u, double l) { return -0.04 * (u - l) / max_opening; }));
  // Jaw (the opening itself is the jaw joint).
  const Field jaw_field = field([&](const Vec& p, const VertexInfo&) -> Vec { return jaw_weight(p) * Vec(1, 1, 1); });
  auto jaw_shift = [&](const Vec& dvec) {
    Field f = zero();
    for (std::size_t v = 0; v < nv; ++v) f[v] = jaw_field[v].x() * dvec;
    return f;
  };
  add("jawForward", jaw_shift(Vec(0, 0, 0.006)));
  add_pair("jaw", jaw_shift(Vec(0.006, 0, 0)));
  // Mouth.
  add("mouthClose", field([&](const Vec& p, const VertexInfo& inf) -> Vec {
        return lower_lip(p, inf) * Vec(0, 0.0045, 0.001) + upper_lip(p, inf) * Vec(0, -0.0015, 0);
      }));
  add("mouthFunnel", field([&](const Vec& p, const VertexInfo& inf) -> Vec {
        const double u = upper_lip(p, inf), l = lower_lip(p, inf), lips = std::max(u, l);
        const double around = front(p) * gauss(p.x(), p.y(), 0.0, kStomionY, 0.028, 0.02);
        return lips * Vec(-0.22 * p.x(), 0.0, 0.0045) + u * Vec(0, 0.0035, 0) + l * Vec(0, -0.0045, 0) +
               around * Vec(-0.12 * p.x(), 0, 0.002);
      }));
  add("mouthPucker", field([&](const Vec& p, const VertexInfo& inf) -> Vec {
        const double u = upper_lip(p, inf), l = lower_lip(p, inf), lips = std::max(u, l);
        const double around = front(p) * gauss(p.x(), p.y(), 0.0, kStomionY, 0.030, 0.022);
        return lips * Vec(-0.25 * p.x(), 0.0, 0.006) + u * Vec(0, -0.001, 0) + l * Vec(0, 0.001, 0) +
               around * Vec(-0.2 * p.x(), 0, 0.003);
      }));
  add_pair("mouth", field([&](const Vec& p, const VertexInfo&) -> Vec {
             return front(p) * gauss(p.x(), p.y(), 0.0, kStomionY - 0.003, 0.030, 0.020) * Vec(0.008, 0, 0);
           }));
  add_pair("mouthSmile", field([&](const Vec& p, const VertexInfo&) -> Vec {
             return corner(p, 0.014, 0.014) * Vec(0.004, 0.0085, -0.004) +
                    front(p) * gauss(p.x(), p.y(), 0.036, -0.020, 0.015, 0.014) * Vec(0.001, 0.003, 0.002);
           }));
  add_pair("mouthFrown", field([&](const Vec& p, const VertexInfo&) -> Vec { return corner(p, 0.012, 0.013) * Vec(0.001, -0.007, 0.0); }));
  add_pair("mouthDimple", field([&](const Vec& p, const VertexInfo&) -> Vec { return corner(p, 0.012, 0.012) * Vec(0.003, 0.0, -0.004); }));
  add_pair("mouthStretch", field([&](const Vec& p, const VertexInfo& inf) -> Vec {
             return corner(p, 0.016, 0.014) * Vec(0.007, -0.003, -0.002) +
                    lower_lip(p, inf) * left_half(p) * Vec(0, -0.002, 0);
           }));
  add("mouthRollLower", field([&](const Vec& p, const VertexInfo& inf) -> Vec { return lower_lip(p, inf) * Vec(0, 0.002, -0.005); }));
  add("mouthRollUpper", field([&](const Vec& p, const VertexInfo& inf) -> Vec { return upper_lip(p, inf) * Vec(0, -0.002, -0.005); }));
  add("mouthShrugLower", field([&](const Vec& p, const VertexInfo& inf) -> Vec {
        return lower_lip(p, inf) * Vec(0, 0.003, 0.003) + front(p) * gauss(p.x(), p.y(), 0.0, -0.084, 0.016, 0.014) * Vec(0, 0.003, 0.002);
      }));
  add("mouthShrugUpper", field([&](const Vec& p, const VertexInfo& inf) -> Vec { return upper_lip(p, inf) * Vec(0, 0.003, 0.002); }));
  add_pair("mouthPress", field([&](const Vec& p, const VertexInfo& inf) -> Vec {
             return left_half(p) * (upper_lip(p, inf) * Vec(0, -0.0015, -0.001) + lower_lip(p, inf) * Vec(0, 0.0015, -0.001));
           }));
  add_pair("mouthLowerDown", field([&](const Vec& p, const VertexInfo& inf) -> Vec {
             return lower_lip(p, inf) * gauss(p.x(), 0.0, 0.012, 0.0, 0.012, 1.0) * Vec(0, -0.005, 0.001);
           }));
  add_pair("mouthUpperUp", field([&](const Vec& p, const VertexInfo& inf) -> Vec {
             return upper_lip(p, inf) * gauss(p.x(), 0.0, 0.012, 0.0, 0.012, 1.0) * Vec(0, 0.005, 0.001);
           }));
  // Brows: the forehead rises with them; the lids below barely move.
  add_pair("browDown", field([&](const Vec& p, const VertexInfo&) -> Vec {
             return front(p) * gauss_ud(p.x(), p.y(), 0.022, 0.045, 0.016, 0.020, 0.009) * Vec(-0.002, -0.005, 0.0015);
           }));
  add("browInnerUp", field([&](const Vec& p, const VertexInfo&) -> Vec {
        return front(p) * gauss_ud(std::abs(p.x()), p.y(), 0.016, 0.046, 0.013, 0.026, 0.0075) * Vec(0, 0.0095, 0.001);
      }));
  add_pair("browOuterUp", field([&](const Vec& p, const VertexInfo&) -> Vec {
             return front(p) * gauss_ud(p.x(), p.y(), 0.044, 0.047, 0.013, 0.024, 0.0075) * Vec(0, 0.008, 0);
           }));
  // Cheeks and nose.
  add("cheekPuff", field([&](const Vec& p, const VertexInfo&) -> Vec {
        const double s = p.x() >= 0 ? 1.0 : -1.0;
        return front(p) * gauss(std::abs(p.x()), p.y(), 0.042, -0.036, 0.017, 0.017) * Vec(s * 0.0055, 0, 0.004);
      }));
  add_pair("cheekSquint", field([&](const Vec& p, const VertexInfo&) -> Vec {
             return front(p) * gauss(p.x(), p.y(), 0.040, 0.003, 0.016, 0.011) * Vec(0, 0.004, 0.001);
           }));
  add_pair("noseSneer", field([&](const Vec& p, const VertexInfo&) -> Vec {
             return front(p) * (gauss(p.x(), p.y(), 0.012, -0.008, 0.008, 0.012) * Vec(0, 0.003, 0.0005) +
                                gauss(p.x(), p.y(), 0.012, -0.036, 0.010, 0.006) * Vec(0, 0.0015, 0));
           }));

  // Pockets follow their rim; Right shapes mirror Left ones; symmetric shapes are symmetrized.
  std::map<std::string, std::size_t> by_name;
  for (std::size_t s = 0; s < shapes.size(); ++s) by_name[shapes[s].name] = s;
  auto mirrored = [&](const Field& f) {
    Field m = zero();
    for (std::size_t v = 0; v < nv; ++v) {
      const Vec& src = f[static_cast<std::size_t>(mirror(static_cast<int>(v)))];
      m[v] = Vec(-src.x(), src.y(), src.z());
    }
    return m;
  };
  for (auto& s : shapes) {
    if (!s.mirror_of.empty()) continue;
    for (std::size_t v = 0; v < nv; ++v) {
      const VertexInfo& inf = info_[v];
      if (inf.kind != Kind::kMouthPocket) continue;
      s.field[v] = inf.source >= 0 ? Vec(inf.follow * s.field[static_cast<std::size_t>(inf.source)]) : Vec(Vec::Zero());
    }
    if (s.name.size() < 4 || s.name.compare(s.name.size() - 4, 4, "Left") != 0) {
      const Field m = mirrored(s.field);
      for (std::size_t v = 0; v < nv; ++v) s.field[v] = 0.5 * (s.field[v] + m[v]);
    }
  }
  for (auto& s : shapes) {
    if (!s.mirror_of.empty()) s.field = mirrored(shapes[by_name.at(s.mirror_of)].field);
  }

  // ARKit's canonical order.
  static const char* kOrder[] = {
      "eyeBlinkLeft", "eyeSquintLeft", "eyeWideLeft", "eyeBlinkRight", "eyeSquintRight", "eyeWideRight",
      "jawForward", "jawLeft", "jawRight", "mouthClose", "mouthFunnel", "mouthPucker", "mouthLeft", "mouthRight",
      "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight", "mouthDimpleLeft", "mouthDimpleRight",
      "mouthStretchLeft", "mouthStretchRight", "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper",
      "mouthPressLeft", "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
      "mouthUpperUpRight", "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft", "browOuterUpRight",
      "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft", "noseSneerRight"};
  const std::size_t e = std::size(kOrder);
  if (e != shapes.size()) throw InternalError("t2s-head-v1: blendshape list out of sync");
  d.num_expression = e;
  d.expression_names.assign(std::begin(kOrder), std::end(kOrder));
  d.exprdirs.assign(nv * 3 * e, 0.0f);
  for (std::size_t k = 0; k < e; ++k) {
    const Field& f = shapes[by_name.at(kOrder[k])].field;
    for (std::size_t v = 0; v < nv; ++v) {
      for (int c = 0; c < 3; ++c) {
        const double x = f[v][c];
        d.exprdirs[(v * 3 + static_cast<std::size_t>(c)) * e + k] = std::abs(x) < 1e-7 ? 0.0f : static_cast<float>(x);
      }
    }
  }
}

LinearHeadModelData HeadBuilder::build() {
  num_skin_ = 2 + rows_ * cols_;
  // Canthi and mouth corners: columns nearest to their x on the lid row.
  auto phi_at = [&](double x, double y, int row) {
    double best = 0.0, bd = 1e9;
    for (double phi : col_phi_) {
      if (phi < 0.0 || phi > 0.5 * kPi) continue;
      const double r = base_radius(phi, y, row) + relief(base_radius(phi, y, row) * std::sin(phi), y, phi);
      const double dd = std::abs(r * std::sin(phi) - x);
      if (dd < bd) {
        bd = dd;
        best = phi;
      }
    }
    return best;
  };
  eye_phi_in_ = phi_at(kEyeInnerX, kEyeSlitY, eye_row_);
  eye_phi_out_ = phi_at(kEyeOuterX, kEyeSlitY, eye_row_);
  mouth_phi_ = phi_at(kMouthCornerX, kStomionY, mouth_row_);
  // Eyeball: centred in the fissure, its front just behind the socket's skin.
  {
    const double ex = 0.5 * (kEyeInnerX + kEyeOuterX), ey = kEyeSlitY + 0.0008;
    const double a = std::asin(std::clamp(ex / 0.08, -1.0, 1.0));
    double z = 0.0;
    for (int it = 0; it < 3; ++it) {
      const double r = base_radius(a, ey, -1);
      const double rr = r + relief(r * std::sin(a), ey, a);
      z = kAxisZ + rr * std::cos(a);
    }
    eye_centre_ = Vec(ex, ey, z - kLidRadii.z() + 0.0012);
  }
  // Calibrate the fissure so the iBUG lid gap is the neutral 9.5 mm.
  for (int it = 0; it < 6; ++it) {
    place_grid();
    const int t1 = column_of(eye_phi_in_ + (eye_phi_out_ - eye_phi_in_) / 3.0);
    const int t2 = column_of(eye_phi_out_ - (eye_phi_out_ - eye_phi_in_) / 3.0);
    const double gap = 0.5 * ((pos_[static_cast<std::size_t>(grid_index(eye_row_, t1))] - pos_[static_cast<std::size_t>(grid_index(eye_row_ + 1, t1))]).norm() +
                              (pos_[static_cast<std::size_t>(grid_index(eye_row_, t2))] - pos_[static_cast<std::size_t>(grid_index(eye_row_ + 1, t2))]).norm());
    const double scale = (kNeutralEyeGap - 2 * kSlitHalf) / (gap - 2 * kSlitHalf);
    lid_up_ *= scale;
    lid_down_ *= scale;
  }
  place_grid();
  make_faces();
  close_openings();
  add_eyeballs();
  symmetrize();

  LinearHeadModelData d;
  d.id = std::string(kBuiltinHeadId);
  d.num_vertices = pos_.size();
  d.v_template.resize(pos_.size() * 3);
  for (std::size_t v = 0; v < pos_.size(); ++v) {
    for (int c = 0; c < 3; ++c) d.v_template[v * 3 + static_cast<std::size_t>(c)] = static_cast<float>(pos_[v][c]);
  }
  d.faces = faces_;
  make_landmarks(d);
  make_regions(d);
  make_colors(d);
  make_skinning(d);
  make_blendshapes(d);
  return d;
}

}  // namespace

LinearHeadModelData build_builtin_head_data() { return HeadBuilder().build(); }

std::shared_ptr<const LinearHeadModel> make_builtin_head() {
  static std::once_flag once;
  static std::shared_ptr<const LinearHeadModel> head;
  std::call_once(once, [] { head = std::make_shared<const LinearHeadModel>(build_builtin_head_data()); });
  return head;
}

}  // namespace t2s
