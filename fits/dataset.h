// Input of fit-eos: the results CSV of voro-analyze or any CSV with Ad, mu_f, phi, Z.
// Bad rows are errors with their line (or skipped and counted on request); repeated
// state points (Ad, mu_f) are averaged.
#pragma once
#include <string>
#include <vector>

namespace pack::fits {

/// One state point (after averaging repeats).
struct DataPoint {
  double ad = 0;         // adhesion parameter Ad (dimensionless)
  double mu_f = 0;       // friction coefficient (dimensionless)
  double phi = 0;        // volume fraction
  double z = 0;          // mean coordination number Z
  double omega = 0;      // reduced free volume (given, else 1/phi - 1)
  double phi_err = 0;    // standard error of phi (0 = unknown)
  double z_err = 0;      // standard error of Z (0 = unknown)
  double omega_err = 0;  // standard error of omega (0 = unknown)
  int n_rows = 1;        // input rows averaged into this point
  std::string where;     // "file:line" of the first row, for messages
};

struct Dataset {
  std::vector<DataPoint> points;  // sorted by (Ad, mu_f)
  int rows_read = 0;
  int rows_skipped = 0;               // bad rows dropped with --skip-bad
  int points_averaged = 0;            // points made from more than one row
  std::vector<std::string> messages;  // one per skipped row, and notes
};

/// Reads and validates rows. Accepted columns (exact names, others ignored): Ad, mu_f,
/// phi, Z required; phi_err, Z_err, omega, omega_err optional; without Ad, the columns
/// w (J/m^2), r_p (m), rho_p (kg/m^3), U0 (m/s) give Ad = w / (2 rho_p U0^2 R), R = r_p/2.
/// A bad row (empty or non-numeric value, phi outside (0,1), Z < 0, Ad < 0, mu_f < 0,
/// negative error) throws InputError naming file:line:column, unless skip_bad.
/// Throws MissingInputError for an unreadable file, InputError for missing columns
/// or when no row is left.
Dataset read_results(const std::vector<std::string>& paths, bool skip_bad);

/// Averages rows with equal (Ad, mu_f) (to tol::kSameStatePointRelative). The mean's error
/// is sqrt(sum sigma_i^2)/n when every row has an error, else the spread s/sqrt(n) for n >= 2
/// (0 = unknown for a single row without error); with both, the larger one.
Dataset aggregate(std::vector<DataPoint> rows);

/// Points of one Ad (indices into Dataset::points, sorted by mu_f).
struct AdGroup {
  double ad = 0;
  std::vector<std::size_t> index;
};
/// Groups points by Ad (same tolerance as aggregate), sorted by Ad.
std::vector<AdGroup> group_by_ad(const Dataset& data);

/// True when a and b are the same Ad or mu_f value within tol::kSameStatePointRelative.
bool same_value(double a, double b);

}  // namespace pack::fits
