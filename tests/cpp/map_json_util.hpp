#pragma once
// Shared fixtures for the map reader's tests: a small map document and the reader's error text.

#include <stdexcept>
#include <string>

#include "ltlplan/json_formats.hpp"

namespace ltlplan::testing {

/// A 10 x 10 workspace with one region `a` and one obstacle `o`.
inline nlohmann::json baseMap() {
  return nlohmann::json::parse(R"({"schema_version": 1, "workspace": {"rect": [0, 0, 10, 10]}, "start": [1, 1],
    "regions": [{"name": "a", "rect": [2, 2, 3, 3]}], "obstacles": [{"name": "o", "rect": [5, 5, 6, 6]}]})");
}

/// The message the map reader refuses `j` with ("" when it reads it).
inline std::string errorOf(const nlohmann::json& j) {
  try {
    mapFromJson(j);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace ltlplan::testing
