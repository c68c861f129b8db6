#include <carbody/core/modal_outcome.hpp>

namespace carbody {

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Ok:
      return "ok";
    case SolveStatus::SturmMismatch:
      return to_string(ModalStatus::SturmMismatch);
    case SolveStatus::NotConverged:
      return to_string(ModalStatus::NotConverged);
    case SolveStatus::FactorizationFailed:
      return to_string(ModalStatus::FactorizationFailed);
    case SolveStatus::RigidModeMismatch:
      return "rigid_mode_mismatch";
  }
  return "unknown";
}

SolveStatus solve_status(ModalStatus status) {
  switch (status) {
    case ModalStatus::Converged:
      return SolveStatus::Ok;
    case ModalStatus::SturmMismatch:
      return SolveStatus::SturmMismatch;
    case ModalStatus::NotConverged:
      return SolveStatus::NotConverged;
    case ModalStatus::FactorizationFailed:
      return SolveStatus::FactorizationFailed;
  }
  return SolveStatus::NotConverged;
}

}  // namespace carbody
