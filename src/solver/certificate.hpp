#pragma once
/// The Sturm certificate of the single-shift solve (modal_solver.hpp; private to src/solver/):
/// applied to the sorted pairs computed so far, it makes the counts the plan needs — at the band's
/// top, or in the gap above mode k_max (above a repeated eigenvalue the gap would split) — and says
/// whether the pairs are certified, some are missing (a retry can find them) or the counts
/// contradict the pairs. Its outcome fields describe the last application.
#include <carbody/solver/sturm_count.hpp>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "band_plan.hpp"
#include "modal_pairs.hpp"

namespace carbody::modal_detail {

enum class Verdict { Certified, Missing, Contradiction };

struct Certifier {
  using CountFunction = modal_detail::CountFunction;
  using NoteFunction = modal_detail::NoteFunction;

  Certifier(const BandPlan& plan, bool has_top, Index n, CountFunction counted_sturm,
            NoteFunction null_pivot_note, const ProgressLog& log, std::string& notes)
      : plan(plan),
        has_top(has_top),
        n(n),
        counted_sturm(std::move(counted_sturm)),
        null_pivot_note(std::move(null_pivot_note)),
        log(log),
        notes(notes),
        certified_shift(plan.omega2_high),
        certified_count(plan.n_band),
        missing(plan.wanted) {}

  const BandPlan& plan;
  bool has_top;  ///< the request has a band top (f_high)
  Index n;       ///< equations
  CountFunction counted_sturm;
  NoteFunction null_pivot_note;
  const ProgressLog& log;
  std::string& notes;  ///< the result's notes, appended to

  // Outcome of the last apply().
  Index accepted_count = 0;       ///< pairs reported (the lowest of the set)
  double certified_shift;         ///< where the certifying count was taken [rad²/s²]
  int certified_count;            ///< that count
  bool band_bound = false;        ///< the band's top, not the count N, ended the request
  Index certified_gap_below = 0;  ///< the certificate's count lies above this mode
  std::string failure;            ///< why not certified
  Index missing;                  ///< modes a retry must find at least
  std::optional<SturmCountResult> top_count;  ///< the count at ω²_high, once made

  /// `sigma`: the shift of the solve, the scale of "one repeated eigenvalue" near zero.
  Verdict apply(const EigenPairs& pairs, double sigma);
};

/// The certificate's outcome in the result: capped, sturm_count and its shift, and (when certified)
/// the certifying point ("band top" or "between modes k and k+1").
void record_certificate(ModalResult& result, const BandPlan& plan, const Certifier& certifier,
                        Verdict verdict);

/// The record of a single-shift solve as one slice ("the whole band at σ"): its shift, the
/// certificate's point and count, the `kept` modes, the factorisation's name, the attempts and
/// requested pairs, `n_solves` operator applications and the result's factorisation and Krylov
/// seconds.
ModalSlice whole_band_slice(const ModalResult& result, const Certifier& certifier, double sigma,
                            Index kept, const char* factorization, long n_solves);

/// The status and message of a single-shift result from the certificate's verdict: certified
/// (describe_certified), or a mismatch / non-convergence naming the failure and the attempts.
void describe_outcome(std::ostringstream& message, ModalResult& result, const BandPlan& plan,
                      const Certifier& certifier, Verdict verdict, Index kept, Index n,
                      bool last_run_converged);

/// The message of a certified single-shift result: what was found and the count that proves it;
/// `kept` pairs from the bottom of the spectrum, the plan's count_low of them below the band.
void describe_certified(std::ostringstream& message, const BandPlan& plan,
                        const Certifier& certifier, Index kept, Index n);

}  // namespace carbody::modal_detail
