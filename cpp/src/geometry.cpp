#include "ltlplan/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ltlplan {

bool Rect::isValid() const {
  return std::isfinite(xmin) && std::isfinite(ymin) && std::isfinite(xmax) && std::isfinite(ymax) &&
         xmin < xmax && ymin < ymax;
}

Rect Rect::intersection(const Rect& o) const {
  return {std::max(xmin, o.xmin), std::max(ymin, o.ymin), std::min(xmax, o.xmax),
          std::min(ymax, o.ymax)};
}

std::string Rect::str() const {
  std::ostringstream s;
  s << "[" << xmin << ", " << ymin << ", " << xmax << ", " << ymax << "]";
  return s.str();
}

double pointRectDistance(const Vec2& p, const Rect& r) {
  const double dx = std::max({r.xmin - p.x(), 0.0, p.x() - r.xmax});
  const double dy = std::max({r.ymin - p.y(), 0.0, p.y() - r.ymax});
  return std::sqrt(dx * dx + dy * dy);  // not std::hypot: map coordinates are far from overflow
}

double pointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  double t = 0.0;
  if (len2 > 0.0) t = std::clamp((p - a).dot(d) / len2, 0.0, 1.0);
  return (a + t * d - p).norm();
}

bool clipSegment(const Vec2& a, const Vec2& b, const Rect& r, double* t0, double* t1) {
  double lo = 0.0;
  double hi = 1.0;
  const double d[2] = {b.x() - a.x(), b.y() - a.y()};
  const double p0[2] = {a.x(), a.y()};
  const double mins[2] = {r.xmin, r.ymin};
  const double maxs[2] = {r.xmax, r.ymax};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (p0[k] < mins[k] || p0[k] > maxs[k]) return false;
      continue;
    }
    double ta = (mins[k] - p0[k]) / d[k];
    double tb = (maxs[k] - p0[k]) / d[k];
    if (ta > tb) std::swap(ta, tb);
    lo = std::max(lo, ta);
    hi = std::min(hi, tb);
    if (lo > hi) return false;
  }
  if (t0 != nullptr) *t0 = lo;
  if (t1 != nullptr) *t1 = hi;
  return true;
}

bool segmentIntersectsRect(const Vec2& a, const Vec2& b, const Rect& r) {
  return clipSegment(a, b, r, nullptr, nullptr);
}

bool segmentCrossesInterior(const Vec2& a, const Vec2& b, const Rect& r) {
  double t0 = 0.0;
  double t1 = 0.0;
  if (!clipSegment(a, b, r, &t0, &t1)) return false;
  // The chord is convex; it meets the open interior iff its midpoint does.
  const Vec2 m = a + 0.5 * (t0 + t1) * (b - a);
  return r.containsStrict(m);
}

double segmentRectDistance(const Vec2& a, const Vec2& b, const Rect& r) {
  if (segmentIntersectsRect(a, b, r)) return 0.0;
  double d = std::min(pointRectDistance(a, r), pointRectDistance(b, r));
  for (const Vec2& c : r.corners()) d = std::min(d, pointSegmentDistance(c, a, b));
  return d;
}

}  // namespace ltlplan
