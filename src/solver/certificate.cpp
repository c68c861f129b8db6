// The Sturm certificate of the single-shift solve (certificate.hpp).
#include "certificate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace carbody::modal_detail {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// λ_upper and λ_upper+1 (1-based) of `pairs` coincide: one repeated eigenvalue
/// (kClusterRelativeGap, relative to |σ| near zero).
bool same_eigenvalue(const EigenPairs& pairs, Index upper, double sigma) {
  const double lower_value = pairs.omega2[upper - 1];
  const double upper_value = pairs.omega2[upper];
  const double scale = std::max({std::abs(lower_value), std::abs(upper_value), std::abs(sigma)});
  return upper_value - lower_value <= kClusterRelativeGap * scale;
}

/// A Sturm count that disagrees with the `found` modes below ω (`where` and the frequency say
/// which point, e.g. "below" 3.16 Hz): the failure message, the number of missing modes and the
/// verdict (more counted than found: Missing; fewer: Contradiction).
Verdict sturm_mismatch(Certifier& c, Index found, const char* where, double frequency_hz_value,
                       int count) {
  std::ostringstream message;
  message << "Sturm mismatch: " << found << " modes found " << where << " " << frequency_hz_value
          << " Hz, Sturm count " << count << ".";
  c.failure = message.str();
  c.missing = count - found;
  return count > found ? Verdict::Missing : Verdict::Contradiction;
}

/// A band: the modes found up to ω²_high (`below_top` of them) must number ν(ω²_high).
Verdict certify_band(Certifier& c, Index below_top) {
  // Band: the modes found up to ω²_high must number ν(ω²_high).
  if (!c.plan.band_counted && !c.top_count) {
    SturmCountResult count;
    if (!c.counted_sturm(c.plan.omega2_high, count)) {
      c.failure = "Sturm count at the band's upper end failed: " + count.message;
      return Verdict::Contradiction;
    }
    c.null_pivot_note(count, "band's upper end");
    c.top_count = count;
  }
  const int band_count = c.plan.band_counted ? c.plan.n_band : c.top_count->negative_pivots;
  c.log("certificate: ", below_top, " modes with f <= ", c.plan.f_high_hz(), " Hz, Sturm count ",
        band_count);
  c.accepted_count = below_top;
  c.certified_shift = c.plan.omega2_high;
  c.certified_count = band_count;
  c.band_bound = true;
  if (below_top == band_count) return Verdict::Certified;
  return sturm_mismatch(c, below_top, "with f <=", c.plan.f_high_hz(), band_count);
}

/// Every mode of the model is wanted: there is no gap above the last one; the count at +∞ is n
/// by definition, and n pairs that pass the checks are all of them.
Verdict certify_whole_space(Certifier& c, const EigenPairs& pairs) {
  c.accepted_count = std::min(pairs.size(), c.n);
  c.certified_shift = kInfinity;
  c.certified_count = static_cast<int>(c.n);
  if (pairs.size() >= c.n) return Verdict::Certified;
  c.missing = c.n - pairs.size();
  c.failure = "only " + std::to_string(pairs.size()) + " of the model's " + std::to_string(c.n) +
              " modes converged.";
  return Verdict::Missing;
}

/// Mode k_max is one copy of a repeated eigenvalue: the count goes above the whole cluster and
/// k_max of its copies are reported (as asked; which copies is immaterial, they span one
/// eigenspace with the rest of the cluster).
Verdict certify_above_cluster(Certifier& c, const EigenPairs& pairs, double sigma) {
  const Index k_max = c.plan.k_max;
  Index top = k_max;
  while (top + 1 < pairs.size() && same_eigenvalue(pairs, top, sigma)) ++top;
  if (top + 1 >= pairs.size() && same_eigenvalue(pairs, top, sigma)) {
    c.missing = std::max<Index>(4, top - k_max);
    c.accepted_count = k_max;
    c.failure = "mode " + std::to_string(k_max) +
                " is in a repeated eigenvalue whose end was not reached by the converged modes.";
    return Verdict::Missing;
  }
  const double midpoint = 0.5 * (pairs.omega2[top - 1] + pairs.omega2[top]);
  SturmCountResult above;
  if (!c.counted_sturm(midpoint, above)) {
    c.failure = "Sturm count above the repeated eigenvalue failed: " + above.message;
    return Verdict::Contradiction;
  }
  c.log("Sturm count at ", frequency_hz(midpoint),
        " Hz (above the repeated eigenvalue, between "
        "modes ",
        top, " and ", top + 1, "): ", above.negative_pivots);
  c.certified_shift = midpoint;
  c.certified_count = above.negative_pivots;
  c.accepted_count = k_max;
  c.certified_gap_below = top;
  if (above.negative_pivots == top) {
    c.notes += " Mode " + std::to_string(k_max - c.plan.count_low) +
               " is one copy of a repeated eigenvalue (modes up to " +
               std::to_string(top - c.plan.count_low) +
               "): the count is taken above it and the modes asked for are reported.";
    return Verdict::Certified;
  }
  return sturm_mismatch(c, top, "below", frequency_hz(midpoint), above.negative_pivots);
}

