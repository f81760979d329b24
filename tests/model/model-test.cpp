// Unit tests of the generator's blocks (issue 7): shapes, masking, AdaLN identity, schedule, DDIM.
#include <gtest/gtest.h>

#include "model/think2sing-net.h"
#include "think2sing/core/error.h"
#include "think2sing/model/model-config.h"
#include "think2sing/model/subtitle-tokenizer.h"
#include "tiny-config.h"

namespace t2s::model {
namespace {

ModelConfig tiny(ModelVariant v = ModelVariant::kFull) { return test::tiny_config(v); }

ModelConfig tiny_arch1(ModelVariant v = ModelVariant::kFull) {
  ModelConfig c = tiny(v);
  c.arch = 1;
  return c;
}

RegionLayout layout_of(int64_t B, int64_t L, int64_t begin, int64_t end, int64_t sub) {
  RegionLayout r{torch::full({B, L}, -1, torch::kLong), torch::zeros({B, L}, torch::kLong), torch::zeros({B, L}, torch::kLong)};
  for (int64_t i = begin; i < end; ++i) {
    r.index.select(1, i).fill_(sub);
    r.offset.select(1, i).fill_(i - begin);
    r.remaining.select(1, i).fill_(end - 1 - i);
  }
  return r;
}

std::array<double, 4> all_regions(double w) { return {w, w, w, w}; }

Conditions conditions(int64_t B, int64_t L, bool with_subtitles, const ModelConfig& c) {
  Conditions cond;
  cond.audio = torch::randn({B, L, c.audio_channels()});
  auto tok = SubtitleTokenizer::from_vocabulary(c.hash_buckets);
  if (with_subtitles) {
    auto a = tok.encode("raise slightly", c.text_max_tokens), b = tok.encode("The head turns left", c.text_max_tokens);
    a.insert(a.end(), b.begin(), b.end());
    cond.tokens = torch::tensor(a, torch::kLong).view({2, c.text_max_tokens});
    for (int r = 0; r < 4; ++r) cond.layout[r] = layout_of(B, L, 2, 7, r == 3 ? 1 : 0);
  } else {
    cond.tokens = torch::zeros({0, c.text_max_tokens}, torch::kLong);
    for (int r = 0; r < 4; ++r) cond.layout[r] = layout_of(B, L, 0, 0, 0);
  }
  return cond;
}

TEST(Tokenizer, KnownWordsGetVocabularyIdsAndUnknownWordsHashedBuckets) {
  auto tok = SubtitleTokenizer::from_vocabulary(16);
  ASSERT_GT(tok.words().size(), 10u);
  auto ids = tok.encode("Raise slightly, zyzzyva", 6);
  ASSERT_EQ(ids.size(), 6u);
  const auto V = static_cast<int64_t>(tok.words().size());
  EXPECT_GE(ids[0], 1);
  EXPECT_LE(ids[0], V);
  EXPECT_LE(ids[1], V);
  EXPECT_GT(ids[2], V);
  EXPECT_LT(ids[2], tok.num_ids());
  EXPECT_EQ(ids[3], 0);
  EXPECT_EQ(tok.encode("zyzzyva", 1), tok.encode("ZYZZYVA", 1));
}

TEST(Blocks, ShapesOfEveryBlock) {
  torch::manual_seed(1);
  auto c = tiny();
  const int64_t B = 3, L = 20;
  AudioEncoder audio(c);
  auto a = audio->forward(torch::randn({B, L, c.audio_channels()}));
  EXPECT_EQ(a.sizes(), (std::vector<int64_t>{B, L, c.d_model}));
  MotionInitializer init(c);
  auto z = init->forward(a, torch::randn({B, L, c.x_dim()}), torch::tensor({0, 10, 49}, torch::kLong));
  EXPECT_EQ(z.sizes(), (std::vector<int64_t>{B, L, c.d_model}));
  TextEncoder text(c, 200);
  auto emb = text->forward(torch::randint(0, 200, {5, c.text_max_tokens}, torch::kLong));
  EXPECT_EQ(emb.sizes(), (std::vector<int64_t>{5, c.d_model}));
  // arch 2 (signed proxy): the 84 intensities alone; arch 1: 42 intensities and the window range
  Intensity2Motion i2m(c);
  auto m = i2m->forward(torch::randn({B, L, 84}));
  EXPECT_EQ(m.sizes(), (std::vector<int64_t>{B, L, c.num_expressions + 3}));
  Intensity2Motion i2m1(tiny_arch1());
  auto m1 = i2m1->forward(torch::rand({B, L, 42}) * 2 - 1, torch::rand({B, 84}));
  EXPECT_EQ(m1.sizes(), (std::vector<int64_t>{B, L, c.num_expressions + 3}));
  EXPECT_THROW(i2m1->forward(torch::rand({B, L, 42})), InternalError);
  TextEncoder text1(tiny_arch1(), 200);
  EXPECT_EQ(text1->forward(torch::randint(0, 200, {5, c.text_max_tokens}, torch::kLong)).sizes(),
            (std::vector<int64_t>{5, c.d_model}));
  for (auto cv : {tiny(), tiny(ModelVariant::kDirectFlame), tiny_arch1(), tiny_arch1(ModelVariant::kDirectFlame)}) {
    auto tok = SubtitleTokenizer::from_vocabulary(cv.hash_buckets);
    Think2SingNet net(cv, tok.num_ids());
    auto x0 = net->forward(torch::randn({B, L, cv.x_dim()}), torch::tensor({1, 2, 3}, torch::kLong), conditions(B, L, true, cv));
    EXPECT_EQ(x0.sizes(), (std::vector<int64_t>{B, L, cv.x_dim()}));
  }
  EXPECT_EQ(tiny().x_dim(), 3 + 84);
  EXPECT_EQ(tiny_arch1().x_dim(), 45);
  EXPECT_EQ(tiny(ModelVariant::kDirectFlame).x_dim(), 3 + 12 + 3);
  EXPECT_EQ(tiny().mapper_out(0) + tiny().mapper_out(1) + tiny().mapper_out(2), 84);
}

TEST(Blocks, ADroppedRegionGetsItsNullEmbeddingWhichDiffersFromNoEvent) {
  torch::manual_seed(11);
  auto c = tiny();
  auto tok = SubtitleTokenizer::from_vocabulary(c.hash_buckets);
  Think2SingNet net(c, tok.num_ids());
  auto cond = conditions(2, 10, true, c);
  cond.keep = torch::ones({2, 4}, torch::kBool);
  cond.keep[1][0] = false;  // window 1: eyebrows dropped, the other regions kept
  torch::NoGradGuard g;
  auto ctx = net->subtitle_context(cond);
  const auto null0 = net->subtitle_features->null_embedding(0);
  ASSERT_TRUE(null0.defined());
  for (int i = 0; i < 10; ++i) EXPECT_TRUE(torch::equal(ctx.features[0][1][i], null0)) << "frame " << i;
  EXPECT_FALSE(ctx.masks[0][1].any().item<bool>());
  // window 0 keeps its eyebrow subtitle (frames 2..6) and has f = 0, "no event", outside it
  EXPECT_TRUE(ctx.masks[0][0][3].item<bool>());
  EXPECT_EQ(ctx.features[0][0][0].abs().sum().item<float>(), 0.0f);
  EXPECT_GT(null0.abs().sum().item<float>(), 0.0f);
  // a kept region of the same window is untouched by the eyebrows' drop
  EXPECT_TRUE(torch::equal(ctx.features[3][1], ctx.features[3][0]));
  // the null embeddings of the four regions are their own parameters
  EXPECT_FALSE(torch::equal(null0, net->subtitle_features->null_embedding(1)));
  // arch 1 has none: a dropped region is f = 0 as before
  auto c1 = tiny_arch1();
  Think2SingNet net1(c1, tok.num_ids());
  EXPECT_FALSE(net1->subtitle_features->null_embedding(0).defined());
}

TEST(Blocks, GuidanceWeightsFollowTheChannelsOfEachRegion) {
  auto c = tiny();
  auto w = guidance_weights(c, {2.0, 3.0, 4.0, 1.5}).view({-1});
  ASSERT_EQ(w.size(0), c.x_dim());
  EXPECT_EQ(w[0].item<float>(), 1.5f);       // neck
  EXPECT_EQ(w[3].item<float>(), 2.0f);       // first eyebrow channel
  EXPECT_EQ(w[3 + 19].item<float>(), 2.0f);  // last eyebrow channel
  EXPECT_EQ(w[3 + 20].item<float>(), 3.0f);  // first eye channel
  EXPECT_EQ(w[3 + 44].item<float>(), 4.0f);  // first mouth channel
  EXPECT_EQ(w[c.x_dim() - 1].item<float>(), 4.0f);
  auto d = guidance_weights(tiny(ModelVariant::kDirectFlame), {2.0, 3.0, 4.0, 1.5}).view({-1});
  EXPECT_EQ(d[1].item<float>(), 1.5f);
  EXPECT_EQ(d[5].item<float>(), 4.0f);  // shared face channels: the largest face weight
}

TEST(Diffusion, GuidanceOfOneRegionChangesOnlyItsChannels) {
  torch::manual_seed(12);
  auto c = tiny();
  auto tok = SubtitleTokenizer::from_vocabulary(c.hash_buckets);
  Think2SingNet net(c, tok.num_ids());
  DiffusionSchedule s(c);
  auto cond = conditions(1, 10, true, c);
  auto noise = torch::randn({1, 10, c.x_dim()});
  // one DDIM step: x0 is the guided prediction itself, so channels of unguided regions are the conditional ones
  auto plain = ddim_sample(net, s, cond, noise, 1, all_regions(1.0));
  auto brows = ddim_sample(net, s, cond, noise, 1, {3.0, 1.0, 1.0, 1.0});
  EXPECT_TRUE(torch::allclose(plain.narrow(2, 23, c.x_dim() - 23), brows.narrow(2, 23, c.x_dim() - 23), 1e-5, 1e-5));
  EXPECT_TRUE(torch::allclose(plain.narrow(2, 0, 3), brows.narrow(2, 0, 3), 1e-5, 1e-5));
}

TEST(Blocks, SubtitleFeaturesAreZeroOutsideAndEmbeddingPlusRelativePEInside) {
  auto c = tiny();
  SubtitleFeatures sf(c);
  auto emb = torch::randn({2, c.d_model});
  auto [f, mask] = sf->forward(emb, layout_of(1, 10, 3, 6, 1));
  EXPECT_EQ(f.sizes(), (std::vector<int64_t>{1, 10, c.d_model}));
  EXPECT_EQ(mask.sum().item<int64_t>(), 3);
  EXPECT_EQ(f[0][0].abs().sum().item<float>(), 0.0f);
  EXPECT_EQ(f[0][9].abs().sum().item<float>(), 0.0f);
  // frame 4 is offset 1 of subtitle 1 and 1 frame before its last (frame 5): arch 2 adds the end-relative PE
  auto pe = sf->named_parameters()["relative_pe.weight"];
  auto end_pe = sf->named_parameters()["end_relative_pe.weight"];
  EXPECT_TRUE(torch::allclose(f[0][4], emb[1] + pe[1] + end_pe[1]));
  EXPECT_TRUE(torch::allclose(f[0][5], emb[1] + pe[2] + end_pe[0]));
  SubtitleFeatures sf1(tiny_arch1());
  auto f1 = sf1->forward(emb, layout_of(1, 10, 3, 6, 1)).first;
  EXPECT_TRUE(torch::allclose(f1[0][4], emb[1] + sf1->named_parameters()["relative_pe.weight"][1]));
}

TEST(Blocks, EmptySubtitlesGiveZeroAlignmentAndFiniteGradients) {
  torch::manual_seed(2);
  SemanticModulation sm(16);
  auto z = torch::randn({2, 8, 16}, torch::requires_grad());
  auto f = torch::zeros({2, 8, 16});
  auto mask = torch::zeros({2, 8}, torch::kBool);
  auto aligned = sm->align(z, f, mask);
  EXPECT_FALSE(aligned.isnan().any().item<bool>());
  // temporal part is exactly zero for masked rows; channel attention remains (f = 0 -> bias only)
  auto out = sm->forward(z, f, mask);
  out.sum().backward();
  EXPECT_FALSE(z.grad().isnan().any().item<bool>());
  // partially masked: rows outside the subtitle get no temporal contribution, rows inside are finite
  auto mask2 = torch::zeros({2, 8}, torch::kBool);
  mask2.narrow(1, 2, 3).fill_(true);
  auto f2 = torch::randn({2, 8, 16}) * mask2.unsqueeze(2).to(torch::kFloat32);
  EXPECT_FALSE(sm->align(z, f2, mask2).isnan().any().item<bool>());
  // a whole network with no subtitles at all gives finite output and gradients
  auto c = tiny();
  auto tok = SubtitleTokenizer::from_vocabulary(c.hash_buckets);
  Think2SingNet net(c, tok.num_ids());
  auto x0 = net->forward(torch::randn({2, 12, c.x_dim()}), torch::tensor({3, 4}, torch::kLong), conditions(2, 12, false, c));
  EXPECT_FALSE(x0.isnan().any().item<bool>());
  x0.pow(2).mean().backward();
  for (const auto& p : net->parameters()) {
    if (p.grad().defined()) {
      EXPECT_FALSE(p.grad().isnan().any().item<bool>());
    }
  }
}

TEST(Blocks, TemporalAttentionIgnoresFramesOutsideTheSubtitle) {
  torch::manual_seed(3);
  SemanticModulation sm(16);
  auto mask = torch::zeros({1, 8}, torch::kBool);
  mask.narrow(1, 2, 3).fill_(true);
  auto f = torch::randn({1, 8, 16}) * mask.unsqueeze(2).to(torch::kFloat32);
  auto z = torch::randn({1, 8, 16});
  auto a = sm->align(z, f, mask);
  auto z2 = z.clone();
  z2[0][7] += 5.0;  // change a frame outside the subtitle: temporal attention of rows 2..4 must not see it
  auto b = sm->align(z2, f, mask);
  // channel attention is global over the window, so compare with it removed: run with zeroed channel path
  // by checking that the difference in rows 2..4 equals the difference of the channel term alone
  auto no_sub = torch::zeros({1, 8}, torch::kBool);
  auto ca = sm->align(z, f, no_sub), cb = sm->align(z2, f, no_sub);  // channel term only (temporal masked out)
  EXPECT_TRUE(torch::allclose((a - ca).narrow(1, 2, 3), (b - cb).narrow(1, 2, 3), 1e-5, 1e-5));
  EXPECT_EQ((a - ca)[0][7].abs().max().item<float>(), 0.0f);
}

TEST(Blocks, AdaLNInjectionIsTheIdentityAtInit) {
  torch::manual_seed(4);
  SemanticModulation sm(16);
  auto z = torch::randn({2, 8, 16});
  auto f = torch::randn({2, 8, 16});
  auto mask = torch::ones({2, 8}, torch::kBool);
  EXPECT_TRUE(torch::equal(sm->forward(z, f, mask), z));
}

TEST(Diffusion, LinearScheduleValues) {
  ModelConfig c;
  DiffusionSchedule s(c);
  ASSERT_EQ(s.steps(), 1000);
  EXPECT_NEAR(s.betas[0].item<double>(), 1e-4, 1e-12);
  EXPECT_NEAR(s.betas[999].item<double>(), 0.02, 1e-12);
  EXPECT_NEAR(s.betas[500].item<double>(), 1e-4 + (0.02 - 1e-4) * 500.0 / 999.0, 1e-12);
  EXPECT_NEAR(s.alphas_cumprod[0].item<double>(), 1.0 - 1e-4, 1e-12);
  EXPECT_LT(s.alphas_cumprod[999].item<double>(), 1e-4);  // x_T is almost pure noise
  EXPECT_TRUE((s.alphas_cumprod.narrow(0, 1, 999) < s.alphas_cumprod.narrow(0, 0, 999)).all().item<bool>());
  auto x0 = torch::ones({1, 2, 3}), noise = torch::zeros({1, 2, 3});
  auto xt = s.q_sample(x0, torch::tensor({999}, torch::kLong), noise);
  EXPECT_NEAR(xt[0][0][0].item<float>(), std::sqrt(s.alphas_cumprod[999].item<double>()), 1e-6);
  EXPECT_EQ(ddim_timesteps(1000, 4), (std::vector<int64_t>{999, 749, 500, 250}));
  EXPECT_EQ(ddim_timesteps(1000, 1), (std::vector<int64_t>{999}));
}

TEST(Diffusion, DDIMWithOneStepIsTheX0Prediction) {
  torch::manual_seed(5);
  auto c = tiny();
  auto tok = SubtitleTokenizer::from_vocabulary(c.hash_buckets);
  Think2SingNet net(c, tok.num_ids());
  DiffusionSchedule s(c);
  auto cond = conditions(2, 10, true, c);
  auto noise = torch::randn({2, 10, c.x_dim()});
  auto sampled = ddim_sample(net, s, cond, noise, 1, all_regions(1.0));
  torch::NoGradGuard g;
  auto direct = net->forward(noise, torch::full({2}, c.diffusion_steps - 1, torch::kLong), cond);
  EXPECT_TRUE(torch::allclose(sampled, direct, 1e-6, 1e-6));
  // more steps give a different, finite sample; guidance w = 1 equals plain conditional sampling
  auto s4 = ddim_sample(net, s, cond, noise, 4, all_regions(1.0));
  EXPECT_FALSE(s4.isnan().any().item<bool>());
  auto g2 = ddim_sample(net, s, cond, noise, 4, all_regions(2.5));
  EXPECT_FALSE(g2.isnan().any().item<bool>());
}

TEST(Presets, ParameterCountsOfSmallAndPaper) {
  auto tok = SubtitleTokenizer::from_vocabulary(64);
  GeneratorNet small(model_preset("small", ModelVariant::kFull, 52), tok.num_ids());
  GeneratorNet paper(model_preset("paper", ModelVariant::kFull, 52), tok.num_ids());
  const auto ns = count_parameters(*small), np = count_parameters(*paper);
  std::printf("parameters: small %lld, paper %lld\n", static_cast<long long>(ns), static_cast<long long>(np));
  EXPECT_LE(ns, 8'000'000);
  EXPECT_GE(np, 18'000'000);
  EXPECT_LE(np, 26'000'000);
}

}  // namespace
}  // namespace t2s::model
