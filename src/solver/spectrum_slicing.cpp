// Spectrum slicing of the modal solver (spectrum_slicing.hpp, algorithm in modal_solver.cpp).
#include "spectrum_slicing.hpp"

#include <carbody/core/error.hpp>
#include <carbody/core/timing.hpp>
#include <carbody/solver/cholmod_shift_invert.hpp>
#include <carbody/solver/sturm_count.hpp>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "krylov_runs.hpp"

namespace carbody::modal_detail {

namespace {

/// Modes certified per slice when ModalOptions::slice_modes = 0. The single-shift Lanczos costs
/// ~ n·ncv² per restart with ncv ≈ 2.2 N (reorthogonalisation: 111 s of 113 s for 201 modes at 90k
/// DOF); a slice of S modes costs ~ n·(2.5 S)² plus one factorisation, so S is a few dozen.
constexpr Index kAutoSliceModes = 60;

}  // namespace

Index slice_size_of(const ModalOptions& options) {
  return options.slice_modes > 0 ? Index{options.slice_modes} : kAutoSliceModes;
}

namespace {

/// The state of a sliced solve: the operators, the modes found so far and the result.
struct SlicedSolve {
  SlicedSolve(const SparseMatrix& K, const SparseMatrix& M, const ModalOptions& options,
              const ProgressLog& log, const BandPlan& plan, std::string notes, ModalResult result)
      : K(K),
        M(M),
        options(options),
        log(log),
        plan(plan),
        notes(std::move(notes)),
        result(std::move(result)),
        n(K.rows()),
        sigma0(this->result.shift_omega2),
        omega2_max(plan.band_counted ? plan.omega2_high : kInfinity),
        n_band(plan.n_band),
        capped(plan.gap),
        wanted(plan.wanted),
        scale(std::abs(sigma0)),
        slice_size(slice_size_of(options)),
        cholmod(K, M),
        mumps(K, M) {
    found.omega2.resize(0);
    found.modes.resize(n, 0);
  }

  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  const SparseMatrix& K;
  const SparseMatrix& M;
  const ModalOptions& options;
  const ProgressLog& log;
  const BandPlan& plan;
  std::string notes;
  ModalResult result;
  const Index n;
  const double sigma0;
  const double omega2_max;
  const int n_band;
  const bool capped;
  const Index wanted;
  const double scale;
  const Index slice_size;
  CholmodShiftInvert cholmod;
  MumpsShiftInvert mumps;
  EigenPairs found;
  bool last_run_converged = true;
  bool saw_non_finite = false;

  long solves() const { return cholmod.n_solves() + mumps.n_solves(); }

  /// Factorises at a slice shift (CHOLMOD for the first slice, MUMPS with inertia otherwise),
  /// releasing the previous factor first.
  bool factorize_at(bool first, double shift, SturmCountResult& count, std::string& error,
                    double& seconds) {
    cholmod.release();
    mumps.release();
    const auto start = Clock::now();
    bool ok = true;
    if (first) {
      try {
        cholmod.set_shift(shift);
      } catch (const NumericalError& failure) {
        error = failure.what();
        ok = false;
      }
    } else {
      log("MUMPS LDL^T at ", frequency_hz(shift), " Hz (slice boundary, shift ", shift,
          " rad^2/s^2)");
      count = mumps.factorize(shift);
      if (!count.ok) {
        error = "MUMPS LDL^T of K - s M at the slice boundary s = " + std::to_string(shift) +
                " rad^2/s^2 failed: " + count.message;
        ok = false;
      }
    }
    seconds = seconds_since(start);
    result.timings.factorize += seconds;
    return ok;
  }

