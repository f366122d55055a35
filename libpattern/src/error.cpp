#include "pattern/error.h"

namespace pattern {

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::bad_usage: return "bad usage";
    case ErrorCode::bad_scene: return "bad scene";
    case ErrorCode::bad_mesh: return "bad mesh";
    case ErrorCode::io_failed: return "i/o failed";
    case ErrorCode::not_built_yet: return "not built yet";
    case ErrorCode::infeasible: return "infeasible";
    case ErrorCode::solver_failed: return "solver failed";
    case ErrorCode::internal: return "internal error";
  }
  return "unknown error";
}

int exit_status(ErrorCode code) {
  switch (code) {
    case ErrorCode::bad_usage:
    case ErrorCode::bad_scene:
    case ErrorCode::bad_mesh: return 2;
    case ErrorCode::io_failed:
    case ErrorCode::not_built_yet:
    case ErrorCode::infeasible:
    case ErrorCode::solver_failed:
    case ErrorCode::internal: return 1;
  }
  return 1;
}

Error::Error(ErrorCode code, std::string message, std::string hint)
    : std::runtime_error(message), code_(code), message_(std::move(message)), hint_(std::move(hint)) {}

Error Error::with_context(std::string_view context) const {
  return Error(code_, std::string(context) + ": " + message_, hint_);
}

}  // namespace pattern
