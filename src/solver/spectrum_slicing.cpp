// Spectrum slicing of the modal solver (spectrum_slicing.hpp, algorithm in modal_solver.cpp).
#include "spectrum_slicing.hpp"

#include <carbody/core/error.hpp>
#include <carbody/core/timing.hpp>
#include <carbody/solver/cholmod_shift_invert.hpp>
#include <carbody/solver/sturm_count.hpp>
#include <cmath>
#include <limits>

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

ModalResult solve_sliced(const SparseMatrix& K, const SparseMatrix& M, const ModalOptions& options,
                         const ProgressLog& log, const BandPlan& plan, std::string notes,
                         ModalResult result) {
  const Index n = K.rows();
  const double sigma0 = result.shift_omega2;
  const double omega2_max =
      plan.band_counted ? plan.omega2_high : std::numeric_limits<double>::infinity();
  const int n_band = plan.n_band;
  const bool capped = plan.gap;
  const Index wanted = plan.wanted;
  const double scale = std::abs(sigma0);
  const Index slice_size = slice_size_of(options);
  constexpr double kInfinity = std::numeric_limits<double>::infinity();

  CholmodShiftInvert cholmod(K, M);
  MumpsShiftInvert mumps(K, M);
  EigenPairs found;
  found.omega2.resize(0);
  found.modes.resize(n, 0);
  auto solves = [&] { return cholmod.n_solves() + mumps.n_solves(); };

  // Factorises at a slice shift (CHOLMOD for the first slice, MUMPS with inertia otherwise),
  // releasing the previous factor first.
  auto factorize_at = [&](bool first, double shift, SturmCountResult& count, std::string& error,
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
  };

  bool last_run_converged = true;
  bool saw_non_finite = false;
  // One Lanczos run with the current factor at `shift`; keeps the verified pairs above keep_above.
  auto run_slice = [&](bool first, double shift, double keep_above, double deflate_above, Index nev,
                       unsigned seed, ModalSlice& record) -> Index {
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
  };

  auto fail = [&](ModalStatus status, const std::string& message) {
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
  };

  bool first = true;
  double lower = sigma0;  // lower boundary of the current slice (σ₀ for the first)
  int count_lower = 0;    // ν(lower): σ₀ lies below every eigenvalue (K − σ₀M SPD)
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
    const double shift = record.shift_omega2;
    const double keep_above = first ? -kInfinity : lower;
    const double deflate_above = first ? -kInfinity : lower - 2.0 * width_max;
    const Index remaining = (capped ? wanted : Index{n_band}) - count_lower;
    const bool take_all = static_cast<double>(remaining) <= kSlicingThreshold * slice_size;
    const Index target = take_all ? remaining : slice_size;
    const Index margin = std::max(target / 4, Index{8});
    const Index guard = std::max(margin / 2, Index{3});
    auto seed = [&](int run) {
      return 20240u + 1000u * static_cast<unsigned>(slice) + static_cast<unsigned>(run);
    };

    // 2./3. Runs until the boundary can be placed: fmax reached, or enough modes above b_k.
    double upper = omega2_max;
    int count_upper = n_band;
    bool at_fmax = false;
    Index nev = target + margin;
    for (;;) {
      run_slice(first, shift, keep_above, deflate_above, nev, seed(record.n_runs), record);
      // The values above b_k (the modes are not needed to place the boundary).
      const Eigen::VectorXd fresh_omega2 =
          found.omega2.tail(found.size() - first_above(found, keep_above));
      const Index F = fresh_omega2.size();
      Index below_fmax = 0;
      while (below_fmax < F && fresh_omega2[below_fmax] <= omega2_max) ++below_fmax;
      if (F > below_fmax || below_fmax >= Index{n_band} - count_lower) {
        at_fmax = true;
        break;
      }
      // Widest relative gap a_j | a_{j+1} (j 1-based) with j in [target/2, min(target + margin/2,
      // F − guard)]; a gap must exceed kClusterRelativeGap (one repeated eigenvalue otherwise).
      const Index hi = std::min(target + margin / 2, F - guard);
      // The last slice of a capped band should reach mode `wanted`: no early boundary there.
      const Index lo = std::max(Index{1}, std::min(take_all ? target : target / 2, hi));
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
        break;
      }
      if (record.n_runs >= options.max_attempts) {
        std::ostringstream message;
        message << "slice " << slice + 1 << " above " << frequency_hz(std::max(lower, 0.0))
                << " Hz: only " << F << " modes converged above its lower boundary after "
                << record.n_runs << " run(s), no boundary for the next slice.";
        return fail(last_run_converged ? ModalStatus::SturmMismatch : ModalStatus::NotConverged,
                    message.str());
      }
      nev = 2 * nev;  // too few modes converged above b_k: a larger subspace
    }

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
    const Index expected = count_upper - count_lower;
    Index in_slice = count_in(found, keep_above, upper);
    log("slice ", slice + 1, " (", frequency_hz(std::max(lower, 0.0)), ", ", frequency_hz(upper),
        ") Hz: ", in_slice, " modes found, Sturm counts ", count_lower, " -> ", count_upper);

    // 5. Missing modes: re-run with the slice's own factor.
    bool upper_factor_lost = false;
    while (in_slice < expected && record.n_runs < options.max_attempts) {
      if (!at_fmax) {
        SturmCountResult unused;
        std::string error;
        double seconds = 0.0;
        if (!factorize_at(first, shift, unused, error, seconds))
          return fail(ModalStatus::FactorizationFailed, error);
        record.factorize_seconds += seconds;
        upper_factor_lost = true;
      }
      const Index missing = expected - in_slice;
      log("slice ", slice + 1, ": ", missing, " mode(s) missing, deflated re-run");
      const Index retry_margin = margin << (record.n_runs - 1);
      run_slice(first, shift, keep_above, deflate_above, missing + retry_margin,
                seed(record.n_runs), record);
      in_slice = count_in(found, keep_above, upper);
    }
    result.n_attempts = std::max(result.n_attempts, record.n_runs);
    if (in_slice != expected) {
      std::ostringstream message;
      message << "Sturm mismatch in slice " << slice + 1 << " ("
              << frequency_hz(std::max(lower, 0.0)) << ", " << frequency_hz(upper)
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
    record.upper_omega2 = upper;
    record.sturm_lower = count_lower;
    record.sturm_upper = count_upper;
    record.n_modes = static_cast<int>(expected);
    result.slices.push_back(record);
    width_max = std::max(width_max, upper - std::max(lower, 0.0));
    count_lower = count_upper;
    lower = upper;
    first = false;
    if (at_fmax || (capped && count_lower >= wanted)) break;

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
                    "MUMPS gave two different inertias at the same shift " + std::to_string(upper) +
                        " rad^2/s^2.");
      }
    }
  }
  cholmod.release();
  mumps.release();
  result.n_operator_applications = static_cast<int>(solves());
  result.eigensolver = eigensolver_name(options);

  // Certified: every mode below `lower` is in `found` (the slice counts add up to ν(lower)).
  Index kept = count_lower;
  result.sturm_count = n_band;
  result.sturm_shift_omega2 = omega2_max;
  std::ostringstream message;
  if (capped) {
    // As in the single-shift solver: back off below a repeated eigenvalue split by the cap, count
    // at the midpoint between mode k and k + 1.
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

}  // namespace carbody::modal_detail
