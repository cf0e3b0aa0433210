// The Elman network against hand-computed values; the sigmoid; gene decoding.
#include <gtest/gtest.h>

#include <cmath>

#include "elman.hpp"

using namespace gaitevo;

TEST(Sigmoid, IsBipolarAndOddWithSlopeAlpha) {
  EXPECT_DOUBLE_EQ(bipolar_sigmoid(0.0, 1.0), 0.0);
  EXPECT_NEAR(bipolar_sigmoid(1.0, 1.0), 2.0 / (1.0 + std::exp(-1.0)) - 1.0, 1e-15);
  EXPECT_NEAR(bipolar_sigmoid(-0.7, 2.0), -bipolar_sigmoid(0.7, 2.0), 1e-15);
  EXPECT_NEAR(bipolar_sigmoid(1e3, 1.0), 1.0, 1e-12);
  EXPECT_NEAR(bipolar_sigmoid(-1e3, 1.0), -1.0, 1e-12);
  // the slope at 0 is alpha / 2
  EXPECT_NEAR((bipolar_sigmoid(1e-6, 3.0) - bipolar_sigmoid(-1e-6, 3.0)) / 2e-6, 1.5, 1e-6);
}

TEST(Elman, GeneCountFollowsTopology) {
  ElmanTopology t{18, 20, 14};
  EXPECT_EQ(t.gene_count(), 20 * (18 + 20) + 20 + 14 * 20 + 14);
  EXPECT_EQ(t.fingerprint(), "elman-i18-h20-o14");
}

TEST(Elman, GenesDecodeLinearlyToTheWeightRange) {
  ElmanTopology t{1, 1, 1};  // genes: w_in, w_ctx, b_h, w_out, b_o
  std::vector<double> g{0.0, 0.5, 1.0, 0.75, 0.25};
  ElmanNet net(t, g, 4.0, 1.0);
  EXPECT_DOUBLE_EQ(net.w_in()(0, 0), -4.0);  // gene 0 -> -range
  // With one input, hidden and output, the output is s(w_out s(w_in x + w_ctx c + b_h) + b_o):
  // w_ctx = 0 (gene 0.5), b_h = +4 (gene 1), w_out = +2 (gene 0.75), b_o = -2 (gene 0.25).
  Eigen::VectorXd x(1);
  x << 0.5;
  const double h = bipolar_sigmoid(-4.0 * 0.5 + 0.0 + 4.0, 1.0);
  EXPECT_NEAR(net.step(x)(0), bipolar_sigmoid(2.0 * h - 2.0, 1.0), 1e-15);
}

TEST(Elman, MatchesHandComputedValuesOverTwoSteps) {
  // 2 inputs, 2 hidden, 1 output; weight_range 1 so w = 2g - 1.
  ElmanTopology t{2, 2, 1};
  // w_in (2x2) row-major, w_ctx (2x2), b_h (2), w_out (1x2), b_o (1)
  std::vector<double> w{0.5, -0.25, 0.1, 0.3,   // w_in
                        0.2, 0.0, -0.4, 0.6,    // w_ctx
                        0.05, -0.1,             // b_h
                        0.7, -0.3,              // w_out
                        0.2};                   // b_o
  std::vector<double> g;
  for (double x : w) g.push_back((x + 1.0) / 2.0);
  const double a = 1.5;
  ElmanNet net(t, g, 1.0, a);
  auto s = [&](double c) { return 2.0 / (1.0 + std::exp(-a * c)) - 1.0; };
  Eigen::VectorXd x(2);
  x << 0.3, -0.8;
  // step 1: context is zero
  double h0 = s(0.5 * 0.3 + -0.25 * -0.8 + 0.05);
  double h1 = s(0.1 * 0.3 + 0.3 * -0.8 + -0.1);
  double y = s(0.7 * h0 + -0.3 * h1 + 0.2);
  EXPECT_NEAR(net.step(x)(0), y, 1e-12);
  // step 2: context is the previous hidden state
  Eigen::VectorXd x2(2);
  x2 << -0.5, 0.25;
  double g0 = s(0.5 * -0.5 + -0.25 * 0.25 + 0.2 * h0 + 0.0 * h1 + 0.05);
  double g1 = s(0.1 * -0.5 + 0.3 * 0.25 + -0.4 * h0 + 0.6 * h1 + -0.1);
  double y2 = s(0.7 * g0 + -0.3 * g1 + 0.2);
  EXPECT_NEAR(net.step(x2)(0), y2, 1e-12);
  // reset forgets the context
  net.reset();
  EXPECT_NEAR(net.step(x)(0), y, 1e-12);
}

