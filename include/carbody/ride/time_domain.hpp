#pragma once
/// Time-domain run of the ride model on a generated track-irregularity sample.
///
/// Sample: η(t) = Σ_k √(2 G_η(f_k) Δf) cos(2π f_k t + φ_k), f_k = f_low + kΔf on the band of
/// ride_indices.hpp, random phases φ_k (fixed seed); wheelset j sees η(t − τ_j), η̇ analytic.
/// Integration: Newmark average acceleration (γ = 1/2, β = 1/4, unconditionally stable, no
/// amplitude error; period error ≈ (ω Δt)²/12). The r.m.s. of the floor acceleration is taken over
/// whole periods 1/Δf after a transient of `transient` seconds, so that it equals the line sum Σ
/// ω_k⁴ |o H e|² G Δf up to the integrator's error (the "same r.m.s." check).
#include <carbody/ride/ride_model.hpp>
#include <string>

namespace carbody::ride {

struct TimeDomainSettings {
  double speed_kmh = 160.0;
  double frequency_step = 0.05;     ///< Δf [Hz] of the sample lines; period 1/Δf
  double time_step = 1.0 / 1000.0;  ///< [s]
  double transient = 10.0;          ///< discarded start [s]
  int periods = 1;                  ///< measured periods of 1/Δf
  unsigned seed = 12299;
};

struct TimeDomainResult {
  double rms_time = 0.0;    ///< from the integrated history [m/s²]
  double rms_lines = 0.0;   ///< the same lines in the frequency domain [m/s²]
  double sample_rms = 0.0;  ///< r.m.s. of the generated irregularity η at the lead wheelset [m]
  double sample_rms_lines = 0.0;  ///< its target √(Σ G Δf) [m]
};

/// Floor acceleration r.m.s. at x by time integration and by the frequency-domain line sum.
TimeDomainResult time_domain_run(const RideModel& model, const std::string& spectrum, double x,
                                 const TimeDomainSettings& settings);

}  // namespace carbody::ride
