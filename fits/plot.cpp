#include "fits/plot.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/format.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "fits/report.h"
#include "theory/eos.h"

namespace fs = std::filesystem;

namespace pack::fits {

namespace {

std::string num(double v) { return std::isfinite(v) ? format_exact(v) : "NaN"; }  // gnuplot: missing

std::string short_label(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string ad_label(double ad) {
  char b[32];
  std::snprintf(b, sizeof b, "Ad = %g", ad);
  return b;
}

struct Writer {
  std::string dir;
  bool overwrite;
  std::vector<std::string> written;
  void put(const std::string& name, const std::string& text) {
    AtomicFile f((fs::path(dir) / name).string(), overwrite);
    f.stream() << text;
    f.commit();
    written.push_back((fs::path(dir) / name).string());
  }
};

// Common head of every script: output name overridable with -e "out='...'", PNG then SVG.
std::string script_head(const std::string& name, const std::string& title) {
  std::ostringstream s;
  s << "# " << title << "\n# Written by fit-eos --plot; data files are beside this script.\n"
    << "# Render: gnuplot " << name << ".gp  (makes " << name << ".png and " << name << ".svg)\n"
    << "if (!exists(\"out\")) out = \"" << name << "\"\n"
    << "set terminal pngcairo size 900,600 enhanced\nset output out.'.png'\n"
    << "set key outside right\nset grid\n";
  return s.str();
}

std::string script_tail() {
  // PNG first (terminal set in the head, so the plot command draws into it), then the
  // same plot again as SVG.
  return "set terminal svg size 900,600 enhanced\nset output out.'.svg'\nreplot\n"
         "set output\n";
}

}  // namespace

std::vector<std::string> write_plots(const std::string& dir, const Dataset& data,
                                     const FitReport& rep, const FittedModel* model, bool overwrite,
                                     bool render) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir)) throw OutputError(dir + ": cannot create the plot directory");
  Writer w{dir, overwrite, {}};
  const auto groups = group_by_ad(data);

  // data.dat: one index block per Ad.
  std::ostringstream d;
  d << "# mu_f phi phi_err Z Z_err omega ; one block per Ad (gnuplot index i)\n";
  for (std::size_t g = 0; g < groups.size(); ++g) {
    d << "# block " << g << ": " << ad_label(groups[g].ad) << "\n";
    for (auto i : groups[g].index) {
      const auto& p = data.points[i];
      d << num(p.mu_f) << " " << num(p.phi) << " " << num(p.phi_err) << " " << num(p.z) << " "
        << num(p.z_err) << " " << num(p.omega) << "\n";
    }
    d << "\n\n";
  }
  w.put("data.dat", d.str());

  // model.dat: predicted phi(mu_f), Z(mu_f) per Ad.
  double mu_lo = 1e300, mu_hi = 0;
  for (const auto& p : data.points)
    if (p.mu_f > 0) {
      mu_lo = std::min(mu_lo, p.mu_f);
      mu_hi = std::max(mu_hi, p.mu_f);
    }
  const bool have_model = model != nullptr && mu_hi > 0;
  if (have_model) {
    std::ostringstream m;
    m << "# mu_f phi phi_err Z Z_err ; fitted counting formula + EOS, one block per Ad\n";
    for (const auto& g : groups) {
      m << "# " << ad_label(g.ad) << "\n";
      for (double mu : log_grid(mu_lo, mu_hi, 120)) {
        const auto p = model->predict(mu, g.ad);
        m << num(mu) << " " << num(p.phi) << " " << num(p.phi_err) << " " << num(p.z) << " "
          << num(p.z_err) << "\n";
      }
      m << "\n\n";
    }
    w.put("model.dat", m.str());
  }

  auto fig1 = [&](const std::string& name, const std::string& title, const std::string& ylabel,
                  int col, int ecol, int mcol) {
    std::ostringstream s;
    s << script_head(name, title) << "set logscale x\nset format x '10^{%L}'\n"
      << "set xlabel '{/Symbol m}_f'\nset ylabel '" << ylabel << "'\n";
    s << "plot ";
    for (std::size_t g = 0; g < groups.size(); ++g) {
      s << (g ? ", \\\n     " : "") << "'data.dat' index " << g << " using 1:" << col << ":" << ecol
        << " with yerrorbars pt 7 lc " << g + 1 << " title '" << ad_label(groups[g].ad) << "'";
      if (have_model)
        s << ", \\\n     'model.dat' index " << g << " using 1:" << mcol << " with lines lc "
          << g + 1 << " notitle";
    }
    s << "\n" << script_tail();
    w.put(name + ".gp", s.str());
  };
  fig1("fig1a_phi_mu", "phi against mu_f per Ad (paper's figure 1a)", "{/Symbol f}", 2, 3, 2);
  fig1("fig1b_z_mu", "Z against mu_f per Ad (paper's figure 1b)", "Z", 4, 5, 4);

  // Limits against Ad with the fitted laws (1c, 1d).
  if (!rep.plateaus.empty()) {
    std::ostringstream l;
    l << "# Ad phi_max phi_max_err phi_min phi_min_err Z_max Z_max_err Z_min Z_min_err\n";
    double ad_max = 0;
    for (const auto& p : rep.plateaus) {
      l << num(p.ad) << " " << num(p.phi_max) << " " << num(p.phi_max_err) << " " << num(p.phi_min)
        << " " << num(p.phi_min_err) << " " << num(p.z_max) << " " << num(p.z_max_err) << " "
        << num(p.z_min) << " " << num(p.z_min_err) << "\n";
      ad_max = std::max(ad_max, p.ad);
    }
    w.put("limits.dat", l.str());
    std::ostringstream lm;
    lm << "# Ad phi_max_law phi_min_law Z_min_law (chi0 + chi1 exp(-lambda Ad); NaN: no fit)\n";
    for (int i = 0; i <= 200; ++i) {
      const double ad = 1.1 * std::max(ad_max, 1e-3) * i / 200.0;
      lm << num(ad);
      for (const auto& r : rep.limits)
        lm << " "
           << (r.converged ? num(theory::limit_law_kernel(ad, r.value("chi0"), r.value("chi1"),
                                                          r.value("lambda")))
                           : "NaN");
      lm << "\n";
    }
    w.put("limits_model.dat", lm.str());
    std::ostringstream c;
    c << script_head("fig1c_phi_limits", "phi_max and phi_min against Ad (paper's figure 1c)")
      << "set xlabel 'Ad'\nset ylabel '{/Symbol f}'\n"
      << "plot 'limits.dat' using 1:2:3 with yerrorbars pt 7 lc 1 title '{/Symbol f}_{max}', \\\n"
      << "     'limits_model.dat' using 1:2 with lines lc 1 title 'fit', \\\n"
      << "     'limits.dat' using 1:4:5 with yerrorbars pt 5 lc 2 title '{/Symbol f}_{min}', \\\n"
      << "     'limits_model.dat' using 1:3 with lines lc 2 title 'fit'\n"
      << script_tail();
    w.put("fig1c_phi_limits.gp", c.str());
    std::ostringstream z;
    z << script_head("fig1d_z_limits", "Z_max and Z_min against Ad (paper's figure 1d)")
      << "set xlabel 'Ad'\nset ylabel 'Z'\n"
      << "plot 'limits.dat' using 1:6:7 with yerrorbars pt 7 lc 1 title 'Z_{max}', \\\n"
      << "     'limits.dat' using 1:8:9 with yerrorbars pt 5 lc 2 title 'Z_{min}', \\\n"
      << "     'limits_model.dat' using 1:4 with lines lc 2 title 'fit'\n"
      << script_tail();
    w.put("fig1d_z_limits.gp", z.str());
  }

  // Phase diagram and EOS lines (2a, 2b).
  std::ostringstream e;
  e << "# Z omega phi ; EOS omega = C Z^-gamma per Ad (block i = i-th usable EOS fit)\n";
  // One line per usable fit: its title and its Ad group's colour, so that it matches the
  // points when some Ad has no usable EOS fit (too few points).
  struct EosLine {
    std::string title;
    std::size_t colour;
  };
  std::vector<EosLine> eos_lines;
  for (const auto& r : rep.eos) {
    if (!r.usable) continue;
    const auto it = std::find_if(groups.begin(), groups.end(),
                                 [&](const AdGroup& g) { return same_value(g.ad, r.group_ad); });
    if (it == groups.end()) continue;  // a fit of an Ad the data do not hold: not drawn
    e << "# " << r.group << "\n";
    for (int i = 0; i <= 100; ++i) {
      const double z = 1.5 + 5.0 * i / 100.0;
      const double om = theory::omega_kernel(z, r.value("C"), r.value("gamma"));
      e << num(z) << " " << num(om) << " " << num(1.0 / (1.0 + om)) << "\n";
    }
    e << "\n\n";
    eos_lines.push_back({r.group, static_cast<std::size_t>(it - groups.begin()) + 1});
  }
  w.put("eos.dat", e.str());
  std::ostringstream sw;
  sw << "# Z omega phi ; Song-Wang-Makse line omega = 2 sqrt(3) / Z\n";
  for (int i = 0; i <= 100; ++i) {
    const double z = 1.5 + 5.0 * i / 100.0;
    sw << num(z) << " " << num(theory::omega_swm(z)) << " " << num(theory::phi_swm(z)) << "\n";
  }
  w.put("swm.dat", sw.str());
  double phi_acp = 0;
  for (const auto& r : rep.limits)
    if (r.fit == "limit/phi_max" && r.converged) phi_acp = r.value("chi0");
  std::ostringstream st;
  st << "# name Z phi ; limit states (ACP phi from the phi_max law at Ad -> inf)\n";
  for (const auto& s : theory::limit_states(phi_acp))
    if (s.phi > 0) st << s.name << " " << num(s.z) << " " << num(s.phi) << "\n";
  w.put("states.dat", st.str());
  auto fig2 = [&](const std::string& name, const std::string& title, bool loglog) {
    std::ostringstream s;
    s << script_head(name, title);
    if (loglog)
      s << "set logscale xy\nset xlabel 'Z'\nset ylabel '{/Symbol w}'\n";
    else
      s << "set xlabel 'Z'\nset ylabel '{/Symbol f}'\n";
    const int ycol = loglog ? 6 : 2;  // data.dat column
    const int ecol = loglog ? 2 : 3;  // eos.dat / swm.dat column
    s << "plot 'swm.dat' using 1:" << ecol
      << " with lines lw 2 lc rgb 'black' title 'Song et al. 2008'";
    for (std::size_t g = 0; g < groups.size(); ++g)
      s << ", \\\n     'data.dat' index " << g << " using 4:" << ycol << " with points pt 7 lc "
        << g + 1 << " title '" << ad_label(groups[g].ad) << "'";
    for (std::size_t i = 0; i < eos_lines.size(); ++i)
      s << ", \\\n     'eos.dat' index " << i << " using 1:" << ecol << " with lines dt 2 lc "
        << eos_lines[i].colour << " title 'EOS " << eos_lines[i].title << "'";
    if (!loglog)
      s << ", \\\n     'states.dat' using 2:3:1 with labels point pt 4 ps 2 offset 1.5,0.8 "
           "notitle";
    s << "\n" << script_tail();
    w.put(name + ".gp", s.str());
  };
  fig2("fig2a_phase", "phase diagram phi against Z with EOS lines and limits (paper's figure 2a)",
       false);
  fig2("fig2b_omega_z", "omega against Z, log-log (paper's figure 2b)", true);

  // Collapse of P_>(omega_s) (paper, text above Eq. EOS): the curves of one Ad against
  // omega_s Z^gamma fall on the fitted master curve q exp(-(y / y0)^beta).
  for (std::size_t c = 0; c < rep.collapse.size(); ++c) {
    const FitResult& r = rep.collapse[c];
    if (!r.usable || r.residuals.empty()) continue;
    const std::string tag = rep.collapse.size() == 1 ? "" : "_" + std::to_string(c);
    std::vector<double> zs;  // one block per curve, in order of first appearance
    for (const auto& q : r.residuals)
      if (std::find(zs.begin(), zs.end(), q.x2) == zs.end()) zs.push_back(q.x2);
    std::ostringstream cd;
    cd << "# omega_s*Z^gamma P_gt P_err ; " << r.group << ", one block per curve (Z)\n";
    double x_hi = 0;
    for (double z : zs) {
      cd << "# Z = " << num(z) << "\n";
      for (const auto& q : r.residuals)
        if (q.x2 == z) {
          cd << num(q.x) << " " << num(q.y) << " " << num(q.sigma) << "\n";
          x_hi = std::max(x_hi, q.x);
        }
      cd << "\n\n";
    }
    w.put("collapse" + tag + ".dat", cd.str());
    std::ostringstream cm;
    cm << "# omega_s*Z^gamma P_gt ; master curve q exp(-(y/y0)^beta)\n";
    const double q0 = r.value("q"), y0 = r.value("y0"), beta = r.value("beta");
    for (int i = 0; i <= 200; ++i) {
      const double y = x_hi * i / 200.0;
      cm << num(y) << " " << num(q0 * std::exp(-std::pow(y / y0, beta))) << "\n";
    }
    w.put("collapse" + tag + "_model.dat", cm.str());
    const std::string name = "fig3_collapse" + tag;
    std::ostringstream s;
    s << script_head(name, "collapse of P_>(omega_s) at " + r.group + " (paper's collapse)")
      << "set logscale y\nset xlabel '{/Symbol w}_s Z^{/Symbol g}'\n"
      << "set ylabel 'P_>({/Symbol w}_s)'\nset yrange [1e-3:1.2]\n"
      << "plot 'collapse" << tag << "_model.dat' using 1:2 with lines lw 2 lc rgb 'black' "
      << "title 'fit, " << r.group << "'";
    for (std::size_t k = 0; k < zs.size(); ++k)
      s << ", \\\n     'collapse" << tag << ".dat' index " << k
        << " using 1:2:3 with yerrorbars pt 7 ps 0.6 lc " << k + 1 << " title 'Z = "
        << short_label(zs[k]) << "'";
    s << "\n" << script_tail();
    w.put(name + ".gp", s.str());
  }

  if (!render) return w.written;
  std::vector<std::string> scripts;
  for (const auto& f : w.written)
    if (f.size() > 3 && f.compare(f.size() - 3, 3, ".gp") == 0) scripts.push_back(f);
  const std::string log = (fs::path(dir) / "gnuplot.log").string();
  for (const auto& sc : scripts) {
    const std::string base = fs::path(sc).stem().string();
    const std::string tmp = ".tmp." + base + "." + std::to_string(::getpid());
    for (const char* ext : {".png", ".svg"})
      check_writable((fs::path(dir) / (base + ext)).string(), overwrite);
    // Paths are quoted with single quotes; a quote inside dir is refused to keep it simple.
    if (dir.find('\'') != std::string::npos)
      throw OutputError(dir + ": plot directory names with a single quote are not supported");
    const std::string cmd = "cd '" + dir + "' && gnuplot -e \"out='" + tmp + "'\" '" + base +
                            ".gp' >> gnuplot.log 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0) {
      std::ifstream in(log);
      std::stringstream ss;
      ss << in.rdbuf();
      std::string text = ss.str();
      if (text.size() > 600) text = text.substr(text.size() - 600);
      const int code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
      throw OutputError(code == 127 ? "gnuplot not found: install gnuplot-nox (.ci/install-deps)"
                                    : sc + ": gnuplot failed (exit " + std::to_string(code) +
                                          "); log " + log + ":\n" + text);
    }
    for (const char* ext : {".png", ".svg"}) {
      const fs::path from = fs::path(dir) / (tmp + ext), to = fs::path(dir) / (base + ext);
      fs::rename(from, to, ec);
      if (ec) throw OutputError(to.string() + ": cannot rename gnuplot output: " + ec.message());
      w.written.push_back(to.string());
    }
  }
  return w.written;
}

}  // namespace pack::fits
