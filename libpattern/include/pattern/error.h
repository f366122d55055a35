// Errors the library raises. The library never prints and never exits: it throws an Error,
// and the tool turns its code into an exit status.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace pattern {

enum class ErrorCode {
  bad_usage,      // the caller asked for something malformed (a flag, a stage name)
  bad_scene,      // the scene JSON is wrong: a key, a type, a value out of range
  bad_mesh,       // a mesh file is unreadable or its contents are invalid
  io_failed,      // reading or writing a file failed for reasons outside the input
  not_built_yet,  // a stage whose algorithm has not landed yet
  infeasible,     // the problem as posed has no valid answer
  solver_failed,  // a numerical method broke down (a matrix not positive definite, ...)
  internal,       // a bug: an invariant of the library itself did not hold
};

// One switch, compiled with -Werror=switch, so no code can lack a name.
std::string_view to_string(ErrorCode code);

// Exit status for the tool: 2 for what the user must fix in their input, 1 for a failed run.
int exit_status(ErrorCode code);

class Error : public std::runtime_error {
 public:
  // `message` says what is wrong and where (file, element); `hint` says what to do about it.
  Error(ErrorCode code, std::string message, std::string hint = {});

  ErrorCode code() const noexcept { return code_; }
  const std::string& message() const noexcept { return message_; }
  const std::string& hint() const noexcept { return hint_; }

  // A copy with `context: ` put before the message (a stage name, a file).
  Error with_context(std::string_view context) const;

 private:
  ErrorCode code_;
  std::string message_;
  std::string hint_;
};

}  // namespace pattern
