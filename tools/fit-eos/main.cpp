// fit-eos: fits the paper's laws (limit laws, EOS per Ad, k, g, P_> collapse) to packing
// results, predicts phi and Z with propagated errors, and plots (tools/fit-eos/README.md).
// Options -> pack::fits calls -> report. All behaviour lives in fits/ and src/theory/.
#include <ceres/version.h>

#include <boost/program_options.hpp>
#include <boost/version.hpp>
#include <cstdio>
#include <optional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.h"
#include "core/command_line.h"
#include "core/errors.h"
#include "core/format.h"
#include "core/tool_options.h"
#include "core/version.h"
#include "fits/driver.h"
#include "fits/plot.h"
#include "fits/report.h"
#include "fits/synthetic.h"
#include "io/csv.h"

namespace po = boost::program_options;
using namespace pack;

namespace {

constexpr const char* kUsage =
    "Usage: fit-eos RESULTS.csv [RESULTS.csv...] [options]\n\n"
    "Fits the laws of Liu et al. (Soft Matter 2017) to packing results: (1) the limit\n"
    "laws chi = chi0 + chi1 exp(-lambda Ad) of phi_max, phi_min, Z_min; (2) the EOS\n"
    "omega = C Z^-gamma per Ad; (3) k of f(mu) = k mu/sqrt(1+k^2 mu^2) from the least\n"
    "adhesive group (g = 0 assumed there); (4) g(mu_f, Ad) of Z = 6(1+f1)/(1+2f2+3g), by\n"
    "default with k fitted jointly (--k-protocol); (5) the collapse of P_>(omega_s) (with\n"
    "--omega-s-curves or --omega-s-table). One phi in every fit: phi = 1/(1+omega) with\n"
    "omega of the cells (--phi-definition). Every quantity is dimensionless (Ad, mu_f, phi, Z, omega, omega_s); only the optional input columns\n"
    "w (J/m^2), r_p (m), rho_p (kg/m^3), U0 (m/s) carry units. Input columns: Ad, mu_f,\n"
    "phi, Z required; phi_err, Z_err, omega, omega_err optional; other columns are ignored\n"
    "(the results CSV of voro-analyze is read as is). The fit summary goes to stdout (to\n"
    "stderr when predictions or --json - go to stdout), notes to stderr.\n\n"
    "Options";

constexpr const char* kEpilog =
    "\nExit codes: 0 ok, 2 usage (unknown option, malformed number), 3 bad data or\n"
    "inconsistent model, 4 missing input, 5 cannot write, 6 numerical, 7 bad rows were\n"
    "skipped (--skip-bad; every output is still written), 70 internal.\n\n"
    "Examples:\n"
    "  fit-eos results.csv --plot plots\n"
    "      every fit, the summary on stdout and the paper's figures in plots/\n"
    "  fit-eos sample_data/results_synthetic.csv --omega-s-curves \\\n"
    "      sample_data/results_pgt_synthetic.csv --json fits.json --parameters params.csv\n"
    "      fits including the P_>(omega_s) collapse, every result as JSON and CSV\n"
    "  fit-eos results.csv --predict 0.01,8 --grid-mu-f 1e-5:10:7 --grid-ad 0.96,48\n"
    "      predictions of Z, omega and phi with errors, as CSV on stdout\n";

/// Every option value as given on the command line.
struct Cli {
  std::vector<std::string> inputs, predict, omega_s_tables;
  std::string fits = "all", loss = "none", omega_s_curves, json, parameters, residuals,
              predictions, plot_dir, grid_mu_f, grid_ad, synthetic, synthetic_curves,
              k_protocol = "joint", phi_definition = "cells";
  double plateau_low = 1e-4, plateau_high = 1.0, loss_scale = 1.0, noise_phi = 0.003,
         noise_z = 0.05;
  int bootstrap = 0, threads = 1;
  unsigned long long seed = 12345;
  bool skip_bad = false, separate_k = false, no_render = false,
       force = false, quiet = false, verbose = false;
};

po::options_description make_options(Cli& c) {
  po::options_description opts(kUsage);
  // clang-format off
  opts.add_options()
    ("help,h", "print this help and exit")
    ("version", "print the version (and library versions) and exit")
    ("input", po::value(&c.inputs), "results CSV file(s) (positional); rows of all files are "
                                    "pooled")
    ("fits", po::value(&c.fits)->default_value(c.fits), "fits to run: all, or a comma list of "
                                    "limits, eos, k, g, collapse")
    ("skip-bad", po::bool_switch(&c.skip_bad), "drop bad rows (missing or non-numeric value, "
                 "phi outside (0,1), Z < 0, Ad < 0, mu_f < 0) instead of stopping; they are "
                 "counted, every output is written and the exit code is 7")
    ("plateau-low", po::value(&c.plateau_low)->default_value(c.plateau_low, "1e-4"),
     "upper limits phi_max, Z_max = mean over the points with mu_f <= this (dimensionless)")
    ("plateau-high", po::value(&c.plateau_high)->default_value(c.plateau_high),
     "lower limits phi_min, Z_min = mean over the points with mu_f >= this (dimensionless)")
    ("separate-k", po::bool_switch(&c.separate_k), "fit separate k1 (in f1) and k2 (in f2) "
                                                   "instead of one k")
    ("k-protocol", po::value(&c.k_protocol)->default_value(c.k_protocol),
     "how k and g are fitted: joint (k fitted with g on all points; no assumption on g at "
     "the least adhesive Ad) or two-step (the paper: k from the least adhesive group with "
     "g = 0 there, held in g; its uncertainty is carried into g and every prediction, but "
     "k is biased when g is not 0 at that Ad)")
    ("phi-definition", po::value(&c.phi_definition)->default_value(c.phi_definition),
     "the one phi of every fit: cells (phi = 1/(1+omega) with the input column omega, the "
     "cells' free volume, as the paper; points without omega use the column phi) or centre "
     "(the column phi, e.g. voro-analyze's centre count, with omega = 1/phi - 1)")
    ("loss", po::value(&c.loss)->default_value(c.loss), "robust loss on the weighted residuals: "
                                  "none, huber, cauchy, soft_l1")
    ("loss-scale", po::value(&c.loss_scale)->default_value(c.loss_scale),
     "weighted residual (in standard errors) where the robust loss sets in")
    ("bootstrap", po::value(&c.bootstrap)->default_value(0), "also estimate errors from N "
                                  "resampled refits (0 = off)")
    ("seed", po::value(&c.seed)->default_value(c.seed), "seed of the bootstrap and of "
                                                        "--write-synthetic(-curves)")
    ("omega-s-curves", po::value(&c.omega_s_curves), "CSV of P_>(omega_s) curves for the "
                     "collapse fit: columns Ad, mu_f, Z, omega_s, P_gt [, P_err]")
    ("omega-s-table", po::value(&c.omega_s_tables), "FILE,AD,MU_F,Z: one P_>(omega_s) curve "
                     "from the table voro-analyze --omega-s-table writes (columns omega_s, "
                     "P_greater [, P_greater_err]) at the given Ad, mu_f and Z (repeatable)")
    ("json", po::value(&c.json), "write every result (parameters, errors, covariance, "
                                 "residuals) as JSON to this file ('-' = stdout); "
                                 "unavailable values are null")
    ("parameters", po::value(&c.parameters), "write one row per fitted parameter as CSV to "
                                             "this file")
    ("residuals", po::value(&c.residuals), "write one row per fitted data point as CSV")
    ("predict", po::value(&c.predict), "MU_F,AD: print Z, omega, phi with 1-sigma errors "
                                       "propagated from the fit covariance (repeatable)")
    ("grid-mu-f", po::value(&c.grid_mu_f), "LO:HI:N prediction grid, N mu_f values "
                                           "log-spaced from LO to HI (> 0), for each --grid-ad")
    ("grid-ad", po::value(&c.grid_ad), "A1,A2,...: Ad values of the prediction grid")
    ("predictions", po::value(&c.predictions), "write predictions as CSV to this file "
                                               "instead of stdout")
    ("plot", po::value(&c.plot_dir), "write the figures (the paper's 1a-d, 2a-b and the "
                                     "P_>(omega_s) collapse) as gnuplot scripts + data, "
                                     "rendered to PNG and SVG, into this directory")
    ("no-render", po::bool_switch(&c.no_render), "with --plot: write scripts and data only, "
                                                 "do not run gnuplot")
    ("write-synthetic", po::value(&c.synthetic), "write a synthetic results CSV from the "
                        "built-in truth (sample_data/README.md) with --noise-phi/--noise-z "
                        "and --seed, then exit")
    ("write-synthetic-curves", po::value(&c.synthetic_curves), "write synthetic "
                        "P_>(omega_s) curves (Ad = 8, five mu_f, stated master curve, P noise "
                        "sd 0.005) for --omega-s-curves, then exit")
    ("noise-phi", po::value(&c.noise_phi)->default_value(c.noise_phi, "0.003"),
     "--write-synthetic: standard deviation of phi noise")
    ("noise-z", po::value(&c.noise_z)->default_value(c.noise_z, "0.05"),
     "--write-synthetic: standard deviation of Z noise")
    ("force", po::bool_switch(&c.force), "overwrite existing output files")
    ("quiet,q", po::bool_switch(&c.quiet), "no notes on stderr (errors are still printed)")
    ("verbose,v", po::bool_switch(&c.verbose), "also print every skipped row and the data "
                                               "summary on stderr")
    ("threads", po::value(&c.threads)->default_value(1), "accepted for uniformity; the fits "
                                  "run on one thread (results never depend on it)");
  // clang-format on
  return opts;
}

// "a,b" -> numbers; a malformed list is a UsageError naming the option.
std::vector<double> numbers(const std::string& text, char sep, const std::string& opt) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, sep)) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError(opt + ": expected numbers separated by '" + std::string(1, sep) +
                       "', found '" + text + "'");
    }
  }
  return v;
}