  /// One Lanczos run with the current factor at `shift`; keeps the verified pairs above
  /// keep_above. Returns how many were new.
  Index run_slice(bool first, double shift, double keep_above, double deflate_above, Index nev,
                  unsigned seed, ModalSlice& record) {
    const EigenPairs deflation = pairs_above(found, deflate_above);
    const Index available = n - deflation.size();
    Index ncv = std::max(2 * nev + 1, nev + 20);
    ncv = std::min(ncv, available - 1);
    nev = std::min(nev, ncv - 2);
    if (nev < 1) {
      last_run_converged = false;
      return 0;
    }
    record.n_requested = record.n_runs == 0 ? static_cast<int>(nev) : record.n_requested;
    result.n_requested = static_cast<int>(nev);
    log("slice ", result.slices.size() + 1, " run ", record.n_runs + 1, ": shift ", shift,
        " rad^2/s^2, nev=", nev, ", ncv=", ncv, ", ", deflation.size(), " deflated");
    Eigen::VectorXd start = start_vector(n, seed);
    const long solves_before = solves();
    LanczosRun run;
    if (options.krylov == KrylovMethod::BlockKrylovSchur) {
      // Block Krylov–Schur: the wanted side is above the shift (θ > 0 ⇔ ω² > σ), the modes below
      // b_k are already certified.
      // All nev must converge here: the modes beyond the target place the next slice boundary.
      run = first ? run_block(cholmod, M, deflation.modes, nev, nev, shift, seed, options, log)
                  : run_block(mumps, M, deflation.modes, nev, nev, shift, seed, options, log);
      if (run.no_room) {
        last_run_converged = false;
        return 0;
      }
    } else if (first) {
      DeflatedShiftInvert<CholmodShiftInvert> op(cholmod, M, deflation.modes, shift);
      op.project(start.data());
      run = run_lanczos(op, M, nev, ncv, shift, start, options, log);
    } else {
      DeflatedShiftInvert<MumpsShiftInvert> op(mumps, M, deflation.modes, shift);
      op.project(start.data());
      run = run_lanczos(op, M, nev, ncv, shift, start, options, log);
    }
    ++record.n_runs;
    record.n_solves += solves() - solves_before;
    record.lanczos_seconds += run.lanczos_seconds;
    result.timings.lanczos += run.lanczos_seconds;
    last_run_converged = run.all_converged && run.error.empty();
    saw_non_finite = saw_non_finite || run.non_finite;
    Index n_rejected = 0;
    const EigenPairs verified =
        first ? verified_pairs(cholmod, shift, M, deflation, std::move(run.pairs), n_rejected,
                               result.timings.verification)
              : verified_pairs(mumps, shift, M, deflation, std::move(run.pairs), n_rejected,
                               result.timings.verification);
    if (n_rejected > 0) last_run_converged = false;
    EigenPairs fresh = pairs_above(verified, keep_above);
    log("  ", run.pairs.size(), " of ", nev, " converged in ", run.lanczos_seconds, " s, ",
        fresh.size(), " new above the lower boundary", run.error.empty() ? "" : " - " + run.error);
    const Index n_fresh = fresh.size();
    found = merge_sorted(std::move(found), std::move(fresh), n);
    return n_fresh;
  }

  /// The result of a failed solve: the modes found below ω²max, the status and the message.
  ModalResult fail(ModalStatus status, const std::string& message) {
    cholmod.release();
    mumps.release();
    result.status = status;
    result.message = message + notes;
    const Index kept = count_in(found, -kInfinity, std::nextafter(omega2_max, kInfinity));
    result.omega2 = found.omega2.head(kept);
    result.modes = found.modes.leftCols(kept);
    set_shift_invert_residuals(result, found, kept);
    mass_normalise(M, result.modes);
    compute_modal_residuals(K, M, result);
    log(to_string(status), ": ", result.message);
    return result;
  }

  /// One slice above its lower boundary b_k.
  struct Window {
    int slice = 0;
    bool first = true;
    double shift = 0.0;
    double lower = 0.0;  ///< b_k (σ₀ for the first slice)
    double keep_above = 0.0;
    double deflate_above = 0.0;
    bool take_all = false;  ///< the remaining modes fit in this slice
    Index target = 0;
    Index margin = 0;
    Index guard = 0;
    unsigned seed(int run) const {
      return 20240u + 1000u * static_cast<unsigned>(slice) + static_cast<unsigned>(run);
    }
  };

