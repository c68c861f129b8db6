// The certificate points of a band plan (band_plan.hpp).
#include "band_plan.hpp"

namespace carbody::modal_detail {

void add_certificate_point(ModalResult& result, const std::string& what, double omega2, int count) {
  for (const auto& point : result.certificate)
    if (point.omega2 == omega2 && point.count == count) return;
  result.certificate.push_back({what, omega2, count});
}

}  // namespace carbody::modal_detail
