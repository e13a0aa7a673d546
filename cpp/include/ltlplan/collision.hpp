#pragma once
// Exact collision checks of a disc robot against rectangular obstacles.
//
// FCL's dynamic AABB tree is the broad phase (below kFclMinObstacles obstacles a linear scan
// of the boxes is cheaper than building the tree, and is used instead); the narrow phase is the
// closed-form segment-to-rectangle distance, which is exact (FCL's capsule-box test goes
// through GJK and carries its tolerance). fclSegmentCollides() runs FCL's own narrow phase for
// comparison.

#include <memory>
#include <vector>

#include "ltlplan/geometry.hpp"

namespace fcl {
template <typename S>
class DynamicAABBTreeCollisionManager;
template <typename S>
class CollisionObject;
}  // namespace fcl

namespace ltlplan {

class CollisionChecker {
 public:
  /// Maps with fewer obstacles scan them linearly instead of building FCL's tree.
  static constexpr std::size_t kFclMinObstacles = 24;

  /// `bounds` is the box the robot's centre must stay in (the workspace shrunk by the radius).
  /// `fcl_min_obstacles`: build FCL's broad phase from this many obstacles on (0 = always).
  CollisionChecker(std::vector<Rect> obstacles, double robot_radius, const Rect& bounds,
                   std::size_t fcl_min_obstacles = kFclMinObstacles);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  double robotRadius() const { return radius_; }
  const Rect& bounds() const { return bounds_; }
  const std::vector<Rect>& obstacles() const { return obstacles_; }

  /// The robot at p touches no obstacle (distance > radius + margin) and p is inside bounds.
  bool pointValid(const Vec2& p, double margin = 0.0) const;
  /// The robot swept along [a, b] touches no obstacle (distance > radius + margin) and stays
  /// inside bounds.
  bool segmentValid(const Vec2& a, const Vec2& b, double margin = 0.0) const;
  /// Smallest distance from the segment to any obstacle (infinity without obstacles).
  double segmentDistance(const Vec2& a, const Vec2& b) const;
  /// Index of the first obstacle the swept robot touches, or -1.
  int firstCollision(const Vec2& a, const Vec2& b, double margin = 0.0) const;
  /// Obstacles whose box meets `box` (closed test; FCL broad phase or linear scan), sorted.
  void candidates(const Rect& box, std::vector<int>* out) const;

  /// Same question as segmentValid, answered by FCL's capsule-vs-box narrow phase (radius > 0).
  bool fclSegmentCollides(const Vec2& a, const Vec2& b) const;

 private:
  std::vector<Rect> obstacles_;
  double radius_;
  Rect bounds_;
  std::vector<std::unique_ptr<fcl::CollisionObject<double>>> objects_;
  std::unique_ptr<fcl::DynamicAABBTreeCollisionManager<double>> manager_;  // null: linear scan
};

}  // namespace ltlplan
