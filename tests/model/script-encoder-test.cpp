// Pretrained TorchScript encoders in the network (issue 7) and the compute-device rule.
#include <gtest/gtest.h>

#include <torch/cuda.h>
#include <torch/script.h>

#include <sstream>

#include "model/compute-device.h"
#include "model/script-encoder.h"
#include "model/think2sing-net.h"
#include "think2sing/core/error.h"
#include "tiny-config.h"

namespace t2s::model {
namespace {

std::string script_bytes(torch::jit::Module& m) {
  std::ostringstream out;
  m.save(out);
  return out.str();
}


TEST(ScriptEncoder, PluggedAudioEncoderIsFrozenAndItsAdapterTrains) {
  torch::jit::Module m("Enc");
  m.register_parameter("w", torch::randn({84, 6}), false);
  m.define("def forward(self, x):\n    return torch.relu(torch.matmul(x, self.w))\n");
  ScriptEncoder enc = load_audio_script(script_bytes(m), "enc.pt");
  EXPECT_EQ(enc.out_dim, 6);
  ModelConfig c = test::tiny_config();
  c.audio_encoder_dim = 6;
  AudioEncoder audio(c, enc);
  // only the adapter is a trainable parameter
  auto params = audio->named_parameters();
  ASSERT_EQ(params.size(), 2u);
  EXPECT_TRUE(params.contains("adapter.weight"));
  auto y = audio->forward(torch::randn({3, 10, 84}));
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{3, 10, 32}));
  y.sum().backward();
  EXPECT_TRUE(params["adapter.weight"].grad().defined());
  for (const auto& p : enc.module->parameters()) {
    EXPECT_FALSE(p.requires_grad());
    EXPECT_FALSE(p.grad().defined());
  }
}

TEST(ScriptEncoder, PluggedTextEncoderMapsTokenIdsToTheModelWidth) {
  torch::jit::Module m("Text");
  m.register_parameter("emb", torch::randn({100, 5}), false);
  m.define("def forward(self, t):\n    return torch.embedding(self.emb, torch.remainder(t, 100)).sum(1)\n");
  ModelConfig c = test::tiny_config();
  ScriptEncoder enc = load_text_script(script_bytes(m), "text.pt", c.text_max_tokens);
  EXPECT_EQ(enc.out_dim, 5);
  c.text_encoder_dim = 5;
  TextEncoder text(c, 200, enc);
  auto y = text->forward(torch::randint(0, 200, {4, c.text_max_tokens}, torch::kLong));
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{4, c.d_model}));
  // a whole network with both plugged runs forward and is the same after a round trip through bytes
  torch::jit::Module a("A");
  a.register_parameter("w", torch::randn({84, 7}), false);
  a.define("def forward(self, x):\n    return torch.matmul(x, self.w)\n");
  PluggedEncoders both{load_audio_script(script_bytes(a), "a.pt"), enc};
  c.audio_encoder_dim = 7;
  GeneratorNet net(c, 200, both);
  torch::serialize::OutputArchive out;
  write_plugged_encoders(out, net->plugged());
  std::ostringstream bytes;
  out.save_to(bytes);
  torch::serialize::InputArchive in;
  std::istringstream is(bytes.str());
  in.load_from(is);
  PluggedEncoders back = read_plugged_encoders(in, 7, 5, c.text_max_tokens, "ckpt");
  auto x = torch::randn({2, 9, 84});
  EXPECT_TRUE(torch::equal(back.audio.forward(x), both.audio.forward(x)));
  EXPECT_THROW(read_plugged_encoders(in, 8, 5, c.text_max_tokens, "ckpt"), InputError);  // width differs
}

TEST(ScriptEncoder, NotAModuleOrAWrongContractIsAnInputError) {
  EXPECT_THROW(load_audio_script("plain text", "x.pt"), InputError);
  torch::jit::Module flat("Flat");
  flat.define("def forward(self, x):\n    return x.sum(2)\n");  // [B, L]: no channel axis
  EXPECT_THROW(load_audio_script(script_bytes(flat), "flat.pt"), InputError);
  torch::jit::Module ints("Ints");
  ints.define("def forward(self, x):\n    return x.long()\n");  // int64 output
  EXPECT_THROW(load_audio_script(script_bytes(ints), "ints.pt"), InputError);
  torch::jit::Module ids("Ids");
  ids.define("def forward(self, x):\n    return x.float() + 1.0\n");  // [N, K] -> [N, C = K] float: valid
  EXPECT_EQ(load_text_script(script_bytes(ids), "ids.pt", 16).out_dim, 16);
}

TEST(ComputeDevice, SpecsResolveOrAreRefused) {
  EXPECT_TRUE(resolve_device("cpu").is_cpu());
  EXPECT_EQ(resolve_device("auto").is_cuda(), torch::cuda::is_available() && torch::cuda::device_count() > 0);
  if (!torch::cuda::is_available()) {
    EXPECT_THROW(resolve_device("cuda"), UserError);
    EXPECT_THROW(resolve_device("cuda:0"), UserError);
  }
  EXPECT_THROW(resolve_device("gpu"), UserError);
  EXPECT_THROW(resolve_device("cuda:x"), UserError);
}

}  // namespace
}  // namespace t2s::model
