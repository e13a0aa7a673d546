#include "ltlplan/hoa.hpp"

#include <algorithm>
#include <climits>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <utility>

#include "ltlplan/map.hpp"

namespace ltlplan {

namespace {

constexpr int kMaxAllSubsetsProps = 16;
constexpr int kMaxAps = 64;  // valuations are 64-bit masks of AP indices
constexpr int kMaxImplicitAps = 20;  // implicit labels: 2^AP edges per state

[[noreturn]] void failAt(int line, int col, const std::string& msg) {
  throw HoaError("HOA line " + std::to_string(line) + ", column " + std::to_string(col) + ": " + msg);
}

// ---------------------------------------------------------------------------------------------
// tokens
// ---------------------------------------------------------------------------------------------
enum class Tk { Header, Ident, Int, Str, Alias, Punct, Body, End, Abort, Eof };

struct Token {
  Tk kind = Tk::Eof;
  std::string text;  // as written (strings: unescaped value)
  int line = 0;
  int col = 0;
  std::uint64_t value = 0;  // Int (up to 2^64 - 1: ltlplan-letters masks over 64 propositions)
};

/// A number used as a state, a mark or a count: at most INT_MAX.
int smallInt(const Token& t) {
  if (t.value > static_cast<std::uint64_t>(INT_MAX)) failAt(t.line, t.col, "number " + t.text + " is too large");
  return static_cast<int>(t.value);
}

bool identStart(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool identChar(char c) { return identStart(c) || (c >= '0' && c <= '9') || c == '-'; }
bool digit(char c) { return c >= '0' && c <= '9'; }

std::vector<Token> tokenize(const std::string& s) {
  std::vector<Token> out;
  std::size_t i = 0;
  const std::size_t n = s.size();
  int line = 1;
  std::size_t line_start = 0;
  auto col = [&](std::size_t pos) { return static_cast<int>(pos - line_start + 1); };
  auto newline = [&](std::size_t pos) {
    ++line;
    line_start = pos + 1;
  };
  while (i < n) {
    const char c = s[i];
    if (c == '\n') {
      newline(i);
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
      ++i;
      continue;
    }
    if (s.compare(i, 2, "/*") == 0) {  // comments nest
      const int l0 = line;
      const int c0 = col(i);
      int depth = 0;
      std::size_t j = i;
      while (j < n) {
        if (s.compare(j, 2, "/*") == 0) {
          ++depth;
          j += 2;
        } else if (s.compare(j, 2, "*/") == 0) {
          --depth;
          j += 2;
          if (depth == 0) break;
        } else {
          if (s[j] == '\n') newline(j);
          ++j;
        }
      }
      if (depth != 0) failAt(l0, c0, "unterminated comment '/*'");
      i = j;
      continue;
    }
    Token t;
    t.line = line;
    t.col = col(i);
    if (c == '"') {
      std::size_t j = i + 1;
      std::string v;
      while (j < n && s[j] != '"') {
        if (s[j] == '\\' && j + 1 < n) {
          v += s[j + 1];
          j += 2;
        } else {
          if (s[j] == '\n') newline(j);
          v += s[j];
          ++j;
        }
      }
      if (j >= n) failAt(t.line, t.col, "unterminated string");
      t.kind = Tk::Str;
      t.text = v;
      out.push_back(t);
      i = j + 1;
      continue;
    }
    if (s.compare(i, 8, "--BODY--") == 0 || s.compare(i, 7, "--END--") == 0 || s.compare(i, 9, "--ABORT--") == 0) {
      const bool body = s.compare(i, 8, "--BODY--") == 0;
      const bool end = !body && s.compare(i, 7, "--END--") == 0;
      t.kind = body ? Tk::Body : end ? Tk::End : Tk::Abort;
      t.text = body ? "--BODY--" : end ? "--END--" : "--ABORT--";
      out.push_back(t);
      i += t.text.size();
      continue;
    }
    if (identStart(c)) {
      std::size_t j = i;
      while (j < n && identChar(s[j])) ++j;
      if (j < n && s[j] == ':') {
        t.kind = Tk::Header;
        t.text = s.substr(i, j + 1 - i);
        i = j + 1;
      } else {
        t.kind = Tk::Ident;
        t.text = s.substr(i, j - i);
        i = j;
      }
      out.push_back(t);
      continue;
    }
    if (digit(c)) {
      std::size_t j = i;
      while (j < n && digit(s[j])) ++j;
      t.kind = Tk::Int;
      t.text = s.substr(i, j - i);
      for (const char d : t.text) {
        const auto dv = static_cast<std::uint64_t>(d - '0');
        if (t.value > (UINT64_MAX - dv) / 10) failAt(t.line, t.col, "number " + t.text + " is too large");
        t.value = t.value * 10 + dv;
      }
      out.push_back(t);
      i = j;
      continue;
    }
    if (c == '@') {
      std::size_t j = i + 1;
      while (j < n && (identChar(s[j]) || digit(s[j]))) ++j;
      if (j == i + 1) failAt(t.line, t.col, "expected an alias name after '@'");
      t.kind = Tk::Alias;
      t.text = s.substr(i, j - i);
      out.push_back(t);
      i = j;
      continue;
    }
    if (std::string("[]{}()!&|").find(c) != std::string::npos) {
      t.kind = Tk::Punct;
      t.text = std::string(1, c);
      out.push_back(t);
      ++i;
      continue;
    }
    failAt(t.line, t.col, std::string("unexpected character '") + c + "'");
  }
  Token eof;
  eof.kind = Tk::Eof;
  eof.line = line;
  eof.col = col(n);
  out.push_back(eof);
  return out;
}

// ---------------------------------------------------------------------------------------------
// labels: a small expression tree over AP indices
// ---------------------------------------------------------------------------------------------
struct Label {
  enum Op { True, False, Ap, Not, And, Or } op = True;
  int ap = 0;
  std::shared_ptr<const Label> a, b;
  bool eval(std::uint64_t mask) const {
    switch (op) {
      case True: return true;
      case False: return false;
      case Ap: return ((mask >> ap) & 1U) != 0;  // ap < kMaxAps
      case Not: return !a->eval(mask);
      case And: return a->eval(mask) && b->eval(mask);
      case Or: return a->eval(mask) || b->eval(mask);
    }
    return false;
  }
};
using LabelPtr = std::shared_ptr<const Label>;

LabelPtr makeLabel(Label::Op op, LabelPtr a = nullptr, LabelPtr b = nullptr, int ap = 0) {
  auto l = std::make_shared<Label>();
  l->op = op;
  l->a = std::move(a);
  l->b = std::move(b);
  l->ap = ap;
  return l;
}

struct Edge {
  LabelPtr label;      // null: implicit or state label
  int dest = 0;
  std::set<int> marks;
};

struct State {
  LabelPtr label;  // state label, or null
  std::string name;
  std::set<int> marks;
  std::vector<Edge> edges;
  int line = 0;
};

struct Automaton {
  int states = -1;  // -1: not given
  std::vector<int> start;
  std::optional<std::vector<std::string>> ap;
  int acceptance_line = -1;  // -1: no Acceptance: header
  std::vector<Token> acceptance_values;
  std::optional<std::vector<std::uint64_t>> letters;
  std::map<int, State> body;
};

class Parser {
 public:
  explicit Parser(const std::string& text) : toks_(tokenize(text)) {}

  Automaton parse() {
    Automaton a;
    const Token& first = peek();
    if (first.kind != Tk::Header || first.text != "HOA:") err("missing header: HOA text must start with 'HOA: v1'", first);
    take();
    const auto version = headerValues();
    if (version.empty() || version[0].text.rfind("v1", 0) != 0) {
      err("unsupported HOA version '" + (version.empty() ? std::string() : version[0].text) + "'; expected v1", first);
    }
    while (peek().kind == Tk::Header) {
      const Token& h = take();
      const std::string name = h.text.substr(0, h.text.size() - 1);
      if (name == "Alias") {
        const Token& t = peek();
        if (t.kind != Tk::Alias) err("expected an @name after 'Alias:'", t);
        take();
        aliases_[t.text] = labelOr();
        continue;
      }
      if (name == "AP") {
        const auto vals = headerValues();
        if (vals.empty() || vals[0].kind != Tk::Int) err("'AP:' must start with the number of propositions", h);
        const std::uint64_t count = vals[0].value;
        std::vector<std::string> names;
        for (std::size_t i = 1; i < vals.size(); ++i) {
          if (vals[i].kind == Tk::Str) names.push_back(vals[i].text);
        }
        if (names.size() != vals.size() - 1 || static_cast<std::uint64_t>(names.size()) != count) {
          err("'AP: " + std::to_string(count) + "' must be followed by exactly " + std::to_string(count) +
                  " quoted names",
              h);
        }
        if (std::set<std::string>(names.begin(), names.end()).size() != names.size()) {
          err("'AP:' lists the same proposition twice", h);
        }
        if (a.ap) err("'AP:' given twice", h);
        if (count > static_cast<std::uint64_t>(kMaxAps)) err("'AP: " + std::to_string(count) + "': at most " + std::to_string(kMaxAps) + " propositions are supported", h);
        a.ap = names;
        num_ap_ = static_cast<int>(count);
        continue;
      }
      const auto vals = headerValues();
      if (name == "States") {
        if (vals.size() != 1 || vals[0].kind != Tk::Int) err("'States:' expects one integer", h);
        a.states = smallInt(vals[0]);
      } else if (name == "Start") {
        if (vals.size() != 1 || vals[0].kind != Tk::Int) {
          for (const Token& v : vals) {
            if (v.text == "&") err("alternating automata (Start: conjunction) are not supported", h);
          }
          err("'Start:' expects one state number", h);
        }
        a.start.push_back(smallInt(vals[0]));
      } else if (name == "Acceptance") {
        a.acceptance_line = h.line;
        a.acceptance_values = vals;
      } else if (name == "ltlplan-letters") {
        std::vector<std::uint64_t> masks;
        for (const Token& v : vals) {
          if (v.kind != Tk::Int) err("'ltlplan-letters:' expects bitmask integers", h);
          masks.push_back(v.value);
        }
        a.letters = masks;
      }
      // other headers (name, tool, acc-name, properties, controllable-AP, ...) are ignored
    }
    if (peek().kind != Tk::Body) err("expected a header or '--BODY--', got " + describe(peek()));
    take();
    if (!a.ap) {
      a.ap = std::vector<std::string>{};
      num_ap_ = 0;
    }
    while (peek().kind == Tk::Header && peek().text == "State:") {
      const Token& h = take();
      State st;
      st.line = h.line;
      if (peek().text == "[" && peek().kind == Tk::Punct) st.label = bracketLabel();
      const int q = expectInt("a state number after 'State:'");
      if (peek().kind == Tk::Str) st.name = take().text;
      st.marks = marks();
      if (a.body.count(q) != 0) err("state " + std::to_string(q) + " is defined twice", h);
      while ((peek().kind == Tk::Punct && peek().text == "[") || peek().kind == Tk::Int) {
        Edge e;
        if (peek().kind == Tk::Punct) e.label = bracketLabel();
        const Token& dest_tok = peek();
        e.dest = expectInt("a destination state");
        if (peek().kind == Tk::Punct && peek().text == "&") {
          err("alternating automata (conjunctive destinations) are not supported");
        }
        e.marks = marks();
        if (e.label && st.label) err("an edge has a label although its state has a state label", dest_tok);
        st.edges.push_back(std::move(e));
      }
      a.body.emplace(q, std::move(st));
    }
    if (peek().kind == Tk::Abort) err("the automaton was aborted (--ABORT--)");
    if (peek().kind != Tk::End) err("expected 'State:' or '--END--', got " + describe(peek()));
    take();
    const Token& rest = peek();
    if (rest.kind != Tk::Eof) {
      if (rest.kind == Tk::Header && rest.text == "HOA:") err("several automata in one text; pass one automaton", rest);
      err("unexpected text after '--END--': '" + rest.text + "'", rest);
    }
    return a;
  }

 private:
  const Token& peek() const { return toks_[i_]; }
  const Token& take() { return toks_[i_ < toks_.size() - 1 ? i_++ : i_]; }
  [[noreturn]] void err(const std::string& msg) const { err(msg, peek()); }
  [[noreturn]] static void err(const std::string& msg, const Token& t) { failAt(t.line, t.col, msg); }
  static std::string describe(const Token& t) {
    if (t.kind == Tk::Eof) return "end of input";
    return "'" + t.text + "'";
  }

  int expectInt(const std::string& what) {
    const Token& t = peek();
    if (t.kind != Tk::Int) err("expected " + what + " (an integer), got " + describe(t));
    take();
    return smallInt(t);
  }

  std::vector<Token> headerValues() {
    std::vector<Token> vals;
    while (peek().kind != Tk::Header && peek().kind != Tk::Body && peek().kind != Tk::Eof &&
           peek().kind != Tk::End && peek().kind != Tk::Abort) {
      vals.push_back(take());
    }
    return vals;
  }

  bool isPunct(const char* p) const { return peek().kind == Tk::Punct && peek().text == p; }

  LabelPtr labelOr() {
    LabelPtr e = labelAnd();
    while (isPunct("|")) {
      take();
      e = makeLabel(Label::Or, e, labelAnd());
    }
    return e;
  }
  LabelPtr labelAnd() {
    LabelPtr e = labelNot();
    while (isPunct("&")) {
      take();
      e = makeLabel(Label::And, e, labelNot());
    }
    return e;
  }
  LabelPtr labelNot() {
    if (isPunct("!")) {
      take();
      return makeLabel(Label::Not, labelNot());
    }
    const Token& t = peek();
    if (isPunct("(")) {
      take();
      LabelPtr e = labelOr();
      if (!isPunct(")")) err("expected ')' in label");
      take();
      return e;
    }
    if (t.kind == Tk::Ident && (t.text == "t" || t.text == "f")) {
      take();
      return makeLabel(t.text == "t" ? Label::True : Label::False);
    }
    if (t.kind == Tk::Int) {
      take();
      if (num_ap_ < 0 || t.value >= static_cast<std::uint64_t>(num_ap_)) {
        const int declared = std::max(num_ap_, 0);
        err("label uses AP index " + t.text + ", but the header declares " + std::to_string(declared) +
                " atomic proposition(s) (AP: " + std::to_string(declared) + " ...)",
            t);
      }
      return makeLabel(Label::Ap, nullptr, nullptr, static_cast<int>(t.value));
    }
    if (t.kind == Tk::Alias) {
      take();
      const auto it = aliases_.find(t.text);
      if (it == aliases_.end()) err("undefined alias " + t.text, t);
      return it->second;
    }
    err("expected a label expression (t, f, an AP index, an @alias, '!' or '('), got " + describe(t));
  }
  LabelPtr bracketLabel() {
    take();  // '['
    LabelPtr e = labelOr();
    if (!isPunct("]")) err("expected ']' to close the label");
    take();
    return e;
  }
  std::set<int> marks() {
    std::set<int> out;
    if (!isPunct("{")) return out;
    take();
    while (peek().kind == Tk::Int) out.insert(smallInt(take()));
    if (!isPunct("}")) err("expected '}' to close the acceptance marks");
    take();
    return out;
  }

  std::vector<Token> toks_;
  std::size_t i_ = 0;
  std::map<std::string, LabelPtr> aliases_;
  int num_ap_ = -1;
};

enum class Acc { All, None, Inf };

std::pair<Acc, int> acceptanceOf(const Automaton& a) {
  if (a.acceptance_line < 0) throw HoaError("HOA: missing 'Acceptance:' header");
  const auto& vals = a.acceptance_values;
  const int line = a.acceptance_line;
  if (vals.empty() || vals[0].kind != Tk::Int) {
    throw HoaError("HOA line " + std::to_string(line) + ": 'Acceptance:' must start with the number of sets");
  }
  const std::uint64_t count = vals[0].value;
  std::string cond;
  for (std::size_t i = 1; i < vals.size(); ++i) cond += vals[i].text;
  if (cond == "t") return {Acc::All, -1};
  if (cond == "f") return {Acc::None, -1};
  // Inf(k): tokens Ident "Inf", "(", Int k, ")"
  if (vals.size() == 5 && vals[1].kind == Tk::Ident && vals[1].text == "Inf" && vals[2].text == "(" &&
      vals[3].kind == Tk::Int && vals[4].text == ")" && vals[3].value < count) {
    return {Acc::Inf, smallInt(vals[3])};
  }
  throw HoaError("HOA line " + std::to_string(line) + ": unsupported acceptance condition 'Acceptance: " +
                 std::to_string(count) + " " + cond +
                 "'; only t, f and Inf(k) (acc-name: Buchi) can be read as finite-word acceptance");
}

using Letter = std::vector<std::string>;  // sorted names

bool letterLess(const Letter& x, const Letter& y) {
  if (x.size() != y.size()) return x.size() < y.size();
  return x < y;
}

std::vector<Letter> sortedLetters(std::set<Letter> s) {
  s.insert(Letter{});
  std::vector<Letter> out(s.begin(), s.end());
  std::sort(out.begin(), out.end(), letterLess);
  return out;
}

std::string letterText(const Letter& l) {
  std::string s = "{";
  for (std::size_t i = 0; i < l.size(); ++i) s += (i ? ", " : "") + l[i];
  return s + "}";
}

}  // namespace

Dfa dfaFromHoa(const std::string& text, const HoaOptions& options) {
  const Automaton a = Parser(text).parse();
  const std::vector<std::string>& aps = *a.ap;
  int n = a.states;
  if (n < 0) {
    n = 0;
    for (const auto& [q, st] : a.body) {
      n = std::max(n, q + 1);
      for (const Edge& e : st.edges) n = std::max(n, e.dest + 1);
    }
  }
  for (const auto& [q, st] : a.body) {
    if (q >= n) {
      throw HoaError("HOA line " + std::to_string(st.line) + ": state " + std::to_string(q) +
                     " is out of range (States: " + std::to_string(n) + ")");
    }
    for (const Edge& e : st.edges) {
      if (e.dest >= n) {
        throw HoaError("HOA line " + std::to_string(st.line) + ": state " + std::to_string(q) + " has an edge to " +
                       std::to_string(e.dest) + ", out of range (States: " + std::to_string(n) + ")");
      }
    }
  }
  if (a.start.empty()) throw HoaError("HOA: no 'Start:' header; ltlplan needs exactly one initial state");
  if (a.start.size() > 1) {
    throw HoaError("HOA: " + std::to_string(a.start.size()) +
                   " initial states; only deterministic automata (one Start:) are supported");
  }
  const int start = a.start[0];
  if (start >= n) {
    throw HoaError("HOA: Start: " + std::to_string(start) + " is out of range (States: " + std::to_string(n) + ")");
  }
  const auto [kind, acc_set] = acceptanceOf(a);
  // The states the text mentions (States: may declare more; those have no edges and are never
  // reached): the tables below are as large as the input, not as the declared count.
  int used = start + 1;
  for (const auto& [q, st] : a.body) {
    used = std::max(used, q + 1);
    for (const Edge& e : st.edges) used = std::max(used, e.dest + 1);
  }

  std::string alive;
  if (options.alive == "auto") {
    if (std::find(aps.begin(), aps.end(), "alive") != aps.end()) alive = "alive";
  } else {
    alive = options.alive;
    if (!alive.empty() && std::find(aps.begin(), aps.end(), alive) == aps.end()) {
      std::string names;
      for (const auto& p : aps) names += (names.empty() ? "" : ", ") + p;
      throw HoaError("alive: '" + alive + "' is not an atomic proposition of the automaton (AP: " + names + ")");
    }
  }
  std::map<std::string, int> ap_index;
  for (std::size_t i = 0; i < aps.size(); ++i) ap_index[aps[i]] = static_cast<int>(i);
  std::vector<std::string> props;
  for (const auto& p : aps) {
    if (p != alive) props.push_back(p);
  }
  std::sort(props.begin(), props.end());
  const std::set<std::string> prop_set(props.begin(), props.end());

  // The alphabet.
  std::vector<Letter> alphabet;
  if (options.letters) {
    std::set<Letter> s;
    for (const auto& l : *options.letters) {
      std::set<std::string> kept;
      for (const auto& name : l) {
        if (prop_set.count(name) != 0) kept.insert(name);
      }
      s.insert(Letter(kept.begin(), kept.end()));
    }
    alphabet = sortedLetters(std::move(s));
  } else if (a.letters) {
    std::set<Letter> s;
    for (const std::uint64_t m : *a.letters) {
      if (aps.size() < 64 && (m >> aps.size()) != 0) {
        throw HoaError("HOA: 'ltlplan-letters:' mask " + std::to_string(m) + " uses AP indices beyond AP: " +
                       std::to_string(aps.size()));
      }
      std::set<std::string> names;
      for (std::size_t i = 0; i < aps.size(); ++i) {
        if (((m >> i) & 1) != 0 && aps[i] != alive) names.insert(aps[i]);
      }
      s.insert(Letter(names.begin(), names.end()));
    }
    alphabet = sortedLetters(std::move(s));
  } else {
    if (static_cast<int>(props.size()) > kMaxAllSubsetsProps) {
      throw HoaError("the automaton has " + std::to_string(props.size()) + " propositions; all 2^" +
                     std::to_string(props.size()) +
                     " letters is too many; pass the letters that can occur (HoaOptions::letters, in Python "
                     "letters=[...])");
    }
    std::set<Letter> s;
    for (std::uint32_t m = 0; m < (1U << props.size()); ++m) {
      Letter l;
      for (std::size_t i = 0; i < props.size(); ++i) {
        if (((m >> i) & 1U) != 0) l.push_back(props[i]);
      }
      s.insert(l);
    }
    alphabet = sortedLetters(std::move(s));
  }
  const std::uint64_t alive_bit = alive.empty() ? 0U : (std::uint64_t{1} << ap_index.at(alive));
  std::vector<std::uint64_t> masks;
  for (const Letter& l : alphabet) {
    std::uint64_t m = alive_bit;
    for (const auto& p : l) m |= std::uint64_t{1} << ap_index.at(p);
    masks.push_back(m);
  }

  // The edges of each state with their guards: (label or implicit valuation, edge).
  struct Guarded {
    LabelPtr label;
    std::uint64_t valuation = 0;  // implicit labels
    const Edge* edge = nullptr;
    bool matches(std::uint64_t mask) const { return label ? label->eval(mask) : valuation == mask; }
  };
  std::vector<std::vector<Guarded>> guarded(static_cast<std::size_t>(used));
  for (const auto& [q, st] : a.body) {
    auto& out = guarded[static_cast<std::size_t>(q)];
    if (st.label) {
      for (const Edge& e : st.edges) out.push_back({st.label, 0, &e});
      continue;
    }
    std::size_t labelled = 0;
    for (const Edge& e : st.edges) labelled += e.label ? 1 : 0;
    if (labelled == st.edges.size()) {
      for (const Edge& e : st.edges) out.push_back({e.label, 0, &e});
      continue;
    }
    if (labelled > 0) {
      throw HoaError("HOA line " + std::to_string(st.line) + ": state " + std::to_string(q) +
                     " mixes labelled and unlabelled edges");
    }
    if (aps.size() > static_cast<std::size_t>(kMaxImplicitAps)) {
      throw HoaError("HOA line " + std::to_string(st.line) + ": state " + std::to_string(q) +
                     " uses implicit labels over " + std::to_string(aps.size()) + " propositions; at most " +
                     std::to_string(kMaxImplicitAps) + " (2^AP edges per state), write explicit labels");
    }
    const std::size_t expected = std::size_t{1} << aps.size();
    if (st.edges.size() != expected) {
      throw HoaError("HOA line " + std::to_string(st.line) + ": state " + std::to_string(q) +
                     " uses implicit labels with " + std::to_string(st.edges.size()) + " edges; expected 2^" +
                     std::to_string(aps.size()) + " = " + std::to_string(expected));
    }
    for (std::size_t i = 0; i < st.edges.size(); ++i) out.push_back({nullptr, static_cast<std::uint64_t>(i), &st.edges[i]});
  }
  // C++17 lambdas cannot capture structured bindings (clang refuses it): copy them first.
  const auto acc_kind = kind;
  const auto acc_mark = acc_set;
  auto stateMarked = [&a, acc_kind, acc_mark](int q) {
    if (acc_kind == Acc::All) return true;
    if (acc_kind == Acc::None) return false;
    const auto it = a.body.find(q);
    return it != a.body.end() && it->second.marks.count(acc_mark) != 0;
  };

  // Successor of a state on each letter: (dest, marked transition) or dest -1. Computed for the
  // states the DFA reaches only (nondeterminism elsewhere does not matter).
  std::vector<std::vector<std::pair<int, bool>>> succ(static_cast<std::size_t>(used));
  std::vector<bool> succ_done(static_cast<std::size_t>(used), false);
  auto successors = [&](int q) -> const std::vector<std::pair<int, bool>>& {
    auto& row = succ[static_cast<std::size_t>(q)];
    if (succ_done[static_cast<std::size_t>(q)]) return row;
    succ_done[static_cast<std::size_t>(q)] = true;
    row.assign(masks.size(), {-1, false});
    for (std::size_t l = 0; l < masks.size(); ++l) {
      for (const Guarded& g : guarded[static_cast<std::size_t>(q)]) {
        if (!g.matches(masks[l])) continue;
        const std::pair<int, bool> cand{g.edge->dest, acc_kind == Acc::Inf && g.edge->marks.count(acc_mark) != 0};
        if (row[l].first >= 0 && row[l] != cand) {
          throw HoaError("HOA: state " + std::to_string(q) + " is nondeterministic: letter " + letterText(alphabet[l]) +
                         " leads to " + std::to_string(row[l].first) + " and to " + std::to_string(cand.first) +
                         "; only deterministic automata are supported (determinise first, e.g. with Spot's "
                         "autfilt -D)");
        }
        row[l] = cand;
      }
    }
    return row;
  };
  bool transition_based = false;
  if (kind == Acc::Inf) {
    for (const auto& [q, st] : a.body) {
      for (const Edge& e : st.edges) transition_based = transition_based || !e.marks.empty();
    }
  }

  // Alive encoding: a state is final iff the infinite !alive continuation from it (the other
  // propositions false, as in from_ltlf formulas) is accepted: it can reach a cycle of the
  // !alive graph through an accepting edge, that is an accepting edge inside a strongly
  // connected component (Tarjan's algorithm, iterative; linear in the graph).
  std::vector<bool> final_state;
  if (!alive.empty()) {
    const auto nu = static_cast<std::size_t>(used);
    std::vector<std::vector<std::pair<int, bool>>> graph(nu);
    for (int q = 0; q < used; ++q) {
      for (const Guarded& g : guarded[static_cast<std::size_t>(q)]) {
        if (!g.matches(0U)) continue;
        const bool marked =
            kind == Acc::All || (kind == Acc::Inf && (g.edge->marks.count(acc_set) != 0 || stateMarked(q)));
        graph[static_cast<std::size_t>(q)].push_back({g.edge->dest, marked});
      }
    }
    std::vector<int> order_of(nu, -1), low(nu, 0), comp(nu, -1), stack;
    std::vector<bool> on_stack(nu, false);
    int counter = 0;
    int ncomp = 0;
    for (int root = 0; root < used; ++root) {
      if (order_of[static_cast<std::size_t>(root)] >= 0) continue;
      std::vector<std::pair<int, std::size_t>> work{{root, 0}};
      while (!work.empty()) {
        auto& [v, i] = work.back();
        const auto vu = static_cast<std::size_t>(v);
        if (i == 0 && order_of[vu] < 0) {
          order_of[vu] = low[vu] = counter++;
          stack.push_back(v);
          on_stack[vu] = true;
        }
        bool descended = false;
        while (i < graph[vu].size()) {
          const auto w = static_cast<std::size_t>(graph[vu][i].first);
          ++i;
          if (order_of[w] < 0) {
            work.push_back({static_cast<int>(w), 0});
            descended = true;
            break;
          }
          if (on_stack[w]) low[vu] = std::min(low[vu], order_of[w]);
        }
        if (descended) continue;
        if (low[vu] == order_of[vu]) {
          while (true) {
            const int w = stack.back();
            stack.pop_back();
            on_stack[static_cast<std::size_t>(w)] = false;
            comp[static_cast<std::size_t>(w)] = ncomp;
            if (w == v) break;
          }
          ++ncomp;
        }
        const int done = v;
        work.pop_back();
        if (!work.empty()) {
          const auto u = static_cast<std::size_t>(work.back().first);
          low[u] = std::min(low[u], low[static_cast<std::size_t>(done)]);
        }
      }
    }
    std::vector<bool> good(static_cast<std::size_t>(ncomp), false);
    std::vector<std::vector<int>> rev(nu);
    for (int q = 0; q < used; ++q) {
      for (const auto& [d, marked] : graph[static_cast<std::size_t>(q)]) {
        if (marked && comp[static_cast<std::size_t>(d)] == comp[static_cast<std::size_t>(q)]) {
          good[static_cast<std::size_t>(comp[static_cast<std::size_t>(q)])] = true;
        }
        rev[static_cast<std::size_t>(d)].push_back(q);
      }
    }
    // Final: the states that reach a component with an accepting cycle.
    final_state.assign(nu, false);
    std::vector<int> todo;
    for (int q = 0; q < used; ++q) {
      if (good[static_cast<std::size_t>(comp[static_cast<std::size_t>(q)])]) {
        final_state[static_cast<std::size_t>(q)] = true;
        todo.push_back(q);
      }
    }
    while (!todo.empty()) {
      const int q = todo.back();
      todo.pop_back();
      for (const int p : rev[static_cast<std::size_t>(q)]) {
        if (!final_state[static_cast<std::size_t>(p)]) {
          final_state[static_cast<std::size_t>(p)] = true;
          todo.push_back(p);
        }
      }
    }
  }

  // The DFA over (state, last transition marked) pairs reachable from the start; -1 is the trap.
  std::map<std::pair<int, bool>, int> index;
  std::vector<std::pair<int, bool>> order;
  auto node = [&](std::pair<int, bool> key) {
    const auto it = index.find(key);
    if (it != index.end()) return it->second;
    const int j = static_cast<int>(order.size());
    index.emplace(key, j);
    order.push_back(key);
    return j;
  };
  node({start, false});
  std::vector<std::vector<int>> rows;
  std::vector<int> accepting;
  std::vector<std::string> names;
  int trap = -1;
  for (std::size_t head = 0; head < order.size(); ++head) {
    const auto [q, last] = order[head];
    if (q == -1) {
      rows.emplace_back(masks.size(), static_cast<int>(head));
      names.emplace_back("false");
      continue;
    }
    std::vector<int> row;
    row.reserve(masks.size());
    for (const auto& [dest, marked] : successors(q)) {
      if (dest < 0) {
        if (trap < 0) trap = node({-1, false});
        row.push_back(trap);
      } else {
        row.push_back(node({dest, marked && transition_based}));
      }
    }
    rows.push_back(std::move(row));
    bool acc = false;
    if (!alive.empty()) {
      acc = final_state[static_cast<std::size_t>(q)];
    } else if (transition_based) {
      acc = last || stateMarked(q);
    } else {
      acc = stateMarked(q);
    }
    if (acc) accepting.push_back(static_cast<int>(head));
    const auto it = a.body.find(q);
    names.push_back(it != a.body.end() ? it->second.name : std::string());
  }
  Dfa dfa(props, alphabet, static_cast<int>(order.size()), 0, accepting, rows, -2, names);
  return options.minimize ? dfa.minimized() : dfa;
}

Dfa dfaFromHoaFile(const std::string& path, const HoaOptions& options) {
  const std::string text = readTextFile(path);
  try {
    return dfaFromHoa(text, options);
  } catch (const HoaError& e) {
    throw HoaError(path + ": " + e.what());
  }
}

}  // namespace ltlplan
