#include "ltlplan/dfa.hpp"

#include <algorithm>
#include <queue>
#include <set>
#include <stdexcept>

#include "ltlplan/json_formats.hpp"
#include "ltlplan/json_util.hpp"
#include "ltlplan/map.hpp"

namespace ltlplan {

using json_util::fail;

Dfa::Dfa(std::vector<std::string> propositions, std::vector<std::vector<std::string>> letters,
         int num_states, int initial, std::vector<int> accepting, std::vector<std::vector<int>> transitions,
         int trap, std::vector<std::string> state_formulas)
    : propositions_(std::move(propositions)), num_states_(num_states), initial_(initial),
      state_formulas_(std::move(state_formulas)) {
  std::set<std::string> seen;
  for (const auto& p : propositions_) {
    if (p.empty()) fail("dfa.propositions", "contains an empty name");
    if (!seen.insert(p).second) fail("dfa.propositions", "duplicate proposition '" + p + "'");
  }
  if (letters.empty()) fail("dfa.letters", "the alphabet is empty; it needs at least one letter");
  for (std::size_t i = 0; i < letters.size(); ++i) {
    std::vector<int> idx;
    for (const auto& name : letters[i]) {
      const int k = propositionIndex(name);
      if (k < 0) {
        fail("dfa.letters[" + std::to_string(i) + "]", "'" + name + "' is not one of the propositions");
      }
      idx.push_back(k);
    }
    std::sort(idx.begin(), idx.end());
    if (std::adjacent_find(idx.begin(), idx.end()) != idx.end()) {
      fail("dfa.letters[" + std::to_string(i) + "]", "repeats a proposition");
    }
    if (!letter_lookup_.emplace(idx, static_cast<int>(i)).second) {
      fail("dfa.letters[" + std::to_string(i) + "]", "duplicates an earlier letter");
    }
    letters_.push_back(std::move(idx));
  }
  if (num_states_ <= 0) fail("dfa.num_states", "must be >= 1");
  if (initial_ < 0 || initial_ >= num_states_) fail("dfa.initial", "is not a state index");
  accepting_.assign(static_cast<std::size_t>(num_states_), false);
  for (int q : accepting) {
    if (q < 0 || q >= num_states_) fail("dfa.accepting", "state " + std::to_string(q) + " does not exist");
    accepting_[static_cast<std::size_t>(q)] = true;
  }
  if (static_cast<int>(transitions.size()) != num_states_) {
    fail("dfa.transitions", "needs one row per state (" + std::to_string(num_states_) + " rows), got " +
                                std::to_string(transitions.size()));
  }
  table_.resize(static_cast<std::size_t>(num_states_) * letters_.size());
  for (int q = 0; q < num_states_; ++q) {
    const auto& row = transitions[static_cast<std::size_t>(q)];
    if (row.size() != letters_.size()) {
      fail("dfa.transitions[" + std::to_string(q) + "]",
           "needs one entry per letter (" + std::to_string(letters_.size()) + "), got " + std::to_string(row.size()));
    }
    for (std::size_t l = 0; l < row.size(); ++l) {
      if (row[l] < 0 || row[l] >= num_states_) {
        fail("dfa.transitions[" + std::to_string(q) + "][" + std::to_string(l) + "]",
             "state " + std::to_string(row[l]) + " does not exist");
      }
      table_[static_cast<std::size_t>(q) * letters_.size() + l] = row[l];
    }
  }
  auto isSink = [this](int q) {
    if (accepting_[static_cast<std::size_t>(q)]) return false;
    for (int l = 0; l < numLetters(); ++l) {
      if (step(q, l) != q) return false;
    }
    return true;
  };
  if (trap == -2) {
    trap_ = -1;
    for (int q = 0; q < num_states_; ++q) {
      if (isSink(q)) {
        trap_ = q;
        break;
      }
    }
  } else if (trap == -1) {
    trap_ = -1;
  } else {
    if (trap < 0 || trap >= num_states_) fail("dfa.trap", "is not a state index");
    if (!isSink(trap)) fail("dfa.trap", "state " + std::to_string(trap) + " is not a non-accepting sink");
    trap_ = trap;
  }
  if (!state_formulas_.empty() && static_cast<int>(state_formulas_.size()) != num_states_) {
    fail("dfa.state_formulas", "needs one entry per state");
  }
}

Dfa dfaFromJson(const nlohmann::json& j) {
  if (!j.is_object()) fail("dfa", "must be a JSON object in the \"ltlplan.dfa\" format");
  json_util::rejectUnknownKeys(j,
                               {"format", "version", "propositions", "letters", "num_states", "initial",
                                "accepting", "trap", "transitions", "state_formulas"},
                               "dfa");
  if (j.contains("format") && json_util::getString(j.at("format"), "dfa.format") != "ltlplan.dfa") {
    fail("dfa.format", "must be \"ltlplan.dfa\"");
  }
  if (j.contains("version") && json_util::getInt(j.at("version"), "dfa.version") != 1) {
    fail("dfa.version", "must be 1");
  }
  for (const char* key : {"propositions", "letters", "num_states", "initial", "accepting", "transitions"}) {
    if (!j.contains(key)) fail(std::string("dfa.") + key, "is missing");
  }
  auto strings = [](const nlohmann::json& v, const std::string& field) {
    if (!v.is_array()) fail(field, "must be an array of strings");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.push_back(json_util::getString(v[i], field + "[" + std::to_string(i) + "]"));
    }
    return out;
  };
  auto ints = [](const nlohmann::json& v, const std::string& field) {
    if (!v.is_array()) fail(field, "must be an array of integers");
    std::vector<int> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      out.push_back(json_util::getInt(v[i], field + "[" + std::to_string(i) + "]"));
    }
    return out;
  };
  auto props = strings(j.at("propositions"), "dfa.propositions");
  const auto& jl = j.at("letters");
  if (!jl.is_array()) fail("dfa.letters", "must be an array of letters (arrays of proposition names)");
  std::vector<std::vector<std::string>> letters;
  for (std::size_t i = 0; i < jl.size(); ++i) letters.push_back(strings(jl[i], "dfa.letters[" + std::to_string(i) + "]"));
  const int n = json_util::getInt(j.at("num_states"), "dfa.num_states");
  const int initial = json_util::getInt(j.at("initial"), "dfa.initial");
  auto accepting = ints(j.at("accepting"), "dfa.accepting");
  const auto& jt = j.at("transitions");
  if (!jt.is_array()) fail("dfa.transitions", "must be an array of rows");
  std::vector<std::vector<int>> rows;
  for (std::size_t i = 0; i < jt.size(); ++i) rows.push_back(ints(jt[i], "dfa.transitions[" + std::to_string(i) + "]"));
  // Absent or null: found (null promises there is none, which is checked); else checked.
  const bool trap_null = j.contains("trap") && j.at("trap").is_null();
  const int trap = j.contains("trap") && !trap_null ? json_util::getInt(j.at("trap"), "dfa.trap") : -2;
  std::vector<std::string> formulas;
  if (j.contains("state_formulas")) formulas = strings(j.at("state_formulas"), "dfa.state_formulas");
  Dfa dfa(std::move(props), std::move(letters), n, initial, std::move(accepting), std::move(rows), trap,
          std::move(formulas));
  if (trap_null && dfa.trap() >= 0) {
    fail("dfa.trap", "is null, but state " + std::to_string(dfa.trap()) +
                         " is a non-accepting sink (give its index, or leave the field out)");
  }
  return dfa;
}

