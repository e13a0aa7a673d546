#pragma once
// Nearest-neighbour structures over 2D points: a nanoflann kd-tree and a linear-scan oracle.
// nanoflann stays an implementation detail: the kd-tree's index lives behind a pointer.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ltlplan/geometry.hpp"

namespace ltlplan {

class NearestNeighbors {
 public:
  virtual ~NearestNeighbors() = default;
  /// Add a point; returns its index (0, 1, 2, ... in insertion order).
  virtual int add(const Vec2& p) = 0;
  virtual int size() const = 0;
  virtual const Vec2& point(int i) const = 0;
  /// Index of the nearest point (-1 when empty).
  virtual int nearest(const Vec2& q) const = 0;
  /// The k nearest points, closest first.
  virtual void kNearest(const Vec2& q, int k, std::vector<int>* out) const = 0;
  /// All points closer than r, closest first.
  virtual void withinRadius(const Vec2& q, double r, std::vector<int>* out) const = 0;
};

enum class NearestNeighborsType { KdTree, Linear };
NearestNeighborsType nearestNeighborsTypeFromString(const std::string& s);  // "kdtree" | "linear"
std::unique_ptr<NearestNeighbors> makeNearestNeighbors(NearestNeighborsType type);

/// The points of a structure that keeps its own copy of them, in insertion order.
class StoredPointsNearestNeighbors : public NearestNeighbors {
 public:
  int size() const final { return static_cast<int>(pts_.size()); }
  const Vec2& point(int i) const final { return pts_[static_cast<std::size_t>(i)]; }

 protected:
  std::vector<Vec2> pts_;
};

/// Brute force; the oracle for the kd-tree and faster below a few dozen points.
class LinearNearestNeighbors final : public StoredPointsNearestNeighbors {
 public:
  int add(const Vec2& p) override;
  int nearest(const Vec2& q) const override;
  void kNearest(const Vec2& q, int k, std::vector<int>* out) const override;
  void withinRadius(const Vec2& q, double r, std::vector<int>* out) const override;
};

/// The linear scans, shared by LinearNearestNeighbors and the kd-tree's small-set mode. Ties go
/// to the lower index.
int linearNearest(const std::vector<Vec2>& pts, const Vec2& q);
void linearKNearest(const std::vector<Vec2>& pts, const Vec2& q, int k, std::vector<int>* out);
void linearWithinRadius(const std::vector<Vec2>& pts, const Vec2& q, double r, std::vector<int>* out);

/// nanoflann's dynamic kd-tree (log-structured forest of static trees). Below kLinearBelow
/// points it scans linearly instead (building and querying the forest costs more than a scan
/// of a few dozen points); the index is built on the point that reaches the threshold.
class KdTreeNearestNeighbors final : public StoredPointsNearestNeighbors {
 public:
  static constexpr std::size_t kLinearBelow = 48;
  KdTreeNearestNeighbors();
  ~KdTreeNearestNeighbors() override;
  // The index refers to pts_ by address: neither copyable nor movable.
  KdTreeNearestNeighbors(const KdTreeNearestNeighbors&) = delete;
  KdTreeNearestNeighbors& operator=(const KdTreeNearestNeighbors&) = delete;
  /// Whether queries go to the kd-tree yet (false while the set is small).
  bool indexed() const { return index_ != nullptr; }
  int add(const Vec2& p) override;
  int nearest(const Vec2& q) const override;
  void kNearest(const Vec2& q, int k, std::vector<int>* out) const override;
  void withinRadius(const Vec2& q, double r, std::vector<int>* out) const override;

 private:
  struct Index;  // nanoflann's dynamic kd-tree over pts_ (defined in nearest.cpp)
  std::unique_ptr<Index> index_;
};

}  // namespace ltlplan