/// The count in the gap above mode k (k_max, or below the repeated eigenvalue a cap splits).
Verdict certify_in_gap(Certifier& c, const EigenPairs& pairs, Index k) {
  const Index k_max = c.plan.k_max;
  const double midpoint = 0.5 * (pairs.omega2[k - 1] + pairs.omega2[k]);
  SturmCountResult mid_count;
  if (!c.counted_sturm(midpoint, mid_count)) {
    c.failure = "Sturm count between modes " + std::to_string(k) + " and " + std::to_string(k + 1) +
                " failed: " + mid_count.message;
    return Verdict::Contradiction;
  }
  c.log("Sturm count at ", frequency_hz(midpoint), " Hz (between modes ", k, " and ", k + 1,
        "): ", mid_count.negative_pivots);
  c.certified_shift = midpoint;
  c.certified_count = mid_count.negative_pivots;
  c.accepted_count = k;
  c.certified_gap_below = k;
  if (mid_count.negative_pivots == k) {
    if (k < k_max) {
      c.notes += " The mode count " + std::to_string(k_max - c.plan.count_low) +
                 " splits a repeated eigenvalue: " + std::to_string(k - c.plan.count_low) +
                 " modes reported.";
    }
    return Verdict::Certified;
  }
  return sturm_mismatch(c, k, "below", frequency_hz(midpoint), mid_count.negative_pivots);
}

}  // namespace

Verdict Certifier::apply(const EigenPairs& pairs, double sigma) {
  Index below_top = 0;
  while (below_top < pairs.size() && pairs.omega2[below_top] <= plan.omega2_high) ++below_top;
  const bool top_first =
      !plan.band_counted && has_top && below_top < pairs.size() && below_top <= plan.k_max;
  if (!plan.gap || top_first) return certify_band(*this, below_top);
  band_bound = false;
  const Index k_max = plan.k_max;
  if (k_max >= n) return certify_whole_space(*this, pairs);
  if (pairs.size() < k_max + 1) {
    missing = k_max + 1 - pairs.size();
    accepted_count = std::min(pairs.size(), k_max);  // returned uncertified if retries run out
    std::ostringstream message;
    message << "only " << pairs.size() << " converged modes, " << k_max + 1
            << " needed to place the Sturm count above mode " << k_max << ".";
    failure = message.str();
    return Verdict::Missing;
  }
  // A cap (max_modes) inside a repeated eigenvalue backs off below it (kClusterRelativeGap),
  // unless the cluster is the lowest one asked for (max_modes 3 on a free body: the six rigid
  // modes), where nothing would be left; a count N, and such a cap, go above the cluster instead.
  Index below_cluster = k_max;
  while (below_cluster > plan.count_low && same_eigenvalue(pairs, below_cluster, sigma))
    --below_cluster;
  if (same_eigenvalue(pairs, k_max, sigma) &&
      (!plan.cap_is_max_modes || below_cluster == plan.count_low))
    return certify_above_cluster(*this, pairs, sigma);
  return certify_in_gap(*this, pairs, below_cluster);
}

void record_certificate(ModalResult& result, const BandPlan& plan, const Certifier& certifier,
                        Verdict verdict) {
  result.capped = plan.gap && !certifier.band_bound && plan.cap_is_max_modes;
  result.sturm_count = certifier.certified_count;
  result.sturm_shift_omega2 = certifier.certified_shift;
  if (verdict == Verdict::Certified && std::isfinite(certifier.certified_shift)) {
    add_certificate_point(result,
                          certifier.band_bound
                              ? std::string("band top")
                              : "between modes " + std::to_string(certifier.certified_gap_below) +
                                    " and " + std::to_string(certifier.certified_gap_below + 1),
                          certifier.certified_shift, certifier.certified_count);
  }
}

void describe_outcome(std::ostringstream& message, ModalResult& result, const BandPlan& plan,
                      const Certifier& certifier, Verdict verdict, Index kept, Index n,
                      bool last_run_converged) {
  if (verdict == Verdict::Certified) {
    result.status = ModalStatus::Converged;
    describe_certified(message, plan, certifier, kept, n);
    return;
  }
  result.status = last_run_converged ? ModalStatus::SturmMismatch : ModalStatus::NotConverged;
  message << certifier.failure;
  if (!last_run_converged) message << " The eigensolver did not converge all requested modes.";
  message << " After " << result.n_attempts << " attempt(s).";
}

void describe_certified(std::ostringstream& message, const BandPlan& plan,
                        const Certifier& certifier, Index kept, Index n) {
  const Index reported = kept - plan.count_low;
  if (!std::isfinite(certifier.certified_shift) && !certifier.band_bound) {
    message << "all " << reported << " modes of the model (" << n << " equations).";
  } else if (!certifier.band_bound) {
    message << reported << " lowest modes";
    if (plan.band_counted) message << " (of " << plan.n_band - plan.count_low << " in the band)";
    message << ", certified by the Sturm count " << certifier.certified_count << " at "
            << frequency_hz(certifier.certified_shift) << " Hz.";
  } else {
    message << reported << " modes below " << plan.f_high_hz()
            << " Hz, certified by the Sturm count " << certifier.certified_count << ".";
  }
  if (plan.count_low > 0)
    message << " " << plan.count_low << " modes below " << plan.f_low_hz()
            << " Hz (Sturm count) are not reported.";
}

ModalSlice whole_band_slice(const ModalResult& result, const Certifier& certifier, double sigma,
                            Index kept, const char* factorization, long n_solves) {
  ModalSlice slice;
  slice.shift_omega2 = sigma;
  slice.lower_omega2 = sigma;
  slice.upper_omega2 = certifier.certified_shift;
  slice.sturm_upper = certifier.certified_count;
  slice.n_modes = static_cast<int>(kept);
  slice.factorization = factorization;
  slice.n_runs = result.n_attempts;
  slice.n_requested = result.n_requested;
  slice.n_solves = n_solves;
  slice.factorize_seconds = result.timings.factorize;
  slice.lanczos_seconds = result.timings.lanczos;
  return slice;
}

}  // namespace carbody::modal_detail
