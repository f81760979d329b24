// t2s-head-v1: the iBUG-68 landmarks, snapped to vertices.
#include "builtin-head-builder.h"

#include <array>
#include <cmath>

#include "think2sing/core/error.h"

namespace t2s::builtin_head {

// The subject's right side is chosen, the left mirrored.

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

}  // namespace t2s::builtin_head
