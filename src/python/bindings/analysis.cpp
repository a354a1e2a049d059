// The voro-analyze pipeline as one call: region, tessellation, cell statistics, contacts,
// force balance and omega_s of one snapshot, with the tool's options as keyword arguments
// (same names, dashes as underscores) and its summary fields, per-particle columns and
// results row. The parts are reachable as objects whose arrays are views.
#include <cmath>

#include "common.h"
#include "options.h"
#include "analysis/height_profile.h"
#include "analysis/voro_analysis.h"
#include "core/json.h"
#include "core/tolerances.h"
#include "analysis/structure_report.h"

namespace pack::python {
namespace {

using analysis::FrameResult;

/// A summary field as a Python value: int or float for numbers (inf spelled "inf" in the
/// text becomes float inf), None for an absent number, str for text fields.
py::object field_value(const analysis::SummaryField& f) {
  if (!f.is_number) return py::str(f.text);
  if (f.text.empty()) return py::none();
  if (f.text.find_first_of(".eE") == std::string::npos && f.text.find("inf") == std::string::npos &&
      f.text.find("nan") == std::string::npos) {
    try {
      std::size_t used = 0;
      const long long v = std::stoll(f.text, &used);
      if (used == f.text.size()) return py::int_(v);
    } catch (const std::exception&) {
    }
  }
  return py::float_(std::stod(f.text));
}

struct Frame {
  std::shared_ptr<const Snapshot> snapshot;  // kept for summaries and columns
  FrameResult result;
  analysis::AnalysisOptions options;  // what it was computed with (the height profile's rules)
};

}  // namespace

void init_analysis(py::module_& m) {
  py::class_<Frame, std::shared_ptr<Frame>>(m, "FrameAnalysis",
                                            "Everything voro-analyze computes for one frame (from analyze()).")
      .def_property_readonly("snapshot", [](const Frame& f) { return std::const_pointer_cast<Snapshot>(f.snapshot); })
      .def_property_readonly("file", [](const Frame& f) { return f.result.file; })
      .def_property_readonly("frame", [](const Frame& f) { return f.result.frame; })
      .def_property_readonly("region", [](const Frame& f) { return f.result.region; })
      .def_property_readonly("phi", [](const Frame& f) { return f.result.phi_region; },
                             "sum of particle volumes in the region / region volume")
      .def_property_readonly("has_cells", [](const Frame& f) { return f.result.has_cells; })
      .def_property_readonly(
          "cells",
          [](Frame& f) -> voronoi::Tessellation* { return f.result.has_cells ? f.result.tessellation.get() : nullptr; },
          py::return_value_policy::reference_internal, "the Tessellation (None unless volumes were computed)")
      .def_property_readonly("tessellation_seconds", [](const Frame& f) { return f.result.tessellation_seconds; })
      .def_property_readonly("tessellation_z_hi", [](const Frame& f) { return f.result.tessellation_z_hi; })
      .def_property_readonly(
          "network",
          [](Frame& f) -> contacts::ContactNetwork* {
            return f.result.has_structure && f.result.structure.has_contacts ? &f.result.structure.network : nullptr;
          },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "coordination",
          [](Frame& f) -> py::object {
            if (!f.result.has_structure || !f.result.structure.has_contacts) return py::none();
            return py::cast(f.result.structure.z);
          })
      .def_property_readonly(
          "force_balance",
          [](Frame& f) -> py::object {
            if (!f.result.has_structure || !f.result.structure.has_force_balance) return py::none();
            return py::cast(f.result.structure.balance);
          })
      .def_property_readonly(
          "omega_s",
          [](Frame& f) -> voronoi::OmegaSDistribution* {
            return f.result.has_structure && f.result.structure.has_omega_s ? &f.result.structure.omega_s : nullptr;
          },
          py::return_value_policy::reference_internal)
      .def_property_readonly("warnings", [](const Frame& f) { return f.result.warnings; })
      .def_property_readonly(
          "summary",
          [](const Frame& f) {
            py::dict d;
            for (const auto& fld : analysis::summary_fields(*f.snapshot, f.result)) d[py::str(fld.name)] = field_value(fld);
            return d;
          },
          "the summary row as a dict (names as in voro-analyze's --summary/--json; README 'Summary')")
      .def("summary_json",
           [](const Frame& f) { return json_text(analysis::summary_json({analysis::summary_fields(*f.snapshot, f.result)})); },
           "the summary as the JSON text voro-analyze --json prints")
      .def("summary_text", [](const Frame& f) { return analysis::summary_text(*f.snapshot, f.result); })
      .def("per_particle",
           [](const Frame& f) {
             py::dict d;
             for (auto& c : analysis::per_particle_columns(*f.snapshot, f.result)) d[py::str(c.name)] = owned(std::move(c.values));
             return d;
           },
           "per-particle columns of voro-analyze -o (in_region, cell_volume, local_phi, omega, faces, cell_flags, Z, "
           "n_sliding, ...) as a dict of arrays")
      .def("results_row",
           [](const Frame& f) {
             const auto row = analysis::results_row(*f.snapshot, f.result);
             const auto& cols = structure::results_columns();
             py::dict d;
             for (std::size_t k = 0; k < cols.size() && k < row.size(); ++k) d[py::str(cols[k])] = row[k];
             return d;
           },
           "the row voro-analyze --results appends (values as the exact text written)")
      .def("height_profile",
           [](const Frame& f, double slab) {
             const auto slabs = analysis::height_profile(*f.snapshot, f.result, f.options, slab);
             py::dict d;
             auto column = [&](const char* name, auto get) {
               std::vector<double> v(slabs.size());
               for (std::size_t g = 0; g < slabs.size(); ++g) v[g] = static_cast<double>(get(slabs[g]));
               d[name] = owned(std::move(v));
             };
             using Slab = analysis::ProfileSlab;
             column("z_lo", [](const Slab& p) { return p.z_lo; });
             column("z_hi", [](const Slab& p) { return p.z_hi; });
             column("n", [](const Slab& p) { return p.n; });
             column("n_region", [](const Slab& p) { return p.n_region; });
             column("phi", [](const Slab& p) { return p.phi; });
             if (f.result.has_cells) {
               column("phi_cells", [](const Slab& p) { return p.cells.phi_cells; });
               column("omega", [](const Slab& p) { return p.cells.omega; });
             }
             if (f.result.has_structure && f.result.structure.has_contacts) {
               column("Z", [](const Slab& p) { return p.z.Z; });
               column("Z_err", [](const Slab& p) { return p.z.Z_err; });
               column("n_Z", [](const Slab& p) { return p.z.n_counted; });
             }
             if (f.result.has_order) {
               column("q6_mean", [](const Slab& p) { return p.order.q6_mean; });
               column("crystalline_fraction", [](const Slab& p) { return p.order.crystalline_fraction; });
             }
             return d;
           },
           py::arg("slab") = 2.0,
           "voro-analyze --profile as a dict of arrays, one entry per slab of `slab` mean radii of centre "
           "height (z_lo, z_hi, n, n_region, phi, and of the quantities computed phi_cells, omega, Z, Z_err, "
           "n_Z, q6_mean, crystalline_fraction); a slab without particles (n = 0) holds 0 for its means")
      .def("write_omega_s_table",
           [](const Frame& f, const std::string& path, bool overwrite) {
             if (!f.result.has_structure || !f.result.structure.has_omega_s)
               throw InputError("write_omega_s_table: omega_s was not computed (add it to compute)");
             structure::write_omega_s_table(path, f.result.structure.omega_s, {"adhesive_packing (Python)"}, overwrite);
           },
           py::arg("path"), py::arg("overwrite") = false, "the --omega-s-table CSV");

  m.def(
      "analyze",
      [](std::shared_ptr<Snapshot> s, const py::object& compute, const py::object& region, std::optional<double> bulk,
         const std::string& open, const py::object& top_wall, const std::string& contacts, double contact_tol,
         int rattlers, const std::string& thresholds, double threshold_tol, std::optional<double> mu_f,
         std::optional<double> w, std::optional<double> youngs_modulus, std::optional<double> poisson,
         std::optional<double> xi_crit, std::optional<double> theta_crit, const std::string& omega_s, const py::object& omega_grid,
         std::size_t omega_samples, const std::string& omega_directions, std::uint64_t seed, bool include_clipped,
         bool per_particle_moments, int threads, const std::string& file) {
        analysis::AnalysisOptions ao;
        // None keeps the tool's default list (forces only for snapshots with a contact list).
        if (!compute.is_none()) ao.what = analysis::parse_quantities(compute.cast<std::string>());
        ao.threads = checked_threads(threads);
        ao.open = parse_open(open);
        if (!region.is_none()) {
          if (py::isinstance<py::str>(region)) {
            parse_z_range(region.cast<std::string>(), "region", ao.region);
          } else {
            auto v = region.cast<std::vector<std::optional<double>>>();
            if (v.size() != 2) throw InputError("region: expected (z_min, z_max), either may be None");
            ao.region.z_min = v[0];
            ao.region.z_max = v[1];
          }
        }
        ao.region.bulk_radii = bulk;
        if (py::isinstance<py::str>(top_wall)) {
          if (top_wall.cast<std::string>() != "box") throw InputError("top_wall: expected a number of mean radii or 'box'");
          ao.top_wall_radii = -1;
        } else {
          ao.top_wall_radii = top_wall.cast<double>();
          if (!(ao.top_wall_radii >= 0) || !std::isfinite(ao.top_wall_radii))
            throw InputError("top_wall: expected a non-negative number of mean radii or 'box'");
        }
        auto& so = ao.structure;
        so.contact.source = parse_contact_source(contacts);
        so.contact.tol_radii = contact_tol;
        if (rattlers < 0) throw InputError("rattlers: expected 0 (keep all) or a positive contact count");
        so.rattlers.remove = rattlers > 0;
        so.rattlers.min_contacts = rattlers;
        so.balance.thresholds = parse_thresholds(thresholds);
        if (!(threshold_tol >= 0 && threshold_tol < 1)) throw InputError("threshold_tol: expected a number in [0, 1)");
        so.balance.threshold_tol = threshold_tol;
        set_limit_parameters(so.balance, mu_f, w, youngs_modulus, poisson, xi_crit, theta_crit);
        so.omega = omega_options(omega_s, omega_grid, omega_samples, omega_directions, seed, include_clipped,
                                 per_particle_moments, threads, "omega_s_");
        ao.keep_tessellation = true;  // FrameAnalysis.cells is the whole Tessellation
        auto f = std::make_shared<Frame>();
        f->snapshot = s;
        f->options = ao;
        {
          py::gil_scoped_release release;
          f->result = analysis::analyze(*s, ao);
        }
        f->result.file = file.empty() ? s->source : file;
        f->result.frame = static_cast<long>(s->frame_index);
        return f;
      },
      py::arg("snapshot"), py::kw_only(), py::arg("compute") = py::none(), py::arg("region") = py::none(),
      py::arg("bulk") = py::none(), py::arg("open") = "clip", py::arg("top_wall") = 4.0, py::arg("contacts") = "auto",
      py::arg("contact_tol") = tol::kDefaultContactTolRadii, py::arg("rattlers") = 0, py::arg("thresholds") = "auto",
      py::arg("threshold_tol") = 1e-3, py::arg("mu_f") = py::none(), py::arg("w") = py::none(),
      py::arg("youngs_modulus") = py::none(), py::arg("poisson") = py::none(), py::arg("xi_crit") = py::none(),
      py::arg("theta_crit") = py::none(), py::arg("omega_s_method") = "exact", py::arg("omega_s_grid") = py::none(),
      py::arg("omega_s_samples") = 1000, py::arg("omega_s_directions") = "fibonacci", py::arg("seed") = 1, py::arg("include_clipped") = false,
      py::arg("per_particle_moments") = false, py::arg("threads") = 1, py::arg("file") = "",
      "Runs voro-analyze's analysis of one snapshot; every keyword is the tool's option of the same name "
      "(dashes as underscores; README 'voro-analyze'): compute 'volumes,neighbours,contacts,forces,omega_s,order' "
      "or 'all' (None: the tool's default, volumes,contacts,forces with the force balance only for snapshots "
      "that have a contact list); region 'ZMIN:ZMAX' or (z_min, z_max); bulk K mean radii; top_wall K or "
      "'box'. "
      "file names the input in the summary (default: the snapshot's source). Same results as the tool on the "
      "same input.");
}

}  // namespace pack::python
