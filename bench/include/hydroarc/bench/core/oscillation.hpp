#pragma once
// A limit cycle in a run: a sustained, narrow-band oscillation of the tracking error above
// what the sensors alone leave in it. μ, M and σ cannot tell a limit cycle (a bounded run that
// never settles) from a large transient; a run is not "fine" because it did not diverge.
//
// The test, on e(t) after the start transient, in windows of about one second:
//   - each window is detrended (the references' slow content and a drift removed), Hann
//     windowed and transformed (Eigen's FFT);
//   - the window *oscillates* when its largest line between the band's edges has an amplitude
//     above `min_amplitude_rad` and that line (± 2 bins, the Hann main lobe) holds at least
//     `min_peak_share` of the band's power: one frequency, not broadband noise;
//   - the run holds a limit cycle when at least `min_fraction` of its windows oscillate, and
//     at least three of them in a row (sustained, not one ringing after a start).
// The band, 5-250 Hz, holds the loop's own dynamics (a line must stand two bins inside its
// lower edge, so the lowest reported is about 7 Hz with the 1.024 s window): the valve, the oil column (54-90 Hz on
// the rig), the links' first mode (21-38 Hz). Below it lie the references (the sine's 1/6 Hz)
// and the error's bumps at each start and reversal, whose slow spectrum would otherwise read
// as a line; a stick-slip hunting at rest (a cycle of seconds) is not looked for here: it
// shows as the error at rest of claim 2.

#include <cstddef>
#include <span>
#include <vector>

namespace hydroarc {

struct OscillationSpec {
  double period_s = 1e-3;           ///< the samples' spacing
  double settle_s = 1.0;            ///< s skipped at the start (the start transient)
  double window_s = 1.024;          ///< one analysis window
  double min_frequency_Hz = 5.0;
  double max_frequency_Hz = 250.0;  ///< clipped to 0.45 / period_s
  double min_amplitude_rad = 2e-4;  ///< the runner sets 2 encoder counts: ±1 count of hunting is the sensor's
  double min_peak_share = 0.5;
  double min_fraction = 0.25;
};

struct Oscillation {
  bool limit_cycle = false;
  double frequency_Hz = 0;  ///< the oscillating windows' median line, the upper one of an even count (0: none oscillates)
  double amplitude_rad = 0; ///< the largest amplitude among the oscillating windows
  double fraction = 0;      ///< of the analysed windows that oscillate
};

Oscillation DetectOscillation(std::span<const double> e, const OscillationSpec& spec);

/// The same test as the samples of a run arrive, for a run that may stop as soon as its verdict
/// is certain (the tuning's failed plant: hydroarc/bench/core/runner.hpp's EarlyStop). Given the
/// run's length, the windows it will have are known; a limit cycle is *certain* once three in
/// a row oscillate and the oscillating ones reach `min_fraction` of all the run's windows,
/// whatever the later ones hold. Fed the whole run, Result() equals DetectOscillation's, bit
/// for bit (DetectOscillation is this tracker).
class OscillationTracker {
 public:
  /// `samples`: the run's length in samples (its windows follow from it and the spec).
  OscillationTracker(const OscillationSpec& spec, std::size_t samples);
  /// Analyses the windows that `e` (every sample so far, from the run's first) now completes.
  void Update(std::span<const double> e);
  /// A limit cycle is the verdict whatever the remaining windows hold.
  bool Certain() const;
  /// The verdict on the windows analysed so far, as if the run had as many windows as it will
  /// have (the run's whole verdict once every window is in).
  Oscillation Result() const;

 private:
  OscillationSpec spec_;
  std::size_t skip_ = 0, window_ = 0;   ///< samples
  std::size_t windows_ = 0;             ///< the run's windows in all
  std::size_t analysed_ = 0, longest_ = 0, in_a_row_ = 0;
  double amplitude_rad_ = 0;
  std::vector<double> frequencies_;     ///< of the oscillating windows
};

}  // namespace hydroarc