/// --write-synthetic-curves: sample P_> curves, q = 0.9, gamma = 1.3, y0 = 5, beta = 0.8 at
/// Ad = 8 (sample_data/README.md).
void write_synthetic_curves(const Cli& c, const std::string& command) {
  fits::SyntheticTruth truth;
  auto curves = fits::synthetic_distributions(truth, 8.0, {1e-4, 1e-2, 0.1, 1.0, 10.0}, 0.9, 1.3,
                                              5.0, 0.8, 30, 3.0, 0.005, c.seed);
  std::vector<std::vector<std::string>> rows;
  for (const auto& d : curves)
    for (std::size_t i = 0; i < d.omega_s.size(); ++i)
      rows.push_back({format_cell(d.ad), format_cell(d.mu_f), format_cell(d.z),
                      format_cell(d.omega_s[i]), format_cell(d.p_gt[i]), format_cell(d.p_err[i])});
  io::write_csv(c.synthetic_curves, {"Ad", "mu_f", "Z", "omega_s", "P_gt", "P_err"}, rows,
                {"SYNTHETIC P_>(omega_s) curves (not a simulation): fit-eos "
                 "--write-synthetic-curves, seed " + std::to_string(c.seed),
                 "truth P_> = q exp(-(omega_s Z^gamma / y0)^beta), q = 0.9, gamma = 1.3, "
                 "y0 = 5, beta = 0.8; Z from the counting formula of the synthetic truth; "
                 "noise sd 0.005",
                 "command: " + command},
                c.force);
  if (!c.quiet)
    std::cerr << "fit-eos: wrote " << rows.size() << " rows to " << c.synthetic_curves << "\n";
}

