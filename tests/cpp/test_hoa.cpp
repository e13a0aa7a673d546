// The HOA reader (the only one: ltlplan.ltl.from_hoa calls it): against the expected DFAs of the
// same files (tests/data/hoa/*.hoa and their *.dfa.json; tests/python/test_hoa_fixtures.py reads
// the same files through Python), against languages stated independently (a predicate on traces,
// checked on every trace up to a length), and on malformed input.

#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "ltlplan/errors.hpp"
#include "ltlplan/hoa.hpp"
#include "ltlplan/map.hpp"
#include "ltlplan/planner.hpp"
#include "ltlplan/product.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

using Letter = std::vector<std::string>;
using Trace = std::vector<Letter>;

std::string hoaPath(const std::string& name) { return testing::sourcePath("tests/data/hoa/" + name); }

/// Equality of the languages of non-empty traces (the only traces there are) of two DFAs over
/// the same set of letters (possibly listed in another order): search of the product for a pair
/// reached by at least one letter that disagrees on acceptance.
bool sameLanguage(const Dfa& x, const Dfa& y, std::string* why) {
  const auto lx = x.letters();
  const auto ly = y.letters();
  if (std::set<Letter>(lx.begin(), lx.end()) != std::set<Letter>(ly.begin(), ly.end())) {
    *why = "different alphabets";
    return false;
  }
  std::vector<int> to_y;
  for (const auto& l : lx) to_y.push_back(y.letterIndex(l));
  auto stepBoth = [&](std::pair<int, int> pq, int l) {
    return std::pair<int, int>{x.step(pq.first, l), y.step(pq.second, to_y[static_cast<std::size_t>(l)])};
  };
  std::set<std::pair<int, int>> seen;
  std::vector<std::pair<int, int>> todo;
  for (int l = 0; l < x.numLetters(); ++l) {  // the pairs after one letter
    const auto next = stepBoth({x.initial(), y.initial()}, l);
    if (seen.insert(next).second) todo.push_back(next);
  }
  while (!todo.empty()) {
    const auto pq = todo.back();
    todo.pop_back();
    if (x.isAccepting(pq.first) != y.isAccepting(pq.second)) {
      *why = "states " + std::to_string(pq.first) + " / " + std::to_string(pq.second) + " disagree";
      return false;
    }
    for (int l = 0; l < x.numLetters(); ++l) {
      const auto next = stepBoth(pq, l);
      if (seen.insert(next).second) todo.push_back(next);
    }
  }
  return true;
}

/// Every trace over `letters` of length 1..max_len: dfa.accepts(t) == oracle(t).
void expectLanguage(const Dfa& dfa, const std::vector<Letter>& letters, int max_len,
                    const std::function<bool(const Trace&)>& oracle) {
  std::vector<std::size_t> idx;
  for (int len = 1; len <= max_len; ++len) {
    idx.assign(static_cast<std::size_t>(len), 0);
    for (;;) {
      Trace t;
      for (std::size_t i : idx) t.push_back(letters[i]);
      ASSERT_EQ(dfa.accepts(t), oracle(t)) << "trace of length " << len;
      std::size_t k = 0;
      while (k < idx.size() && ++idx[k] == letters.size()) idx[k++] = 0;
      if (k == idx.size()) break;
    }
  }
}

bool has(const Letter& l, const std::string& p) { return std::find(l.begin(), l.end(), p) != l.end(); }

const std::vector<Letter> kA = {{}, {"a"}};
const std::vector<Letter> kAB = {{}, {"a"}, {"b"}, {"a", "b"}};

TEST(Hoa, ReadsEveryFixtureAsItsExpectedDfa) {
  const std::vector<std::string> names = {"implicit_aliases",         "spot_ltlf_alive_sequence",
                                          "spot_monitor_never_a",     "spot_state_based_fa",
                                          "spot_transition_based_gfa", "spot_transition_based_response"};
  for (const auto& name : names) {
    SCOPED_TRACE(name);
    const Dfa cpp = dfaFromHoaFile(hoaPath(name + ".hoa"));
    const Dfa py = Dfa::fromJsonText(readTextFile(hoaPath(name + ".dfa.json")));
    EXPECT_EQ(cpp.propositions(), py.propositions());
    EXPECT_EQ(cpp.numStates(), py.numStates());  // both minimal
    std::string why;
    EXPECT_TRUE(sameLanguage(cpp, py, &why)) << why;
    EXPECT_EQ(cpp.trap() >= 0, py.trap() >= 0);
  }
}

