#include "ltlplan/grid.hpp"

#include "ltlplan/errors.hpp"

#include <stb_image.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "ltlplan/json_util.hpp"
#include "ltlplan/map.hpp"

namespace ltlplan {

namespace fs = std::filesystem;
using json_util::fail;

Rect OccupancyGrid::extent() const { return Rect(x(0), y(0), x(width), y(height)); }

Rect OccupancyGrid::pixelRect(int col, int row) const { return Rect(x(col), y(row), x(col + 1), y(row + 1)); }

void OccupancyGrid::validate() const {
  if (width <= 0 || height <= 0) fail("grid", "has no pixels (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  if (!std::isfinite(resolution) || resolution <= 0.0) fail("grid.resolution", "must be a finite number > 0 (metres per pixel)");
  if (!std::isfinite(origin.x()) || !std::isfinite(origin.y())) fail("grid.origin", "must be finite");
  if (cells.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    fail("grid", "has " + std::to_string(cells.size()) + " values for " + std::to_string(width) + " x " +
                     std::to_string(height) + " pixels");
  }
  for (std::int8_t v : cells) {
    if (v != kFree && v != kOccupied && v != kUnknown) fail("grid", "holds a value other than 0, 100 or -1");
  }
}

namespace {

void checkThresholds(double occupied_thresh, double free_thresh, const std::string& where) {
  if (!std::isfinite(occupied_thresh) || occupied_thresh < 0.0 || occupied_thresh > 1.0) {
    fail(where + "occupied_thresh", "must be a number in [0, 1]");
  }
  if (!std::isfinite(free_thresh) || free_thresh < 0.0 || free_thresh > 1.0) {
    fail(where + "free_thresh", "must be a number in [0, 1]");
  }
  if (!(free_thresh < occupied_thresh)) {
    fail(where + "free_thresh", "(" + std::to_string(free_thresh) + ") must be below occupied_thresh (" +
                                    std::to_string(occupied_thresh) + ")");
  }
}

std::int8_t classify(double occ, double occupied_thresh, double free_thresh) {
  if (occ > occupied_thresh) return OccupancyGrid::kOccupied;
  if (occ < free_thresh) return OccupancyGrid::kFree;
  return OccupancyGrid::kUnknown;
}

}  // namespace

OccupancyGrid OccupancyGrid::fromOccupancy(const std::vector<int>& values, int width, int height,
                                           double resolution, const Vec2& origin, double occupied_thresh,
                                           double free_thresh) {
  checkThresholds(occupied_thresh, free_thresh, "grid.");
  OccupancyGrid g;
  g.width = width;
  g.height = height;
  g.resolution = resolution;
  g.origin = origin;
  if (width <= 0 || height <= 0) fail("grid", "has no pixels (" + std::to_string(width) + " x " + std::to_string(height) + ")");
  if (values.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    fail("grid", "has " + std::to_string(values.size()) + " values for " + std::to_string(width) + " x " +
                     std::to_string(height) + " pixels");
  }
  g.cells.resize(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const int v = values[i];
    if (v == -1) {
      g.cells[i] = kUnknown;
    } else if (v < 0 || v > 100) {
      fail("grid", "value " + std::to_string(v) + " at index " + std::to_string(i) +
                       " is not -1 (unknown) or an occupancy in 0..100");
    } else {
      g.cells[i] = classify(v / 100.0, occupied_thresh, free_thresh);
    }
  }
  g.validate();
  return g;
}

Vec2 gridOrigin(const std::vector<double>& origin, const std::string& field) {
  if (origin.size() != 2 && origin.size() != 3) fail(field, "must be [x, y] or [x, y, yaw]");
  for (double v : origin) {
    if (!std::isfinite(v)) fail(field, "must be finite");
  }
  if (origin.size() == 3 && origin[2] != 0.0) {
    fail(field + "[2]", "(yaw " + std::to_string(origin[2]) +
                            ") is not 0: rotated grids are not supported (cells and obstacles are axis-aligned); "
                            "rotate the image and set the yaw to 0");
  }
  return Vec2(origin[0], origin[1]);
}

namespace {

const std::set<std::string> kYamlKeys = {"image", "resolution", "origin", "negate", "occupied_thresh",
                                         "free_thresh", "mode"};

double yamlDouble(const YAML::Node& n, const std::string& field) {
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(field, "must be finite");
    return v;
  } catch (const YAML::Exception&) {
    fail(field, "must be a number");
  }
}

}  // namespace

namespace {

/// The system's reason in an IoError's message (after the path), or "".
std::string ioReason(const IoError& e) {
  const std::string what = e.what();
  const std::string key = "'" + e.path() + "': ";
  const auto k = what.find(key);
  return k == std::string::npos ? std::string() : what.substr(k + key.size());
}

}  // namespace

GridYaml readGridYaml(const std::string& path) {
  const std::string text = [&] {
    try {
      return readTextFile(path);
    } catch (const IoError& e) {
      // a file the map names that cannot be read is an I/O error, with the field in the message
      throw IoError(path, "grid: cannot read the map_server YAML file", ioReason(e));
    }
  }();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(path, std::string("invalid YAML (") + e.what() + ")");
  }
  if (!root.IsMap()) fail("grid", path + " is not a YAML mapping of map_server keys");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    if (kYamlKeys.count(key) == 0) {
      const std::string near = json_util::closestMatch(key, kYamlKeys);
      fail("grid." + key, "is not a map_server key" + (near.empty() ? std::string() : " (did you mean '" + near + "'?)") +
                              "; the keys are image, resolution, origin, negate, occupied_thresh, free_thresh, mode");
    }
  }
  GridYaml p;
  if (!root["image"]) fail("grid.image", "is missing (the PGM or PNG file of the map)");
  try {
    p.image = root["image"].as<std::string>();
  } catch (const YAML::Exception&) {
    fail("grid.image", "must be a file name");
  }
  if (p.image.empty()) fail("grid.image", "is empty");
  fs::path img(p.image);
  if (img.is_relative()) img = fs::path(path).parent_path() / img;
  p.image = img.string();
  if (!root["resolution"]) fail("grid.resolution", "is missing (metres per pixel)");
  p.resolution = yamlDouble(root["resolution"], "grid.resolution");
  if (!(p.resolution > 0.0)) fail("grid.resolution", "must be > 0 (metres per pixel)");
  if (!root["origin"]) fail("grid.origin", "is missing ([x, y, yaw] of the lower-left pixel)");
  {
    const YAML::Node o = root["origin"];
    if (!o.IsSequence() || (o.size() != 3 && o.size() != 2)) fail("grid.origin", "must be [x, y, yaw]");
    std::vector<double> v;
    for (std::size_t i = 0; i < o.size(); ++i) v.push_back(yamlDouble(o[i], "grid.origin[" + std::to_string(i) + "]"));
    const Vec2 xy = gridOrigin(v, "grid.origin");
    p.origin_x = xy.x();
    p.origin_y = xy.y();
  }
  if (root["negate"]) {
    const YAML::Node n = root["negate"];
    try {
      p.negate = n.as<bool>();
    } catch (const YAML::Exception&) {
      try {
        const int v = n.as<int>();
        if (v != 0 && v != 1) fail("grid.negate", "must be 0 or 1");
        p.negate = v == 1;
      } catch (const YAML::Exception&) {
        fail("grid.negate", "must be 0 or 1");
      }
    }
  }
  if (root["occupied_thresh"]) p.occupied_thresh = yamlDouble(root["occupied_thresh"], "grid.occupied_thresh");
  if (root["free_thresh"]) p.free_thresh = yamlDouble(root["free_thresh"], "grid.free_thresh");
  checkThresholds(p.occupied_thresh, p.free_thresh, "grid.");
  if (root["mode"]) {
    try {
      p.mode = root["mode"].as<std::string>();
    } catch (const YAML::Exception&) {
      fail("grid.mode", "must be \"trinary\", \"scale\" or \"raw\"");
    }
    if (p.mode != "trinary" && p.mode != "scale" && p.mode != "raw") {
      fail("grid.mode", "is '" + p.mode + "'; use \"trinary\", \"scale\" or \"raw\"");
    }
  }
  return p;
}

