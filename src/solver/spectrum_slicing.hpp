#pragma once
/// The band solved slice by slice when it holds many modes (modal_solver.hpp, "Many modes";
/// private to src/solver/).
#include <carbody/solver/modal_solver.hpp>
#include <string>

#include "band_plan.hpp"
#include "modal_pairs.hpp"

namespace carbody::modal_detail {

using Index = Eigen::Index;

/// Slicing is used when the modes wanted exceed this many slices (one slice of up to 1.5 S is one
/// shift, exactly the single-shift solver).
constexpr double kSlicingThreshold = 1.5;

Index slice_size_of(const ModalOptions& options);

/// The band solved slice by slice (modal_solver.hpp, "Many modes"). Called after the Sturm count
/// at fmax; `result` carries σ₀, ω²max and the count timings. Slice k:
///  1. operator: CHOLMOD LLᵀ at σ₀ (k = 0) or the MUMPS LDLᵀ at its lower boundary b_k (computed
///     at the end of slice k − 1, with the count ν(b_k));
///  2. one Lanczos run for S + margin modes (all remaining ones if ≤ 1.5 S), with the found modes
///     of the last two slice widths below deflated (closer modes below b_k would otherwise be
///     re-found: |θ| = 1/|ω² − b_k| is largest on both sides of the shift); pairs at or below b_k
///     are dropped (that region is already certified complete);
///  3. upper boundary: fmax when the run reached beyond it, else the midpoint of the widest
///     relative gap between found modes S/2 … S + margin/2 above b_k, at least `guard` modes below
///     the highest one found (Lanczos converges roughly outward from the shift, so the last
///     converged values may have unconverged neighbours);
///  4. MUMPS LDLᵀ at the upper boundary: ν(upper) certifies the slice (modes found in the slice
///     = ν(upper) − ν(b_k)) and is the next slice's operator;
///  5. missing modes: the slice's own shift is refactorised (one factor alive at a time) and
///     re-run with every found mode of the window deflated and a new start vector, up to
///     max_attempts runs; then the upper factor is recomputed for the next slice.
ModalResult solve_sliced(const SparseMatrix& K, const SparseMatrix& M, const ModalOptions& options,
                         const ProgressLog& log, const BandPlan& plan, std::string notes,
                         ModalResult result);

}  // namespace carbody::modal_detail
