// t2s-head-v1: the skin surface (a grid of rows by columns around a vertical axis), its eye and
// mouth openings closed behind by pockets, the eyeballs, and the left/right symmetry.
#include "builtin-head-builder.h"

#include <cmath>
#include <map>
#include <tuple>

#include "think2sing/core/error.h"

namespace t2s::builtin_head {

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

}  // namespace t2s::builtin_head