/// --write-synthetic: the stated truth of fits::SyntheticTruth on the grid of
/// sample_data/README.md.
void write_synthetic_rows(const Cli& c, const std::string& command) {
  fits::SyntheticTruth truth;
  const std::vector<double> ads{0.05, 0.96, 8.0, 48.0};
  const auto mus = fits::log_grid(1e-5, 10.0, 10);
  auto rows = fits::synthetic_rows(truth, ads, mus, c.noise_phi, c.noise_z, c.seed, 1);
  char info[512];
  std::snprintf(info, sizeof info,
                "SYNTHETIC data (not a simulation): fit-eos --write-synthetic, seed %llu; "
                "truth k1=k2=%g c1=%g a1=%g b1=%g a2=%g b2=%g; C(Ad)=%.6f+%g(1-exp(-Ad/%g)),"
                " gamma(Ad)=1+%g(1-exp(-Ad/%g)); noise sd phi %g, Z %g",
                c.seed, truth.friction.k1, truth.adhesion.c1, truth.adhesion.a1, truth.adhesion.b1,
                truth.adhesion.a2, truth.adhesion.b2, truth.c0, truth.dc, truth.ad_c, truth.dgamma,
                truth.ad_gamma, c.noise_phi, c.noise_z);
  fits::write_rows_csv(c.synthetic, rows,
                       {info, "command: " + command,
                        "columns: Ad, mu_f, phi, phi_err, Z, Z_err, omega (dimensionless)"},
                       c.force);
  if (!c.quiet) std::cerr << "fit-eos: wrote " << rows.size() << " rows to " << c.synthetic << "\n";
}

