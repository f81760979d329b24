#pragma once
// A tiny generator configuration (D = 32, one layer per block, 50 diffusion steps) for fast unit tests.
#include "think2sing/model/model-config.h"

namespace t2s::test {

inline ModelConfig tiny_config(ModelVariant v = ModelVariant::kFull) {
  ModelConfig c = model_preset("small", v, 12);
  c.d_model = 32;
  c.heads = 2;
  c.text_dim = 32;
  c.i2m_dim = 32;
  c.audio_layers = c.init_layers = c.mapper_layers = c.i2m_layers = 1;
  c.diffusion_steps = 50;
  return c;
}

}  // namespace t2s::test
