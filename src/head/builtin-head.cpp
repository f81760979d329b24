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
// The builder's parts live in builtin-head-*.cpp (builtin-head-builder.h lists them).
#include "think2sing/head/builtin-head.h"

#include <cmath>
#include <mutex>
#include <string>

#include "builtin-head-builder.h"

namespace t2s {
namespace builtin_head {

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

}  // namespace builtin_head

LinearHeadModelData build_builtin_head_data() { return builtin_head::HeadBuilder().build(); }

std::shared_ptr<const LinearHeadModel> make_builtin_head() {
  static std::once_flag once;
  static std::shared_ptr<const LinearHeadModel> head;
  std::call_once(once, [] { head = std::make_shared<const LinearHeadModel>(build_builtin_head_data()); });
  return head;
}

}  // namespace t2s