  /// 2./3. Runs until the upper boundary can be placed: fmax reached (`at_fmax`), or the widest
  /// gap among enough modes above b_k (`upper`). The failure result when no boundary was found.
  std::optional<ModalResult> place_upper_boundary(const Window& w, int count_lower,
                                                  ModalSlice& record, double& upper,
                                                  bool& at_fmax) {
    Index nev = w.target + w.margin;
    for (;;) {
      run_slice(w.first, w.shift, w.keep_above, w.deflate_above, nev, w.seed(record.n_runs),
                record);
      // The values above b_k (the modes are not needed to place the boundary).
      const Eigen::VectorXd fresh_omega2 =
          found.omega2.tail(found.size() - first_above(found, w.keep_above));
      const Index F = fresh_omega2.size();
      Index below_fmax = 0;
      while (below_fmax < F && fresh_omega2[below_fmax] <= omega2_max) ++below_fmax;
      if (F > below_fmax || below_fmax >= Index{n_band} - count_lower) {
        at_fmax = true;
        return std::nullopt;
      }
      // Widest relative gap a_j | a_{j+1} (j 1-based) with j in [target/2, min(target + margin/2,
      // F − guard)]; a gap must exceed kClusterRelativeGap (one repeated eigenvalue otherwise).
      const Index hi = std::min(w.target + w.margin / 2, F - w.guard);
      // The last slice of a capped band should reach mode `wanted`: no early boundary there.
      const Index lo = std::max(Index{1}, std::min(w.take_all ? w.target : w.target / 2, hi));
      Index best = 0;
      double best_gap = 0.0;
      for (Index j = lo; j <= hi; ++j) {
        const double a = fresh_omega2[j - 1], b = fresh_omega2[j];
        const double gap = (b - a) / std::max({std::abs(a), std::abs(b), scale});
        if (gap > best_gap) {
          best_gap = gap;
          best = j;
        }
      }
      if (best > 0 && best_gap > kClusterRelativeGap) {
        upper = 0.5 * (fresh_omega2[best - 1] + fresh_omega2[best]);
        return std::nullopt;
      }
      if (record.n_runs >= options.max_attempts) {
        std::ostringstream message;
        message << "slice " << w.slice + 1 << " above " << frequency_hz(std::max(w.lower, 0.0))
                << " Hz: only " << F << " modes converged above its lower boundary after "
                << record.n_runs << " run(s), no boundary for the next slice.";
        return fail(last_run_converged ? ModalStatus::SturmMismatch : ModalStatus::NotConverged,
                    message.str());
      }
      nev = 2 * nev;  // too few modes converged above b_k: a larger subspace
    }
  }

  /// 5. Missing modes of the slice (`expected` by its counts): re-runs with the slice's own
  /// factor (`upper_factor_lost`: the upper boundary's factor must be recomputed). The failure
  /// result when the slice stays short.
  std::optional<ModalResult> complete_slice(const Window& w, double upper, bool at_fmax,
                                            int count_lower, int count_upper, ModalSlice& record,
                                            bool& upper_factor_lost) {
    const Index expected = count_upper - count_lower;
    Index in_slice = count_in(found, w.keep_above, upper);
    log("slice ", w.slice + 1, " (", frequency_hz(std::max(w.lower, 0.0)), ", ",
        frequency_hz(upper), ") Hz: ", in_slice, " modes found, Sturm counts ", count_lower, " -> ",
        count_upper);
    upper_factor_lost = false;
    while (in_slice < expected && record.n_runs < options.max_attempts) {
      if (!at_fmax) {
        SturmCountResult unused;
        std::string error;
        double seconds = 0.0;
        if (!factorize_at(w.first, w.shift, unused, error, seconds))
          return fail(ModalStatus::FactorizationFailed, error);
        record.factorize_seconds += seconds;
        upper_factor_lost = true;
      }
      const Index missing = expected - in_slice;
      log("slice ", w.slice + 1, ": ", missing, " mode(s) missing, deflated re-run");
      const Index retry_margin = w.margin << (record.n_runs - 1);
      run_slice(w.first, w.shift, w.keep_above, w.deflate_above, missing + retry_margin,
                w.seed(record.n_runs), record);
      in_slice = count_in(found, w.keep_above, upper);
    }
    result.n_attempts = std::max(result.n_attempts, record.n_runs);
    if (in_slice == expected) return std::nullopt;
    std::ostringstream message;
    message << "Sturm mismatch in slice " << w.slice + 1 << " ("
            << frequency_hz(std::max(w.lower, 0.0)) << ", " << frequency_hz(upper)
            << ") Hz: " << in_slice << " modes found, Sturm counts " << count_lower << " and "
            << count_upper << " give " << expected << ", after " << record.n_runs << " run(s).";
    if (!last_run_converged)
      message << " The Lanczos iteration did not converge all requested modes.";
    if (saw_non_finite) message << " Non-finite Ritz values: M may not be positive definite.";
    const ModalStatus status = in_slice < expected && !last_run_converged
                                   ? ModalStatus::NotConverged
                                   : ModalStatus::SturmMismatch;
    return fail(status, message.str());
  }

