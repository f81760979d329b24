// t2s-head-v1: the ARKit expressions.
#include "builtin-head-builder.h"

#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "think2sing/core/error.h"

namespace t2s::builtin_head {

// Displacement fields on the neutral mesh, weight 1 = the full pose.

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

}  // namespace t2s::builtin_head
