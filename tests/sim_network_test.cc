#include "swarmplan/comm/sim_network.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "swarmplan/comm/sim_endpoint.h"

namespace swarmplan::comm {
namespace {

using Net = SimNetwork<int>;

Net makeNetwork(int agents, const LinkModel& model, std::uint64_t seed = 7, bool fifo = true) {
  Net net(SimNetworkOptions{.default_link = model, .seed = seed, .fifo_per_link = fifo});
  for (int i = 0; i < agents; ++i) net.addAgent(i);
  return net;
}

/// Sends `count` unicast messages from -> to, one every `period_s`, and returns their delays.
std::vector<double> sampleDelays(Net& net, AgentId from, AgentId to, int count, double period_s) {
  for (int i = 0; i < count; ++i) net.send(from, to, i * period_s, i);
  std::vector<double> delays;
  for (const auto& d : net.popDue(1e9)) delays.push_back(d.delivery_time_s - d.send_time_s);
  return delays;
}

TEST(LinkModel, MaxDelayAndValidation) {
  EXPECT_DOUBLE_EQ((LinkModel{.fixed_delay_s = 0.05}).maxDelayS(), 0.05);
  EXPECT_DOUBLE_EQ(
      (LinkModel{.fixed_delay_s = 0.05, .jitter_s = 0.02, .jitter_kind = JitterKind::kUniform})
          .maxDelayS(),
      0.07);
  EXPECT_DOUBLE_EQ(
      (LinkModel{.fixed_delay_s = 0.05, .jitter_s = 0.02, .jitter_kind = JitterKind::kNormal})
          .maxDelayS(),
      0.11);
  EXPECT_THROW((LinkModel{.fixed_delay_s = -1.0}).validate(), UsageError);
  EXPECT_THROW((LinkModel{.loss_probability = 1.5}).validate(), UsageError);
  EXPECT_THROW((LinkModel{.jitter_s = std::nan("")}).validate(), UsageError);
  EXPECT_NE(linkSeed(1, 0, 1), linkSeed(1, 1, 0));
  EXPECT_NE(linkSeed(1, 0, 1), linkSeed(2, 0, 1));
}

TEST(SimNetwork, FixedDelayDeliversExactlyAtSendPlusDelay) {
  Net net = makeNetwork(2, LinkModel{.fixed_delay_s = 0.05});
  net.send(0, 1.0, 42);
  ASSERT_TRUE(net.nextDeliveryTime().has_value());
  EXPECT_EQ(*net.nextDeliveryTime(), 1.0 + 0.05);
  EXPECT_TRUE(net.popDue(1.0 + 0.05 - 1e-12).empty());
  const auto got = net.popDue(1.0 + 0.05);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].delivery_time_s, 1.0 + 0.05);
  EXPECT_EQ(got[0].send_time_s, 1.0);
  EXPECT_EQ(got[0].from, 0);
  EXPECT_EQ(got[0].to, 1);
  EXPECT_EQ(got[0].payload, 42);
  EXPECT_FALSE(net.nextDeliveryTime().has_value());
  EXPECT_NEAR(net.linkStats(0, 1).max_delay_s, 0.05, 1e-12);
}

TEST(SimNetwork, UniformJitterIsBoundedAndRoughlyUniform) {
  const LinkModel model{
      .fixed_delay_s = 0.02, .jitter_s = 0.03, .jitter_kind = JitterKind::kUniform};
  Net net = makeNetwork(2, model, 11, /*fifo=*/false);
  const int n = 20000;
  const std::vector<double> delays = sampleDelays(net, 0, 1, n, 1e-3);
  ASSERT_EQ(delays.size(), static_cast<std::size_t>(n));
  std::array<int, 10> bins{};
  double mean = 0.0;
  for (const double d : delays) {
    ASSERT_GE(d, 0.02 - 1e-12);
    ASSERT_LT(d, model.maxDelayS());
    bins[std::min(9, static_cast<int>((d - 0.02) / 0.003))]++;
    mean += d / n;
  }
  for (const int b : bins) EXPECT_NEAR(b, n / 10, 200);  // +-10%, ~4.7 sigma
  EXPECT_NEAR(mean, 0.035, 0.0005);                      // sigma of the mean ~6e-5
  EXPECT_LE(net.linkStats(0, 1).max_delay_s, model.maxDelayS());
  EXPECT_GT(net.linkStats(0, 1).max_delay_s, 0.049);
}

