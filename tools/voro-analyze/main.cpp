// voro-analyze: radical Voronoi analysis of packing snapshots (README "voro-analyze").
// Options -> pack::analysis calls -> report. All behaviour lives in src/.
#include <CGAL/version.h>
#include <H5public.h>

#include <boost/program_options.hpp>
#include <boost/version.hpp>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/voro_analysis.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/version.h"
#include "io/snapshot_io.h"

namespace po = boost::program_options;
using namespace pack;

namespace {

std::string command_line(int argc, char** argv) {
  std::string s;
  for (int k = 0; k < argc; ++k) s += (k ? " " : "") + std::string(argv[k]);
  return s;
}

void print_version() {
  std::printf("voro-analyze %s (CGAL %s, HDF5 %d.%d.%d, Boost %d.%d, Eigen %d.%d.%d)\n", PACK_VERSION,
              CGAL_VERSION_STR, H5_VERS_MAJOR, H5_VERS_MINOR, H5_VERS_RELEASE, BOOST_VERSION / 100000,
              BOOST_VERSION / 100 % 1000, EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION);
}

}  // namespace

int main(int argc, char** argv) {
  po::options_description opts(
      "Usage: voro-analyze SNAPSHOT [SNAPSHOT...] [options]\n\n"
      "Radical (power) Voronoi analysis of packings. SNAPSHOT is a LAMMPS text dump\n"
      "(plain or gzip) or an H5MD file written by this toolkit; the format is detected\n"
      "from the file's first bytes. Lengths are in the snapshot's own unit (SI metres for\n"
      "dem-pack output). The summary goes to stdout, warnings and progress to stderr.\n\n"
      "Options");
  std::vector<std::string> inputs;
  std::string region, compute = "volumes", open = "clip", output, format, neighbours, summary;
  long frame = -1, timestep = 0;
  double bulk = -1;
  int threads = 1;
  // clang-format off
  opts.add_options()
    ("help,h", "print this help and exit")
    ("version", "print the version (and library versions) and exit")
    ("input", po::value(&inputs), "snapshot file(s) (positional)")
    ("frame", po::value(&frame), "frame index in multi-frame files: 0-based, negative counts "
                                 "from the end (default -1 = last)")
    ("timestep", po::value(&timestep), "select the frame with this timestep instead of --frame")
    ("all-frames", "analyse every frame of each file (one summary row per frame)")
    ("region", po::value(&region), "analysis region ZMIN:ZMAX of particle centres, in length "
                                   "units (either side may be empty = box bound)")
    ("bulk", po::value(&bulk), "bulk rule: exclude a layer of this many mean radii above the "
                               "floor and below the top surface (ignored with --region)")
    ("compute", po::value(&compute)->default_value("volumes"),
        "comma-separated quantities to compute: volumes (radical Voronoi cells: W, faces, "
        "phi_cells, omega), neighbours (per-face table, implies volumes); only these are computed")
    ("open", po::value(&open)->default_value("clip"),
        "cells unbounded along an open axis: clip (clip to the box, flagged 'clipped') or mark "
        "(volume +inf, flagged 'unbounded', left out of averages)")
    ("threads", po::value(&threads)->default_value(1), "worker threads (results are identical "
                                                       "for any count)")
    ("output,o", po::value(&output), "per-particle output file (id, type, x, y, z, radius, "
                                     "in_region, cell_volume [length^3], local_phi, omega, faces, "
                                     "cell_flags); format from the extension or --format")
    ("format", po::value(&format), "per-particle format: csv (pandas: comment='#'), h5 (H5MD, "
                                   "extra arrays beside the positions) or dump (LAMMPS text "
                                   "dump with extra columns, for OVITO)")
    ("neighbours", po::value(&neighbours), "per-face CSV: id_i, id_j (or wall_*), area "
                                           "[length^2], h_ij [length], outward normal")
    ("summary", po::value(&summary), "machine-readable summary, one row per frame: .json for "
                                     "JSON, else CSV")
    ("json", "print the summary as JSON on stdout instead of text")
    ("force", "overwrite existing output files")
    ("quiet,q", "no warnings on stderr (they still appear in --summary as n_warnings)");
  // clang-format on
  po::positional_options_description pos;
  pos.add("input", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(argc, argv).options(opts).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    std::fprintf(stderr, "voro-analyze: %s (see --help)\n", e.what());
    return kExitUsage;
  }
  if (vm.count("help")) {
    std::cout << opts << "\nExit codes: 0 ok, 2 usage, 3 bad input data, 4 missing input, "
                         "5 cannot write, 6 numerical failure, 70 internal error.\n";
    return kExitOk;
  }
  if (vm.count("version")) {
    print_version();
    return kExitOk;
  }
  if (inputs.empty()) {
    std::fprintf(stderr, "voro-analyze: no SNAPSHOT given (see --help)\n");
    return kExitUsage;
  }
  const bool quiet = vm.count("quiet") > 0, force = vm.count("force") > 0;
  try {
    analysis::AnalysisOptions ao;
    ao.what = analysis::parse_quantities(compute);
    ao.threads = threads;
    if (threads < 1) throw InputError("--threads: expected a positive integer, found " + std::to_string(threads));
    if (open == "clip") ao.open = voronoi::OpenBoundary::Clip;
    else if (open == "mark") ao.open = voronoi::OpenBoundary::Mark;
    else throw InputError("--open: expected clip or mark, found '" + open + "'");
    if (!region.empty()) parse_z_range(region, "--region", ao.region);
    if (vm.count("bulk")) ao.region.bulk_radii = bulk;
    io::FrameSelection sel;
    if (vm.count("all-frames")) sel.all = true;
    else if (vm.count("timestep")) sel.timestep = timestep;
    else sel.index = frame;
    if (!neighbours.empty() && !ao.what.volumes)
      throw InputError("--neighbours needs the tessellation: add volumes to --compute");
    // Check outputs before the long work, so a bad path fails in a second, not after it.
    for (const auto* p : {&output, &neighbours, &summary})
      if (!p->empty()) check_writable(*p, force);

    const std::vector<std::string> header = {
        "voro-analyze " + std::string(PACK_VERSION), "command: " + command_line(argc, argv),
        "lengths in the snapshot's unit (SI metres for dem-pack output)"};
    std::vector<std::vector<analysis::SummaryField>> rows;
    std::size_t n_frames = 0, n_warnings = 0;
    for (const auto& path : inputs) {
      std::vector<Snapshot> frames = io::read_snapshots(path, sel);
      for (std::size_t fi = 0; fi < frames.size(); ++fi) {
        const Snapshot& s = frames[fi];
        analysis::FrameResult r = analysis::analyze(s, ao);
        r.file = path;
        r.frame = static_cast<long>(fi);
        if (auto idx = s.metadata.find("frame_index"); idx != s.metadata.end()) r.frame = std::stol(idx->second);
        ++n_frames;
        n_warnings += r.warnings.size();
        if (!quiet)
          for (const auto& w : r.warnings) std::fprintf(stderr, "voro-analyze: warning: %s: %s\n", path.c_str(), w.c_str());
        if (!vm.count("json")) std::cout << analysis::summary_text(s, r) << (inputs.size() + frames.size() > 2 ? "\n" : "");
        rows.push_back(analysis::summary_fields(s, r));
        const bool single = inputs.size() == 1 && frames.size() == 1;
        if ((!output.empty() || !neighbours.empty()) && !single)
          throw InputError("--output/--neighbours write one frame: select a single frame of a single file");
        if (!output.empty()) analysis::write_per_particle(output, format, s, r, header, force);
        if (!neighbours.empty()) analysis::write_neighbours(neighbours, s, r, header, force);
      }
    }
    if (vm.count("json")) std::cout << analysis::summary_json(rows);
    if (!summary.empty()) analysis::write_summaries(summary, rows, header, force);
    if (!quiet && n_warnings)
      std::fprintf(stderr, "voro-analyze: %zu warning(s) over %zu frame(s)\n", n_warnings, n_frames);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "voro-analyze: error: %s\n", e.what());
    return exit_code(e);
  }
  return kExitOk;
}
