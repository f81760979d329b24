#include "think2sing/audio/voice-detector.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <Eigen/Core>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "think2sing/core/data-path.h"
#include "think2sing/core/error.h"
#include "think2sing/io/npz.h"

namespace t2s {
namespace {

constexpr float kMelScale = 4.0f;
constexpr double kLoudQuantile = 0.9;
constexpr double kPitchReferenceHz = 220.0;
constexpr int kMaxLayers = 64;
constexpr int kMaxWidth = 1024;

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;

void check_layers(const std::vector<VoiceConv>& layers) {
  if (layers.size() < 2) throw InternalError("voice detector: fewer than two layers");
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const VoiceConv& c = layers[i];
    const int want_in = i == 0 ? kVoiceInputs : layers[i - 1].out;
    if (c.in != want_in || c.out < 1 || c.kernel < 1 || c.kernel % 2 == 0 || c.dilation < 1 ||
        c.weight.size() != static_cast<std::size_t>(c.out) * c.in * c.kernel ||
        c.bias.size() != static_cast<std::size_t>(c.out))
      throw InternalError(fmt::format("voice detector: layer {} has inconsistent shapes", i));
    const bool residual = i > 0 && i + 1 < layers.size();
    if (residual && c.out != c.in) throw InternalError(fmt::format("voice detector: residual layer {} changes width", i));
  }
  if (layers.back().out != 1) throw InternalError("voice detector: the output layer must have one channel");
}

// y (out x T) = conv(x (in x T)), zero-padded, plus the bias.
Matrix convolve(const VoiceConv& c, const Matrix& x) {
  const Eigen::Index t = x.cols();
  Matrix y = Eigen::Map<const Eigen::VectorXf>(c.bias.data(), c.out).replicate(1, t);
  for (int k = 0; k < c.kernel; ++k) {
    // tap k reads x[t + (k - centre) * dilation]
    const Eigen::Index shift = static_cast<Eigen::Index>(k - c.kernel / 2) * c.dilation;
    const Eigen::Index lo = std::max<Eigen::Index>(0, -shift), hi = std::min<Eigen::Index>(t, t - shift);
    if (hi <= lo) continue;
    Matrix w(c.out, c.in);  // weight [out][in][kernel] -> the tap's (out x in)
    for (int o = 0; o < c.out; ++o)
      for (int i = 0; i < c.in; ++i) w(o, i) = c.weight[(static_cast<std::size_t>(o) * c.in + i) * c.kernel + k];
    y.middleCols(lo, hi - lo).noalias() += w * x.middleCols(lo + shift, hi - lo);
  }
  return y;
}

const NpyArray& array(const std::map<std::string, NpyArray>& arrays, const std::string& name,
                      const std::filesystem::path& path) {
  auto it = arrays.find(name);
  if (it == arrays.end()) throw InputError(path.string(), "not a voice detector: no array '" + name + "'");
  return it->second;
}

}  // namespace

std::vector<float> voice_detector_inputs(const std::vector<HopFeature>& hops, const std::vector<float>& hop_mel) {
  const std::size_t n = hops.size();
  if (hop_mel.size() != n * kVoiceMelBands)
    throw InternalError(fmt::format("voice detector: {} mel values for {} hops", hop_mel.size(), n));
  std::vector<float> level(n);
  for (std::size_t j = 0; j < n; ++j) {
    double sum = 0.0;
    for (int b = 0; b < kVoiceMelBands; ++b) sum += hop_mel[j * kVoiceMelBands + b];
    level[j] = static_cast<float>(sum / kVoiceMelBands);
  }
  float loud = 0.0f;
  if (n > 0) {
    std::vector<float> sorted = level;
    auto at = sorted.begin() + static_cast<std::ptrdiff_t>(kLoudQuantile * static_cast<double>(n - 1));
    std::nth_element(sorted.begin(), at, sorted.end());
    loud = *at;
  }
  std::vector<float> out(n * kVoiceInputs);
  for (std::size_t j = 0; j < n; ++j) {
    float* row = out.data() + j * kVoiceInputs;
    for (int b = 0; b < kVoiceMelBands; ++b) row[b] = (hop_mel[j * kVoiceMelBands + b] - loud) / kMelScale;
    row[kVoiceMelBands] = hops[j].voicing;
    row[kVoiceMelBands + 1] =
        hops[j].f0_hz > 0.0f ? static_cast<float>(std::log2(hops[j].f0_hz / kPitchReferenceHz)) : 0.0f;
  }
  return out;
}

VoiceDetector::VoiceDetector(std::vector<VoiceConv> layers) : layers_(std::move(layers)) { check_layers(layers_); }

std::size_t VoiceDetector::parameters() const {
  std::size_t n = 0;
  for (const auto& c : layers_) n += c.weight.size() + c.bias.size();
  return n;
}

std::vector<float> VoiceDetector::probabilities(const std::vector<float>& inputs) const {
  if (inputs.size() % kVoiceInputs != 0) throw InternalError("voice detector: inputs are not whole hops");
  const auto t = static_cast<Eigen::Index>(inputs.size() / kVoiceInputs);
  if (t == 0) return {};
  Matrix x = Eigen::Map<const Matrix>(inputs.data(), kVoiceInputs, t);
  for (std::size_t i = 0; i + 1 < layers_.size(); ++i) {
    Matrix y = convolve(layers_[i], x).cwiseMax(0.0f);  // relu
    x = i == 0 ? std::move(y) : Matrix(x + y);          // the blocks after the first are residual
  }
  const Matrix logit = convolve(layers_.back(), x);
  std::vector<float> p(static_cast<std::size_t>(t));
  for (Eigen::Index j = 0; j < t; ++j) p[static_cast<std::size_t>(j)] = 1.0f / (1.0f + std::exp(-logit(0, j)));
  return p;
}

