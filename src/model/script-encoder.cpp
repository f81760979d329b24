#include "script-encoder.h"

#include <torch/script.h>

#include <cstring>
#include <sstream>

#include "think2sing/core/error.h"
#include "think2sing/model/model-config.h"

namespace t2s::model {

torch::Tensor ScriptEncoder::forward(const torch::Tensor& input) const {
  torch::NoGradGuard frozen;
  return module->forward({input}).toTensor();
}

void ScriptEncoder::to(const torch::Device& device) const {
  if (module) module->to(device);
}

namespace {

// Loads the module (eval mode, parameters frozen) and runs `probe` on it; returns C.
ScriptEncoder load_script(std::string bytes, const std::string& name, const char* what, const torch::Tensor& probe,
                          const std::string& contract) {
  ScriptEncoder enc;
  try {
    std::istringstream in(bytes);
    enc.module = std::make_shared<torch::jit::Module>(torch::jit::load(in, torch::Device(torch::kCPU)));
  } catch (const c10::Error& e) {
    throw InputError(name, std::string("not a TorchScript module (") + what + " encoder): " + e.what_without_backtrace());
  } catch (const std::exception& e) {
    throw InputError(name, std::string("not a TorchScript module (") + what + " encoder): " + e.what());
  }
  enc.module->eval();
  for (const auto& p : enc.module->parameters()) p.set_requires_grad(false);
  torch::Tensor out;
  try {
    out = enc.forward(probe);
  } catch (const std::exception& e) {
    throw InputError(name, std::string(what) + " encoder: forward on " + contract + " failed: " + e.what());
  }
  const int64_t rank = probe.dim() == 3 ? 3 : 2;  // audio [B, L, C], text [N, C]
  if (out.dim() != rank || out.size(0) != probe.size(0) || (rank == 3 && out.size(1) != probe.size(1)) ||
      out.scalar_type() != torch::kFloat32 || out.size(-1) < 1)
    throw InputError(name, std::string(what) + " encoder must map " + contract + " -> " +
                               (rank == 3 ? "[B, L, C]" : "[N, C]") + " float32, gave " + c10::str(out.sizes()) + " " +
                               c10::toString(out.scalar_type()));
  enc.out_dim = out.size(-1);
  enc.bytes = std::move(bytes);
  return enc;
}

torch::Tensor bytes_tensor(const std::string& bytes) {
  auto t = torch::empty({static_cast<int64_t>(bytes.size())}, torch::kUInt8);
  std::memcpy(t.data_ptr<uint8_t>(), bytes.data(), bytes.size());
  return t;
}

}  // namespace

ScriptEncoder load_audio_script(std::string bytes, const std::string& name) {
  return load_script(std::move(bytes), name, "audio", torch::zeros({2, 8, kAudioChannels}), "[B, L, 84] float32");
}

ScriptEncoder load_text_script(std::string bytes, const std::string& name, int max_tokens) {
  return load_script(std::move(bytes), name, "text", torch::ones({2, max_tokens}, torch::kLong), "[N, K] int64 token ids");
}

void write_plugged_encoders(torch::serialize::OutputArchive& root, const PluggedEncoders& e) {
  if (e.audio) root.write("audio_encoder_script", bytes_tensor(e.audio.bytes));
  if (e.text) root.write("text_encoder_script", bytes_tensor(e.text.bytes));
}

PluggedEncoders read_plugged_encoders(torch::serialize::InputArchive& root, int audio_dim, int text_dim, int max_tokens,
                                      const std::string& name) {
  PluggedEncoders e;
  auto read = [&](const char* key, int dim, auto load) {
    if (dim <= 0) return ScriptEncoder{};
    torch::Tensor t;
    if (!root.try_read(key, t)) throw InputError(name, std::string("checkpoint has no ") + key);
    t = t.cpu().contiguous();
    std::string bytes(reinterpret_cast<const char*>(t.data_ptr<uint8_t>()), static_cast<std::size_t>(t.numel()));
    ScriptEncoder s = load(std::move(bytes));
    if (s.out_dim != dim)
      throw InputError(name, std::string(key) + " gives width " + std::to_string(s.out_dim) + ", the config " +
                                 std::to_string(dim));
    return s;
  };
  e.audio = read("audio_encoder_script", audio_dim, [&](std::string b) { return load_audio_script(std::move(b), name); });
  e.text = read("text_encoder_script", text_dim,
                [&](std::string b) { return load_text_script(std::move(b), name, max_tokens); });
  return e;
}

}  // namespace t2s::model
