#include <gtest/gtest.h>

#include "ltlplan/dfa.hpp"
#include "ltlplan/json_formats.hpp"
#include "test_util.hpp"

namespace ltlplan {
namespace {

TEST(Dfa, SequentialTaskByHand) {
  const Dfa d = testing::sequentialDfa();
  EXPECT_EQ(d.numStates(), 6);
  EXPECT_EQ(d.trap(), 5);
  EXPECT_TRUE(d.accepts({{}, {"g1"}, {"g2"}, {"g3"}, {"g4"}}));
  EXPECT_TRUE(d.accepts({{"us"}, {"g1"}, {}, {"g2"}, {"g3"}, {"g4"}}));
  EXPECT_FALSE(d.accepts({{"g1"}, {"us"}, {"g2"}, {"g3"}, {"g4"}}));
  EXPECT_FALSE(d.accepts({{"g1"}, {"g3"}, {"g2"}, {"g4"}}));
  // Names that are not propositions are projected away.
  EXPECT_TRUE(d.accepts({{"start"}, {"g1"}, {"g2"}, {"g3"}, {"g4", "start"}}));
  EXPECT_THROW(d.accepts({{"g1", "g2"}}), std::invalid_argument);
  EXPECT_FALSE(d.isEmpty());
}

TEST(Dfa, JsonRoundTrip) {
  const Dfa d = testing::choiceDfa();
  const Dfa e = dfaFromJson(dfaToJson(d));
  EXPECT_EQ(e.numStates(), d.numStates());
  EXPECT_EQ(e.trap(), -1);
  for (int q = 0; q < d.numStates(); ++q) {
    for (int l = 0; l < d.numLetters(); ++l) EXPECT_EQ(e.step(q, l), d.step(q, l));
  }
  EXPECT_EQ(e.accepting(), d.accepting());
}

TEST(Dfa, FindsTheTrapWhenNotGiven) {
  const Dfa d({"a"}, {{}, {"a"}}, 3, 0, {1}, {{0, 1}, {2, 1}, {2, 2}}, -2);
  EXPECT_EQ(d.trap(), 2);
}

TEST(Dfa, RejectsInconsistentTables) {
  EXPECT_THROW(Dfa({"a"}, {{}, {"a"}}, 2, 0, {1}, {{0, 1}}, -1), std::invalid_argument);         // missing row
  EXPECT_THROW(Dfa({"a"}, {{}, {"a"}}, 2, 0, {1}, {{0, 1}, {1, 7}}, -1), std::invalid_argument);  // bad target
  EXPECT_THROW(Dfa({"a"}, {{}, {"b"}}, 1, 0, {0}, {{0, 0}}, -1), std::invalid_argument);          // unknown prop
  EXPECT_THROW(Dfa({"a"}, {{"a"}, {"a"}}, 1, 0, {0}, {{0, 0}}, -1), std::invalid_argument);       // duplicate letter
  EXPECT_THROW(Dfa({"a"}, {{}, {"a"}}, 2, 0, {1}, {{0, 1}, {1, 1}}, 1), std::invalid_argument);   // trap accepting
  EXPECT_THROW(Dfa({"a"}, {{}, {"a"}}, 2, 5, {1}, {{0, 1}, {1, 1}}, -1), std::invalid_argument);  // bad initial
  try {
    Dfa::fromJsonText(R"({"format": "ltlplan.dfa", "propositions": ["a"], "letters": [[]], "num_states": 1,
                         "initial": 0, "accepting": [], "transitions": [[0]], "colour": 1})");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'colour'"), std::string::npos);
  }
  EXPECT_THROW(Dfa::fromJsonText("{\"propositions\": [}"), std::invalid_argument);
}

TEST(Dfa, JsonTrapNullMeansThereIsNoSink) {
  const std::string doc = R"({"propositions": ["a"], "letters": [[], ["a"]], "num_states": 3, "initial": 0,
                              "accepting": [1], "transitions": [[0, 1], [2, 1], [2, 2]], "trap": TRAP})";
  auto withTrap = [&](const std::string& t) { return doc.substr(0, doc.find("TRAP")) + t + "}"; };
  EXPECT_EQ(Dfa::fromJsonText(withTrap("2")).trap(), 2);
  EXPECT_EQ(Dfa::fromJsonText(doc.substr(0, doc.find(", \"trap\"")) + "}").trap(), 2);  // left out: found
  try {
    Dfa::fromJsonText(withTrap("null"));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dfa.trap: is null, but state 2 is a non-accepting sink"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(Dfa::fromJsonText(withTrap("0")), std::invalid_argument);  // not a sink
  // No sink: null is right.
  const Dfa none = Dfa::fromJsonText(R"({"propositions": ["a"], "letters": [[], ["a"]], "num_states": 1,
                                         "initial": 0, "accepting": [0], "transitions": [[0, 0]], "trap": null})");
  EXPECT_EQ(none.trap(), -1);
}

TEST(Dfa, EmptyLanguage) {
  const Dfa d({"a"}, {{}, {"a"}}, 2, 0, {}, {{0, 1}, {1, 1}}, -2);
  EXPECT_TRUE(d.isEmpty());
}

}  // namespace
}  // namespace ltlplan
