#include "ltlplan/collision.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ltlplan {

namespace {

constexpr double kSlab = 1.0;  // thickness of the 2D world extruded along z

std::unique_ptr<fcl::CollisionObjectd> makeBox(const Rect& r) {
  const double w = std::max(r.width(), 1e-12);
  const double h = std::max(r.height(), 1e-12);
  auto geom = std::make_shared<fcl::Boxd>(w, h, kSlab);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(0.5 * (r.xmin + r.xmax), 0.5 * (r.ymin + r.ymax), 0.0);
  auto obj = std::make_unique<fcl::CollisionObjectd>(geom, tf);
  obj->setUserData(nullptr);  // FCL 0.7 leaves CollisionObject::user_data uninitialised
  obj->computeAABB();
  return obj;
}

struct CandidateData {
  std::vector<int>* out;
};

bool collectCandidate(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
  auto* data = static_cast<CandidateData*>(cdata);
  for (fcl::CollisionObjectd* o : {o1, o2}) {
    void* ud = o->getUserData();
    if (ud != nullptr) data->out->push_back(static_cast<int>(reinterpret_cast<std::intptr_t>(ud)) - 1);
  }
  return false;  // keep going: we want every candidate
}

}  // namespace

CollisionChecker::CollisionChecker(std::vector<Rect> obstacles, double robot_radius, const Rect& bounds,
                                   std::size_t fcl_min_obstacles)
    : obstacles_(std::move(obstacles)), radius_(robot_radius), bounds_(bounds) {
  if (!(radius_ >= 0.0) || !std::isfinite(radius_)) throw std::invalid_argument("robot_radius must be >= 0");
  if (obstacles_.empty() || obstacles_.size() < fcl_min_obstacles) return;  // linear scan
  manager_ = std::make_unique<fcl::DynamicAABBTreeCollisionManagerd>();
  // Build the tree from Morton codes (FCL's init level 2) instead of the recursive top-down
  // split: a few times faster to build, same queries.
  manager_->tree_init_level = 2;
  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(obstacles_.size());
  objects_.reserve(obstacles_.size());
  for (std::size_t i = 0; i < obstacles_.size(); ++i) {
    auto obj = makeBox(obstacles_[i]);
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i + 1)));
    raw.push_back(obj.get());
    objects_.push_back(std::move(obj));
  }
  manager_->registerObjects(raw);
  manager_->setup();
}

CollisionChecker::~CollisionChecker() = default;

void CollisionChecker::candidates(const Rect& box, std::vector<int>* out) const {
  out->clear();
  if (!manager_) {
    for (std::size_t i = 0; i < obstacles_.size(); ++i) {
      if (obstacles_[i].intersects(box)) out->push_back(static_cast<int>(i));
    }
    return;
  }
  // One query box per thread, resized in place: a query allocates nothing. The broadphase
  // only reads the query's AABB (the callback does no narrowphase).
  thread_local std::shared_ptr<fcl::Boxd> geom;
  thread_local std::unique_ptr<fcl::CollisionObjectd> query;
  if (!query) {
    geom = std::make_shared<fcl::Boxd>(1.0, 1.0, kSlab);
    query = std::make_unique<fcl::CollisionObjectd>(geom, fcl::Transform3d::Identity());
    query->setUserData(nullptr);
  }
  geom->side = fcl::Vector3d(std::max(box.width(), 1e-12), std::max(box.height(), 1e-12), kSlab);
  geom->computeLocalAABB();
  query->setTranslation(fcl::Vector3d(0.5 * (box.xmin + box.xmax), 0.5 * (box.ymin + box.ymax), 0.0));
  query->computeAABB();
  CandidateData data{out};
  manager_->collide(query.get(), &data, collectCandidate);
  std::sort(out->begin(), out->end());
  out->erase(std::unique(out->begin(), out->end()), out->end());
}

bool CollisionChecker::pointValid(const Vec2& p, double margin) const { return segmentValid(p, p, margin); }

int CollisionChecker::firstCollision(const Vec2& a, const Vec2& b, double margin) const {
  const double reach = radius_ + margin;
  const Rect box(std::min(a.x(), b.x()) - reach, std::min(a.y(), b.y()) - reach,
                 std::max(a.x(), b.x()) + reach, std::max(a.y(), b.y()) + reach);
  thread_local std::vector<int> cand;
  candidates(box, &cand);
  for (int i : cand) {
    if (segmentRectDistance(a, b, obstacles_[static_cast<std::size_t>(i)]) <= reach) return i;
  }
  return -1;
}

bool CollisionChecker::segmentValid(const Vec2& a, const Vec2& b, double margin) const {
  if (!bounds_.contains(a) || !bounds_.contains(b)) return false;
  return firstCollision(a, b, margin) < 0;
}

double CollisionChecker::segmentDistance(const Vec2& a, const Vec2& b) const {
  double d = std::numeric_limits<double>::infinity();
  for (const Rect& r : obstacles_) d = std::min(d, segmentRectDistance(a, b, r));
  return d;
}

bool CollisionChecker::fclSegmentCollides(const Vec2& a, const Vec2& b) const {
  if (radius_ <= 0.0) throw std::invalid_argument("fclSegmentCollides needs robot_radius > 0");
  const Vec2 d = b - a;
  const double len = d.norm();
  auto capsule = std::make_shared<fcl::Capsuled>(radius_, len);
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  const Vec2 m = 0.5 * (a + b);
  tf.translation() = fcl::Vector3d(m.x(), m.y(), 0.0);
  if (len > 0.0) {
    // FCL capsules lie along z; rotate z onto the segment direction.
    const fcl::Vector3d dir(d.x() / len, d.y() / len, 0.0);
    tf.linear() = Eigen::Quaterniond::FromTwoVectors(fcl::Vector3d::UnitZ(), dir).toRotationMatrix();
  }
  fcl::CollisionObjectd robot(capsule, tf);
  robot.setUserData(nullptr);
  for (const Rect& r : obstacles_) {
    const auto obj = makeBox(r);
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(&robot, obj.get(), request, result);
    if (result.isCollision()) return true;
  }
  return false;
}

}  // namespace ltlplan