/// The fit settings from the command line; checks every value.
fits::DriverOptions driver_options(const Cli& c) {
  if (c.threads < 1) throw InputError("--threads: expected >= 1");
  if (c.bootstrap < 0) throw InputError("--bootstrap: expected >= 0");
  if (!(c.loss_scale > 0)) throw InputError("--loss-scale: expected > 0");
  fits::DriverOptions o;
  o.select = fits::parse_selection(c.fits);
  o.fit.loss = fits::parse_loss(c.loss, "--loss");
  o.fit.loss_scale = c.loss_scale;
  o.fit.bootstrap = c.bootstrap;
  o.fit.seed = c.seed;
  o.plateau = {c.plateau_low, c.plateau_high};
  o.separate_k = c.separate_k;
  o.k_protocol = fits::parse_k_protocol(c.k_protocol);
  return o;
}

/// The (mu_f, Ad) points of --predict and the --grid-mu-f x --grid-ad grid, parsed before
/// the (longer) fits so that typos fail fast.
std::vector<std::pair<double, double>> prediction_requests(const Cli& c) {
  std::vector<std::pair<double, double>> requests;
  for (const auto& p : c.predict) {
    auto v = numbers(p, ',', "--predict");
    if (v.size() != 2) throw UsageError("--predict: expected MU_F,AD, found '" + p + "'");
    requests.push_back({v[0], v[1]});
  }
  if (!c.grid_mu_f.empty() || !c.grid_ad.empty()) {
    if (c.grid_mu_f.empty() || c.grid_ad.empty())
      throw UsageError("--grid-mu-f and --grid-ad: give both");
    auto g = numbers(c.grid_mu_f, ':', "--grid-mu-f");
    if (g.size() != 3 || g[2] < 1 || g[2] != static_cast<int>(g[2]))
      throw UsageError("--grid-mu-f: expected LO:HI:N with N a positive integer, found '" +
                       c.grid_mu_f + "'");
    const auto mus = fits::log_grid(g[0], g[1], static_cast<int>(g[2]));
    for (double ad : numbers(c.grid_ad, ',', "--grid-ad"))
      for (double mu : mus) requests.push_back({mu, ad});
  }
  return requests;
}

