#pragma once
// The builder of t2s-head-v1 (builtin-head.h), shared by its files, one per part of the head:
//   builtin-head.cpp             the order of the build and the public entry points
//   builtin-head-surface.cpp     the skin's grid, its eye and mouth openings and pockets, the eyeballs
//   builtin-head-landmarks.cpp   the iBUG-68 landmarks
//   builtin-head-regions.cpp     the face regions (lips, brows, ...) and the skin's colours
//   builtin-head-skinning.cpp    joints, skinning weights, the joint regressor
//   builtin-head-blendshapes.cpp the 52 ARKit expressions (eyes, jaw, mouth, brows, cheeks and nose)
// Dimensions in metres, FLAME-like frame: y up, z toward the viewer, +x the subject's left.
#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "rig-geometry.h"
#include "think2sing/head/linear-head-model.h"

namespace t2s::builtin_head {

using Vec = Eigen::Vector3d;
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDeg = kPi / 180.0;

// ---- dimensions, metres (FLAME-like frame: y up, z toward the viewer, +x the subject's left) ----
inline constexpr double kAxisZ = -0.008;        // the vertical axis of the parametrisation
inline constexpr double kTopY = 0.128;          // vertex of the skull
inline constexpr double kDomeY = 0.060;         // below: profiles; above: an elliptic dome
inline constexpr double kNeckBottomY = -0.200;
inline constexpr double kEyeSlitY = 0.026;      // lid margins meet here at the canthi
inline constexpr double kEyeInnerX = 0.0185;    // canthi (palpebral fissure ~27 mm wide)
inline constexpr double kEyeOuterX = 0.0455;
inline constexpr double kEyeballRadius = 0.0121;
inline constexpr double kStomionY = -0.047;     // lip margins
inline constexpr double kMouthCornerX = 0.025;
inline constexpr double kSlitHalf = 0.0003;     // half the rest distance of a margin pair
inline constexpr double kNeutralEyeGap = 0.0095;  // between iBUG 37/41 and 38/40 (issue 4)
// Lid shell: an ellipsoid around the eyeball centre that the lids lie on.
inline const Vec kLidRadii(0.0168, 0.0150, 0.0134);

using rig::smoothstep;

inline double gauss(double x, double y, double cx, double cy, double sx, double sy) {
  const double dx = (x - cx) / sx, dy = (y - cy) / sy;
  return std::exp(-(dx * dx + dy * dy));
}

// A Gaussian with different vertical spreads above and below its centre.
inline double gauss_ud(double x, double y, double cx, double cy, double sx, double sy_up, double sy_down) {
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
inline double superellipse(double a, double w, double d, double n) {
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

}  // namespace t2s::builtin_head
