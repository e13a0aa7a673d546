#pragma once
// The standalone executable's JSON config.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "ltlplan/decomposition.hpp"
#include "ltlplan/dfa.hpp"
#include "ltlplan/json_formats.hpp"
#include "ltlplan/map.hpp"
#include "ltlplan/planner.hpp"

namespace ltlplan {

/// A run of the planner described in JSON:
///   {"map": <map object> | "path/to/map.json",
///    "dfa": <"ltlplan.dfa" object> | "path/to/task.dfa.json",
///    "merge": true,
///    ...plan options (planner, high_level, seed, step_size, ...)}
/// Relative paths are resolved against the config file's folder.
struct RunConfig {
  std::shared_ptr<Map> map;
  std::shared_ptr<Dfa> dfa;
  DecompositionOptions decomposition;
  PlanOptions options;

  static RunConfig fromJson(const nlohmann::json& j, const std::string& base_dir);
  static RunConfig fromFile(const std::string& path);
};

/// Decompose, plan, and return the result JSON (with "decomposition" statistics).
nlohmann::json runConfig(const RunConfig& config);

/// Write text to `path` atomically (a temporary file renamed over the target); throws IoError
/// (ltlplan/errors.hpp) when it cannot be written, e.g. on a full disk.
void writeFileAtomic(const std::string& path, const std::string& text);

}  // namespace ltlplan
