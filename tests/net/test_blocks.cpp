// Output shapes and memory format of every block, CLSA attention, neighbourhood shapes.
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <torch/torch.h>

#include "pcl_smac/core/error.h"
#include "pcl_smac/net/smac_net.h"

using namespace pcl_smac::net;

namespace {
constexpr auto kCL = at::MemoryFormat::ChannelsLast;
torch::Tensor randomCL(std::vector<int64_t> shape) { return torch::randn(shape).contiguous(kCL); }
}  // namespace

TEST(Blocks, NeighbourhoodShapes) {
  EXPECT_EQ(neighbourhoodOffsets(NeighbourhoodShape::Cross, 3).size(), 5u);  // 2K - 1
  EXPECT_EQ(neighbourhoodOffsets(NeighbourhoodShape::Cross, 5).size(), 9u);
  EXPECT_EQ(neighbourhoodOffsets(NeighbourhoodShape::Diamond, 5).size(), 13u);
  EXPECT_EQ(neighbourhoodOffsets(NeighbourhoodShape::Square, 3).size(), 9u);
  const auto dil = neighbourhoodOffsets(NeighbourhoodShape::SquareDilated, 3);
  EXPECT_EQ(dil.size(), 9u);
  EXPECT_EQ(dil.front(), std::make_pair(0, 0));  // centre first
  for (const auto& o : dil) EXPECT_TRUE(std::abs(o.first) % 2 == 0 && std::abs(o.second) % 2 == 0);
  EXPECT_THROW(neighbourhoodOffsets(NeighbourhoodShape::Cross, 4), pcl_smac::Error);
}

TEST(Blocks, ClsaFusedInferenceEqualsTheDifferentiableOps) {
  torch::manual_seed(3);
  for (const auto shape : {NeighbourhoodShape::Cross, NeighbourhoodShape::Diamond, NeighbourhoodShape::Square,
                           NeighbourhoodShape::SquareDilated})
    for (const int kernel : {3, 5})
      // 5 x 9 pixels so that every neighbour of the 5 x 5 shapes leaves the image somewhere;
      // 3 x 300 so that a row spans several of the kernel's column tiles, the last one partial.
      for (const auto& [height, width] : {std::pair<int64_t, int64_t>{5, 9}, {3, 300}}) {
      ClsaConv clsa(6, 7, shape, kernel, 8);
      clsa->eval();
      // Positions up to +-8 m (beyond the 3 m clamp), a third of the pixels empty, 2 scans.
      auto geometry = torch::randn({2, 5, height, width}) * 8.0;
      geometry.select(1, 4).copy_((torch::rand({2, height, width}) > 0.33).to(torch::kFloat));
      geometry = geometry.contiguous(kCL);
      const auto x = randomCL({2, 6, height, width});
      const auto reference = clsa->forwardOps(x, geometry);
      torch::Tensor fused;
      {
        torch::NoGradGuard no_grad;
        fused = clsa(x, geometry);
      }
      ASSERT_EQ(fused.sizes(), reference.sizes());
      EXPECT_TRUE(fused.is_contiguous(kCL));
      EXPECT_LT((fused - reference).abs().max().item<float>(), 1e-5f)
          << "shape " << static_cast<int>(shape) << " kernel " << kernel << " width " << width;
      // And on plain NCHW tensors (the kernel makes the layouts it needs).
      torch::NoGradGuard no_grad;
      EXPECT_LT((clsa(x.contiguous(), geometry.contiguous()) - reference).abs().max().item<float>(), 1e-5f);
    }
}

TEST(Blocks, ClsaAttentionSumsToOnePerChannel) {
  torch::NoGradGuard ng;
  ClsaConv clsa(8, 12, NeighbourhoodShape::Cross, 3, 8);
  const auto geometry = randomCL({2, 5, 6, 10});
  const auto a = clsa->attention(geometry);
  EXPECT_EQ(a.sizes(), (std::vector<int64_t>{5, 2, 8, 6, 10}));
  EXPECT_TRUE(torch::allclose(a.sum(0), torch::ones({2, 8, 6, 10}), 1e-5, 1e-5));
  const auto y = clsa(randomCL({2, 8, 6, 10}), geometry);
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{2, 12, 6, 10}));
  EXPECT_TRUE(y.is_contiguous(kCL));
}

