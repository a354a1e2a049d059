// Helpers shared by the fit models that need no Ceres: portable seeded random numbers,
// bootstrap resampling and input checks.
#pragma once
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fits/fit_result.h"

namespace pack::fits {

/// SplitMix64: a small portable generator, so seeded results (bootstrap, synthetic data)
/// are identical on every platform (std::normal_distribution is not).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  /// Uniform in [0, 1).
  double uniform();
  /// Standard normal (Box-Muller).
  double normal();
  /// Uniform integer in [0, n).
  std::size_t index(std::size_t n);

 private:
  std::uint64_t state_;
  bool have_spare_ = false;
  double spare_ = 0;
};

/// Bootstrap: refits `n` resamples of the points (indices drawn with replacement) through
/// `refit`, which returns a result for the subset; the spread of each parameter over the
/// converged refits (1.4826 x median absolute deviation, = standard deviation for normal
/// scatter, robust to a few wild refits) goes to Parameter::bootstrap_error. Adds a warning
/// when fewer than half the refits were usable.
void bootstrap(FitResult& r, std::size_t n_points, const FitOptions& options,
               const std::function<FitResult(const std::vector<std::size_t>&)>& refit);

/// Throws ModelError unless every value is finite (results never carry NaN).
void check_finite(const FitResult& r);

}  // namespace pack::fits
