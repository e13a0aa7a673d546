// plan_task MAP.json TASK [--seed N] [--planner NAME]: plan a path on a map for a task given as a
// DFA table ("ltlplan.dfa" JSON, e.g. from `ltlplan ltl2dfa FORMULA --json FILE`) or as a
// deterministic HOA automaton (TASK ending in .hoa: from `ltlplan ltl2dfa FORMULA --hoa FILE`,
// or from Spot, e.g. `ltlfilt --from-ltlf -f 'F(a & F b)' | ltl2tgba -D`), and print it.
//
// Output: "status: <status>", then for a solved task "length: <m>", "points: <n>" and one
// "x y" line per path point, then "regions:" and the label sets of the cells the path passes
// through, in order ({g1} {g2,us} ...).
// Exit status: 0 solved, 1 not solved, 2 bad input, 4 I/O error.

#include <cstdlib>
#include <exception>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <ltlplan/decomposition.hpp>
#include <ltlplan/dfa.hpp>
#include <ltlplan/errors.hpp>
#include <ltlplan/hoa.hpp>
#include <ltlplan/map.hpp>
#include <ltlplan/planner.hpp>
#include <ltlplan/product.hpp>

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int usage() {
  std::cerr << "usage: plan_task MAP.json TASK.dfa.json|TASK.hoa [--seed N] [--planner NAME]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const std::string map_path = argv[1];
  const std::string task_path = argv[2];
  ltlplan::PlanOptions options;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage();
    if (a == "--seed") {
      options.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (a == "--planner") {
      options.planner = argv[++i];
    } else {
      return usage();
    }
  }
  try {
    // The map is shared: the decomposition keeps it alive.
    const auto map = std::make_shared<const ltlplan::Map>(ltlplan::Map::fromFile(map_path));
    const std::shared_ptr<const ltlplan::Decomposition> decomposition = ltlplan::Decomposition::build(map);
    ltlplan::Dfa dfa = [&] {
      if (endsWith(task_path, ".hoa")) {
        // Read over the letters that occur on this map (a Spot automaton has all valuations).
        ltlplan::HoaOptions hoa;
        hoa.letters = ltlplan::mapLetters(*decomposition);
        return ltlplan::dfaFromHoaFile(task_path, hoa);
      }
      return ltlplan::Dfa::fromJsonText(ltlplan::readTextFile(task_path));
    }();
    options.validate();
    const ltlplan::PlanResult result = ltlplan::plan(*decomposition, dfa, options);
    std::cout << "status: " << ltlplan::toString(result.status) << "\n";
    if (result.status != ltlplan::PlanStatus::Solved) {
      std::cout << "message: " << result.message << "\n";
      return 1;
    }
    std::cout << std::setprecision(17);
    std::cout << "length: " << result.path_length << "\n";
    std::cout << "points: " << result.path.size() << "\n";
    for (const ltlplan::Vec2& p : result.path) std::cout << p.x() << " " << p.y() << "\n";
    // The regions along the path, in order (cells of the decomposition it passes through).
    std::cout << "regions:";
    std::vector<std::string> last;
    for (int cell : decomposition->tracePolyline(result.path)) {
      if (cell < 0) continue;
      const std::vector<std::string> names = decomposition->labelNames(cell);
      if (names == last) continue;
      last = names;
      if (names.empty()) continue;
      std::cout << " {";
      for (std::size_t i = 0; i < names.size(); ++i) std::cout << (i ? "," : "") << names[i];
      std::cout << "}";
    }
    std::cout << "\n";
    return 0;
  } catch (const ltlplan::IoError& e) {
    std::cerr << "plan_task: I/O error: " << e.what() << "\n";
    return 4;
  } catch (const std::invalid_argument& e) {
    std::cerr << "plan_task: error: " << e.what() << "\n";
    return 2;
  }
}