TEST(Blocks, ClsaWithUniformAttentionAveragesTheNeighbourhood) {
  // Zero the last MLP layer: equal attention, so before mixing each channel is the mean
  // of the 5 cross neighbours (zero padded).
  torch::NoGradGuard ng;
  ClsaConv clsa(1, 1, NeighbourhoodShape::Cross, 3, 4);
  for (auto& p : clsa->named_parameters())
    if (p.key().rfind("mlp.4", 0) == 0) p.value().zero_();
  const auto a = clsa->attention(randomCL({1, 5, 3, 3}));
  EXPECT_TRUE(torch::allclose(a, torch::full_like(a, 0.2f)));
}

TEST(Blocks, RelativeGeometryMasksEmptyPixels) {
  // Two pixels in a row: occupied at (0,0) with x = 1, empty at (0,1).
  auto g = torch::zeros({1, 5, 1, 2});
  g[0][0][0][0] = 1.0f;
  g[0][4][0][0] = 1.0f;
  const auto gp = torch::constant_pad_nd(g, {1, 1, 1, 1}, 0.0);
  const auto rel = relativeGeometry(gp, 1, 1, 2, {0, 1});
  // Centre (0,0), neighbour (0,1) empty: deltas zero, neighbour occupancy 0.
  for (int c = 0; c < 5; ++c) EXPECT_EQ(rel[0][c][0][0].item<float>(), 0.0f);
  // Centre (0,1) empty looking at (0,2) (padding): zero too.
  const auto back = relativeGeometry(gp, 1, 1, 2, {0, -1});
  EXPECT_EQ(back[0][4][0][1].item<float>(), 1.0f);  // its left neighbour is occupied
  EXPECT_EQ(back[0][0][0][1].item<float>(), 0.0f);  // but the delta is masked
}

TEST(Blocks, ConvBnActAndClsaBlockShapes) {
  torch::NoGradGuard ng;
  ConvBnAct conv(6, 10, 3, 2);
  conv->eval();
  const auto y = conv(torch::randn({1, 6, 8, 20}));  // NCHW in, channels_last out
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{1, 10, 4, 10}));
  EXPECT_TRUE(y.is_contiguous(kCL));
  NetConfig c;
  c.clsa_layers = 2;
  for (const auto shape : {NeighbourhoodShape::Cross, NeighbourhoodShape::Diamond, NeighbourhoodShape::Square,
                           NeighbourhoodShape::SquareDilated}) {
    c.clsa_shape = shape;
    ClsaBlock block(6, 8, c);
    block->eval();
    const auto z = block(randomCL({2, 6, 7, 12}), randomCL({2, 5, 7, 12}));
    EXPECT_EQ(z.sizes(), (std::vector<int64_t>{2, 8, 7, 12})) << toString(shape);
    EXPECT_TRUE(z.is_contiguous(kCL)) << toString(shape);
  }
}

TEST(Blocks, ClsaAttentionFollowsGeometry) {
  // The attention must depend on the relative geometry: move one neighbour and the
  // weights of that pixel change, while a pixel out of reach keeps its weights.
  torch::NoGradGuard ng;
  torch::manual_seed(1);
  ClsaConv clsa(2, 2, NeighbourhoodShape::Cross, 3, 8);
  auto g = torch::zeros({1, 5, 1, 6});
  for (int col = 0; col < 6; ++col) {
    g[0][0][0][col] = static_cast<float>(col);  // x
    g[0][3][0][col] = 10.0f;                    // range
    g[0][4][0][col] = 1.0f;                     // occupied
  }
  const auto a = clsa->attention(g.contiguous(kCL));
  auto moved = g.clone();
  moved[0][0][0][1] = 2.5f;  // pixel 1 moves next to pixel 2
  const auto b = clsa->attention(moved.contiguous(kCL));
  EXPECT_FALSE(torch::allclose(a.select(4, 0), b.select(4, 0)));  // pixel 0 sees pixel 1
  EXPECT_TRUE(torch::allclose(a.select(4, 4), b.select(4, 4)));   // pixel 4 does not
}