TEST(Hoa, SpotStateBasedFinitelyEventually) {
  const Dfa d = dfaFromHoaFile(hoaPath("spot_state_based_fa.hoa"));
  expectLanguage(d, kA, 6, [](const Trace& t) {
    for (const auto& l : t) if (has(l, "a")) return true;
    return false;
  });
}

TEST(Hoa, TransitionBasedMarksMeanTheLastTransition) {
  // G F a read on finite words: the last letter holds a.
  const Dfa d = dfaFromHoaFile(hoaPath("spot_transition_based_gfa.hoa"));
  EXPECT_EQ(d.numStates(), 2);
  expectLanguage(d, kA, 6, [](const Trace& t) { return has(t.back(), "a"); });
  // G(a -> F b): every a is answered by a b at the same or a later step.
  const Dfa r = dfaFromHoaFile(hoaPath("spot_transition_based_response.hoa"));
  expectLanguage(r, kAB, 5, [](const Trace& t) {
    bool open = false;
    for (const auto& l : t) {
      if (has(l, "b")) open = false;
      else if (has(l, "a")) open = true;
    }
    return !open;
  });
}

TEST(Hoa, MonitorWithAcceptanceTRejectsMissingEdges) {
  const Dfa d = dfaFromHoaFile(hoaPath("spot_monitor_never_a.hoa"));
  expectLanguage(d, kA, 6, [](const Trace& t) {
    for (const auto& l : t) if (has(l, "a")) return false;
    return true;
  });
  EXPECT_GE(d.trap(), 0);
}

TEST(Hoa, SpotLtlfAliveEncoding) {
  // from_ltlf(F(a & F b)): alive is dropped from the propositions.
  const Dfa d = dfaFromHoaFile(hoaPath("spot_ltlf_alive_sequence.hoa"));
  EXPECT_EQ(d.propositions(), (std::vector<std::string>{"a", "b"}));
  expectLanguage(d, kAB, 5, [](const Trace& t) {
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (!has(t[i], "a")) continue;
      for (std::size_t j = i; j < t.size(); ++j) if (has(t[j], "b")) return true;
    }
    return false;
  });
  // Read as it is, alive is an ordinary proposition.
  HoaOptions plain;
  plain.alive = "";
  EXPECT_EQ(dfaFromHoaFile(hoaPath("spot_ltlf_alive_sequence.hoa"), plain).propositions(),
            (std::vector<std::string>{"a", "alive", "b"}));
  HoaOptions wrong;
  wrong.alive = "running";
  EXPECT_THROW(dfaFromHoaFile(hoaPath("spot_ltlf_alive_sequence.hoa"), wrong), HoaError);
}

TEST(Hoa, ImplicitLabelsAliasesCommentsAndStateNames) {
  const Dfa d = dfaFromHoaFile(hoaPath("implicit_aliases.hoa"));
  expectLanguage(d, kAB, 5, [](const Trace& t) {
    for (const auto& l : t) if (has(l, "a") && has(l, "b")) return true;
    return false;
  });
  HoaOptions raw;
  raw.minimize = false;
  const Dfa unmin = dfaFromHoaFile(hoaPath("implicit_aliases.hoa"), raw);
  EXPECT_EQ(unmin.numStates(), 3);
  EXPECT_EQ(unmin.stateFormulas().at(0), "waiting");
  EXPECT_EQ(d.numStates(), 2);  // states 0 and 1 accept the same words
}

