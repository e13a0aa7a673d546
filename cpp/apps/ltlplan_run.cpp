// ltlplan-run CONFIG.json [-o RESULT.json]: decompose, search and plan from a JSON config.

#include <atomic>
#include <csignal>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include "ltlplan/errors.hpp"
#include "ltlplan/json_io.hpp"

namespace {

// Ctrl-C (SIGINT) or SIGTERM asks the planner to stop; it then returns status "cancelled".
std::atomic<bool> g_cancel{false};
extern "C" void onSignal(int) { g_cancel.store(true); }

void usage(std::ostream& os) {
  os << "usage: ltlplan-run CONFIG.json [-o RESULT.json]\n"
        "  CONFIG.json holds \"map\" (object or path), \"dfa\" (ltlplan.dfa table or path),\n"
        "  optional \"merge\" and plan options (planner, high_level, seed, step_size, ...).\n"
        "  The result JSON goes to RESULT.json (written atomically) or to stdout.\n"
        "  Exit status: 0 solved, 1 not solved (status in the result), 2 bad input,\n"
        "  3 internal error, 4 I/O error (a file that cannot be read or written, a full disk),\n"
        "  130 interrupted (Ctrl-C; the result says \"cancelled\").\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string config_path;
  std::string out_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(std::cout);
      return 0;
    }
    if (a == "-o" || a == "--output") {
      if (i + 1 >= argc) {
        std::cerr << "ltlplan-run: error: " << a << " needs a file name\n";
        return 2;
      }
      out_path = argv[++i];
    } else if (config_path.empty() && (a.empty() || a[0] != '-')) {
      config_path = a;
    } else {
      std::cerr << "ltlplan-run: error: unexpected argument '" << a << "'\n";
      usage(std::cerr);
      return 2;
    }
  }
  if (config_path.empty()) {
    usage(std::cerr);
    return 2;
  }
  try {
    auto config = ltlplan::RunConfig::fromFile(config_path);
    config.options.cancel = &g_cancel;
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const auto result = ltlplan::runConfig(config);
    const std::string text = result.dump(2) + "\n";
    if (out_path.empty()) {
      std::cout << text;
      std::cout.flush();
      if (!std::cout) throw ltlplan::IoError("<stdout>", "cannot write the result to", "write error");
    } else {
      ltlplan::writeFileAtomic(out_path, text);
    }
    if (result.at("status") == "cancelled") {
      std::cerr << "ltlplan-run: cancelled\n";
      return 130;
    }
    if (result.at("status") != "solved") {
      std::cerr << "ltlplan-run: " << result.at("status").get<std::string>() << ": "
                << result.at("message").get<std::string>() << "\n";
      return 1;
    }
    return 0;
  } catch (const ltlplan::IoError& e) {
    std::cerr << "ltlplan-run: I/O error: " << e.what() << "\n";
    return 4;
  } catch (const std::invalid_argument& e) {
    std::cerr << "ltlplan-run: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "ltlplan-run: internal error: " << e.what() << "\n";
    return 3;
  }
}