TEST(Elman, ZeroWeightsGiveABiasOnlyOutput) {
  ElmanTopology t{3, 4, 2};
  std::vector<double> g(std::size_t(t.gene_count()), 0.5);
  g[g.size() - 2] = 0.75;  // b_o[0] = 0.5 * range
  ElmanNet net(t, g, 2.0, 1.0);
  Eigen::VectorXd x = Eigen::VectorXd::Constant(3, 0.9);
  auto y = net.step(x);
  EXPECT_NEAR(y(0), bipolar_sigmoid(1.0, 1.0), 1e-15);
  EXPECT_DOUBLE_EQ(y(1), 0.0);
}

TEST(Elman, RefusesTheWrongGeneCount) {
  ElmanTopology t{3, 4, 2};
  std::vector<double> g(5, 0.5);
  EXPECT_THROW(ElmanNet(t, g, 1.0, 1.0), std::invalid_argument);
}

// Adding inputs to a network keeps its behaviour: the old inputs' weights and every other
// gene are copied, a new input starts with weight 0 (gene 0.5), a dropped one disappears; the
// outputs of the new network on the old inputs (new ones at any value) equal the old outputs.
TEST(Elman, TransferredGenesKeepTheOutputsAndIgnoreNewInputs) {
  const ElmanTopology from{2, 3, 2}, to{3, 3, 2};
  std::vector<double> g(std::size_t(from.gene_count()));
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 0.1 + 0.8 * double((i * 7) % 11) / 10.0;
  const std::vector<double> t = transfer_inputs(g, from, {"a", "b"}, to, {"b", "new", "a"});
  ASSERT_EQ(int(t.size()), to.gene_count());
  EXPECT_EQ(t[0], g[1]);    // hidden 0, input "b"
  EXPECT_EQ(t[1], 0.5);     // hidden 0, input "new"
  EXPECT_EQ(t[2], g[0]);    // hidden 0, input "a"
  EXPECT_EQ(t.back(), g.back());
  ElmanNet old_net(from, g, 2.0, 1.0), new_net(to, t, 2.0, 1.0);
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd x_old(2), x_new(3);
    x_old << 0.3 * k - 0.5, 0.9 - 0.2 * k;
    x_new << x_old(1), 0.77 * k - 1, x_old(0);
    EXPECT_EQ(old_net.step(x_old), new_net.step(x_new));
  }
  EXPECT_THROW(transfer_inputs(g, from, {"a", "b"}, ElmanTopology{3, 4, 2}, {"a", "b", "c"}), std::invalid_argument);
  EXPECT_THROW(transfer_inputs(g, from, {"a"}, to, {"a", "b", "c"}), std::invalid_argument);
}

// A lesioned input no longer reaches the outputs, whatever it reads; the others still do.
TEST(Elman, ALesionedInputIsIgnoredAndTheOthersAreNot) {
  const ElmanTopology t{3, 4, 2};
  std::vector<double> g(std::size_t(t.gene_count()));
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 0.1 + 0.8 * double((i * 7) % 11) / 10.0;
  const std::vector<std::string> names{"a", "b", "c"};
  const std::vector<double> lesioned = lesion_inputs(g, t, names, {"b"});
  auto outputs = [&](const std::vector<double>& genes, double b_value, double c_value) {
    ElmanNet net(t, genes, 2.0, 1.0);
    Eigen::VectorXd x(3), y;
    for (int k = 0; k < 4; ++k) {
      x << 0.2 * k - 0.3, b_value, c_value;
      y = net.step(x);
    }
    return y;
  };
  EXPECT_EQ(outputs(lesioned, -1.0, 0.2), outputs(lesioned, 0.9, 0.2));
  EXPECT_NE(outputs(lesioned, 0.9, 0.2), outputs(lesioned, 0.9, -0.7));
  EXPECT_NE(outputs(g, -1.0, 0.2), outputs(g, 0.9, 0.2));
  EXPECT_THROW(lesion_inputs(g, t, names, {"d"}), std::invalid_argument);
}