TEST(SimNetwork, NormalJitterIsHalfNormalTruncatedAtThreeSigma) {
  const double sigma = 0.01;
  const LinkModel model{
      .fixed_delay_s = 0.1, .jitter_s = sigma, .jitter_kind = JitterKind::kNormal};
  Net net = makeNetwork(2, model, 13, /*fifo=*/false);
  const int n = 20000;
  const std::vector<double> delays = sampleDelays(net, 0, 1, n, 1e-3);
  double mean = 0.0;
  int beyond_two_sigma = 0;
  for (const double d : delays) {
    ASSERT_GE(d, 0.1);
    ASSERT_LE(d, 0.1 + 3.0 * sigma + 1e-12);
    mean += (d - 0.1) / n;
    if (d - 0.1 > 2.0 * sigma) ++beyond_two_sigma;
  }
  // Half-normal truncated at 3 sigma: mean = sigma sqrt(2/pi) (1 - e^-4.5) / erf(3/sqrt 2).
  const double expected_mean = sigma * std::sqrt(2.0 / std::numbers::pi) * (1.0 - std::exp(-4.5)) /
                               std::erf(3.0 / std::sqrt(2.0));
  EXPECT_NEAR(mean, expected_mean, 0.02 * expected_mean);
  // P(2 sigma < |N| <= 3 sigma) / P(|N| <= 3 sigma) = 0.0428: the tail is really there.
  EXPECT_NEAR(beyond_two_sigma / static_cast<double>(n), 0.0428, 0.006);
  EXPECT_DOUBLE_EQ(net.maxPossibleDelayS(), 0.13);
}

TEST(SimNetwork, LossProbabilityDropsThatFraction) {
  Net net = makeNetwork(2, LinkModel{.fixed_delay_s = 0.01, .loss_probability = 0.3}, 17);
  const int n = 10000;
  int queued = 0;
  for (int i = 0; i < n; ++i) queued += net.send(0, 1, i * 1e-3, i) ? 1 : 0;
  const double drop_rate = 1.0 - queued / static_cast<double>(n);
  EXPECT_NEAR(drop_rate, 0.3, 0.02);  // sigma = 0.0046
  EXPECT_EQ(net.popDue(1e9).size(), static_cast<std::size_t>(queued));
  const LinkStats ls = net.linkStats(0, 1);
  EXPECT_EQ(ls.sent, static_cast<std::uint64_t>(n));
  EXPECT_EQ(ls.delivered + ls.dropped, ls.sent);
  EXPECT_EQ(net.stats().dropped, ls.dropped);
  EXPECT_EQ(net.stats().delivered, static_cast<std::uint64_t>(queued));
  EXPECT_EQ(net.stats().messages, static_cast<std::uint64_t>(n));
}

std::vector<Delivery<int>> runScript(std::uint64_t seed) {
  const LinkModel model{.fixed_delay_s = 0.02,
                        .jitter_s = 0.05,
                        .jitter_kind = JitterKind::kUniform,
                        .loss_probability = 0.2};
  Net net = makeNetwork(4, model, seed);
  std::vector<Delivery<int>> all;
  for (int i = 0; i < 400; ++i) {
    const double t = i * 0.01;
    net.send(i % 4, t, i);
    for (auto& d : net.popDue(t)) all.push_back(d);
  }
  for (auto& d : net.popDue(1e9)) all.push_back(d);
  return all;
}

TEST(SimNetwork, SameSeedSameDeliveries) {
  const auto a = runScript(99), b = runScript(99), c = runScript(100);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].from, b[i].from);
    EXPECT_EQ(a[i].to, b[i].to);
    EXPECT_EQ(a[i].payload, b[i].payload);
    EXPECT_EQ(a[i].delivery_time_s, b[i].delivery_time_s);
  }
  bool differs = a.size() != c.size();
  for (std::size_t i = 0; !differs && i < a.size(); ++i) {
    differs = a[i].delivery_time_s != c[i].delivery_time_s || a[i].payload != c[i].payload;
  }
  EXPECT_TRUE(differs);
}

TEST(SimNetwork, LinksAreIndependent) {
  const LinkModel model{.fixed_delay_s = 0.01,
                        .jitter_s = 0.04,
                        .jitter_kind = JitterKind::kNormal,
                        .loss_probability = 0.1};
  auto link_b_delays = [&](int extra_on_a) {
    Net net = makeNetwork(3, model, 5, /*fifo=*/false);
    std::vector<double> b;
    for (int i = 0; i < 200; ++i) {
      const double t = i * 0.01;
      for (int k = 0; k < extra_on_a; ++k) net.send(0, 1, t, -1);  // link A: 0 -> 1
      net.send(2, 1, t, i);                                        // link B: 2 -> 1
      if (i % 3 == 0) net.send(1, t, -2);  // broadcasts over 1 -> 0 and 1 -> 2
    }
    for (const auto& d : net.popDue(1e9)) {
      if (d.from == 2) b.push_back(d.delivery_time_s - d.send_time_s);
    }
    return b;
  };
  const std::vector<double> quiet = link_b_delays(0);
  const std::vector<double> busy = link_b_delays(5);
  ASSERT_GT(quiet.size(), 150u);
  EXPECT_EQ(quiet, busy);
}

TEST(SimNetwork, FifoPerLinkKeepsSendOrder) {
  const LinkModel model{.fixed_delay_s = 0.0, .jitter_s = 0.1, .jitter_kind = JitterKind::kUniform};
  auto reorderings = [&](bool fifo) {
    Net net = makeNetwork(3, model, 21, fifo);
    for (int i = 0; i < 500; ++i) net.send(0, i * 1e-3, i);  // to 1 and 2
    std::array<int, 3> last{-1, -1, -1};
    int reordered = 0;
    for (const auto& d : net.popDue(1e9)) {
      if (d.payload < last[d.to]) ++reordered;
      last[d.to] = std::max(last[d.to], d.payload);
      EXPECT_LE(d.delivery_time_s - d.send_time_s, net.maxPossibleDelayS() + 1e-12);
    }
    return reordered;
  };
  EXPECT_EQ(reorderings(true), 0);
  EXPECT_GT(reorderings(false), 50);  // without FIFO this jitter reorders a lot
}