TEST(Blocks, EveryBlockOfTheNetworkIsChannelsLast) {
  torch::NoGradGuard ng;
  NetConfig c;
  c.base_width = 4;
  SmacNet net(c);
  net->eval();
  const int64_t H = 16, W = 64, w = 4;
  const std::map<std::string, std::vector<int64_t>> expected{
      {"clsa", {1, w, H, W}},
      {"cross1", {1, 2 * w, H / 2, W / 2}},
      {"cross2", {1, 4 * w, H / 4, W / 4}},
      {"cross3", {1, 4 * w, H / 8, W / 8}},
      {"bottleneck", {1, 4 * w, H / 8, W / 8}},
      {"sem_up3", {1, 2 * w, H / 4, W / 4}},
      {"sem_up2", {1, w, H / 2, W / 2}},
      {"sem_up1", {1, w, H, W}},
      {"ins_up3", {1, 2 * w, H / 4, W / 4}},
      {"ins_up2", {1, w, H / 2, W / 2}},
      {"ins_up1", {1, w, H, W}},
      {"sem_head", {1, c.num_classes, H, W}},
      {"offset_head", {1, 2, H, W}}};
  std::vector<std::string> seen;
  const BlockObserver observer = [&](const std::string& name, const torch::Tensor& in, const torch::Tensor& out,
                                     double ms) {
    seen.push_back(name);
    ASSERT_TRUE(expected.count(name)) << name;
    EXPECT_EQ(out.sizes().vec(), expected.at(name)) << name;
    EXPECT_TRUE(in.is_contiguous(kCL)) << name << " input";
    EXPECT_TRUE(out.is_contiguous(kCL)) << name << " output";
    EXPECT_GE(ms, 0.0);
  };
  // Plain NCHW input: the network converts it once, at the entrance.
  const auto out = net->forward(torch::randn({1, 6, H, W}), torch::randn({1, 5, H, W}), observer);
  EXPECT_EQ(seen.size(), expected.size());
  EXPECT_TRUE(out.logits.is_contiguous(kCL));
  EXPECT_TRUE(out.offsets.is_contiguous(kCL));
  // Observed and plain forward passes compute the same thing.
  const auto x = randomCL({1, 6, H, W}), g = randomCL({1, 5, H, W});
  EXPECT_TRUE(torch::equal(net->forward(x, g).logits, net->forward(x, g, observer).logits));
}

TEST(Blocks, CrossBlockHalvesResolution) {
  torch::NoGradGuard ng;
  CrossBlock block(8, 16, 2);
  block->eval();
  const auto y = block(randomCL({2, 8, 16, 30}));
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{2, 16, 8, 15}));
  EXPECT_TRUE(y.is_contiguous(kCL));
}

TEST(Blocks, BottleneckAndUpBlockShapes) {
  torch::NoGradGuard ng;
  Bottleneck b(16);
  b->eval();
  EXPECT_EQ(b(randomCL({1, 16, 4, 8})).sizes(), (std::vector<int64_t>{1, 16, 4, 8}));
  UpBlock up(16, 8, 4);
  up->eval();
  const auto y = up(randomCL({1, 16, 4, 8}), randomCL({1, 8, 8, 16}));
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{1, 4, 8, 16}));
  EXPECT_TRUE(y.is_contiguous(kCL));
}

TEST(Blocks, SmacNetOutputsAtAnySize) {
  torch::NoGradGuard ng;
  NetConfig c;
  c.base_width = 4;
  c.num_classes = 7;
  SmacNet net(c);
  net->eval();
  for (const auto& hw : {std::make_pair(16, 64), std::make_pair(13, 37)}) {
    const auto out = net->forward(randomCL({2, 6, hw.first, hw.second}), randomCL({2, 5, hw.first, hw.second}));
    EXPECT_EQ(out.logits.sizes(), (std::vector<int64_t>{2, 7, hw.first, hw.second}));
    EXPECT_EQ(out.offsets.sizes(), (std::vector<int64_t>{2, 2, hw.first, hw.second}));
    EXPECT_EQ(out.features.sizes(), (std::vector<int64_t>{2, c.featureDim(), hw.first, hw.second}));
  }
  EXPECT_EQ(net->smaLogits(torch::randn({9, c.featureDim()})).sizes(), (std::vector<int64_t>{9, 5}));
}

TEST(Blocks, WidthMultiplierScalesParameters) {
  NetConfig small, big;
  small.base_width = 8;
  big.base_width = 16;
  SmacNet a(small), b(big);
  const double ratio = static_cast<double>(parameterCount(*b)) / parameterCount(*a);
  EXPECT_GT(ratio, 3.0);  // convolutions dominate: ~4x for 2x width
  EXPECT_LT(ratio, 4.5);
}

TEST(Blocks, ConfigValidation) {
  NetConfig c;
  c.base_width = 2;
  EXPECT_THROW(c.validate(), pcl_smac::Error);
  EXPECT_THROW(NetConfig::preset("huge"), pcl_smac::Error);
  EXPECT_THROW(parseNeighbourhoodShape("hexagon"), pcl_smac::Error);
  EXPECT_EQ(parseNeighbourhoodShape("square-dilated"), NeighbourhoodShape::SquareDilated);
}