OccupancyGrid classifyImage(const unsigned char* pixels, int width, int height, int channels, const GridYaml& p) {
  if (channels < 1 || channels > 4) fail("grid.image", "has " + std::to_string(channels) + " channels");
  checkThresholds(p.occupied_thresh, p.free_thresh, "grid.");
  OccupancyGrid g;
  g.width = width;
  g.height = height;
  g.resolution = p.resolution;
  g.origin = Vec2(p.origin_x, p.origin_y);
  g.cells.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  const int colour = channels >= 3 ? 3 : 1;
  const bool alpha = channels == 2 || channels == 4;
  for (int r = 0; r < height; ++r) {
    const unsigned char* row = pixels + static_cast<std::size_t>(r) * static_cast<std::size_t>(width) * static_cast<std::size_t>(channels);
    std::int8_t* out = g.cells.data() + static_cast<std::size_t>(height - 1 - r) * static_cast<std::size_t>(width);
    for (int c = 0; c < width; ++c) {
      const unsigned char* px = row + static_cast<std::size_t>(c) * static_cast<std::size_t>(channels);
      int sum = 0;
      for (int k = 0; k < colour; ++k) sum += px[k];
      int n = colour;
      const int a = alpha ? px[channels - 1] : 255;
      if (p.mode == "trinary" && alpha) {  // map_server averages the opacity in, in trinary mode
        sum += a;
        ++n;
      }
      const double shade = static_cast<double>(sum) / (255.0 * n);
      const double occ = p.negate ? shade : 1.0 - shade;
      std::int8_t v = OccupancyGrid::kUnknown;
      if (p.mode == "raw") {
        const double percent = std::round(shade * 255.0);
        if (percent <= 100.0) v = classify(percent / 100.0, p.occupied_thresh, p.free_thresh);
      } else if (p.mode == "scale" && a != 255) {
        v = OccupancyGrid::kUnknown;
      } else {
        v = classify(occ, p.occupied_thresh, p.free_thresh);
      }
      out[c] = v;
    }
  }
  g.validate();
  return g;
}