TEST(Hoa, ReadsTheProjectsOwnHoaOverTheMapsLetters) {
  // examples/paper_sequential.hoa is `ltlplan ltl2dfa --hoa` of examples/paper_sequential.dfa.json.
  const Dfa hoa = dfaFromHoaFile(testing::sourcePath("examples/paper_sequential.hoa"));
  const Dfa json = Dfa::fromJsonText(readTextFile(testing::sourcePath("examples/paper_sequential.dfa.json")));
  EXPECT_EQ(hoa.numLetters(), 6);  // the ltlplan-letters header restores the alphabet
  std::string why;
  EXPECT_TRUE(sameLanguage(hoa, json, &why)) << why;
  EXPECT_EQ(hoa.numStates(), json.numStates());
  // Explicit letters: the map's, projected onto the automaton's propositions.
  const auto d = Decomposition::build(testing::paperMap());
  HoaOptions opt;
  opt.letters = mapLetters(*d);
  const Dfa over_map = dfaFromHoaFile(testing::sourcePath("examples/paper_sequential.hoa"), opt);
  EXPECT_TRUE(sameLanguage(over_map, json, &why)) << why;
  // ... and it plans.
  PlanOptions po;
  po.seed = 1;
  const PlanResult r = plan(*d, over_map, po);
  ASSERT_EQ(r.status, PlanStatus::Solved) << r.message;
  EXPECT_TRUE(d->map().regions[static_cast<std::size_t>(d->map().regionIndex("g4"))].rect.contains(r.path.back()));
}

TEST(Hoa, LettersOptionProjectsAndAddsTheEmptyLetter) {
  HoaOptions opt;
  opt.letters = std::vector<Letter>{{"a", "zz"}};
  const Dfa d = dfaFromHoaFile(hoaPath("spot_state_based_fa.hoa"), opt);
  EXPECT_EQ(d.letters(), (std::vector<Letter>{{}, {"a"}}));
}

TEST(Hoa, MinimizedKeepsTheLanguage) {
  // An unminimised DFA with two equivalent accepting sinks and an unreachable state.
  const Dfa d({"a"}, {{}, {"a"}}, 4, 0, {1, 2}, {{0, 1}, {2, 2}, {1, 1}, {3, 3}}, -1);
  const Dfa m = d.minimized();
  EXPECT_EQ(m.numStates(), 2);
  std::string why;
  EXPECT_TRUE(sameLanguage(d, m, &why)) << why;
}

/// The base automaton of the malformed cases: Spot's "F a" (tests/data/hoa/spot_state_based_fa.hoa).
std::string goodText() { return readTextFile(hoaPath("spot_state_based_fa.hoa")); }

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  if (pos == std::string::npos) throw std::logic_error("test text lacks '" + from + "'");
  return s.replace(pos, from.size(), to);
}

TEST(Hoa, MalformedInputNamesTheProblem) {
  // The cases the Python reader is tested on too (tests/data/hoa/malformed.json).
  const auto doc = nlohmann::json::parse(readTextFile(hoaPath("malformed.json")));
  const std::string g = readTextFile(hoaPath(doc.at("base").get<std::string>()));
  ASSERT_GE(doc.at("cases").size(), 20u);
  for (const auto& c : doc.at("cases")) {
    std::string text;
    if (c.contains("text")) {
      text = c.at("text").get<std::string>();
    } else if (c.contains("replace")) {
      text = replaced(g, c.at("replace").at(0).get<std::string>(), c.at("replace").at(1).get<std::string>());
    } else {
      for (int k = 0; k < c.at("repeat").get<int>(); ++k) text += g;
    }
    const std::string message = c.at("message").get<std::string>();
    try {
      dfaFromHoa(text);
      ADD_FAILURE() << "no error for text expecting '" << message << "':\n" << text;
    } catch (const HoaError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what() << " (expected " << message << ")";
    }
  }
}

TEST(Hoa, ErrorsGiveTheLineAndAreBadInput) {
  try {
    dfaFromHoa(replaced(goodText(), "[0] 1", "[2] 1"));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("HOA line 12, column 2"), std::string::npos) << e.what();
  }
}

/// The HoaError message dfaFromHoa gives for `text`, or "" when it reads it.
std::string hoaError(const std::string& text) {
  try {
    dfaFromHoa(text);
  } catch (const HoaError& e) {
    return e.what();
  }
  return "";
}