Dfa Dfa::fromJsonText(const std::string& text) { return dfaFromJson(parseJson(text, "dfa")); }

std::string Dfa::toJsonText() const { return dfaToJson(*this).dump(); }

nlohmann::json dfaToJson(const Dfa& dfa) {
  nlohmann::json j;
  j["format"] = "ltlplan.dfa";
  j["version"] = 1;
  j["propositions"] = dfa.propositions();
  j["letters"] = dfa.letters();
  j["num_states"] = dfa.numStates();
  j["initial"] = dfa.initial();
  j["accepting"] = dfa.accepting();
  j["trap"] = dfa.trap() >= 0 ? nlohmann::json(dfa.trap()) : nlohmann::json(nullptr);
  nlohmann::json rows = nlohmann::json::array();
  for (int q = 0; q < dfa.numStates(); ++q) {
    nlohmann::json row = nlohmann::json::array();
    for (int l = 0; l < dfa.numLetters(); ++l) row.push_back(dfa.step(q, l));
    rows.push_back(row);
  }
  j["transitions"] = rows;
  if (!dfa.stateFormulas().empty()) j["state_formulas"] = dfa.stateFormulas();
  return j;
}

std::vector<int> Dfa::accepting() const {
  std::vector<int> out;
  for (int q = 0; q < num_states_; ++q) {
    if (accepting_[static_cast<std::size_t>(q)]) out.push_back(q);
  }
  return out;
}