  /// The slices one after the other up to fmax (or mode `wanted` of a capped band); `count_lower`
  /// is then ν of the last boundary. The failure result of a slice that could not be certified.
  std::optional<ModalResult> solve_slices(int& count_lower) {
    bool first = true;
    double lower = sigma0;  // lower boundary of the current slice (σ₀ for the first)
    count_lower = 0;        // ν(lower): σ₀ lies below every eigenvalue (K − σ₀M SPD)
    double width_max = 0.0;
    ModalSlice record;
    record.shift_omega2 = sigma0;
    record.lower_omega2 = sigma0;
    record.factorization = "cholmod_llt";
    {
      SturmCountResult unused;
      std::string error;
      log("factorising K - sigma M (n=", n, ", nnz=", K.nonZeros(), " + ", M.nonZeros(),
          " lower), sigma=", sigma0, " rad^2/s^2; ", wanted, " modes in slices of ~", slice_size);
      if (!factorize_at(true, sigma0, unused, error, record.factorize_seconds))
        return fail(ModalStatus::FactorizationFailed, error);
    }
    for (int slice = 0;; ++slice) {
      Window w;
      w.slice = slice;
      w.first = first;
      w.shift = record.shift_omega2;
      w.lower = lower;
      w.keep_above = first ? -kInfinity : lower;
      w.deflate_above = first ? -kInfinity : lower - 2.0 * width_max;
      const Index remaining = (capped ? wanted : Index{n_band}) - count_lower;
      w.take_all = static_cast<double>(remaining) <= kSlicingThreshold * slice_size;
      w.target = w.take_all ? remaining : slice_size;
      w.margin = std::max(w.target / 4, Index{8});
      w.guard = std::max(w.margin / 2, Index{3});

      double upper = omega2_max;
      int count_upper = n_band;
      bool at_fmax = false;
      if (auto failed = place_upper_boundary(w, count_lower, record, upper, at_fmax)) return failed;

      // 4. Count at the upper boundary (and the next slice's operator).
      double upper_factorize_seconds = 0.0;
      if (!at_fmax) {
        SturmCountResult count;
        std::string error;
        if (!factorize_at(false, upper, count, error, upper_factorize_seconds))
          return fail(ModalStatus::FactorizationFailed, error);
        count_upper = count.negative_pivots;
        if (count.null_pivots > 0) {
          notes += " The slice boundary at " + std::to_string(frequency_hz(upper)) +
                   " Hz is numerically an eigenvalue (null pivots).";
        }
      }
      bool upper_factor_lost = false;
      if (auto failed = complete_slice(w, upper, at_fmax, count_lower, count_upper, record,
                                       upper_factor_lost))
        return failed;
      record.upper_omega2 = upper;
      record.sturm_lower = count_lower;
      record.sturm_upper = count_upper;
      record.n_modes = count_upper - count_lower;
      result.slices.push_back(record);
      width_max = std::max(width_max, upper - std::max(lower, 0.0));
      count_lower = count_upper;
      lower = upper;
      first = false;
      if (at_fmax || (capped && count_lower >= wanted)) return std::nullopt;

      record = ModalSlice{};
      record.shift_omega2 = upper;
      record.lower_omega2 = upper;
      record.factorization = "mumps_ldlt";
      record.factorize_seconds = upper_factorize_seconds;
      if (upper_factor_lost) {
        SturmCountResult count;
        std::string error;
        double seconds = 0.0;
        if (!factorize_at(false, upper, count, error, seconds))
          return fail(ModalStatus::FactorizationFailed, error);
        record.factorize_seconds += seconds;
        if (count.negative_pivots != count_upper) {
          return fail(ModalStatus::FactorizationFailed,
                      "MUMPS gave two different inertias at the same shift " +
                          std::to_string(upper) + " rad^2/s^2.");
        }
      }
    }
  }

