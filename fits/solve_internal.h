// Shared Ceres plumbing of the fit models. Included ONLY by fits/*.cpp (it pulls in
// Ceres): the public headers stay Ceres-free to keep compile times low.
#pragma once
#include <ceres/ceres.h>

#include <memory>
#include <string>
#include <vector>

#include "fits/fit_result.h"

namespace pack::fits::detail {

/// The loss of FitOptions, or nullptr for plain least squares. Owned by the caller.
std::unique_ptr<ceres::LossFunction> make_loss(const FitOptions& options);

/// Solver outcome of one parameter block.
struct SolveOutcome {
  bool converged = false;
  bool covariance_ok = false;
  Eigen::MatrixXd covariance;  // unscaled (J^T J)^-1 of the weighted residuals
  int iterations = 0;
  double final_cost = 0;  // Ceres cost (with the robust loss)
  std::string termination;
};

/// Sets bounds and fixed entries of the single parameter block x (size p), solves, and
/// computes the covariance. `fixed[i]` holds x[i] constant.
SolveOutcome solve_block(ceres::Problem& problem, double* x, int p,
                         const std::vector<Bound>& bounds, const std::vector<bool>& fixed,
                         const FitOptions& options, bool want_covariance = true);

/// Fills params, covariance (scaled by chi2_reduced for an unweighted fit), chi2,
/// usable flags of `r` from the solution x and `r.residuals` (which the caller filled
/// with model values at x). `report` lists the indices of x that are reported, in
/// order; `fixed` marks held parameters.
void finish(FitResult& r, const SolveOutcome& out, const std::vector<std::string>& names,
            const std::vector<double>& x, const std::vector<Bound>& bounds,
            const std::vector<bool>& fixed, const std::vector<int>& report);

}  // namespace pack::fits::detail