std::vector<std::vector<std::string>> Dfa::letters() const {
  std::vector<std::vector<std::string>> out;
  for (const auto& l : letters_) {
    std::vector<std::string> names;
    for (int k : l) names.push_back(propositions_[static_cast<std::size_t>(k)]);
    std::sort(names.begin(), names.end());
    out.push_back(std::move(names));
  }
  return out;
}

int Dfa::propositionIndex(const std::string& name) const {
  for (std::size_t i = 0; i < propositions_.size(); ++i) {
    if (propositions_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int Dfa::letterIndexOfProps(const std::vector<int>& props) const {
  const auto it = letter_lookup_.find(props);
  return it == letter_lookup_.end() ? -1 : it->second;
}

int Dfa::letterIndex(const std::vector<std::string>& names) const {
  std::vector<int> idx;
  for (const auto& n : names) {
    const int k = propositionIndex(n);
    if (k >= 0) idx.push_back(k);
  }
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return letterIndexOfProps(idx);
}

std::string Dfa::letterString(int letter) const {
  std::string s = "{";
  bool first = true;
  for (int k : letters_.at(static_cast<std::size_t>(letter))) {
    s += (first ? "" : ", ") + propositions_[static_cast<std::size_t>(k)];
    first = false;
  }
  return s + "}";
}

int Dfa::run(const std::vector<std::vector<std::string>>& trace) const {
  int q = initial_;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const int l = letterIndex(trace[i]);
    if (l < 0) {
      std::string names;
      for (const auto& n : trace[i]) names += (names.empty() ? "" : ", ") + n;
      throw std::invalid_argument("trace[" + std::to_string(i) + "]: letter {" + names +
                                  "} is not in the DFA's alphabet");
    }
    q = step(q, l);
  }
  return q;
}

bool Dfa::accepts(const std::vector<std::vector<std::string>>& trace) const {
  return isAccepting(run(trace));
}

std::vector<bool> Dfa::reachableFrom(int q) const {
  std::vector<bool> seen(static_cast<std::size_t>(num_states_), false);
  std::queue<int> todo;
  seen[static_cast<std::size_t>(q)] = true;
  todo.push(q);
  while (!todo.empty()) {
    const int s = todo.front();
    todo.pop();
    for (int l = 0; l < numLetters(); ++l) {
      const int t = step(s, l);
      if (!seen[static_cast<std::size_t>(t)]) {
        seen[static_cast<std::size_t>(t)] = true;
        todo.push(t);
      }
    }
  }
  return seen;
}

bool Dfa::isEmpty() const {
  const auto r = reachableFrom(initial_);
  for (int q = 0; q < num_states_; ++q) {
    if (r[static_cast<std::size_t>(q)] && accepting_[static_cast<std::size_t>(q)]) return false;
  }
  return true;
}

namespace {

/// A DFA table during minimisation; members[k]: the original states state k stands for.
struct Table {
  std::vector<std::vector<int>> rows;
  std::vector<bool> acc;
  std::vector<std::vector<int>> members;
};

/// The quotient of `t` by the classes `cls` (states of a class have successors in the same
/// classes), numbered in breadth-first order from the class of `initial` (letters in column
/// order); unreachable classes are dropped. A class's acceptance is its first state's.
Table quotient(const Table& t, int initial, const std::vector<int>& cls) {
  const int ncls = cls.empty() ? 0 : *std::max_element(cls.begin(), cls.end()) + 1;
  std::vector<int> rep(static_cast<std::size_t>(ncls), -1);
  for (std::size_t q = 0; q < cls.size(); ++q) {
    if (rep[static_cast<std::size_t>(cls[q])] < 0) rep[static_cast<std::size_t>(cls[q])] = static_cast<int>(q);
  }
  auto classOf = [&](int q) { return static_cast<std::size_t>(cls[static_cast<std::size_t>(q)]); };
  std::vector<int> number(static_cast<std::size_t>(ncls), -1);
  std::vector<std::size_t> order{classOf(initial)};
  number[classOf(initial)] = 0;
  for (std::size_t h = 0; h < order.size(); ++h) {
    for (int s : t.rows[static_cast<std::size_t>(rep[order[h]])]) {
      if (number[classOf(s)] < 0) {
        number[classOf(s)] = static_cast<int>(order.size());
        order.push_back(classOf(s));
      }
    }
  }
  Table out;
  out.rows.resize(order.size());
  out.acc.resize(order.size());
  out.members.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto q = static_cast<std::size_t>(rep[order[k]]);
    for (int s : t.rows[q]) out.rows[k].push_back(number[classOf(s)]);
    out.acc[k] = t.acc[q];
  }
  for (std::size_t q = 0; q < cls.size(); ++q) {
    const int k = number[static_cast<std::size_t>(cls[q])];
    if (k < 0) continue;
    auto& m = out.members[static_cast<std::size_t>(k)];
    m.insert(m.end(), t.members[q].begin(), t.members[q].end());
  }
  return out;
}

}  // namespace

Dfa Dfa::minimized() const {
  const int nl = numLetters();
  Table t;
  for (int q = 0; q < num_states_; ++q) {
    std::vector<int> row;
    for (int l = 0; l < nl; ++l) row.push_back(step(q, l));
    t.rows.push_back(std::move(row));
    t.acc.push_back(isAccepting(q));
    t.members.push_back({q});
  }
  // Moore: refine the accepting / non-accepting partition until it is stable.
  const auto n = static_cast<std::size_t>(num_states_);
  std::vector<int> cls(n);
  for (std::size_t q = 0; q < n; ++q) cls[q] = t.acc[q] ? 1 : 0;
  std::size_t classes = 0;
  for (;;) {
    std::map<std::vector<int>, int> ids;
    std::vector<int> next(n);
    for (std::size_t q = 0; q < n; ++q) {
      std::vector<int> sig{cls[q]};
      for (int s : t.rows[q]) sig.push_back(cls[static_cast<std::size_t>(s)]);
      next[q] = ids.emplace(std::move(sig), static_cast<int>(ids.size())).first->second;
    }
    const bool stable = ids.size() == classes;
    classes = ids.size();
    cls = std::move(next);
    if (stable) break;
  }
  Table m = quotient(t, initial_, cls);
  // Traces are never empty, so when nothing leads back to the initial state its acceptance does
  // not matter: it may merge with a state that has the same successors.
  bool incoming = false;
  for (const auto& row : t.rows) incoming = incoming || std::find(row.begin(), row.end(), initial_) != row.end();
  if (!incoming && m.members[0].size() == 1) {
    for (std::size_t q = 1; q < m.rows.size(); ++q) {
      if (m.rows[q] != m.rows[0]) continue;
      std::vector<int> merged(m.rows.size());
      for (std::size_t k = 0; k < merged.size(); ++k) merged[k] = static_cast<int>(k);
      merged[0] = static_cast<int>(q);
      m.acc[0] = m.acc[q];
      m = quotient(m, static_cast<int>(q), merged);
      break;
    }
  }
  // The trap (a non-accepting sink), if any, is numbered last.
  const int k = static_cast<int>(m.rows.size());
  int trap = -1;
  for (int q = 0; q < k && trap < 0; ++q) {
    const auto& row = m.rows[static_cast<std::size_t>(q)];
    if (!m.acc[static_cast<std::size_t>(q)] && std::all_of(row.begin(), row.end(), [q](int s) { return s == q; })) trap = q;
  }
  std::vector<int> perm(static_cast<std::size_t>(k));  // old -> new
  for (int q = 0; q < k; ++q) perm[static_cast<std::size_t>(q)] = q;
  if (trap > 0 && trap < k - 1) {
    for (int q = trap + 1; q < k; ++q) perm[static_cast<std::size_t>(q)] = q - 1;
    perm[static_cast<std::size_t>(trap)] = k - 1;
  }
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(k));
  std::vector<int> acc;
  std::vector<std::string> formulas(state_formulas_.empty() ? 0 : static_cast<std::size_t>(k));
  for (int q = 0; q < k; ++q) {
    const auto nq = static_cast<std::size_t>(perm[static_cast<std::size_t>(q)]);
    for (int s : m.rows[static_cast<std::size_t>(q)]) rows[nq].push_back(perm[static_cast<std::size_t>(s)]);
    if (m.acc[static_cast<std::size_t>(q)]) acc.push_back(static_cast<int>(nq));
    if (!formulas.empty()) {
      // The class's formula: "false" / "true" if a member has it, else the shortest.
      const std::string* best = nullptr;
      for (int member : m.members[static_cast<std::size_t>(q)]) {
        const std::string& f = state_formulas_[static_cast<std::size_t>(member)];
        if (f == "false" || f == "true") {
          best = &f;
          break;
        }
        if (best == nullptr || f.size() < best->size()) best = &f;
      }
      formulas[nq] = *best;
    }
  }
  return Dfa(propositions_, letters(), k, 0, acc, rows, -2, formulas);
}

}  // namespace ltlplan
