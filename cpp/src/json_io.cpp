#include "ltlplan/json_io.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "ltlplan/errors.hpp"
#include "ltlplan/json_util.hpp"

namespace ltlplan {

namespace fs = std::filesystem;

namespace {

nlohmann::json inlineOrFile(const nlohmann::json& v, const std::string& field, const std::string& base_dir) {
  if (v.is_object()) return v;
  if (v.is_string()) {
    fs::path p(v.get<std::string>());
    if (p.is_relative()) p = fs::path(base_dir) / p;
    return parseJson(readTextFile(p.string()), p.string());
  }
  json_util::fail(field, "must be an object or a path to a JSON file");
}

}  // namespace

RunConfig RunConfig::fromJson(const nlohmann::json& j, const std::string& base_dir) {
  if (!j.is_object()) json_util::fail("config", "must be a JSON object");
  if (!j.contains("map")) json_util::fail("map", "is missing; give a map object or a path to one");
  if (!j.contains("dfa")) {
    json_util::fail("dfa", "is missing; give a DFA table (\"ltlplan.dfa\" format, e.g. from `ltlplan ltl2dfa FORMULA --json FILE`) or a path to one");
  }
  RunConfig c;
  {
    // A map file's relative paths (its "grid") are read next to it; an inline map's next to the config.
    std::string map_dir = base_dir;
    if (j.at("map").is_string()) {
      fs::path p(j.at("map").get<std::string>());
      if (p.is_relative()) p = fs::path(base_dir) / p;
      map_dir = p.parent_path().string();
    }
    c.map = std::make_shared<Map>(mapFromJson(inlineOrFile(j.at("map"), "map", base_dir), map_dir));
  }
  c.dfa = std::make_shared<Dfa>(dfaFromJson(inlineOrFile(j.at("dfa"), "dfa", base_dir)));
  nlohmann::json rest = j;
  rest.erase("map");
  rest.erase("dfa");
  if (rest.contains("merge")) {
    c.decomposition.merge = json_util::getBool(rest.at("merge"), "merge");
    rest.erase("merge");
  }
  if (rest.contains("max_cells")) {
    c.decomposition.max_cells = json_util::getUInt64(rest.at("max_cells"), "max_cells");
    rest.erase("max_cells");
  }
  try {
    c.options = planOptionsFromJson(rest);
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();
    const std::string prefix = "options: unknown key";
    if (msg.rfind(prefix, 0) == 0) msg = "config: unknown key" + msg.substr(prefix.size()) + ", map, dfa, merge, max_cells";
    throw std::invalid_argument(msg);
  }
  c.decomposition.visit_depth = c.options.visit_depth;  // cells split where visits begin
  return c;
}

RunConfig RunConfig::fromFile(const std::string& path) {
  const auto j = parseJson(readTextFile(path), path);
  return fromJson(j, fs::path(path).parent_path().string());
}

nlohmann::json runConfig(const RunConfig& config) {
  const auto t0 = std::chrono::steady_clock::now();
  // timeout_s covers the decomposition too.
  DecompositionOptions dopt = config.decomposition;
  dopt.deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(config.options.timeout_s));
  std::shared_ptr<const Decomposition> d;
  try {
    d = Decomposition::build(config.map, dopt);
  } catch (const DeadlineExceeded& e) {
    PlanResult r;
    r.status = PlanStatus::Timeout;
    r.message = e.what();
    r.options = config.options;
    r.timings.decomposition_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.timings.total_s = r.timings.decomposition_s;
    nlohmann::json out = planResultToJson(r);
    out["warnings"] = config.map->warnings;
    return out;
  }
  const double t_dec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  PlanResult r = plan(*d, *config.dfa, config.options, t0);
  r.timings.decomposition_s = t_dec;
  nlohmann::json out = planResultToJson(r);
  out["decomposition"] = {{"merge", config.decomposition.merge},
                          {"num_cells", d->numCells()},
                          {"num_edges", d->edges().size()},
                          {"free_area", d->freeArea()}};
  out["warnings"] = config.map->warnings;
  return out;
}

void writeFileAtomic(const std::string& path, const std::string& text) {
  const fs::path target(path);
  fs::path tmp = target;
  tmp += ".tmp-" + std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path, "cannot write", errno != 0 ? std::strerror(errno) : "");
    out << text;
    out.flush();
    const int err = errno;
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw IoError(path, "cannot write", err != 0 ? std::strerror(err) : "write error");
    }
    out.close();
    if (!out) {
      const int close_err = errno;
      std::error_code ec;
      fs::remove(tmp, ec);
      throw IoError(path, "cannot write", close_err != 0 ? std::strerror(close_err) : "write error");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw IoError(path, "cannot write", ec.message());
  }
}

}  // namespace ltlplan