namespace {
// BatchNorm statistics and affine parameters far from the initial ones, so that folding
// them is visible.
void randomiseBatchNorm(torch::nn::Module& m) {
  torch::NoGradGuard ng;
  for (auto& b : m.named_buffers())
    if (b.key().find("running_mean") != std::string::npos) b.value().normal_(0.0, 0.5);
    else if (b.key().find("running_var") != std::string::npos) b.value().uniform_(0.2, 3.0);
  for (auto& p : m.named_parameters())
    if (p.key().find("bn.") != std::string::npos) p.value().uniform_(0.5, 1.5);
}
}  // namespace

TEST(Blocks, FoldedBatchNormGivesTheSameNetworkOutputs) {
  torch::manual_seed(3);
  NetConfig c;
  c.base_width = 4;
  SmacNet net(c);
  randomiseBatchNorm(*net);
  net->eval();
  const auto x = randomCL({1, 6, 16, 64}), g = randomCL({1, 5, 16, 64});
  torch::NoGradGuard ng;
  const NetOutput reference = net->forward(x, g);
  EXPECT_GT(foldBatchNorm(*net), 20);
  const NetOutput folded = net->forward(x, g);
  EXPECT_LT((folded.logits - reference.logits).abs().max().item<float>(), 1e-4f);
  EXPECT_LT((folded.offsets - reference.offsets).abs().max().item<float>(), 1e-4f);
  EXPECT_FALSE(torch::equal(folded.logits, reference.logits));  // the folded path did run
  EXPECT_TRUE(folded.logits.is_contiguous(kCL));
}

TEST(Blocks, FoldedBatchNormLeavesTrainingAndGradientsAlone) {
  torch::manual_seed(4);
  ConvBnAct plain(8, 16, 3, 2, 1), folded(8, 16, 3, 2, 1);
  randomiseBatchNorm(*plain);
  {
    torch::NoGradGuard ng;
    for (std::size_t i = 0; i < plain->parameters().size(); ++i)
      folded->parameters()[i].copy_(plain->parameters()[i]);
    for (std::size_t i = 0; i < plain->buffers().size(); ++i) folded->buffers()[i].copy_(plain->buffers()[i]);
  }
  folded->eval();
  folded->foldBatchNorm();
  EXPECT_TRUE(folded->folded());
  const auto x = randomCL({2, 8, 12, 20});
  // Eval with gradients (the trainer's eval-mode losses): the two layers, gradients flow.
  plain->eval();
  const auto with_grad = folded(x);
  EXPECT_TRUE(with_grad.requires_grad());
  EXPECT_TRUE(torch::equal(with_grad, plain(x)));
  // Training mode: batch statistics, running statistics updated, exactly as unfolded.
  plain->train();
  folded->train();
  {
    torch::NoGradGuard ng;
    EXPECT_TRUE(torch::equal(folded(x), plain(x)));
  }
  for (std::size_t i = 0; i < plain->buffers().size(); ++i)
    EXPECT_TRUE(torch::equal(folded->buffers()[i], plain->buffers()[i]));
  folded->unfoldBatchNorm();
  EXPECT_FALSE(folded->folded());
}

TEST(Blocks, FoldedConvolutionOfPartsEqualsTheConvolutionOfTheirConcatenation) {
  torch::manual_seed(5);
  for (const bool relu : {true, false}) {
    ConvBnAct conv(12, 7, 3, 1, 2, relu);
    randomiseBatchNorm(*conv);
    conv->eval();
    const auto a = randomCL({2, 5, 9, 30}), b = randomCL({2, 4, 9, 30}), c = torch::randn({2, 3, 9, 30});  // c NCHW
    torch::NoGradGuard ng;
    const auto reference = conv(torch::cat({a, b, c.contiguous(kCL)}, 1));
    EXPECT_TRUE(torch::equal(conv->forwardConcatenated({a, b, c}), reference));  // unfolded: the concatenation
    conv->foldBatchNorm();
    const auto split = conv->forwardConcatenated({a, b, c});
    EXPECT_LT((split - reference).abs().max().item<float>(), 1e-4f) << "relu " << relu;
    EXPECT_TRUE(split.is_contiguous(kCL));
    if (relu) {
      EXPECT_GE(split.min().item<float>(), 0.0f);
    }
    EXPECT_THROW(conv->forwardConcatenated({a, b}), pcl_smac::Error);  // 9 channels for a 12-channel convolution
  }
}
