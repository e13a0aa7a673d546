#pragma once
/// \file
/// The two kinds of error the library throws for problems outside its own code.
///
/// - Bad input (a malformed or inconsistent value: a map field, an option, a DFA table, an HOA
///   automaton) is std::invalid_argument, with a message that names the field and the fix. Its
///   subclasses (HoaError) say which reader refused the input.
/// - A file that cannot be opened, read or written (missing, unreadable, a full disk) is
///   IoError, a std::runtime_error and not a std::invalid_argument, so that a front end can tell
///   the two apart: ltlplan-run exits with 2 for bad input and 4 for an I/O error.
///
/// Anything else escaping the library (std::bad_alloc, std::logic_error from a broken
/// invariant) is an internal error.

#include <stdexcept>
#include <string>

namespace ltlplan {

/// A file could not be opened, read or written.
class IoError : public std::runtime_error {
 public:
  /// `path`: the file; `what`: "cannot read file", "cannot write"...; `reason`: the system's
  /// explanation (strerror), may be empty. The message is "<what> '<path>': <reason>".
  IoError(const std::string& path, const std::string& what, const std::string& reason)
      : std::runtime_error(what + " '" + path + "'" + (reason.empty() ? "" : ": " + reason)), path_(path) {}
  /// The file the operation was about.
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace ltlplan
