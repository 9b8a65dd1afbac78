#pragma once
// Errors that reach users. InputError maps to exit code 2 (bad job, bad file, bad option),
// RunError to exit code 3 (the simulation itself failed: instability, NaN, energy blow-up).
#include <stdexcept>
#include <string>

namespace brisance {

/// A user-reachable input problem. `pointer` is a JSON pointer (RFC 6901) into the job, or a
/// field/option name, so the message can say exactly what to fix.
class InputError : public std::runtime_error {
 public:
  InputError(std::string pointer, const std::string& message)
      : std::runtime_error(message), pointer_(std::move(pointer)) {}
  const std::string& pointer() const { return pointer_; }

 private:
  std::string pointer_;
};

/// The run started but could not produce a trustworthy result.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace brisance

/// Always-on check for user-reachable conditions; throws InputError naming `field`.
#define BRISANCE_VERIFY(cond, field, msg)                      \
  do {                                                         \
    if (!(cond)) throw ::brisance::InputError((field), (msg)); \
  } while (0)
