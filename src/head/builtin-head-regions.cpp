// t2s-head-v1: the face regions and the skin colours, as functions of the neutral position.
#include "builtin-head-builder.h"

#include <cmath>

namespace t2s::builtin_head {

namespace {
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
}  // namespace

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

}  // namespace t2s::builtin_head
