// The invariant tier: WALKER_DEMAND(condition, message) states an internal invariant, a
// fact the code relies on that no input can break (a table's layout, a size two records
// agree on, a function's precondition that its callers guarantee).  It is on in every
// build, release included, like the build's asserts: a broken invariant is a programming
// error, and it must stop the program loudly rather than produce a wrong number.
//
// It throws walker::InvariantError (not an exception that any layer catches to turn into a
// result: verify::runJob lets it through, and the command ends with its message), naming
// the condition, the message, the file and the line.  Bad input is not an invariant:
// reject it with the caller's own error type (std::invalid_argument, json::ReadLog, ...).
//
//   WALKER_DEMAND(kLedgerTerms[0].member == &Ledger::W_act, "the CSV writes W_act first");
//
// Where the invariant is known at compile time, a static_assert says it instead.
#pragma once

#include <stdexcept>
#include <string>

namespace walker {

/// A broken internal invariant (WALKER_DEMAND): a bug, never a result.
class InvariantError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

[[noreturn]] inline void demandFailed(const char* condition, const std::string& message,
                                      const char* file, int line) {
  throw InvariantError(std::string(file) + ":" + std::to_string(line) +
                       ": internal invariant broken (a bug, please report it): " + condition +
                       ": " + message);
}

}  // namespace walker

#define WALKER_DEMAND(condition, message)                                       \
  do {                                                                          \
    if (!(condition)) ::walker::demandFailed(#condition, (message), __FILE__, __LINE__); \
  } while (false)