VoiceDetector VoiceDetector::load(const std::filesystem::path& path) {
  const auto arrays = read_npz(path);
  const auto format = array(arrays, "format", path).to_strings(path.string() + ":format");
  if (format.size() != 1 || format[0] != kVoiceDetectorFormat)
    throw InputError(path.string(), fmt::format("not a voice detector (format is not '{}')", kVoiceDetectorFormat));
  const auto shapes = array(arrays, "layers", path).to_double(path.string() + ":layers");  // [layers][4]
  if (shapes.empty() || shapes.size() % 4 != 0 || shapes.size() / 4 > kMaxLayers)
    throw InputError(path.string(), "voice detector: 'layers' must be a [n][4] table of at most 64 layers");
  std::vector<VoiceConv> layers;
  for (std::size_t i = 0; i < shapes.size() / 4; ++i) {
    VoiceConv c;
    int* fields[4] = {&c.in, &c.out, &c.kernel, &c.dilation};
    for (int f = 0; f < 4; ++f) {
      const double v = shapes[i * 4 + f];
      if (!(v >= 1 && v <= kMaxWidth) || v != std::floor(v))
        throw InputError(path.string(), fmt::format("voice detector: layer {} has a bad shape value {}", i, v));
      *fields[f] = static_cast<int>(v);
    }
    c.weight = array(arrays, fmt::format("layer{}.weight", i), path).to_float(path.string());
    c.bias = array(arrays, fmt::format("layer{}.bias", i), path).to_float(path.string());
    for (float w : c.weight)
      if (!std::isfinite(w)) throw InputError(path.string(), fmt::format("voice detector: layer {} has a non-finite weight", i));
    layers.push_back(std::move(c));
  }
  try {
    return VoiceDetector(std::move(layers));
  } catch (const InternalError& e) {
    throw InputError(path.string(), e.what());
  }
}

void write_voice_detector(const std::filesystem::path& path, const VoiceDetector& detector, const std::string& header) {
  std::map<std::string, NpyArray> arrays;
  arrays["format"] = npy_unicode({kVoiceDetectorFormat}, true);
  arrays["header"] = npy_unicode({header}, true);
  std::vector<float> shapes;
  const auto& layers = detector.layers();
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const VoiceConv& c = layers[i];
    shapes.insert(shapes.end(), {static_cast<float>(c.in), static_cast<float>(c.out), static_cast<float>(c.kernel),
                                 static_cast<float>(c.dilation)});
    arrays[fmt::format("layer{}.weight", i)] =
        npy_float32({static_cast<std::size_t>(c.out), static_cast<std::size_t>(c.in), static_cast<std::size_t>(c.kernel)},
                    c.weight);
    arrays[fmt::format("layer{}.bias", i)] = npy_float32({static_cast<std::size_t>(c.out)}, c.bias);
  }
  arrays["layers"] = npy_float32({layers.size(), 4}, shapes);
  write_npz(path, arrays);
}

std::optional<std::filesystem::path> find_voice_detector() {
  if (const char* named = std::getenv("THINK2SING_VOICE_DETECTOR"); named && *named) {
    if (std::string(named) == "none") return std::nullopt;
    return std::filesystem::path(named);
  }
  return find_data_file("THINK2SING_MODELS", "models", "models", kVoiceDetectorFile);
}

std::vector<Phrase> voice_spans(const std::vector<float>& probability, const VoiceSpanConfig& config) {
  const std::size_t n = probability.size();
  std::vector<double> sum(n + 1, 0.0);
  for (std::size_t j = 0; j < n; ++j) sum[j + 1] = sum[j] + probability[j];
  const auto half = static_cast<std::size_t>(std::lround(0.5 * config.smoothing_s / kHopSeconds));
  std::vector<Phrase> spans;
  bool on = false;
  std::size_t start = 0;
  for (std::size_t j = 0; j <= n; ++j) {
    double p = 0.0;
    if (j < n) {
      const std::size_t lo = j > half ? j - half : 0, hi = std::min(n, j + half + 1);
      p = (sum[hi] - sum[lo]) / static_cast<double>(hi - lo);
    }
    if (!on && j < n && p > config.on) {
      on = true;
      start = j;
    } else if (on && (j == n || p < config.off)) {
      on = false;
      const double s = static_cast<double>(start) * kHopSeconds, e = static_cast<double>(j) * kHopSeconds;
      if (!spans.empty() && s - spans.back().end < config.max_gap_s) spans.back().end = e;
      else spans.push_back({s, e});
    }
  }
  std::erase_if(spans, [&](const Phrase& p) { return p.duration() < config.min_span_s; });
  return spans;
}

double voice_macro_f(const std::vector<std::uint8_t>& decided, const std::vector<std::uint8_t>& truth) {
  const std::size_t n = std::min(decided.size(), truth.size());
  if (n == 0) return 0.0;
  double tp = 0, fp = 0, fn = 0, tn = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const bool d = decided[j] != 0, t = truth[j] != 0;
    tp += d && t;
    fp += d && !t;
    fn += !d && t;
    tn += !d && !t;
  }
  const auto f1 = [](double hit, double false_alarm, double miss) {
    return hit > 0 ? 2 * hit / (2 * hit + false_alarm + miss) : 0.0;
  };
  return 0.5 * (f1(tp, fp, fn) + f1(tn, fn, fp));
}

}  // namespace t2s