/// The P_>(omega_s) curves of --omega-s-curves and every --omega-s-table FILE,AD,MU_F,Z.
std::vector<fits::Distribution> read_curves(const Cli& c) {
  std::vector<fits::Distribution> dists;
  if (!c.omega_s_curves.empty()) dists = fits::read_distributions(c.omega_s_curves);
  for (const auto& spec : c.omega_s_tables) {
    const auto comma = spec.find(',');
    if (comma == std::string::npos)
      throw UsageError("--omega-s-table: expected FILE,AD,MU_F,Z, found '" + spec + "'");
    auto v = numbers(spec.substr(comma + 1), ',', "--omega-s-table");
    if (v.size() != 3)
      throw UsageError("--omega-s-table: expected FILE,AD,MU_F,Z, found '" + spec + "'");
    const fits::CurveMeta meta{v[0], v[1], v[2]};
    for (auto& d : fits::read_distributions(spec.substr(0, comma), &meta)) dists.push_back(std::move(d));
  }
  return dists;
}

/// Predictions as CSV to --predictions or stdout, with notes on partial errors and
/// extrapolation.
void write_predictions(const Cli& c, const fits::FittedModel& model, const fits::FitReport& rep,
                       const fits::DriverOptions& o,
                       const std::vector<std::pair<double, double>>& requests,
                       const std::string& command) {
  std::vector<fits::FittedModel::Prediction> ps;
  for (const auto& [mu, ad] : requests) ps.push_back(model.predict(mu, ad));
  const auto cols = fits::prediction_columns();
  const auto rows = fits::prediction_rows(ps);
  if (!c.predictions.empty()) {
    io::write_csv(c.predictions, cols, rows,
                  {"fit-eos " + std::string(PACK_VERSION) + " predictions", "command: " + command,
                   "Z from the counting formula (--k-protocol " + fits::k_protocol_name(o.k_protocol) +
                       "), phi = 1/(1+omega), omega = C Z^-gamma with C, gamma interpolated "
                       "in ln(1+Ad); errors 1 sigma from the covariance",
                   "phi: " + rep.phi_definition},
                  c.force);
  } else {
    for (std::size_t k = 0; k < cols.size(); ++k) std::cout << (k ? "," : "") << cols[k];
    std::cout << "\n";
    for (const auto& r : rows) {
      for (std::size_t k = 0; k < r.size(); ++k) std::cout << (k ? "," : "") << r[k];
      std::cout << "\n";
    }
  }
  if (c.quiet) return;
  for (const auto& p : ps)
    if (p.errors_partial) {
      std::cerr << "fit-eos: note: the g (or k) fit has no covariance: prediction errors "
                   "are understated (column errors_partial = 1)\n";
      break;
    }
  for (const auto& p : ps)
    if (p.interpolated) {
      std::cerr << "fit-eos: note: some predictions lie between fitted Ad groups (C, gamma "
                   "interpolated in ln(1+Ad); omega_err and phi_err do not include that "
                   "interpolation; column interpolated = 1)\n";
      break;
    }
  for (const auto& p : ps)
    if (p.extrapolated) {
      std::cerr << "fit-eos: note: some predictions lie outside the fitted Ad range "
                   "(C, gamma held at the nearest group; column extrapolated = 1)\n";
      break;
    }
}