namespace {

/// stb_image reads a binary PGM/PPM whose pixel data is cut short without an error (the missing
/// pixels come back black, i.e. occupied): check the length the header promises first.
void checkNetpbmLength(const std::string& data, const std::string& image) {
  if (data.size() < 2 || data[0] != 'P' || (data[1] != '5' && data[1] != '6')) return;
  std::size_t i = 2;
  // Fields of 2^24 and more are left to stb_image, which refuses such sizes (the product below
  // then cannot overflow).
  constexpr long long kCap = 1LL << 24;
  long long fields[3] = {0, 0, 0};
  for (long long& f : fields) {
    while (i < data.size()) {  // whitespace and comments
      if (data[i] == '#') {
        while (i < data.size() && data[i] != '\n') ++i;
      } else if (std::isspace(static_cast<unsigned char>(data[i])) != 0) {
        ++i;
      } else {
        break;
      }
    }
    if (i >= data.size() || std::isdigit(static_cast<unsigned char>(data[i])) == 0) return;  // stb reports it
    while (i < data.size() && std::isdigit(static_cast<unsigned char>(data[i])) != 0) {
      if (f >= kCap) return;
      f = 10 * f + (data[i++] - '0');
    }
    if (f >= kCap) return;
  }
  ++i;  // the single whitespace character before the pixels
  const long long bytes = fields[0] * fields[1] * (data[1] == '6' ? 3 : 1) * (fields[2] > 255 ? 2 : 1);
  if (static_cast<long long>(data.size()) - static_cast<long long>(i) < bytes) {
    fail("grid.image", "'" + image + "' is cut short: its header promises " + std::to_string(fields[0]) + " x " +
                           std::to_string(fields[1]) + " pixels (" + std::to_string(bytes) + " bytes), the file holds " +
                           std::to_string(data.size() > i ? data.size() - i : 0));
  }
}

}  // namespace

OccupancyGrid readGrid(const std::string& yaml_path) {
  const GridYaml p = readGridYaml(yaml_path);
  const std::string data = [&] {
    try {
      return readTextFile(p.image);
    } catch (const IoError& e) {
      throw IoError(p.image, "grid.image: cannot read the image (named by " + yaml_path + ")", ioReason(e));
    }
  }();
  int w = 0;
  int h = 0;
  int channels = 0;
  if (data.size() > static_cast<std::size_t>(INT32_MAX)) fail("grid.image", "'" + p.image + "' is too large");
  checkNetpbmLength(data, p.image);
  unsigned char* px = stbi_load_from_memory(reinterpret_cast<const unsigned char*>(data.data()),
                                            static_cast<int>(data.size()), &w, &h, &channels, 0);
  if (px == nullptr) {
    const std::string why = stbi_failure_reason() != nullptr ? stbi_failure_reason() : "unknown reason";
    fail("grid.image", "cannot decode '" + p.image + "' (" + why +
                           "); use a binary PGM (P5) or a PNG");
  }
  try {
    OccupancyGrid g = classifyImage(px, w, h, channels, p);
    stbi_image_free(px);
    return g;
  } catch (...) {
    stbi_image_free(px);
    throw;
  }
}

std::vector<Rect> gridObstacleRects(const OccupancyGrid& grid, bool unknown_is_free) {
  struct Run {
    int x0;
    int x1;  // one past the last pixel
    int row0;
  };
  std::vector<Rect> out;
  std::vector<Run> open;  // runs of the previous row still growing upwards, sorted by x0
  std::vector<Run> next;
  auto blocked = [&](std::int8_t v) {
    return v == OccupancyGrid::kOccupied || (v == OccupancyGrid::kUnknown && !unknown_is_free);
  };
  auto close = [&](const Run& r, int row_end) {
    out.emplace_back(grid.x(r.x0), grid.y(r.row0), grid.x(r.x1), grid.y(row_end));
  };
  for (int row = 0; row <= grid.height; ++row) {
    next.clear();
    std::size_t p = 0;
    int c = 0;
    while (row < grid.height && c < grid.width) {
      if (!blocked(grid.at(c, row))) {
        ++c;
        continue;
      }
      const int x0 = c;
      while (c < grid.width && blocked(grid.at(c, row))) ++c;
      // Runs of the row below that start before this one cannot continue: close them.
      while (p < open.size() && open[p].x0 < x0) close(open[p++], row);
      if (p < open.size() && open[p].x0 == x0 && open[p].x1 == c) {
        next.push_back(open[p++]);
      } else {
        next.push_back({x0, c, row});
      }
    }
    while (p < open.size()) close(open[p++], row);
    std::swap(open, next);
  }
  return out;
}

}  // namespace ltlplan
