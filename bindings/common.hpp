#pragma once
// Conversions shared by the binding files.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/typing.h>

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "ltlplan/geometry.hpp"

namespace ltlplan::bindings {

namespace py = pybind11;

inline py::array_t<double> pointsToArray(const std::vector<Vec2>& pts) {
  py::array_t<double> a({static_cast<py::ssize_t>(pts.size()), static_cast<py::ssize_t>(2)});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    m(static_cast<py::ssize_t>(i), 0) = pts[i].x();
    m(static_cast<py::ssize_t>(i), 1) = pts[i].y();
  }
  return a;
}

/// (N, 2) float array -> points; raises ValueError for other shapes.
inline std::vector<Vec2> arrayToPoints(const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                                       const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 2) {
    throw py::value_error(std::string(name) + ": expected an (N, 2) array of points");
  }
  auto r = a.unchecked<2>();
  std::vector<Vec2> pts(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) pts[static_cast<std::size_t>(i)] = Vec2(r(i, 0), r(i, 1));
  return pts;
}

inline Vec2 toPoint(const std::pair<double, double>& p) { return {p.first, p.second}; }

inline std::tuple<double, double, double, double> rectTuple(const Rect& r) {
  return {r.xmin, r.ymin, r.xmax, r.ymax};
}

inline Rect toRect(const std::tuple<double, double, double, double>& t) {
  return {std::get<0>(t), std::get<1>(t), std::get<2>(t), std::get<3>(t)};
}

/// Python objects (dict, list, tuple, str, int, float, bool, None) -> JSON, without going
/// through text. Raises ValueError for anything else.
nlohmann::json toJson(const py::handle& obj, const std::string& where);

void bindMap(py::module_& m);
void bindPlanning(py::module_& m);

}  // namespace ltlplan::bindings
