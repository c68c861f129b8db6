#include <carbody/core/modal_result.hpp>

namespace carbody {

const char* to_string(ModalStatus status) {
  switch (status) {
    case ModalStatus::Converged:
      return "converged";
    case ModalStatus::SturmMismatch:
      return "sturm_mismatch";
    case ModalStatus::NotConverged:
      return "not_converged";
    case ModalStatus::FactorizationFailed:
      return "factorization_failed";
  }
  return "unknown";
}

}  // namespace carbody
