// Map, decomposition, collision checks and geometry.

#include <chrono>
#include <cmath>
#include <string_view>

#include "common.hpp"
#include "ltlplan/decomposition.hpp"
#include "ltlplan/errors.hpp"
#include "ltlplan/json_formats.hpp"
#include "ltlplan/map.hpp"
#include "ltlplan/product.hpp"
#include "ltlplan/visibility.hpp"

namespace ltlplan::bindings {

namespace {

std::vector<std::pair<double, double>> pointTuples(const std::vector<Vec2>& points) {
  std::vector<std::pair<double, double>> out;
  out.reserve(points.size());
  for (const Vec2& p : points) out.emplace_back(p.x(), p.y());
  return out;
}

std::vector<std::tuple<double, double, double, double>> rectTuples(const std::vector<Rect>& rects) {
  std::vector<std::tuple<double, double, double, double>> out;
  out.reserve(rects.size());
  for (const Rect& r : rects) out.push_back(rectTuple(r));
  return out;
}

// Where a value sits in the converted object ("obstacles[3].rect[1]"); only spelled out for an
// error message, so a valid object costs no string building.
struct JsonPath {
  const JsonPath* parent = nullptr;
  bool is_key = false;   // a dict key (key) or a list element (index)
  std::string_view key;
  std::size_t index = 0;
  std::string_view root;  // the top level's name ("map"), only on the root

