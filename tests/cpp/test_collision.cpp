#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "ltlplan/collision.hpp"

namespace ltlplan {
namespace {

std::vector<Rect> randomRects(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(0, 9);
  std::uniform_real_distribution<double> s(0.1, 1.5);
  std::vector<Rect> out;
  for (int i = 0; i < n; ++i) {
    const double x = u(rng);
    const double y = u(rng);
    out.emplace_back(x, y, x + s(rng), y + s(rng));
  }
  return out;
}

TEST(Collision, BroadPhaseMatchesLinearScan) {
  // Both broad phases: FCL's tree (built from 0 obstacles on) and the linear scan (never FCL).
  for (const std::size_t fcl_min : {std::size_t{0}, std::size_t{1000000}}) {
    std::mt19937 rng(3);
    const auto rects = randomRects(rng, 200);
    const CollisionChecker cc(rects, 0.0, Rect(0, 0, 10, 10), fcl_min);
    std::uniform_real_distribution<double> u(-1, 11);
    std::vector<int> got;
    for (int i = 0; i < 500; ++i) {
      const double x = u(rng);
      const double y = u(rng);
      const Rect box(x, y, x + 0.7, y + 0.3);
      cc.candidates(box, &got);
      std::vector<int> expect;
      for (std::size_t k = 0; k < rects.size(); ++k) {
        if (rects[k].overlapsInterior(box)) expect.push_back(static_cast<int>(k));
      }
      // The tests are closed (touching boxes count), so they may report extra touching boxes.
      EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
      for (int k : expect) EXPECT_TRUE(std::binary_search(got.begin(), got.end(), k)) << "fcl_min " << fcl_min;
      for (int k : got) EXPECT_TRUE(rects[static_cast<std::size_t>(k)].intersects(box)) << "fcl_min " << fcl_min;
    }
  }
}

TEST(Collision, LinearScanAndFclTreeGiveTheSameAnswers) {
  std::mt19937 rng(5);
  const auto rects = randomRects(rng, 60);
  for (double radius : {0.0, 0.2}) {
    const CollisionChecker tree(rects, radius, Rect(-100, -100, 100, 100), 0);
    const CollisionChecker scan(rects, radius, Rect(-100, -100, 100, 100), 1000000);
    std::uniform_real_distribution<double> u(0, 10);
    int collisions = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec2 a(u(rng), u(rng));
      const Vec2 b = a + Vec2(u(rng) - 5, u(rng) - 5) * 0.4;
      const int t = tree.firstCollision(a, b);
      EXPECT_EQ(t, scan.firstCollision(a, b));
      collisions += t >= 0 ? 1 : 0;
    }
    EXPECT_GT(collisions, 300);  // the comparison covered both outcomes
    EXPECT_LT(collisions, 2700);
  }
}

TEST(Collision, ExactSegmentCheckMatchesBruteForceAndFcl) {
  std::mt19937 rng(11);
  const auto rects = randomRects(rng, 40);
  for (double radius : {0.0, 0.05, 0.3}) {
    const CollisionChecker cc(rects, radius, Rect(-100, -100, 100, 100));
    std::uniform_real_distribution<double> u(0, 10);
    int disagreements_far_from_contact = 0;
    for (int i = 0; i < 2000; ++i) {
      const Vec2 a(u(rng), u(rng));
      const Vec2 b = a + Vec2(u(rng) - 5, u(rng) - 5) * 0.3;
      double dist = 1e300;
      for (const Rect& r : rects) dist = std::min(dist, segmentRectDistance(a, b, r));
      const bool brute_valid = dist > radius;
      EXPECT_EQ(cc.segmentValid(a, b), brute_valid);
      EXPECT_DOUBLE_EQ(cc.segmentDistance(a, b), dist);
      if (radius > 0.0 && std::abs(dist - radius) > 1e-6) {
        // FCL's GJK-based capsule-box test agrees away from grazing contact.
        if (cc.fclSegmentCollides(a, b) == brute_valid) ++disagreements_far_from_contact;
      }
    }
    EXPECT_EQ(disagreements_far_from_contact, 0) << "radius " << radius;
  }
}

TEST(Collision, TouchingCountsAsCollision) {
  const CollisionChecker cc({Rect(1, 1, 2, 2)}, 0.0, Rect(0, 0, 10, 10));
  EXPECT_FALSE(cc.segmentValid(Vec2(0, 1), Vec2(3, 1)));  // runs along the bottom edge
  EXPECT_FALSE(cc.pointValid(Vec2(2, 2)));
  EXPECT_TRUE(cc.pointValid(Vec2(2.0001, 2)));
  EXPECT_FALSE(cc.segmentValid(Vec2(5, 5), Vec2(11, 5)));  // leaves the bounds
  const CollisionChecker rc({Rect(1, 1, 2, 2)}, 0.5, Rect(0, 0, 10, 10));
  EXPECT_FALSE(rc.pointValid(Vec2(2.5, 1.5)));
  EXPECT_TRUE(rc.pointValid(Vec2(2.51, 1.5)));
  EXPECT_TRUE(rc.pointValid(Vec2(2.36, 2.36)));  // beyond the rounded corner (0.509 > 0.5)
  EXPECT_FALSE(rc.pointValid(Vec2(2.3, 2.3)));
  EXPECT_EQ(rc.firstCollision(Vec2(0, 0.8), Vec2(3, 0.8)), 0);
  EXPECT_TRUE(rc.segmentValid(Vec2(0, 0.4), Vec2(3, 0.4)));
}

}  // namespace
}  // namespace ltlplan
