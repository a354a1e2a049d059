// dem-pack: makes the paper's adhesive packings by deposition (options -> pack_dem ->
// report). All behaviour lives in src/dem; this file parses options, prints the derived
// parameters and maps exceptions to the documented exit codes.
#include <boost/program_options.hpp>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json.h"
#include "core/progress.h"
#include "core/tool_options.h"
#include "core/version.h"
#include "dem/config.h"
#include "dem/contact_model.h"
#include "dem/deposition.h"
#include "dem/equilibrium.h"
#include "dem/lammps_emit.h"
#include "io/snapshot_io.h"

namespace po = boost::program_options;
using namespace pack;
using namespace pack::dem;

namespace {

void print_summary(const DemConfig& c, const Derived& d, bool verbose) {
  std::fprintf(stderr, "dem-pack: N = %lld, r_p = %g m, rho_p = %g kg/m^3, U0 = %g m/s, "
               "H = %g r_p above the pile, L = %g r_p\n", static_cast<long long>(c.n), d.r_p,
               c.rho_p, c.u0, c.height_radii, c.side_radii);
  std::fprintf(stderr, "dem-pack: real material: E = %g Pa, nu = %g, w = %g J/m^2, Ad = %g, "
               "mu_f = %g, e = %g, xi_crit = %g m (theta_crit %g)\n", d.youngs_modulus, c.poisson,
               d.work_adhesion, d.ad, c.mu_f, c.restitution, d.xi_crit_pair,
               d.xi_crit_pair / (0.5 * d.r_p));
  std::fprintf(stderr, "dem-pack: simulated contact (stiffness reduction f = %g, scaling %s): "
               "E = %g Pa, w = %g J/m^2; a0/r_p = %.4g (real %.4g), delta_C/r_p = %.3g, "
               "F_C/(m g) = %.3g (real %.3g)\n", d.stiffness_reduction, c.scaling.c_str(),
               d.youngs_modulus_sim, d.work_adhesion_sim, d.a0_radii, d.a0_radii_real,
               d.delta_c_radii, d.pulloff_over_weight_sim, d.pulloff_over_weight);
  if (d.resting_age > 0)
    std::fprintf(stderr, "dem-pack: contacts older than %g s (twice the collision time) resist "
                 "as the real material (sliding, rolling, twisting), g = %g m/s^2\n",
                 d.resting_age, d.gravity_sim);
  std::fprintf(stderr, "dem-pack: dt = %g s = %.4g t_R (t_R = %g s, Hertz t_c = %g s = %.1f dt, "
               "omega dt = %.3g), injection every %g s, stall time %g s\n", d.dt,
               d.dt / d.rayleigh_time, d.rayleigh_time, d.hertz_time, d.hertz_time / d.dt,
               d.stiffest_omega_dt, d.interval, d.stall_time);
  if (d.dt_rule == "impacts")
    std::fprintf(stderr, "dem-pack: time-step rule: collisions at this dt differ from converged "
                 "ones by at most %.3g (restitution, tangential ratio, spin; src/dem/README.md)\n",
                 d.dt_error);
  else
    std::fprintf(stderr, "dem-pack: time step from %s\n", d.dt_rule.c_str());
  for (const auto& n : d.notes) std::fprintf(stderr, "dem-pack: %s\n", n.c_str());
  for (const auto& w : d.warnings) std::fprintf(stderr, "dem-pack: warning: %s\n", w.c_str());
  if (verbose)
    for (const auto& line : registry_description())
      std::fprintf(stderr, "dem-pack: registry: %s\n", line.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description general("General");
  general.add_options()
      ("help,h", "this help")
      ("version", "program and library versions")
      ("config", po::value<std::string>(), "key = value file with any of the model options below "
       "(command-line options override it)")
      ("out,o", po::value<std::string>(), "final snapshot as H5MD (positions, radii, velocities, "
       "angular velocities, contacts, every parameter as metadata)")
      ("dump", po::value<std::string>(), "also write the final state as a LAMMPS text dump")
      ("contact-file", po::value<std::string>(), "also write the contact list as a LAMMPS "
       "pair/local-like file (floor contacts have id2 = 0)")
      ("json", po::value<std::string>(), "summary of the run as JSON to this file ('-' = stdout): "
       "stop reason, steps, simulated and wall time, insertions, contacts and every parameter "
       "(real and simulated) as stored in the snapshot's metadata")
      ("frames", po::value<std::string>(), "directory for LAMMPS dump frames (frame_<step>.dump)")
      ("frame-every", po::value<long long>()->default_value(0), "steps between frames (0: none)")
      ("checkpoint", po::value<std::string>(), "checkpoint file, rewritten atomically")
      ("checkpoint-every", po::value<long long>()->default_value(0),
       "steps between checkpoints (0: only at the end)")
      ("resume", po::value<std::string>(), "continue a run from its checkpoint (bit-identical); every "
                                           "input must match but --rest-speed, --rest-energy, --rest-window "
                                           "and the limits: a packing at rest continues under a stricter "
                                           "stop rule")
      ("emit-lammps", po::value<std::string>(), "after the run, write DIR/in.deposit: the LAMMPS "
       "input that replays it (same simulated contact, a DMT floor, exactly this run's "
       "injections, our stop rule as a fix halt) and DIR/README.txt with every difference")
      ("equilibrium-diagram", po::value<std::string>(), "write the two-particle equilibrium "
       "diagram (the paper's fig. 4: data + gnuplot script) to DIR and exit")
      ("dry-run", "print the derived parameters and checks, then exit")
      ("force", "overwrite existing output files")
      ("quiet,q", "no summary and no progress bar")
      ("verbose,v", "also list the contact-part registry");
  po::options_description model("Model and protocol (also valid as config-file keys)");
  for (const auto& k : config_keys()) {
    std::string help = k.help + " [" + (k.unit.empty() ? "" : k.unit + "; ") + "default " +
                       k.default_value + "]";
    model.add_options()(k.key.c_str(), po::value<std::string>(), help.c_str());
  }
  po::options_description all;
  all.add(general).add(model);
  po::variables_map vm;
  if (!parse_tool_options("dem-pack", argc, argv, all, po::positional_options_description(), vm))
    return kExitUsage;
  if (vm.count("help")) {
    std::cout << "Usage: dem-pack [options]\n"
                 "Deposits N adhesive frictional spheres (JKR + damping + sliding + rolling +\n"
                 "twisting, Marshall 2009) by the paper's protocol and writes the packing.\n"
                 "The real material is simulated with a reduced stiffness (src/dem/README.md).\n"
              << all
              << "\nContact parts (registry):\n";
    for (const auto& l : registry_description()) std::cout << "  " << l << "\n";
    std::cout << "\nExit codes: 0 at rest, 2 usage, 3 bad input/model, 4 missing input, 5 cannot "
                 "write, 6 numerical failure, 7 stopped before rest (step/time limit, stalled),\n"
                 "70 internal error.\n"
                 "\nExamples:\n"
                 "  dem-pack --ad 8 --mu-f 0.01 --seed 1 --out packing.h5\n"
                 "  dem-pack --ad 48 --mu-f 10 --checkpoint run.ck --checkpoint-every 200000 --out loose.h5\n"
                 "  dem-pack --ad 48 --mu-f 10 --resume run.ck --rest-speed 1e-6 --rest-energy 1e-12 --out strict.h5\n"
                 "                                          # the packing taken on to a stricter rest\n"
                 "  dem-pack --ad 8 --mu-f 0.1 --dry-run      # print the derived parameters only\n"
                 "  dem-pack --ad 8 --mu-f 0.1 --n 300 --dump ours.dump --emit-lammps lmp/\n"
                 "  (cd lmp && lmp -in in.deposit)          # LAMMPS replays it, stops at rest\n";
    return kExitOk;
  }
  if (vm.count("version")) {
    std::cout << "dem-pack " << PACK_VERSION << " (" << PACK_PROGRAM_NAME << "), Eigen "
              << EIGEN_WORLD_VERSION << "." << EIGEN_MAJOR_VERSION << "." << EIGEN_MINOR_VERSION
#ifdef _OPENMP
              << ", OpenMP " << _OPENMP
#endif
              << "\n";
    return kExitOk;
  }
  const bool quiet = vm.count("quiet") > 0, force = vm.count("force") > 0;
  try {
    DemConfig cfg;
    if (vm.count("config")) cfg.read_file(vm["config"].as<std::string>());
    for (const auto& k : config_keys())
      if (vm.count(k.key)) cfg.set(k.key, vm[k.key].as<std::string>(), "--" + k.key);

    if (vm.count("equilibrium-diagram")) {
      const std::string dir = vm["equilibrium-diagram"].as<std::string>();
      const auto files = write_equilibrium_diagram(dir, cfg, force);
      for (const auto& f : files) std::printf("%s\n", f.c_str());
      // The plot itself: gnuplot (gnuplot-nox, .ci/install-deps) if it is installed.
      const std::string cmd = "cd '" + dir + "' && gnuplot equilibrium.gp 2>/dev/null";
      if (std::system("command -v gnuplot >/dev/null 2>&1") == 0 && std::system(cmd.c_str()) == 0)
        std::printf("%s/equilibrium.png\n", dir.c_str());
      else if (!quiet)
        std::fprintf(stderr, "dem-pack: gnuplot not run; plot with: cd %s && gnuplot equilibrium.gp\n", dir.c_str());
      return kExitOk;
    }
    const Derived d = derive(cfg);
    if (!quiet) print_summary(cfg, d, vm.count("verbose") > 0);
    const std::string lammps_dir =
        vm.count("emit-lammps") ? vm["emit-lammps"].as<std::string>() : "";
    if (!lammps_dir.empty()) {
      // The input replays this run's injections (the plane rises with our pile): it needs
      // the whole run, which a dry run or a resumed one does not have.
      if (vm.count("dry-run") || vm.count("resume")) {
        std::fprintf(stderr, "dem-pack: --emit-lammps replays the injections of this run: it "
                     "cannot be combined with --%s\n", vm.count("dry-run") ? "dry-run" : "resume");
        return kExitUsage;
      }
      std::error_code ec;
      std::filesystem::create_directories(lammps_dir, ec);
      if (ec) throw OutputError(lammps_dir + ": cannot create directory (" + ec.message() + ")");
      for (const char* name : {"/in.deposit", "/README.txt"})
        check_writable(lammps_dir + name, force);
      lammps_coefficients(cfg, d);  // refuses a law LAMMPS cannot express, before the run
    }
    if (vm.count("dry-run")) return kExitOk;
    // Check every output before the (long) run starts: nothing is discovered at the end.
    for (const char* o : {"out", "dump", "contact-file", "json"})
      if (vm.count(o) && vm[o].as<std::string>() != "-") check_writable(vm[o].as<std::string>(), force);
    if (!vm.count("out") && !vm.count("dump") && lammps_dir.empty())
      std::fprintf(stderr, "dem-pack: warning: no --out or --dump given; only the summary is printed\n");
    const long long frame_every = vm["frame-every"].as<long long>();
    const long long ck_every = vm["checkpoint-every"].as<long long>();
    std::string frames;
    if (vm.count("frames")) {
      frames = vm["frames"].as<std::string>();
      std::filesystem::create_directories(frames);
    }

    Deposition run(cfg);
    if (vm.count("resume")) run.resume(vm["resume"].as<std::string>());
    if (!run.stop_rule_change().empty())
      std::fprintf(stderr, "dem-pack: resumed under a changed stop rule (%s): the run goes on until that rule holds\n",
                   run.stop_rule_change().c_str());
    const std::string ck = vm.count("checkpoint") ? vm["checkpoint"].as<std::string>() : "";
    Progress bar("dem-pack", static_cast<double>(cfg.n), !quiet);
    const auto t0 = std::chrono::steady_clock::now();
    const std::int64_t step0 = run.engine().steps();
    double particle_steps = 0;
    while (run.status() == StopReason::Running) {
      std::int64_t chunk = cfg.check_every;
      const std::int64_t s = run.engine().steps();
      auto until = [&](long long every) {
        if (every > 0) chunk = std::min<std::int64_t>(chunk, every - s % every);
      };
      until(frame_every);
      until(ck_every);
      run.advance(chunk);
      particle_steps += static_cast<double>(chunk) * static_cast<double>(run.engine().size());
      const std::int64_t now = run.engine().steps();
      if (frame_every > 0 && now % frame_every == 0 && !frames.empty()) {
        char name[64];
        std::snprintf(name, sizeof name, "/frame_%012lld.dump", static_cast<long long>(now));
        io::write_lammps_dump(frames + name, run.snapshot(), {}, true);
      }
      if (!ck.empty() && ck_every > 0 && now % ck_every == 0) run.save_checkpoint(ck);
      const auto e = run.engine().energy();
      char extra[160];
      std::snprintf(extra, sizeof extra, "in %lld/%lld t=%.3gs vmax=%.2g frozen=%zu",
                    static_cast<long long>(run.inserted()), static_cast<long long>(cfg.n),
                    run.engine().time(), e.max_speed, run.engine().frozen_count());
      bar.update(static_cast<double>(run.inserted()) - (run.status() == StopReason::Running ? 0.5 : 0), extra);
    }
    bar.finish();
    if (!ck.empty()) run.save_checkpoint(ck);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Snapshot snap = run.snapshot();
    snap.set_meta("wall_seconds", secs);
    snap.set_meta("particle_steps_per_second", particle_steps / std::max(secs, 1e-9));
    if (vm.count("out")) io::write_h5md(vm["out"].as<std::string>(), snap, {}, force);
    if (vm.count("dump")) io::write_lammps_dump(vm["dump"].as<std::string>(), snap, {}, force);
    if (vm.count("contact-file")) io::write_lammps_contacts(vm["contact-file"].as<std::string>(), snap, force);
    if (!lammps_dir.empty()) {
      if (run.inserted() < cfg.n)
        std::fprintf(stderr, "dem-pack: only %lld of %lld spheres were injected: the LAMMPS input "
                     "is not written\n", static_cast<long long>(run.inserted()),
                     static_cast<long long>(cfg.n));
      else
        for (const auto& f : emit_lammps(lammps_dir, cfg, d, force, &run.insertions()))
          std::printf("%s\n", f.c_str());
    }
    std::size_t adhesive_tail = 0;
    for (const auto& c : snap.contacts) adhesive_tail += (c.flags & kContactAdhesiveTail) ? 1 : 0;
    const bool at_rest = run.status() == StopReason::AtRest;
    if (vm.count("json")) {
      Json doc;
      doc["tool"] = "dem-pack";
      doc["version"] = PACK_VERSION;
      doc["stop_reason"] = stop_reason_name(run.status());
      doc["at_rest"] = at_rest;
      doc["rest_rule"] = run.rest_rule();
      doc["exit_code"] = at_rest ? kExitOk : kExitIncomplete;
      doc["steps"] = run.engine().steps();
      doc["simulated_time"] = json_number(run.engine().time());
      doc["wall_seconds"] = json_number(secs);
      doc["inserted"] = run.inserted();
      doc["n"] = cfg.n;
      doc["deferred_insertions"] = run.deferred_insertions();
      doc["contacts"] = snap.contacts.size();
      doc["contacts_in_jkr_tail"] = adhesive_tail;
      Json params = Json::object();
      for (const auto& [key, value] : snap.metadata) {
        double v = 0;
        const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
        const bool number = r.ec == std::errc() && r.ptr == value.data() + value.size();
        params[key] = number ? json_number(v) : Json(value);
      }
      doc["parameters"] = params;
      write_json_file(vm["json"].as<std::string>(), doc, force);
    }
    if (!quiet || !at_rest) {
      std::fprintf(stderr, "dem-pack: stopped: %s%s after %lld steps (%.6g s simulated, %.1f s wall, "
                   "%.3g particle-steps/s), %lld/%lld inserted (%lld deferred), %zu contacts "
                   "(%zu in the JKR tail), a0/r_p = %.4g\n",
                   stop_reason_name(run.status()),
                   at_rest ? (std::string(" (") + run.rest_rule() + " rule)").c_str() : "",
                   static_cast<long long>(run.engine().steps()),
                   run.engine().time(), secs, particle_steps / std::max(secs, 1e-9),
                   static_cast<long long>(run.inserted()), static_cast<long long>(cfg.n),
                   static_cast<long long>(run.deferred_insertions()), snap.contacts.size(),
                   adhesive_tail, d.a0_radii);
      if (!at_rest)
        std::fprintf(stderr, "dem-pack: the packing is NOT at rest (%s): exit code 7\n",
                     stop_reason_name(run.status()));
      (void)step0;
    }
    for (const auto& w : d.warnings) std::fprintf(stderr, "dem-pack: warning (repeated): %s\n", w.c_str());
    // A packing not at rest is not the product asked for: its outputs are written (and
    // say 'stop_reason'), but the exit code tells scripts.
    return at_rest ? kExitOk : kExitIncomplete;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dem-pack: error: %s\n", e.what());
    return exit_code(e);
  }
}