TEST(SimNetwork, SenderDoesNotReceiveItsOwnBroadcast) {
  Net net = makeNetwork(4, LinkModel{.fixed_delay_s = 0.01});
  EXPECT_EQ(net.send(2, 0.0, 7), 3u);
  std::vector<AgentId> receivers;
  for (const auto& d : net.popDue(1.0)) {
    EXPECT_EQ(d.from, 2);
    receivers.push_back(d.to);
  }
  EXPECT_EQ(receivers, (std::vector<AgentId>{0, 1, 3}));
  EXPECT_THROW(net.send(2, 2, 1.0, 7), UsageError);
  EXPECT_TRUE(net.popDueFor(2, 1e9).empty());
}

TEST(SimNetwork, PopDueOrdersByDeliveryTimeThenSendOrder) {
  Net net = makeNetwork(4, LinkModel{.fixed_delay_s = 0.05});
  net.setLinkModel(1, 0, LinkModel{.fixed_delay_s = 0.01});
  net.setLinkModel(3, 0, LinkModel{.fixed_delay_s = 0.03});
  EXPECT_DOUBLE_EQ(net.maxPossibleDelayS(), 0.05);
  net.send(2, 0, 0.00, 20);  // due 0.05
  net.send(1, 0, 0.00, 10);  // due 0.01
  net.send(3, 0, 0.02, 30);  // due 0.05: same time as 20, sent later
  net.send(1, 0, 0.01, 11);  // due 0.02
  net.send(3, 1, 0.03, 31);  // due 0.08 (default model)
  EXPECT_DOUBLE_EQ(*net.nextDeliveryTime(), 0.01);
  EXPECT_DOUBLE_EQ(*net.nextDeliveryTimeFor(1), 0.08);
  EXPECT_EQ(net.inFlight(), 5u);
  std::vector<int> order;
  std::vector<double> times;
  for (const auto& d : net.popDue(0.05)) {
    order.push_back(d.payload);
    times.push_back(d.delivery_time_s);
  }
  EXPECT_EQ(order, (std::vector<int>{10, 11, 20, 30}));
  EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
  EXPECT_EQ(net.inFlight(), 1u);
  EXPECT_TRUE(net.popDue(0.079).empty());
  EXPECT_EQ(net.popDue(0.08).front().payload, 31);
}

TEST(SimNetwork, RejectsMisuse) {
  Net net = makeNetwork(2, LinkModel{});
  EXPECT_THROW(net.addAgent(1), UsageError);
  EXPECT_THROW(net.addAgent(-3), UsageError);
  EXPECT_THROW(net.send(5, 0.0, 1), UsageError);
  EXPECT_THROW(net.send(0, 9, 0.0, 1), UsageError);
  EXPECT_THROW(net.setLinkModel(0, 0, LinkModel{}), UsageError);
  EXPECT_THROW(net.setLinkModel(0, 1, LinkModel{.loss_probability = -0.1}), UsageError);
  net.send(0, 1.0, 1);
  EXPECT_THROW(net.send(0, 0.5, 2), UsageError);  // a sender's clock does not run backwards
  EXPECT_THROW(net.send(0, std::nan(""), 2), UsageError);
  EXPECT_THROW((void)net.popDueFor(4, 0.0), UsageError);
  EXPECT_THROW(Net(SimNetworkOptions{.default_link = LinkModel{.jitter_s = -1.0}}), UsageError);
}

TEST(SimEndpoint, PublishAndPollThroughTransportInterface) {
  SimNetwork<std::string> net(SimNetworkOptions{.default_link = LinkModel{.fixed_delay_s = 0.1}});
  SimEndpoint<std::string> a(net, 0), b(net, 1), c(net, 2);
  std::array<Transport<std::string>*, 3> transports{&a, &b, &c};
  transports[0]->publish(0.0, "from a");
  transports[1]->publish(0.05, "from b");
  EXPECT_TRUE(transports[1]->poll(0.09).empty());
  EXPECT_EQ(transports[1]->poll(0.1), (std::vector<std::string>{"from a"}));
  EXPECT_TRUE(transports[1]->poll(1.0).empty());  // its own message never comes back
  EXPECT_EQ(transports[0]->poll(1.0), (std::vector<std::string>{"from b"}));
  EXPECT_DOUBLE_EQ(*c.nextDeliveryTime(), 0.1);
  EXPECT_EQ(transports[2]->poll(1.0), (std::vector<std::string>{"from a", "from b"}));
  EXPECT_FALSE(c.nextDeliveryTime().has_value());
  EXPECT_EQ(net.agents(), (std::vector<AgentId>{0, 1, 2}));
}

}  // namespace
}  // namespace swarmplan::comm
