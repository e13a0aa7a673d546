#pragma once
// Internal (not installed): the JSON documents of the formats, as nlohmann::json values, for
// the sources, the Python bindings (a dict converted once into a document), ltlplan-run's
// config and the tests. The installed headers offer the same formats as text and files
// (Map::fromJsonText, Map::fromFile, Map::toJsonText, Dfa::fromJsonText, Dfa::toJsonText,
// PlanOptions::fromJsonText, PlanOptions::toJsonText, PlanResult::toJsonText).

#include <nlohmann/json.hpp>

#include <string>

#include "ltlplan/dfa.hpp"
#include "ltlplan/grid.hpp"
#include "ltlplan/map.hpp"
#include "ltlplan/planner.hpp"

namespace ltlplan {

/// Parse JSON text; throws std::invalid_argument with line/column context on syntax errors
/// (`what` names the document in the message).
nlohmann::json parseJson(const std::string& text, const std::string& what);

/// Read and validate a map document (docs/map_format.md); throws std::invalid_argument naming
/// the field and the fix, IoError when its grid file cannot be read. `base_dir`: the directory
/// relative "grid" paths are read from (a map file's directory).
Map mapFromJson(const nlohmann::json& j, const std::string& base_dir = "");
/// The same for a map given with its grid in memory: `j` holds everything but "grid".
Map mapFromJsonWithGrid(const nlohmann::json& j, const OccupancyGrid& grid);
/// The map document of a map (what Map::toJsonText prints).
nlohmann::json mapToJson(const Map& map);

/// Read an "ltlplan.dfa" document (the format ltlplan.ltl.Dfa.to_json writes); throws
/// std::invalid_argument naming the field.
Dfa dfaFromJson(const nlohmann::json& j);
/// The "ltlplan.dfa" document of a DFA.
nlohmann::json dfaToJson(const Dfa& dfa);

/// Read plan options (the keys listed at PlanOptions); unknown keys are errors.
PlanOptions planOptionsFromJson(const nlohmann::json& j);
/// The options as a document, every key present.
nlohmann::json planOptionsToJson(const PlanOptions& options);
/// The result document of a plan call.
nlohmann::json planResultToJson(const PlanResult& result);

}  // namespace ltlplan
