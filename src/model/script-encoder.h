#pragma once
// Pretrained TorchScript encoders plugged in place of the built-in audio / subtitle text encoders
// (`think2sing train --audio-encoder A.pt --text-encoder T.pt`). Contract (docs/TRAINING.md):
//   audio: forward(x) with x [B, L, 84] float32 normalised frame features -> [B, L, C]
//   text:  forward(tokens) with tokens [N, K] int64 ids of model/subtitle-tokenizer.h (0 = pad) -> [N, C]
// The module is frozen (eval mode, no gradients); a trainable Linear(C -> D) adapter of the network
// maps its output to the model width. The TorchScript bytes are stored in checkpoints, so a
// checkpoint stays self-contained. Internal header (includes torch, not torch/script.h).
#include <torch/torch.h>

#include <memory>
#include <string>

namespace torch::jit {
struct Module;
}

namespace t2s::model {

struct ScriptEncoder {
  std::shared_ptr<torch::jit::Module> module;  // null = not plugged
  std::string bytes;                           // the TorchScript archive (as saved by torch.jit.save)
  int64_t out_dim = 0;                         // C
  explicit operator bool() const { return module != nullptr; }
  // Runs the frozen module (no gradients): returns its output tensor.
  torch::Tensor forward(const torch::Tensor& input) const;
  void to(const torch::Device& device) const;
};

// Loads an audio / text encoder from TorchScript bytes and probes it on a small input to find C.
// `name` (the file, or the checkpoint) is used in errors: InputError when the bytes are not a
// TorchScript module or the module does not follow the contract.
ScriptEncoder load_audio_script(std::string bytes, const std::string& name);
ScriptEncoder load_text_script(std::string bytes, const std::string& name, int max_tokens);

// The encoders of one network: each may be plugged or not.
struct PluggedEncoders {
  ScriptEncoder audio, text;
};

// Checkpoint archive entries "audio_encoder_script" / "text_encoder_script" (uint8 tensors).
void write_plugged_encoders(torch::serialize::OutputArchive& root, const PluggedEncoders& encoders);
// Reads the entries a config needs (audio_encoder_dim / text_encoder_dim > 0); InputError(name, ...)
// when one is missing or its output width differs from the config's.
PluggedEncoders read_plugged_encoders(torch::serialize::InputArchive& root, int audio_dim, int text_dim,
                                      int max_tokens, const std::string& name);

}  // namespace t2s::model
