// Synthetic data from the paper's laws with stated parameters and seeded Gaussian noise:
// used by the recovery tests, the benchmark and sample_data/ (labelled synthetic there).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "fits/dataset.h"
#include "fits/models.h"
#include "theory/counting.h"

namespace pack::fits {

/// The truth behind synthetic data. Z(mu_f, Ad) from the counting formula; omega from the
/// EOS with C(Ad) = c0 + dc (1 - exp(-Ad / ad_c)) and gamma(Ad) = 1 + dgamma
/// (1 - exp(-Ad / ad_gamma)) (a smooth stated choice: the paper gives C and gamma only
/// as figures), so C(0) = 2 sqrt 3 and gamma(0) = 1 by default.
struct SyntheticTruth {
  theory::FrictionParams friction{10.0, 10.0};
  theory::AdhesionParams adhesion{0.98, 0.1, 2.0, 10.0, 1.0};
  double c0 = 3.4641016151377545870548926830117;  // 2 sqrt 3
  double dc = 11.8;
  double ad_c = 10.0;
  double dgamma = 0.13;
  double ad_gamma = 8.0;
  double c(double ad) const;
  double gamma(double ad) const;
  double z(double mu_f, double ad) const;
  double phi(double mu_f, double ad) const;
};

/// One row per (Ad, mu_f, repeat): phi and Z from the truth plus N(0, phi_noise) and
/// N(0, z_noise) noise; phi_err, Z_err set to the noise levels (0: noise-free, no errors).
/// phi is clipped into (0, 1) and Z at 0 so that rows stay valid.
std::vector<DataPoint> synthetic_rows(const SyntheticTruth& t, const std::vector<double>& ads,
                                      const std::vector<double>& mus, double phi_noise,
                                      double z_noise, std::uint64_t seed, int repeats = 1);

/// Distributions P_> = q exp(-(omega_s Z^gamma / y0)^beta) on n_grid omega_s values in
/// (0, omega_max], one per mu_f at one Ad with Z from the truth, plus N(0, noise)
/// (P_err = noise).
std::vector<Distribution> synthetic_distributions(const SyntheticTruth& t, double ad,
                                                  const std::vector<double>& mus, double q,
                                                  double gamma, double y0, double beta, int n_grid,
                                                  double omega_max, double noise,
                                                  std::uint64_t seed);

/// Writes rows as a results CSV (columns Ad, mu_f, phi, phi_err, Z, Z_err, omega) with
/// the given '#' comments, atomically. Throws OutputError.
void write_rows_csv(const std::string& path, const std::vector<DataPoint>& rows,
                    const std::vector<std::string>& comments, bool overwrite);

}  // namespace pack::fits
