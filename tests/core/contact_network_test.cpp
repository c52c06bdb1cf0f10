// ContactNetwork::add: sign convention (compression > 0) and the normal/tangential split.
#include "core/contact_network.h"

#include <gtest/gtest.h>

#include <random>

namespace forcechain {
namespace {

TEST(ContactNetwork, PushingApartIsCompressive) {
  ContactNetwork<2> net;
  // j at +x of i pushes i towards −x: a compressive 3 N, plus 2 N along +y.
  net.add(0, 1, Vec<2>(0.5, 0), Vec<2>(1, 0), Vec<2>(1, 0), Vec<2>(-3, 2), ContactKind::contact);
  ASSERT_EQ(net.size(), 1u);
  EXPECT_DOUBLE_EQ(net.normal_force[0], 3);
  EXPECT_NEAR((net.tangential_force[0] - Vec<2>(0, 2)).norm(), 0, 1e-15);
  // Pulling i towards j is tensile.
  net.add(0, 1, Vec<2>(0.5, 0), Vec<2>(1, 0), Vec<2>(1, 0), Vec<2>(4, 0),
          ContactKind::cohesive_bond);
  EXPECT_DOUBLE_EQ(net.normal_force[1], -4);
  EXPECT_EQ(net.kind[1], ContactKind::cohesive_bond);
}

TEST(ContactNetwork, TangentialPartIsOrthogonalAndTheSplitIsExact) {
  std::mt19937_64 engine(3);
  std::normal_distribution<double> g;
  ContactNetwork<3> net;
  for (int k = 0; k < 100; ++k) {
    const Vec<3> n = Vec<3>(g(engine), g(engine), g(engine)).normalized();
    const Vec<3> f(g(engine), g(engine), g(engine));
    net.add(k, k + 1, Vec<3>::Zero(), n, n, f, ContactKind::contact);
    EXPECT_NEAR(net.tangential_force[k].dot(n), 0, 1e-14 * f.norm());
    // force_on_i = −f_n n + f_t.
    EXPECT_NEAR((-net.normal_force[k] * n + net.tangential_force[k] - f).norm(), 0,
                1e-14 * f.norm());
  }
}

}  // namespace
}  // namespace forcechain
