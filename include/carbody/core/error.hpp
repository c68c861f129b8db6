#pragma once
/// Error handling for carbody (house style: deal.II Assert/AssertThrow, Spectra CompInfo).
///  - CARBODY_REQUIRE(cond, msg): always checked; user input and environment. Throws InputError,
///    whose message must name the file, line or entity, the expected range and the usual cause.
///  - CARBODY_ASSERT(cond): debug-only internal invariant.
///  - Numerical outcomes (no convergence, Sturm mismatch, mechanism) are a status in the result,
///    never an exception (ModalStatus in solver/modal_solver.hpp).
#include <cassert>
#include <sstream>
#include <stdexcept>
#include <string>

namespace carbody {

/// Bad user input (model file, mesh, command line). The CLI maps it to exit code 2.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// A failure of the environment or of a library call that is not the user's fault (exit code 3).
class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace carbody

#define CARBODY_REQUIRE(condition, message)                       \
  do {                                                            \
    if (!(condition)) {                                           \
      std::ostringstream carbody_require_stream_;                 \
      carbody_require_stream_ << message;                         \
      throw ::carbody::InputError(carbody_require_stream_.str()); \
    }                                                             \
  } while (false)

#define CARBODY_ASSERT(condition) assert(condition)