TEST(Hoa, ManyPropositionsWithExplicitLabelsAndWideLetterMasks) {
  // 40 propositions p00..p39, "visit p39": masks of the ltlplan-letters header need 40 bits.
  std::string aps;
  for (int i = 0; i < 40; ++i) aps += std::string(" \"p") + (i < 10 ? "0" : "") + std::to_string(i) + "\"";
  const std::uint64_t top = std::uint64_t{1} << 39;
  const std::string text = "HOA: v1\nStates: 2\nStart: 0\nAP: 40" + aps +
                           "\nltlplan-letters: 0 1 " + std::to_string(top) + " " + std::to_string(top | 1U) +
                           "\nAcceptance: 1 Inf(0)\n--BODY--\nState: 0\n[!39] 0\n[39] 1\nState: 1 {0}\n[t] 1\n--END--\n";
  const Dfa d = dfaFromHoa(text);
  EXPECT_EQ(d.propositions().size(), 40u);
  EXPECT_EQ(d.numLetters(), 4);
  EXPECT_TRUE(d.accepts({{}, {"p39"}}));
  EXPECT_TRUE(d.accepts({{"p00"}, {"p00", "p39"}, {}}));
  EXPECT_FALSE(d.accepts({{"p00"}, {}}));
  // Implicit labels over that many propositions would need 2^40 edges per state: refused.
  EXPECT_THROW(dfaFromHoa(replaced(replaced(text, "[!39] 0\n[39] 1", "0 1"), "[t] 1", "1")), HoaError);
  // A mask wider than the propositions is refused; a number past 2^64 - 1 is too large.
  EXPECT_THROW(dfaFromHoa(replaced(text, "ltlplan-letters: 0", "ltlplan-letters: " + std::to_string(top << 1))), HoaError);
  const std::string e1 = hoaError(replaced(text, "ltlplan-letters: 0", "ltlplan-letters: 18446744073709551616"));
  EXPECT_NE(e1.find("number 18446744073709551616 is too large"), std::string::npos) << e1;
}

TEST(Hoa, StateNumbersPastIntAreTooLargeAndDeclaredStatesCostNothing) {
  const std::string g = goodText();
  const std::string e2 = hoaError(replaced(g, "Start: 0", "Start: 4294967296"));
  EXPECT_NE(e2.find("number 4294967296 is too large"), std::string::npos) << e2;
  // States: may declare far more states than the text has; the tables follow the text.
  const std::string many = "HOA: v1\nStates: 2000000000\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\n"
                           "State: 0\n[!0] 0\n[0] 1\nState: 1 {0}\n[t] 1\n--END--\n";
  const Dfa d = dfaFromHoa(many);
  EXPECT_EQ(d.numStates(), 2);
  EXPECT_TRUE(d.accepts({{}, {"a"}}));
  EXPECT_FALSE(d.accepts({{}}));
}

TEST(Hoa, NondeterminismOnlyMattersWhereTheDfaGoes) {
  // State 2 is nondeterministic on "a" but unreachable: the automaton is read; made reachable,
  // it is refused.
  const std::string text = "HOA: v1\nStates: 3\nStart: 0\nAP: 1 \"a\"\nAcceptance: 1 Inf(0)\n--BODY--\n"
                           "State: 0\n[!0] 0\n[0] 1\nState: 1 {0}\n[t] 1\nState: 2\n[0] 0\n[0] 1\n--END--\n";
  EXPECT_TRUE(dfaFromHoa(text).accepts({{"a"}}));
  const std::string e3 = hoaError(replaced(text, "State: 1 {0}\n[t] 1", "State: 1 {0}\n[t] 2"));
  EXPECT_NE(e3.find("state 2 is nondeterministic"), std::string::npos) << e3;
}

TEST(Hoa, MissingFileIsAnIoError) {
  EXPECT_THROW(dfaFromHoaFile(hoaPath("no_such_file.hoa")), IoError);
}

}  // namespace
}  // namespace ltlplan
