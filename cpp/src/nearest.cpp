#include "ltlplan/sampling/nearest.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace ltlplan {

namespace {

/// nanoflann's dataset adaptor over the kd-tree's points.
struct Cloud {
  const std::vector<Vec2>* pts = nullptr;
  std::size_t kdtree_get_point_count() const { return pts->size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return (*pts)[i][static_cast<Eigen::Index>(dim)]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox& /*bb*/) const {
    return false;
  }
};

using DynamicIndex =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud, 2>;

}  // namespace

struct KdTreeNearestNeighbors::Index {
  Cloud cloud;
  DynamicIndex tree;
  explicit Index(const std::vector<Vec2>* pts)
      : cloud{pts}, tree(2, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10)) {}
};

NearestNeighborsType nearestNeighborsTypeFromString(const std::string& s) {
  if (s == "kdtree") return NearestNeighborsType::KdTree;
  if (s == "linear") return NearestNeighborsType::Linear;
  throw std::invalid_argument("nearest_neighbors: '" + s + "' is not one of \"kdtree\", \"linear\"");
}

std::unique_ptr<NearestNeighbors> makeNearestNeighbors(NearestNeighborsType type) {
  if (type == NearestNeighborsType::Linear) return std::make_unique<LinearNearestNeighbors>();
  return std::make_unique<KdTreeNearestNeighbors>();
}

int LinearNearestNeighbors::add(const Vec2& p) {
  pts_.push_back(p);
  return static_cast<int>(pts_.size()) - 1;
}

int linearNearest(const std::vector<Vec2>& pts, const Vec2& q) {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = (pts[i] - q).squaredNorm();
    if (d < bd) {
      bd = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

void linearKNearest(const std::vector<Vec2>& pts, const Vec2& q, int k, std::vector<int>* out) {
  std::vector<std::pair<double, int>> all;
  all.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) all.push_back({(pts[i] - q).squaredNorm(), static_cast<int>(i)});
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(std::max(k, 0)), all.size());
  std::partial_sort(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n), all.end());
  out->clear();
  for (std::size_t i = 0; i < n; ++i) out->push_back(all[i].second);
}

void linearWithinRadius(const std::vector<Vec2>& pts, const Vec2& q, double r, std::vector<int>* out) {
  std::vector<std::pair<double, int>> hits;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double d = (pts[i] - q).squaredNorm();
    if (d < r * r) hits.push_back({d, static_cast<int>(i)});
  }
  std::sort(hits.begin(), hits.end());
  out->clear();
  for (const auto& h : hits) out->push_back(h.second);
}

int LinearNearestNeighbors::nearest(const Vec2& q) const { return linearNearest(pts_, q); }

void LinearNearestNeighbors::kNearest(const Vec2& q, int k, std::vector<int>* out) const {
  linearKNearest(pts_, q, k, out);
}

void LinearNearestNeighbors::withinRadius(const Vec2& q, double r, std::vector<int>* out) const {
  linearWithinRadius(pts_, q, r, out);
}

KdTreeNearestNeighbors::KdTreeNearestNeighbors() = default;

KdTreeNearestNeighbors::~KdTreeNearestNeighbors() = default;

int KdTreeNearestNeighbors::add(const Vec2& p) {
  pts_.push_back(p);
  const auto i = static_cast<std::uint32_t>(pts_.size() - 1);
  if (index_) {
    index_->tree.addPoints(i, i);
  } else if (pts_.size() >= kLinearBelow) {
    // The constructor indexes every point already in the cloud.
    index_ = std::make_unique<Index>(&pts_);
  }
  return static_cast<int>(i);
}

int KdTreeNearestNeighbors::nearest(const Vec2& q) const {
  if (!index_) return linearNearest(pts_, q);
  std::uint32_t idx = 0;
  double d2 = 0.0;
  nanoflann::KNNResultSet<double, std::uint32_t> rs(1);
  rs.init(&idx, &d2);
  const double qp[2] = {q.x(), q.y()};
  index_->tree.findNeighbors(rs, qp, nanoflann::SearchParams());
  return static_cast<int>(idx);
}

void KdTreeNearestNeighbors::kNearest(const Vec2& q, int k, std::vector<int>* out) const {
  if (!index_) {
    linearKNearest(pts_, q, k, out);
    return;
  }
  out->clear();
  const std::size_t n = std::min<std::size_t>(static_cast<std::size_t>(std::max(k, 0)), pts_.size());
  if (n == 0) return;
  std::vector<std::uint32_t> idx(n);
  std::vector<double> d2(n);
  nanoflann::KNNResultSet<double, std::uint32_t> rs(n);
  rs.init(idx.data(), d2.data());
  const double qp[2] = {q.x(), q.y()};
  index_->tree.findNeighbors(rs, qp, nanoflann::SearchParams());
  // KNNResultSet keeps its entries sorted by distance.
  for (std::size_t i = 0; i < rs.size(); ++i) out->push_back(static_cast<int>(idx[i]));
}

void KdTreeNearestNeighbors::withinRadius(const Vec2& q, double r, std::vector<int>* out) const {
  if (!index_) {
    linearWithinRadius(pts_, q, r, out);
    return;
  }
  out->clear();
  std::vector<std::pair<std::uint32_t, double>> hits;
  nanoflann::RadiusResultSet<double, std::uint32_t> rs(r * r, hits);
  const double qp[2] = {q.x(), q.y()};
  index_->tree.findNeighbors(rs, qp, nanoflann::SearchParams());
  std::sort(hits.begin(), hits.end(), [](const auto& a, const auto& b) {
    return a.second < b.second || (a.second == b.second && a.first < b.first);
  });
  for (const auto& h : hits) out->push_back(static_cast<int>(h.first));
}

}  // namespace ltlplan