  /// The certified result: every mode below the last boundary is in `found` (the slice counts
  /// add up to its ν = `count_lower`); a capped band is counted between mode k and k + 1.
  ModalResult certified(int count_lower) {
    Index kept = count_lower;
    result.sturm_count = n_band;
    result.sturm_shift_omega2 = omega2_max;
    std::ostringstream message;
    if (capped) {
      // As in the single-shift solver: back off below a repeated eigenvalue split by the cap,
      // count at the midpoint between mode k and k + 1.
      const Index k_max = plan.k_max;
      Index k = k_max;
      auto same_eigenvalue = [&](Index upper_index) {
        const double a = found.omega2[upper_index - 1], b = found.omega2[upper_index];
        return b - a <= kClusterRelativeGap * std::max({std::abs(a), std::abs(b), scale});
      };
      while (k >= 1 && same_eigenvalue(k)) --k;
      if (k == 0) {
        return fail(ModalStatus::SturmMismatch,
                    "capped band: the lowest " + std::to_string(k_max + 1) +
                        " modes are one repeated eigenvalue, no Sturm shift separates them.");
      }
      const double midpoint = 0.5 * (found.omega2[k - 1] + found.omega2[k]);
      const auto start = Clock::now();
      const SturmCountResult mid = sturm_count(K, M, midpoint);
      result.timings.sturm += seconds_since(start);
      log("Sturm count at ", frequency_hz(midpoint), " Hz (between modes ", k, " and ", k + 1,
          "): ", mid.negative_pivots);
      result.sturm_count = mid.negative_pivots;
      result.sturm_shift_omega2 = midpoint;
      result.capped = plan.cap_is_max_modes;
      add_certificate_point(result,
                            "between modes " + std::to_string(k) + " and " + std::to_string(k + 1),
                            midpoint, mid.negative_pivots);
      if (!mid.ok || mid.negative_pivots != k) {
        std::ostringstream failure;
        failure << "Sturm mismatch: " << k << " modes found below " << frequency_hz(midpoint)
                << " Hz, Sturm count " << mid.negative_pivots << " " << mid.message;
        return fail(ModalStatus::SturmMismatch, failure.str());
      }
      if (k < k_max) {
        notes += " The mode count " + std::to_string(k_max - plan.count_low) +
                 " splits a repeated eigenvalue: " + std::to_string(k - plan.count_low) +
                 " modes reported.";
      }
      kept = k;
      message << kept - plan.count_low << " lowest modes";
      if (plan.band_counted) message << " (of " << n_band - plan.count_low << " in the band)";
      message << ", certified by the Sturm count " << mid.negative_pivots << " at "
              << frequency_hz(midpoint) << " Hz";
    } else {
      CARBODY_ASSERT(count_lower == n_band);
      add_certificate_point(result, "band top", omega2_max, n_band);
      message << kept - plan.count_low << " modes below " << plan.f_high_hz()
              << " Hz, certified by the Sturm count " << n_band;
    }
    message << " (" << result.slices.size() << " slices, each certified by the Sturm counts at its"
            << " boundaries).";
    result.omega2 = found.omega2.head(kept);
    set_shift_invert_residuals(result, found, kept);
    found.modes.conservativeResize(n, kept);  // in place (column-major), no n × N copy
    result.modes = std::move(found.modes);
    found = EigenPairs{};
    mass_normalise(M, result.modes);
    compute_modal_residuals(K, M, result);
    result.status = ModalStatus::Converged;
    return finish_result(std::move(result), message, notes, log);
  }
};

}  // namespace

ModalResult solve_sliced(const SparseMatrix& K, const SparseMatrix& M, const ModalOptions& options,
                         const ProgressLog& log, const BandPlan& plan, std::string notes,
                         ModalResult result) {
  SlicedSolve solve(K, M, options, log, plan, std::move(notes), std::move(result));
  int count_lower = 0;
  if (auto failed = solve.solve_slices(count_lower)) return std::move(*failed);
  solve.cholmod.release();
  solve.mumps.release();
  solve.result.n_operator_applications = static_cast<int>(solve.solves());
  solve.result.eigensolver = eigensolver_name(options);
  return solve.certified(count_lower);
}

}  // namespace carbody::modal_detail
