#pragma once
// Helpers for reading validated values out of nlohmann::json with errors that name the field.

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <string>

#include "ltlplan/geometry.hpp"

namespace ltlplan::json_util {

/// Throw std::invalid_argument("<field>: <message>").
[[noreturn]] void fail(const std::string& field, const std::string& message);

/// Reject keys of `obj` not in `allowed`, suggesting the closest allowed key.
void rejectUnknownKeys(const nlohmann::json& obj, const std::set<std::string>& allowed,
                       const std::string& where);

/// The allowed key closest to `key` by edit distance, or "" if none is close.
std::string closestMatch(const std::string& key, const std::set<std::string>& allowed);

double getDouble(const nlohmann::json& v, const std::string& field);  // finite number
int getInt(const nlohmann::json& v, const std::string& field);
std::uint64_t getUInt64(const nlohmann::json& v, const std::string& field);
bool getBool(const nlohmann::json& v, const std::string& field);
std::string getString(const nlohmann::json& v, const std::string& field);
Rect getRect(const nlohmann::json& v, const std::string& field);  // [xmin, ymin, xmax, ymax]
Vec2 getPoint(const nlohmann::json& v, const std::string& field);  // [x, y]

// The same reads for hot loops over map items: `field` is a callable returning the field's
// name, called only when the value is invalid (to build the error message).
template <class Field>
void rejectUnknownKeysLazy(const nlohmann::json& obj, const std::set<std::string>& allowed, const Field& field) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (allowed.count(it.key()) == 0) rejectUnknownKeys(obj, allowed, field());
  }
}

template <class Field>
std::string getStringLazy(const nlohmann::json& v, const Field& field) {
  if (v.is_string()) return v.get<std::string>();
  return getString(v, field());
}

template <class Field>
Rect getRectLazy(const nlohmann::json& v, const Field& field) {
  if (v.is_array() && v.size() == 4 && v[0].is_number() && v[1].is_number() && v[2].is_number() &&
      v[3].is_number()) {
    const Rect r(v[0].get<double>(), v[1].get<double>(), v[2].get<double>(), v[3].get<double>());
    if (r.xmin < r.xmax && r.ymin < r.ymax && std::isfinite(r.xmin) && std::isfinite(r.ymin) &&
        std::isfinite(r.xmax) && std::isfinite(r.ymax)) {
      return r;
    }
  }
  return getRect(v, field());  // throws with the field's name
}

}  // namespace ltlplan::json_util
