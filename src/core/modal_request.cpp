#include <carbody/core/modal_request.hpp>
#include <cmath>
#include <sstream>

namespace carbody {

std::string describe(const ModalRequest& request) {
  std::ostringstream text;
  text.precision(6);
  const bool low = request.f_low_hz.has_value(), high = request.f_high_hz.has_value();
  if (request.n_modes) {
    text << "the " << *request.n_modes << " lowest mode" << (*request.n_modes == 1 ? "" : "s");
    if (low && high)
      text << " in [" << *request.f_low_hz << ", " << *request.f_high_hz << "] Hz";
    else if (low)
      text << " above " << *request.f_low_hz << " Hz";
    else if (high)
      text << " below " << *request.f_high_hz << " Hz";
    return text.str();
  }
  if (low && high)
    text << "every mode in [" << *request.f_low_hz << ", " << *request.f_high_hz << "] Hz";
  else if (high)
    text << "every mode below " << *request.f_high_hz << " Hz";
  else if (low)
    text << "every mode above " << *request.f_low_hz << " Hz";
  else
    return "nothing";
  text << " (at most " << request.max_modes << ")";
  return text.str();
}

std::vector<std::string> request_problems(const ModalRequest& request) {
  std::vector<std::string> problems;
  auto frequency = [&](const std::optional<double>& value, const char* name) {
    if (value && !(std::isfinite(*value) && *value >= 0.0)) {
      std::ostringstream line;
      line << name << " = " << *value << " Hz must be finite and >= 0";
      problems.push_back(line.str());
    }
  };
  frequency(request.f_low_hz, "lower frequency");
  frequency(request.f_high_hz, "upper frequency");
  if (request.f_high_hz && !(*request.f_high_hz > 0.0))
    problems.push_back("upper frequency must be > 0 Hz");
  if (request.f_low_hz && request.f_high_hz && !(*request.f_low_hz < *request.f_high_hz)) {
    std::ostringstream line;
    line << "lower frequency " << *request.f_low_hz << " Hz must be below the upper frequency "
         << *request.f_high_hz << " Hz";
    problems.push_back(line.str());
  }
  if (request.n_modes && *request.n_modes < 1)
    problems.push_back("number of modes " + std::to_string(*request.n_modes) + " must be >= 1");
  if (request.max_modes < 1)
    problems.push_back("max_modes " + std::to_string(request.max_modes) + " must be >= 1");
  return problems;
}

}  // namespace carbody