  std::string str() const {
    if (parent == nullptr) return std::string(root);
    // The map's top-level keys stand alone ("start", not "map.start"), as in the core's messages.
    if (is_key && parent->parent == nullptr && parent->root == "map") return std::string(key);
    if (is_key) return parent->str() + "." + std::string(key);
    return parent->str() + "[" + std::to_string(index) + "]";
  }
};

// Built-in types (and their subclasses) are read with the CPython API directly: a map of a few
// hundred rectangles is mostly floats, lists and short strings.
std::string utf8(PyObject* o, const JsonPath& at) {
  Py_ssize_t n = 0;
  const char* c = PyUnicode_AsUTF8AndSize(o, &n);
  if (c == nullptr) {
    PyErr_Clear();
    throw py::value_error(at.str() + ": the string is not valid UTF-8");
  }
  return std::string(c, static_cast<std::size_t>(n));
}

nlohmann::json toJsonAt(const py::handle& obj, const JsonPath& at) {
  PyObject* o = obj.ptr();
  if (PyFloat_Check(o)) return PyFloat_AS_DOUBLE(o);  // numpy float64 too
  if (PyList_Check(o) || PyTuple_Check(o)) {
    const bool list = PyList_Check(o);
    const Py_ssize_t n = list ? PyList_GET_SIZE(o) : PyTuple_GET_SIZE(o);
    nlohmann::json j = nlohmann::json::array();
    j.get_ref<nlohmann::json::array_t&>().reserve(static_cast<std::size_t>(n));
    for (Py_ssize_t i = 0; i < n; ++i) {
      const JsonPath child{&at, false, {}, static_cast<std::size_t>(i), {}};
      j.push_back(toJsonAt(list ? PyList_GET_ITEM(o, i) : PyTuple_GET_ITEM(o, i), child));
    }
    return j;
  }
  if (PyUnicode_Check(o)) return utf8(o, at);
  if (o == Py_None) return nullptr;
  if (PyBool_Check(o)) return o == Py_True;
  if (PyDict_Check(o)) {
    nlohmann::json j = nlohmann::json::object();
    PyObject* k = nullptr;
    PyObject* v = nullptr;
    Py_ssize_t pos = 0;
    while (PyDict_Next(o, &pos, &k, &v)) {
      if (!PyUnicode_Check(k)) throw py::value_error(at.str() + ": keys must be strings");
      std::string key = utf8(k, at);
      const JsonPath child{&at, true, key, 0, {}};
      nlohmann::json value = toJsonAt(v, child);
      j.emplace(std::move(key), std::move(value));
    }
    return j;
  }
  if (PyIndex_Check(o)) {  // int and its subclasses, numpy integers
    PyObject* i = PyNumber_Index(o);
    if (i != nullptr) {
      int overflow = 0;
      const long long v = PyLong_AsLongLongAndOverflow(i, &overflow);
      const double big = overflow != 0 ? PyLong_AsDouble(i) : 0.0;  // beyond 64 bits: a number
      Py_DECREF(i);
      if (overflow == 0 && !(v == -1 && PyErr_Occurred())) return static_cast<std::int64_t>(v);
      if (overflow != 0 && !(big == -1.0 && PyErr_Occurred())) return big;  // the core checks its range
    }
    PyErr_Clear();
  }
  if (py::hasattr(obj, "__float__")) {
    const double v = PyFloat_AsDouble(o);  // other floating scalars; fails for arrays
    if (!(v == -1.0 && PyErr_Occurred())) return v;
    PyErr_Clear();
  }
  throw py::value_error(at.str() + ": " + std::string(py::str(py::type::handle_of(obj).attr("__name__"))) +
                        " is not a JSON value");
}

}  // namespace

nlohmann::json toJson(const py::handle& obj, const std::string& where) {
  const JsonPath root{nullptr, false, {}, 0, where};
  return toJsonAt(obj, root);
}

void bindMap(py::module_& m) {
  py::class_<Region>(m, "Region")
      .def_readonly("name", &Region::name)
      .def_property_readonly("rect", [](const Region& r) { return rectTuple(r.rect); })
      .def_readonly("description", &Region::description)
      .def_readonly("aliases", &Region::aliases)
      .def_property_readonly("target", [](const Region& r) -> std::optional<std::pair<double, double>> {
        if (!r.target) return std::nullopt;
        return std::make_pair(r.target->x(), r.target->y());
      }, "The point the robot must reach to visit the region (x, y), else None.")
      .def_readonly("target_tolerance", &Region::target_tolerance)
      .def_readonly("target_heading", &Region::target_heading)
      .def_readonly("heading_tolerance", &Region::heading_tolerance)
      .def_readonly("kind", &Region::kind)
      .def_property_readonly("polygon", [](const Region& r) -> std::optional<std::vector<std::pair<double, double>>> {
        if (r.polygon.empty()) return std::nullopt;
        return pointTuples(r.polygon);
      }, "A polygon region's vertices (counter-clockwise), else None; rect is then its bounding box.")
      .def_property_readonly("pieces", [](const Region& r) { return rectTuples(r.cover()); },
                             "The rectangles (disjoint interiors) whose union is the region.");

  py::class_<Obstacle>(m, "Obstacle")
      .def_readonly("name", &Obstacle::name)
      .def_property_readonly("rect", [](const Obstacle& o) { return rectTuple(o.rect); })
      .def_readonly("outline", &Obstacle::outline,
                    "For a piece of a polygon obstacle: its index in Map.obstacle_outlines, else -1.")
      .def_readonly("part", &Obstacle::part);

  py::class_<ObstacleOutline>(m, "ObstacleOutline")
      .def_readonly("name", &ObstacleOutline::name)
      .def_property_readonly("vertices", [](const ObstacleOutline& o) { return pointTuples(o.vertices); })
      .def_readonly("index", &ObstacleOutline::index);

  py::class_<OneWayZone>(m, "OneWayZone")
      .def_readonly("name", &OneWayZone::name)
      .def_property_readonly("rect", [](const OneWayZone& z) { return rectTuple(z.rect); })
      .def_property_readonly("direction", [](const OneWayZone& z) { return toString(z.direction); });

  py::class_<Map, std::shared_ptr<Map>>(m, "Map")
      .def_static("from_json_text", [](const std::string& text) { return std::make_shared<Map>(Map::fromJsonText(text)); },
                  py::arg("text"), "Parse and validate a map from JSON text (raises ValueError).")
      .def_static("from_dict", [](const py::typing::Dict<py::str, py::object>& d, const std::string& base_dir) {
        // One reader: the dict becomes a JSON document, read by the core's map reader.
        return std::make_shared<Map>(mapFromJson(toJson(d, "map"), base_dir));
      }, py::arg("data"), py::arg("base_dir") = "",
      "Parse and validate a map from a dict with the JSON format's keys (raises ValueError naming the field). "
      "base_dir: where a relative \"grid\" path is read from.")
      .def_static("from_grid", [](const py::array_t<int, py::array::c_style | py::array::forcecast>& values,
                                  double resolution, const std::vector<double>& origin, const py::dict& d,
                                  double occupied_thresh, double free_thresh) {
        if (values.ndim() != 2) throw py::value_error("grid: must be a 2-D array (rows, columns), got " + std::to_string(values.ndim()) + "-D");
        const auto h = static_cast<int>(values.shape(0));
        const auto w = static_cast<int>(values.shape(1));
        std::vector<int> v(values.data(), values.data() + values.size());
        const OccupancyGrid g = OccupancyGrid::fromOccupancy(v, w, h, resolution, gridOrigin(origin, "origin"),
                                                             occupied_thresh, free_thresh);
        return std::make_shared<Map>(mapFromJsonWithGrid(toJson(d, "map"), g));
      }, py::arg("values"), py::arg("resolution"), py::arg("origin"), py::arg("data"),
      py::arg("occupied_thresh") = 0.65, py::arg("free_thresh") = 0.196,
      "A grid map from nav_msgs/OccupancyGrid values (integers, rows from the bottom; -1 unknown, 0..100) and "
      "a dict of the other map keys (raises ValueError).")
      .def("to_json_text", [](const Map& self) { return self.toJsonText(1); })
      .def_readonly("name", &Map::name)
      .def_property_readonly("workspace", [](const Map& self) { return rectTuple(self.workspace); })
      .def_property_readonly("start", [](const Map& self) { return std::make_pair(self.start.x(), self.start.y()); })
      .def_readonly("robot_radius", &Map::robot_radius)
      .def_readonly("regions", &Map::regions)
      .def_readonly("obstacles", &Map::obstacles)
      .def_readonly("obstacle_outlines", &Map::obstacle_outlines)
      .def_readonly("one_way", &Map::one_way)
      .def_readonly("warnings", &Map::warnings)
      .def_readonly("frame_id", &Map::frame_id)
      .def_property_readonly("tasks_json", [](const Map& self) { return self.tasks_json; })
      .def("region_names", &Map::regionNames);

  py::class_<Cell>(m, "Cell")
      .def_readonly("id", &Cell::id)
      .def_property_readonly("rect", [](const Cell& c) { return rectTuple(c.rect); })
      .def_readonly("label_indices", &Cell::labels)
      .def_readonly("visit_indices", &Cell::visits)
      .def_property_readonly("area", [](const Cell& c) { return c.rect.area(); })
      .def_property_readonly("center", [](const Cell& c) { return std::make_pair(c.rect.center().x(), c.rect.center().y()); })
      .def("__repr__", [](const Cell& c) { return "<Cell " + std::to_string(c.id) + " " + c.rect.str() + ">"; });

  py::class_<CellEdge>(m, "CellEdge")
      .def_readonly("source", &CellEdge::from)
      .def_readonly("target", &CellEdge::to)
      .def_property_readonly("side", [](const CellEdge& e) { return toString(e.side); })
      .def_property_readonly("portal", [](const CellEdge& e) { return pointsToArray({e.a, e.b}); })
      .def_property_readonly("midpoint", [](const CellEdge& e) { return std::make_pair(e.midpoint().x(), e.midpoint().y()); })
      .def_property_readonly("width", &CellEdge::width);

  py::class_<Decomposition, std::shared_ptr<Decomposition>>(m, "Decomposition")
      .def_property_readonly("map", [](const Decomposition& d) { return std::const_pointer_cast<Map>(d.mapPtr()); })
      .def_property_readonly("merged", [](const Decomposition& d) { return d.options().merge; })
      .def_property_readonly("num_cells", &Decomposition::numCells)
      .def_property_readonly("cells", &Decomposition::cells)
      .def_property_readonly("edges", &Decomposition::edges)
      .def("__len__", &Decomposition::numCells)
      .def("cell", &Decomposition::cell, py::arg("id"))
      .def_property_readonly("rects", [](const Decomposition& d) {
        py::array_t<double> a({static_cast<py::ssize_t>(d.numCells()), static_cast<py::ssize_t>(4)});
        auto w = a.mutable_unchecked<2>();
        for (const Cell& c : d.cells()) {
          w(c.id, 0) = c.rect.xmin;
          w(c.id, 1) = c.rect.ymin;
          w(c.id, 2) = c.rect.xmax;
          w(c.id, 3) = c.rect.ymax;
        }
        return a;
      }, "(N, 4) array of the cells' [xmin, ymin, xmax, ymax].")
      .def("out_edges", [](const Decomposition& d, int c) {
        if (c < 0 || c >= d.numCells()) throw py::index_error("cell id out of range");
        std::vector<CellEdge> out;
        const auto [b, e] = d.outEdgeRange(c);
        for (int i = b; i < e; ++i) out.push_back(d.edges()[static_cast<std::size_t>(i)]);
        return out;
      }, py::arg("cell"))
      .def("neighbors", [](const Decomposition& d, int c) {
        if (c < 0 || c >= d.numCells()) throw py::index_error("cell id out of range");
        std::vector<int> out;
        const auto [b, e] = d.outEdgeRange(c);
        for (int i = b; i < e; ++i) out.push_back(d.edges()[static_cast<std::size_t>(i)].to);
        return out;
      }, py::arg("cell"))
      .def("has_edge", [](const Decomposition& d, int a, int b) { return d.findEdge(a, b) >= 0; })
      .def("locate", [](const Decomposition& d, const std::pair<double, double>& p) { return d.locate(toPoint(p)); },
           py::arg("point"), "Cell containing the point, or -1.")
      .def("locate_many", [](const Decomposition& d, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
        const auto pts = arrayToPoints(a, "points");
        py::array_t<int> out(static_cast<py::ssize_t>(pts.size()));
        auto w = out.mutable_unchecked<1>();
        for (std::size_t i = 0; i < pts.size(); ++i) w(static_cast<py::ssize_t>(i)) = d.locate(pts[i]);
        return out;
      }, py::arg("points"))
      .def("trace_polyline", [](const Decomposition& d, const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
        const auto pts = arrayToPoints(a, "points");
        py::gil_scoped_release release;
        return d.tracePolyline(pts);
      }, py::arg("points"), "Cells a polyline passes through, in order (-1: outside free cells).")
      .def("cells_intersecting", [](const Decomposition& d, const std::tuple<double, double, double, double>& box) {
        std::vector<int> out;
        d.cellsIntersecting(toRect(box), &out);
        return out;
      }, py::arg("rect"))
      .def_property_readonly("start_cell", &Decomposition::startCell)
      .def_property_readonly("free_area", &Decomposition::freeArea)
      .def("label_names", &Decomposition::labelNames, py::arg("cell"))
      .def("letters", [](const Decomposition& d) { return mapLetters(d); },
           "Distinct cell labels (lists of region names) plus the empty letter.")
      .def_property_readonly("alphabet_key", &alphabetKey,
                             "One string naming the map's regions and cell letters: what a task's DFA depends on.")
      .def("regions_without_cells", &Decomposition::regionsWithoutCells)
      .def_property_readonly("visit_depth", &Decomposition::requestedVisitDepth,
                             "The visit_depth the cells were built for (m; the robot's radius unless given).")
      .def_property_readonly("visit_rects", [](const Decomposition& d) {
        std::vector<std::tuple<double, double, double, double>> out;
        for (std::size_t i = 0; i < d.map().regions.size(); ++i) out.push_back(rectTuple(d.visitRect(static_cast<int>(i))));
        return out;
      }, "Per region (map order): its visit area [xmin, ymin, xmax, ymax] (a polygon region's: the bounding box).")
      .def_property_readonly("visit_pieces", [](const Decomposition& d) {
        std::vector<std::vector<std::tuple<double, double, double, double>>> out;
        for (std::size_t i = 0; i < d.map().regions.size(); ++i) out.push_back(rectTuples(d.visitPieces(static_cast<int>(i))));
        return out;
      }, "Per region (map order): its visit area as rectangles with disjoint interiors.")
      .def_property_readonly("visit_depths", [](const Decomposition& d) {
        std::vector<double> out;
        for (std::size_t i = 0; i < d.map().regions.size(); ++i) out.push_back(d.visitDepth(static_cast<int>(i)));
        return out;
      }, "Per region: the depth its visit reaches (visit_depth, 0 after the small-region fallback, -1 with a target).")
      .def_property_readonly("visit_notes", &Decomposition::visitNotes)
      .def_property_readonly("has_visit_bands", &Decomposition::hasVisitBands)
      .def("visit_label_names", &Decomposition::visitLabelNames, py::arg("cell"),
           "Regions visited in the cell, then those it is in without visiting them, each with a trailing '?'.")
      .def("first_collision", [](const Decomposition& d, const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                                 double margin) -> std::optional<std::pair<int, int>> {
        const auto pts = arrayToPoints(a, "points");
        int seg = -1;
        int obstacle = -1;
        {
          py::gil_scoped_release release;
          const CollisionChecker& cc = d.collision();
          for (std::size_t i = 0; i < pts.size(); ++i) {
            const Vec2& b = pts[i + 1 < pts.size() ? i + 1 : i];
            const int o = cc.firstCollision(pts[i], b, margin);
            if (o >= 0 || !cc.bounds().contains(pts[i]) || !cc.bounds().contains(b)) {
              seg = static_cast<int>(i);
              obstacle = o;
              break;
            }
          }
        }
        if (seg < 0) return std::nullopt;
        return std::make_pair(seg, obstacle);
      }, py::arg("points"), py::arg("margin") = 0.0,
      "First segment i (points[i] -> points[i+1]) where the robot touches an obstacle or leaves the "
      "workspace, as (i, obstacle index or -1 for the boundary); None when the polyline is free.")
      .def("segment_valid", [](const Decomposition& d, const std::pair<double, double>& a, const std::pair<double, double>& b,
                               double margin) { return d.collision().segmentValid(toPoint(a), toPoint(b), margin); },
           py::arg("a"), py::arg("b"), py::arg("margin") = 0.0)
      .def("segment_obstacle_distance", [](const Decomposition& d, const std::pair<double, double>& a,
                                           const std::pair<double, double>& b) {
        return d.collision().segmentDistance(toPoint(a), toPoint(b));
      }, py::arg("a"), py::arg("b"));

  py::register_exception<DeadlineExceeded>(m, "DeadlineExceeded", PyExc_TimeoutError);
  py::register_exception<IoError>(m, "IoError", PyExc_OSError);
  m.attr("DEFAULT_MAX_CELLS") = DecompositionOptions::kDefaultMaxCells;
  m.def("decompose", [](const std::shared_ptr<Map>& map, bool merge, double timeout_s, std::size_t max_cells,
                        const py::typing::Optional<py::typing::Callable<py::object(double)>>& progress,  // its return is ignored
                        const py::typing::Optional<double>& visit_depth) {
    DecompositionOptions o;
    o.merge = merge;
    if (!visit_depth.is_none()) {
      if (PyBool_Check(visit_depth.ptr()) || !PyNumber_Check(visit_depth.ptr())) {
        throw std::invalid_argument("visit_depth: must be a number >= 0 (metres) or None");
      }
      o.visit_depth = visit_depth.cast<double>();
    }
    o.max_cells = max_cells;
    if (!progress.is_none()) {
      if (!PyCallable_Check(progress.ptr())) throw std::invalid_argument("progress: must be callable (share done, 0 to 1)");
      o.progress = [callback = py::object(progress)](double share) {
        py::gil_scoped_acquire gil;
        callback(share);
      };
    }
    if (!(timeout_s >= 0.0) || !std::isfinite(timeout_s)) throw std::invalid_argument("timeout_s: must be a finite number >= 0 (seconds; 0 = none)");
    if (timeout_s > 0.0) {
      o.deadline = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout_s));
    }
    py::gil_scoped_release release;
    return std::const_pointer_cast<Decomposition>(Decomposition::build(map, o));
  }, py::arg("map"), py::arg("merge") = true, py::arg("timeout_s") = 0.0,
     py::arg("max_cells") = DecompositionOptions::kDefaultMaxCells, py::arg("progress") = py::none(),
     py::arg("visit_depth") = py::none(),
     "Rectangular cell decomposition of the map's free space. timeout_s > 0: raise DeadlineExceeded (a "
     "TimeoutError) when it takes longer; more than max_cells cells (0 = no limit): ValueError with the numbers. "
     "progress: called with the share done (0 to 1) now and then. visit_depth: how far (m) inside a region the "
     "robot's centre must get to visit it (None: the robot's radius); cells are split at the visit areas.");

  m.def("shortest_path", [](const std::vector<std::tuple<double, double, double, double>>& obstacles,
                            const std::tuple<double, double, double, double>& bounds, const std::pair<double, double>& start,
                            const std::tuple<double, double, double, double>& goal)
                -> std::optional<std::pair<double, py::array_t<double>>> {
    std::vector<Rect> obs;
    for (const auto& o : obstacles) obs.push_back(toRect(o));
    ShortestPath r;
    {
      py::gil_scoped_release release;
      r = shortestPathAmongRectangles(obs, toRect(bounds), toPoint(start), toRect(goal));
    }
    if (!r.found) return std::nullopt;
    return std::make_pair(r.length, pointsToArray(r.path));
  }, py::arg("obstacles"), py::arg("bounds"), py::arg("start"), py::arg("goal"),
     "Exact shortest path for a point from start into the goal rectangle among rectangles (visibility graph): "
     "(length, path) or None.");

  m.def("segment_rect_distance", [](const std::pair<double, double>& a, const std::pair<double, double>& b,
                                    const std::tuple<double, double, double, double>& r) {
    return segmentRectDistance(toPoint(a), toPoint(b), toRect(r));
  }, py::arg("a"), py::arg("b"), py::arg("rect"));
}

}  // namespace ltlplan::bindings