/// The fits and every output; returns the exit code (7 when rows were skipped).
int run(const Cli& c, const std::string& command) {
  const fits::DriverOptions o = driver_options(c);
  const auto requests = prediction_requests(c);
  for (const auto& path : {c.parameters, c.residuals, c.predictions})
    if (!path.empty()) check_writable(path, c.force);
  if (!c.json.empty() && c.json != "-") check_writable(c.json, c.force);

  fits::Dataset data =
      fits::read_results(c.inputs, c.skip_bad, fits::parse_phi_definition(c.phi_definition));
  if (!c.quiet && data.rows_skipped)
    std::cerr << "fit-eos: skipped " << data.rows_skipped << " bad row(s) of " << data.rows_read << "\n";
  if (c.verbose)
    for (const auto& m : data.messages) std::cerr << "fit-eos: " << m << "\n";
  const std::vector<fits::Distribution> dists = read_curves(c);
  if (o.select.collapse && dists.empty() && c.fits != "all")
    throw InputError("--fits collapse needs --omega-s-curves FILE or --omega-s-table FILE,AD,MU_F,Z");

  const fits::FitReport rep = fits::run_fits(data, dists, o);

  fits::RunInfo info;
  info.version = PACK_VERSION;
  info.command_line = command;
  info.inputs = c.inputs;
  if (!c.omega_s_curves.empty()) info.inputs.push_back(c.omega_s_curves);
  for (const auto& spec : c.omega_s_tables) info.inputs.push_back(spec);
  info.loss = fits::loss_name(o.fit.loss);
  if (!c.json.empty()) fits::write_json(c.json, info, data, rep, c.force);
  if (!c.parameters.empty()) fits::write_params_csv(c.parameters, info, rep, c.force);
  if (!c.residuals.empty()) fits::write_residuals_csv(c.residuals, info, rep, c.force);

  const bool stdout_taken = (!requests.empty() && c.predictions.empty()) || c.json == "-";
  (stdout_taken ? std::cerr : std::cout) << fits::summary(data, rep);

  std::optional<fits::FittedModel> model;
  if (!requests.empty() || !c.plot_dir.empty()) {
    try {
      model.emplace(rep);
    } catch (const ModelError& e) {
      if (!requests.empty()) throw;
      if (!c.quiet) std::cerr << "fit-eos: plots without model lines: " << e.what() << "\n";
    }
  }
  if (!requests.empty()) write_predictions(c, *model, rep, o, requests, command);
  if (!c.plot_dir.empty()) {
    auto files = fits::write_plots(c.plot_dir, data, rep, model ? &*model : nullptr, c.force, !c.no_render);
    if (!c.quiet) std::cerr << "fit-eos: wrote " << files.size() << " plot files to " << c.plot_dir << "\n";
  }
  const int warnings = rep.warning_count();
  if (!c.quiet && warnings) std::cerr << "fit-eos: " << warnings << " warning(s), listed in the summary\n";
  if (data.rows_skipped) {
    if (!c.quiet)
      std::cerr << "fit-eos: " << data.rows_skipped << " bad row(s) were skipped: exit code "
                << kExitIncomplete << "\n";
    return kExitIncomplete;
  }
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Cli c;
  po::options_description opts = make_options(c);
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  if (!parse_tool_options("fit-eos", argc, argv, opts, pos, vm)) return kExitUsage;
  if (vm.count("help")) {
    std::cout << opts << kEpilog;
    return kExitOk;
  }
  if (vm.count("version")) {
    std::printf("fit-eos %s (Ceres %s, Eigen %d.%d.%d, Boost %d.%d)\n", PACK_VERSION,
                CERES_VERSION_STRING, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION,
                BOOST_VERSION / 100000, BOOST_VERSION / 100 % 1000);
    return kExitOk;
  }
  try {
    const std::string command = command_line(argc, argv);
    if (!c.synthetic_curves.empty()) {
      write_synthetic_curves(c, command);
      return kExitOk;
    }
    if (!c.synthetic.empty()) {
      write_synthetic_rows(c, command);
      return kExitOk;
    }
    if (c.inputs.empty()) {
      std::cerr << "fit-eos: no input CSV given (see --help)\n";
      return kExitUsage;
    }
    return run(c, command);
  } catch (const std::exception& e) {
    std::cerr << "fit-eos: error: " << e.what() << "\n";
    return exit_code(e);
  }
}
