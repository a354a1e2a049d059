#include "dem/engine.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <istream>
#include <numeric>
#include <ostream>

#include "core/errors.h"
#include "dem/contact_kernels.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pack::dem {

namespace k = kernel;

namespace {
void check_supported(const PairCoefficients& c);  // throws InternalError; after dispatch()
}  // namespace

Engine::Engine(const ContactModel& particle_model, const ContactModel& wall_model,
               const Material& particle, const Material& wall, const EngineSettings& s)
    : s_(s) {
  particle.validate("particle material");
  wall.validate("floor material");
  if (!(s.dt > 0) || !std::isfinite(s.dt))
    throw InputError("time step dt must be > 0 s, found " + format_exact(s.dt));
  if (s.periodic_xy && !(s.box_x > 0 && s.box_y > 0))
    throw InputError("box side must be > 0 m");
  if (!(particle.density > 0))
    throw InputError("particle density must be > 0 kg/m^3, found " + format_exact(particle.density));
  density_ = particle.density;
  if (s_.threads < 1) s_.threads = 1;
  pp_ = particle_model.resolve(particle, particle, s_.reduction);
  pw_ = particle_model.mix(wall_model).resolve(particle, wall, s_.reduction);
  // Unsupported part combinations throw here, never inside the parallel force region.
  check_supported(pp_);
  if (s_.floor) check_supported(pw_);
}

void Engine::set_external_force(std::size_t i, const Vec3& f) {
  if (fext_.size() < x_.size()) fext_.resize(x_.size(), Vec3::Zero());
  if (text_.size() < x_.size()) text_.resize(x_.size(), Vec3::Zero());
  fext_[i] = f;
  has_fext_ = true;
}

void Engine::set_external_torque(std::size_t i, const Vec3& t) {
  set_external_force(i, has_fext_ && i < fext_.size() ? fext_[i] : Vec3::Zero());
  text_[i] = t;
}

std::size_t Engine::add_particle(const Vec3& x, const Vec3& v, double radius, const Vec3& omega,
                                 bool fixed) {
  if (!(radius > 0) || !std::isfinite(radius))
    throw InputError("particle radius must be > 0 m, found " + format_exact(radius));
  if (!x.allFinite() || !v.allFinite() || !omega.allFinite())
    throw InputError("particle " + std::to_string(x_.size()) + ": non-finite position or velocity");
  const double cutoff_before = cutoff_extra_;
  r_max_ = std::max(r_max_, radius);
  skin_ = s_.skin > 0 ? s_.skin : 0.1 * r_max_;
  // The neighbour cutoff must cover the JKR pull-off distance of the largest pair
  // (src/README.md, "Contact models are sets of parts"; lammps PR #4685): delta_C grows
  // with R, so take R = r_max / 2.
  double dc = 0;
  if (pp_.adhesive) {
    const double rr = 0.5 * r_max_;
    dc = k::jkr_pulloff_distance(k::jkr_zero_load_radius(rr, pp_.work_adhesion, pp_.e_eff), rr);
  }
  cutoff_extra_ = dc + skin_;
  if (s_.periodic_xy && (s_.box_x < 2 * (2 * r_max_ + cutoff_extra_) ||
                         s_.box_y < 2 * (2 * r_max_ + cutoff_extra_)))
    throw ModelError("periodic box side " + format_exact(std::min(s_.box_x, s_.box_y)) +
                     " m is below twice the neighbour cutoff " +
                     format_exact(2 * r_max_ + cutoff_extra_) + " m");
  Vec3 xw = x;
  if (s_.periodic_xy) {  // the minimum image assumes positions in [0, L)
    xw[0] -= s_.box_x * std::floor(xw[0] / s_.box_x);
    xw[1] -= s_.box_y * std::floor(xw[1] / s_.box_y);
  }
  x_.push_back(xw);
  v_.push_back(v);
  w_.push_back(omega);
  f_.push_back(Vec3::Zero());
  t_.push_back(Vec3::Zero());
  if (has_fext_) {
    fext_.push_back(Vec3::Zero());
    text_.push_back(Vec3::Zero());
  }
  r_.push_back(radius);
  // Fixed spheres: infinite mass (inverse 0).
  const double vol = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  m_.push_back(vol * density_);
  inv_m_.push_back(fixed ? 0.0 : 1.0 / m_.back());
  inv_i_.push_back(fixed ? 0.0 : 1.0 / (0.4 * m_.back() * radius * radius));  // I = 2/5 m r^2
  frozen_.push_back(0);
  wall_state_.emplace_back();
  wall_touching_.push_back(0);
  wall_out_.push_back({Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
  // A sphere injected far from all others joins the list with an empty row: injections
  // then cost no rebuild (one per injection was the largest part of a deposition's
  // rebuilds). A larger cutoff (a new largest radius) needs the full rebuild.
  const std::size_t last = x_.size() - 1;
  if (!rebuild_pending_ && row_start_.size() == last + 1 && x_ref_.size() == last &&
      cutoff_extra_ == cutoff_before && outside_every_cutoff(last)) {
    row_start_.push_back(row_start_.back());
    col_start_.push_back(col_start_.back());
    x_ref_.push_back(x_[last]);
    if (!pair_split_.empty()) pair_split_.back() = x_.size();  // an empty row: no work
  } else {
    rebuild_pending_ = true;
  }
  // The others' forces stay valid: recomputing them at the next step would advance their
  // contact history twice in one step. The newcomer is placed out of contact reach (the
  // caller's duty; the pair loop forms any contact at the next force evaluation), so its
  // first half kick is gravity alone.
  if (forces_valid_) f_.back() = m_.back() * s_.gravity;
  if (n_frozen_ > 0) update_live();
  return x_.size() - 1;
}

Vec3 Engine::min_image(const Vec3& d) const {
  if (!s_.periodic_xy) return d;
  // Positions are wrapped into [0, L), so |d| < L and one conditional shift is enough
  // (cheaper than a division and rounding per pair).
  Vec3 r = d;
  const double hx = 0.5 * s_.box_x, hy = 0.5 * s_.box_y;
  r[0] += r[0] > hx ? -s_.box_x : (r[0] < -hx ? s_.box_x : 0.0);
  r[1] += r[1] > hy ? -s_.box_y : (r[1] < -hy ? s_.box_y : 0.0);
  return r;
}

bool Engine::needs_rebuild() const {
  if (rebuild_pending_) return true;
  // Half the skin: two particles approaching each other each move at most skin/2.
  const double lim2 = 0.25 * skin_ * skin_;
  const std::size_t n = x_.size();
  for (std::size_t i = 0; i < n; ++i)
    if ((x_[i] - x_ref_[i]).squaredNorm() > lim2) return true;
  return false;
}

namespace {
double seconds_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
// Cumulative shares of nt threads, each 1/nt: [0, 1/nt, ..., 1].
std::vector<double> equal_cuts(std::size_t nt) {
  std::vector<double> c(nt + 1);
  for (std::size_t t = 0; t <= nt; ++t) c[t] = static_cast<double>(t) / static_cast<double>(nt);
  return c;
}
// The calling thread's place in the enclosing parallel region (0 of 1 outside one).
int team_rank() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}
int team_size() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}
}  // namespace

bool Engine::outside_every_cutoff(std::size_t last) const {
  // Until the next rebuild every particle stays within skin/2 of its reference, so it moves
  // at most one skin from where it is now, and the newcomer at most skin/2 from its
  // insertion point: a pair further apart than the contact range plus 1.5 skins
  // (= r_i + r_j + cutoff_extra_ + skin/2) cannot touch before the list is rebuilt.
  const Vec3& xn = x_[last];
  for (std::size_t j = 0; j < last; ++j) {
    const double rc = r_[j] + r_[last] + cutoff_extra_ + 0.5 * skin_;
    if (min_image(x_[j] - xn).squaredNorm() < rc * rc) return false;
  }
  return true;
}

void Engine::bin_particles() {
  const std::size_t n = x_.size();
  Grid& g = grid_;
  g.cell = 2 * r_max_ + cutoff_extra_;
  g.nx = s_.periodic_xy ? static_cast<int>(s_.box_x / g.cell) : 0;
  g.ny = s_.periodic_xy ? static_cast<int>(s_.box_y / g.cell) : 0;
  // Few particles or a box of fewer than 3 cells (the periodic stencil would visit a cell
  // twice): all pairs.
  g.all_pairs = !s_.periodic_xy || g.nx < 3 || g.ny < 3 || n < 64;
  if (g.all_pairs) return;
  double zmin = x_[0][2], zmax = x_[0][2];
  for (std::size_t i = 1; i < n; ++i) {
    zmin = std::min(zmin, x_[i][2]);
    zmax = std::max(zmax, x_[i][2]);
  }
  g.zmin = zmin;
  g.nz = std::max(1, static_cast<int>((zmax - zmin) / g.cell) + 1);
  g.cx = s_.box_x / g.nx;
  g.cy = s_.box_y / g.ny;
  auto wrapi = [](int a, int m) { return ((a % m) + m) % m; };
  cell_of_.resize(n);
  order_.resize(n);
  cell_start_.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int ix = wrapi(static_cast<int>(std::floor(x_[i][0] / g.cx)), g.nx);
    const int iy = wrapi(static_cast<int>(std::floor(x_[i][1] / g.cy)), g.ny);
    const int iz = std::clamp(static_cast<int>((x_[i][2] - zmin) / g.cell), 0, g.nz - 1);
    cell_of_[i] = static_cast<std::uint32_t>((iz * g.ny + iy) * g.nx + ix);
    ++cell_start_[cell_of_[i] + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  // Particles in increasing index within each cell.
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void Engine::neighbour_row(std::size_t i, std::vector<std::uint32_t>& row) const {
  const std::size_t n = x_.size();
  auto within = [&](std::size_t j) {
    const double rc = r_[i] + r_[j] + cutoff_extra_;
    return min_image(x_[j] - x_[i]).squaredNorm() < rc * rc;
  };
  const std::size_t first = row.size();
  if (grid_.all_pairs) {
    for (std::size_t j = i + 1; j < n; ++j)
      if (within(j)) row.push_back(static_cast<std::uint32_t>(j));
    return;
  }
  const Grid& g = grid_;
  const int c = static_cast<int>(cell_of_[i]);
  const int ix = c % g.nx, iy = (c / g.nx) % g.ny, iz = c / (g.nx * g.ny);
  // The periodic neighbours of the cell column (no modulo in the inner loops: integer
  // divisions were a large part of a rebuild).
  const int xs[3] = {ix == 0 ? g.nx - 1 : ix - 1, ix, ix == g.nx - 1 ? 0 : ix + 1};
  const int ys[3] = {iy == 0 ? g.ny - 1 : iy - 1, iy, iy == g.ny - 1 ? 0 : iy + 1};
  for (int z = std::max(0, iz - 1); z <= std::min(g.nz - 1, iz + 1); ++z) {
    for (int y : ys)
      for (int x : xs) {
        const int cc = (z * g.ny + y) * g.nx + x;
        for (std::uint32_t q = cell_start_[cc]; q < cell_start_[cc + 1]; ++q) {
          const std::uint32_t j = order_[q];
          if (j > i && within(j)) row.push_back(j);
        }
      }
  }
  // Sorted rows make the list (and so the summation order) independent of the grid.
  std::sort(row.begin() + static_cast<std::ptrdiff_t>(first), row.end());
}

void Engine::build_neighbours() {
  const std::size_t n = x_.size();
#pragma omp single
  {
    bin_particles();
    rows_.resize(std::max<std::size_t>(rows_.size(), static_cast<std::size_t>(team_size())));
    new_start_.assign(n + 1, 0);
  }  // implicit barrier: grid and work arrays ready
  // Each thread an equal block of rows, into its own buffer (building a row costs about the
  // same for every particle: its cells' scan and a sort).
  const std::size_t tid = static_cast<std::size_t>(team_rank());
  std::size_t i0, i1;
  particle_block(i0, i1);
  std::vector<std::uint32_t>& mine = rows_[tid];
  mine.clear();
  for (std::size_t i = i0; i < i1; ++i) {
    const std::size_t before = mine.size();
    neighbour_row(i, mine);
    new_start_[i + 1] = static_cast<std::uint32_t>(mine.size() - before);
  }
#pragma omp barrier
#pragma omp single
  {
    std::partial_sum(new_start_.begin(), new_start_.end(), new_start_.begin());
    // Sizes only: each thread writes every entry of its rows below (a serial fill of the
    // ~1 MB of states was the largest serial part of a rebuild).
    new_nbr_.resize(new_start_[n]);
    new_state_.resize(new_start_[n]);
    new_touching_.resize(new_start_[n]);
    out_.resize(new_start_[n]);
  }  // implicit barrier
  std::copy(mine.begin(), mine.end(), new_nbr_.begin() + new_start_[i0]);
  std::fill(new_state_.begin() + new_start_[i0], new_state_.begin() + new_start_[i1], PairState{});
  std::fill(new_touching_.begin() + new_start_[i0], new_touching_.begin() + new_start_[i1], 0);
  std::fill(out_.begin() + new_start_[i0], out_.begin() + new_start_[i1],
            PairOut{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()});
  // Carry the history of existing entries over (merge of sorted rows). Active contacts are
  // inside the cutoff, so none is lost.
  const std::size_t old_rows = row_start_.empty() ? 0 : row_start_.size() - 1;
  bool lost = false;
  for (std::size_t i = i0; i < std::min(i1, old_rows); ++i) {
    std::uint32_t a = row_start_[i], ae = row_start_[i + 1];
    std::uint32_t b = new_start_[i], be = new_start_[i + 1];
    while (a < ae && b < be) {
      if (nbr_[a] < new_nbr_[b]) {
        lost |= touching_[a] != 0;
        ++a;
      } else if (nbr_[a] > new_nbr_[b]) {
        ++b;
      } else {
        new_state_[b] = state_[a];
        new_touching_[b] = touching_[a];
        ++a;
        ++b;
      }
    }
    while (a < ae) lost |= touching_[a++] != 0;
  }
  if (lost) {
#pragma omp critical(pack_dem_lost_contact)
    lost_contact_ = true;
  }
#pragma omp barrier
#pragma omp single
  finish_rebuild();  // implicit barrier
}

void Engine::finish_rebuild() {
  const std::size_t n = x_.size();
  ++rebuilds_;
  row_start_.swap(new_start_);
  nbr_.swap(new_nbr_);
  state_.swap(new_state_);  // out_ was sized and zeroed with the rows
  touching_.swap(new_touching_);
  // Transposed index for the deterministic per-particle sums.
  col_start_.assign(n + 1, 0);
  for (std::uint32_t j : nbr_) ++col_start_[j + 1];
  std::partial_sum(col_start_.begin(), col_start_.end(), col_start_.begin());
  col_entry_.resize(nbr_.size());
  fill_.assign(col_start_.begin(), col_start_.end() - 1);
  for (std::uint32_t e = 0; e < nbr_.size(); ++e) col_entry_[fill_[nbr_[e]]++] = e;
  x_ref_ = x_;
  rebuild_pending_ = false;
  split_pair_rows();
  update_live();
}

void Engine::team_block(std::size_t& i0, std::size_t& i1) const {
  const std::size_t n = x_.size(), nt = static_cast<std::size_t>(team_size()),
                    t = static_cast<std::size_t>(team_rank());
  if (pair_split_.size() == nt + 1 && pair_split_.back() == n) {
    i0 = pair_split_[t];
    i1 = pair_split_[t + 1];
  } else {
    particle_block(i0, i1);
  }
}

void Engine::particle_block(std::size_t& i0, std::size_t& i1) const {
  share_block(x_.size(), particle_cut_, i0, i1);
}

void Engine::share_block(std::size_t n, const std::vector<double>& cut, std::size_t& k0,
                         std::size_t& k1) const {
  const std::size_t nt = static_cast<std::size_t>(team_size()), t = static_cast<std::size_t>(team_rank());
  if (cut.size() != nt + 1) return equal_block(n, k0, k1);
  auto at = [&](std::size_t q) {
    return q == nt ? n : static_cast<std::size_t>(std::llround(static_cast<double>(n) * cut[q]));
  };
  k0 = t == 0 ? 0 : at(t);
  k1 = at(t + 1);
}

void Engine::equal_block(std::size_t n, std::size_t& k0, std::size_t& k1) const {
  const std::size_t nt = static_cast<std::size_t>(team_size()), t = static_cast<std::size_t>(team_rank());
  k0 = n * t / nt;
  k1 = n * (t + 1) / nt;
}

void Engine::update_live() {
  live_.clear();
  live_rows_.clear();
  if (n_frozen_ == 0) return;
  const std::size_t n = x_.size(), rows = row_start_.empty() ? 0 : row_start_.size() - 1;
  for (std::size_t i = 0; i < n; ++i) {
    if (!frozen_[i]) {
      live_.push_back(static_cast<std::uint32_t>(i));
    } else {
      // Not integrated: no force sum (as the sums left it before they skipped it).
      f_[i].setZero();
      t_[i].setZero();
    }
    bool live = !frozen_[i];
    for (std::uint32_t e = i < rows ? row_start_[i] : 0; !live && i < rows && e < row_start_[i + 1]; ++e)
      live = !frozen_[nbr_[e]];
    if (live && i < rows) live_rows_.push_back(static_cast<std::uint32_t>(i));
  }
}

void Engine::split_pair_rows() {
  // Rows hold j > i, so the oldest particles' rows are the longest, and the oldest touch
  // the floor: equal numbers of rows per thread left one thread with most of the pairs
  // and every floor contact. Split the pair and floor loops (one phase, one barrier) by
  // their work instead, in units of a list entry's distance test (set from per-thread
  // timings of a deposition at Ad 48, mu_f 10, 550 spheres): an active contact 20 more
  // (the contact law), a floor contact 40, a row 2.
  const std::size_t n = row_start_.size() - 1;
  std::vector<double>& work = split_work_;
  work.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    double w = 2;
    for (std::uint32_t e = row_start_[i]; e < row_start_[i + 1]; ++e) w += touching_[e] ? 21 : 1;
    if (s_.floor && wall_touching_[i]) w += 40;
    work[i + 1] = work[i] + w;
  }
  place_pair_split();
}

void Engine::place_pair_split() {
  const std::vector<double>& work = split_work_;
  const std::size_t n = work.size() - 1, nt = static_cast<std::size_t>(std::max(1, s_.threads));
  pair_split_.assign(nt + 1, x_.size());  // rows past n joined empty (add_particle)
  pair_split_[0] = 0;
  std::size_t i = 0;
  for (std::size_t t = 1; t < nt; ++t) {
    const double share = pair_cut_.size() == nt + 1 ? pair_cut_[t] : static_cast<double>(t) / static_cast<double>(nt);
    const double target = work[n] * share;
    while (i < n && work[i] < target) ++i;
    pair_split_[t] = i;
  }
}

void Engine::prepare_team() {
  const std::size_t nt = static_cast<std::size_t>(s_.threads);
  step_barrier_.reset(s_.threads);
  phase_times_.assign(nt, PhaseTimes{});
  if (pair_cut_.size() != nt + 1 || particle_cut_.size() != nt + 1) {  // equal shares to start
    pair_cut_ = particle_cut_ = equal_cuts(nt);
    shares_fixed_ = false;  // fixed shares were for another thread count
    if (!split_work_.empty()) place_pair_split();
  }
}

void rebalance_shares(std::vector<double>& cut, const std::vector<double>& busy_seconds) {
  // A thread's speed is its share over its busy time; the new shares are proportional to
  // the speeds (equal times if the speeds hold), moved halfway there so that the noise of
  // one window cannot swing them.
  const std::size_t nt = busy_seconds.size();
  if (cut.size() != nt + 1 || nt < 2) return;
  std::vector<double> share(nt);
  double speeds = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    const double s = cut[t + 1] - cut[t], time = busy_seconds[t];
    if (!(time > 0) || !(s > 0) || !std::isfinite(time)) return;  // no measurement: keep them
    share[t] = s / time;
    speeds += share[t];
  }
  constexpr double kMinShare = 0.1;  // no thread below a tenth of an equal share
  double sum = 0;
  for (std::size_t t = 0; t < nt; ++t) {
    share[t] = std::max(0.5 * (cut[t + 1] - cut[t]) + 0.5 * share[t] / speeds,
                        kMinShare / static_cast<double>(nt));
    sum += share[t];
  }
  for (std::size_t t = 0; t < nt; ++t) cut[t + 1] = cut[t] + share[t] / sum;
  cut[nt] = 1.0;
}

void Engine::balance_shares() {
  // At ~370 ns between the two cores of a shared machine, equal particle blocks and the
  // work model's pair blocks left each thread waiting 4-9 us per step: the model does not
  // know which blocks read lines the other thread wrote (tools/dem-pack/README.md).
  std::vector<double> pair(phase_times_.size()), particles(phase_times_.size());
  for (std::size_t t = 0; t < phase_times_.size(); ++t) {
    pair[t] = phase_times_[t].pair;
    particles[t] = phase_times_[t].particles;
    phase_times_[t].pair = phase_times_[t].particles = 0;
  }
  if (!shares_fixed_) {
    rebalance_shares(pair_cut_, pair);
    rebalance_shares(particle_cut_, particles);
    if (!split_work_.empty()) place_pair_split();
  }
}

void Engine::fix_thread_shares(std::vector<double> pair_cut, std::vector<double> particle_cut) {
  auto valid = [&](const std::vector<double>& cut) {
    if (cut.empty()) return true;
    if (cut.size() != static_cast<std::size_t>(s_.threads) + 1 || cut.front() != 0 || cut.back() != 1)
      return false;
    for (std::size_t t = 0; t + 1 < cut.size(); ++t)
      if (!(cut[t + 1] > cut[t])) return false;
    return true;
  };
  if (!valid(pair_cut) || !valid(particle_cut))
    throw InputError("thread shares: threads + 1 increasing fractions from 0 to 1 expected");
  const std::size_t nt = static_cast<std::size_t>(s_.threads);
  pair_cut_ = pair_cut.empty() ? equal_cuts(nt) : std::move(pair_cut);
  particle_cut_ = particle_cut.empty() ? equal_cuts(nt) : std::move(particle_cut);
  shares_fixed_ = true;
  if (!split_work_.empty()) place_pair_split();
}

void Engine::form_contact(PairState& st, double ri, double rj, double inv_mi, double inv_mj,
                          const PairCoefficients& c) const {
  st = PairState{};
  st.r_eff = k::reduced_radius(ri, rj);
  const double inv = inv_mi + inv_mj;
  st.m_eff = inv > 0 ? 1.0 / inv : 0.0;  // two fixed spheres: no dynamics, no damping
  if (c.adhesive) {
    st.f_c = k::jkr_pulloff_force(st.r_eff, c.work_adhesion);
    st.a0 = k::jkr_zero_load_radius(st.r_eff, c.work_adhesion, c.e_eff);
    st.inv_dc6 = 1.0 / (k::kCbrt6 * k::jkr_pulloff_distance(st.a0, st.r_eff));
    if (c.damping)
      st.eta_jkr = k::damping_coefficient(c.damping_alpha, st.m_eff, k::normal_stiffness(c.e_eff, st.a0));
  }
  st.xi_crit = c.xi_crit_rolling > 0 ? c.xi_crit_rolling : c.theta_crit_rolling * st.r_eff;
}

namespace {

/// Rotates a stored spring into the plane normal to n, keeping its length (the frame of
/// the contact turns with the particles; Luding 2008).
inline void to_tangent_plane(Vec3& spring, const Vec3& n) {
  const double len2 = spring.squaredNorm();
  if (len2 == 0) return;
  spring -= spring.dot(n) * n;
  const double l2 = spring.squaredNorm();
  if (l2 > 0) spring *= std::sqrt(len2 / l2);
}

struct PairInput {
  Vec3 n;          // unit normal from i to j
  double delta;    // overlap (m)
  Vec3 v_rel;      // v_i - v_j + (l_i w_i + l_j w_j) x n
  Vec3 w_rel;      // w_i - w_j
  double l_i, l_j; // lever arms to the contact point (m)
};

/// The contact law of one pair, composed at compile time: parts switched off cost nothing.
/// Returns false if the contact broke (state reset). Writes the force on i and torques.
/// Everything it calls is inlined (flatten): GCC otherwise kept a 3-vector update as a
/// call, 7 % of a deposition; one thread is 9 % faster, with the same bits (no FMA).
template <bool kAdh, bool kDamp, bool kSlide, bool kRoll, bool kTwist>
[[gnu::flatten]] inline bool contact_law(const PairInput& in, const PairCoefficients& c, double dt, PairState& st,
                        Vec3& force_i, Vec3& torque_i, Vec3& torque_j) {
  double a, f_ne;
  double s = 0;  // sqrt(a/a0), the root the JKR inversion solves for (0 without adhesion)
  std::uint32_t flags = 0;
  if constexpr (kAdh) {
    // Hysteresis: formed at delta = 0 (caller), broken at delta = -delta_C (JKR; a
    // release_overlap_fraction below 1 breaks it earlier, to emulate LAMMPS 2021).
    // d = delta / (6^(1/3) delta_C), so delta = -delta_C is d 6^(1/3) = -1.
    const double d = in.delta * st.inv_dc6;
    if (d * k::kCbrt6 < -c.release_overlap_fraction) {
      st = PairState{};
      return false;
    }
    s = st.s > 0 ? k::jkr_root_newton_scaled(d, st.s) : k::jkr_root_scaled(d);
    st.s = s;
    a = st.a0 * s * s;
    f_ne = k::jkr_force_from_root(s, st.f_c);
    if (in.delta < 0) flags |= kContactAdhesiveTail;
  } else {
    if (in.delta <= 0) {
      st = PairState{};
      return false;
    }
    a = k::hertz_contact_radius(st.r_eff, in.delta);
    f_ne = k::hertz_force(a, st.r_eff, c.e_eff);
  }
  st.a = a;
  const double v_n = in.v_rel.dot(in.n);  // d(delta)/dt
  double eta = 0;
  // JKR: eta = alpha sqrt(m_eff 2 E* a0 s^2) = eta_jkr s, no root on the step's chain.
  if constexpr (kDamp)
    eta = kAdh ? st.eta_jkr * s : k::damping_coefficient(c.damping_alpha, st.m_eff, k::normal_stiffness(c.e_eff, a));
  const double f_n = f_ne + eta * v_n;  // repulsive positive
  force_i = -f_n * in.n;
  torque_i.setZero();
  torque_j.setZero();
  // Resistances: those of the simulated contact during the collision, those of the real
  // material once the contact rests (src/dem/README.md, "Reduced stiffness"): F_C of the
  // resistances moves from F_C,sim to F_C,real = F_C,sim f^(2/5), the twisting lever arm
  // from a to a f^(-1/5). `grow` is the step's change of the rolling stiffness.
  double f_c_res = st.f_c, a_res = a, grow = 1;
  const double age0 = st.age;
  st.age += dt;  // counted always: snapshots store it (the caps a contact had depend on it)
  if (c.resting_age > 0) {
    const double w0 = k::resting_resistance_weight(age0, c.resting_age);
    const double w1 = k::resting_resistance_weight(st.age, c.resting_age);
    f_c_res = st.f_c * (1 + (c.resting_force_factor - 1) * w1);
    a_res = a * (1 + (c.resting_radius_factor - 1) * w1);
    grow = (1 + (c.resting_force_factor - 1) * w1) / (1 + (c.resting_force_factor - 1) * w0);
  }
  double f_s_crit = 0, k_t = 0;
  if constexpr (kSlide) {
    const Vec3 v_t = in.v_rel - v_n * in.n;
    to_tangent_plane(st.xi_sliding, in.n);
    k_t = k::sliding_stiffness(c.g_eff, a);
    f_s_crit = k::sliding_limit(c.mu_sliding, f_ne, f_c_res);
    Vec3 f_s;
    if (k::spring_dashpot_slider(st.xi_sliding, v_t, k_t, eta, f_s_crit, dt, f_s))
      flags |= kContactSliding;
    force_i += f_s;
    const Vec3 nxf = in.n.cross(f_s);
    torque_i += in.l_i * nxf;
    torque_j += in.l_j * nxf;
  }
  if constexpr (kRoll) {
    // N (torque per m); zero without adhesion (s = 0): Hertz contacts do not resist rolling.
    const double k_r = k::rolling_stiffness_from_root(f_c_res, s);
    if (k_r > 0) {
      const Vec3 v_r = -st.r_eff * in.w_rel.cross(in.n);
      to_tangent_plane(st.xi_rolling, in.n);
      // A stiffer spring keeps the torque it carried (no energy is added as it stiffens).
      if (grow != 1) st.xi_rolling /= grow;
      const double k_lin = k_r / st.r_eff;  // as a force spring on xi (N/m)
      double eta_r = 0;
      if constexpr (kDamp) eta_r = c.damping_alpha * std::sqrt(st.m_eff * k_lin);
      Vec3 f_r;
      // The cap on the force spring: M_r,crit / R = k_lin xi_crit.
      if (k::spring_dashpot_slider(st.xi_rolling, v_r, k_lin, eta_r,
                                   k::rolling_limit(k_lin, st.xi_crit), dt, f_r))
        flags |= kContactRolling;
      // M_i = -R n x F_R = k_R n x xi_R for the spring part (energy-consistent with v_R).
      const Vec3 m = -st.r_eff * in.n.cross(f_r);
      torque_i += m;
      torque_j -= m;
    }
  }
  if constexpr (kTwist) {
    const double k_q = k::twisting_stiffness(k_t, a);
    if (k_q > 0) {
      const double w_t = in.w_rel.dot(in.n);
      double m_t;
      if (k::spring_dashpot_slider(st.phi_twist, w_t, k_q, 0.5 * eta * a * a,
                                   k::twisting_limit(a_res, f_s_crit), dt, m_t))
        flags |= kContactTwisting;
      torque_i += m_t * in.n;
      torque_j -= m_t * in.n;
    }
  }
  st.flags = flags;
  return true;
}

}  // namespace

template <bool kAdh, bool kDamp, bool kSlide, bool kRoll, bool kTwist>
void Engine::pair_loop(bool team) {
  const double dt = s_.dt;
  // Rows split among the threads by their work (split_pair_rows). No barrier when the
  // floor loop follows: it writes other slots and ends with one.
  std::size_t i0 = 0, i1 = x_.size();
  if (team) team_block(i0, i1);
  auto row = [&](std::size_t i) {
    const bool fi = n_frozen_ > 0 && frozen_[i];
    for (std::uint32_t e = row_start_[i]; e < row_start_[i + 1]; ++e) {
      const std::uint32_t j = nbr_[e];
      if (fi && frozen_[j]) continue;  // both frozen: history and last force kept
      const Vec3 d = min_image(x_[j] - x_[i]);
      const double r2 = d.squaredNorm();
      const double sum_r = r_[i] + r_[j];
      PairState& st = state_[e];  // not read for the entries that do not touch
      if (!touching_[e]) {
        if (r2 >= sum_r * sum_r) continue;  // not touching: contacts form at delta = 0
        form_contact(st, r_[i], r_[j], inv_m_[i], inv_m_[j], pp_);
        touching_[e] = 1;
      }
      PairInput in;
      const double r = std::sqrt(r2);
      in.n = d * (1.0 / r);  // one division, not three
      in.delta = sum_r - r;
      in.l_i = r_[i] - 0.5 * in.delta;
      in.l_j = r_[j] - 0.5 * in.delta;
      in.w_rel = w_[i] - w_[j];
      in.v_rel = v_[i] - v_[j] + (in.l_i * w_[i] + in.l_j * w_[j]).cross(in.n);
      PairOut& o = out_[e];
      if (!contact_law<kAdh, kDamp, kSlide, kRoll, kTwist>(in, pp_, dt, st, o.force, o.torque_i,
                                                           o.torque_j))
        touching_[e] = 0;  // broken (state reset)
    }
  };
  if (n_frozen_ > 0) {  // the rows that hold a particle not frozen, by the pair shares
    std::size_t k0 = 0, k1 = live_rows_.size();
    if (team) share_block(live_rows_.size(), pair_cut_, k0, k1);
    for (std::size_t k = k0; k < k1; ++k) row(live_rows_[k]);
  } else {
    for (std::size_t i = i0; i < i1; ++i) row(i);
  }
}

template <bool kAdh, bool kDamp, bool kSlide, bool kRoll, bool kTwist>
void Engine::wall_loop(bool team) {
  const double dt = s_.dt;
  const Vec3 nw(0, 0, -1);  // from the particle to the floor
  // The floor contacts of the thread's pair block (split_pair_rows counts them).
  std::size_t i0 = 0, i1 = x_.size();
  if (team) team_block(i0, i1);
  auto contact = [&](std::size_t i) {  // live spheres only (update_live)
    PairState& st = wall_state_[i];
    const double delta = r_[i] - x_[i][2];
    if (!wall_touching_[i]) {
      if (delta <= 0) return;
      // Sphere on a plane: R = r_i, m_eff = m_i.
      form_contact(st, r_[i], INFINITY, inv_m_[i], 0.0, pw_);
      wall_touching_[i] = 1;
    }
    PairInput in;
    in.n = nw;
    in.delta = delta;
    in.l_i = r_[i] - delta;
    in.l_j = 0;
    in.w_rel = w_[i];
    in.v_rel = v_[i] + (in.l_i * w_[i]).cross(nw);
    PairOut& o = wall_out_[i];
    if (!contact_law<kAdh, kDamp, kSlide, kRoll, kTwist>(in, pw_, dt, st, o.force, o.torque_i,
                                                         o.torque_j))
      wall_touching_[i] = 0;  // broken (state reset)
  };
  if (n_frozen_ > 0) {
    std::size_t k0 = 0, k1 = live_.size();
    if (team) share_block(live_.size(), pair_cut_, k0, k1);
    for (std::size_t k = k0; k < k1; ++k) contact(live_[k]);
  } else {
    for (std::size_t i = i0; i < i1; ++i) contact(i);
  }
}

void Engine::step_barrier() { step_barrier_.wait(team_rank(), team_size()); }

namespace {
// Dispatch on the five switches once per step: the composed law is a compile-time choice.
template <class F>
void dispatch(const PairCoefficients& c, F&& f) {
  const int mask = (c.adhesive ? 1 : 0) | (c.damping ? 2 : 0) | (c.sliding ? 4 : 0) |
                   (c.rolling ? 8 : 0) | (c.twisting ? 16 : 0);
  switch (mask) {
#define PACK_CASE(m) \
  case m: f.template operator()<(m & 1) != 0, (m & 2) != 0, (m & 4) != 0, (m & 8) != 0, (m & 16) != 0>(); break;
    PACK_CASE(0) PACK_CASE(1) PACK_CASE(2) PACK_CASE(3) PACK_CASE(4) PACK_CASE(5) PACK_CASE(6)
    PACK_CASE(7) PACK_CASE(9) PACK_CASE(11) PACK_CASE(13) PACK_CASE(15) PACK_CASE(20)
    PACK_CASE(21) PACK_CASE(22) PACK_CASE(23) PACK_CASE(29) PACK_CASE(31)
#undef PACK_CASE
    default:
      throw InternalError("unsupported contact-part combination mask " + std::to_string(mask));
  }
}

void check_supported(const PairCoefficients& c) {
  dispatch(c, []<bool A, bool D, bool S, bool R, bool T>() {});
}
}  // namespace

void Engine::accumulate(std::size_t i) {
  const Vec3 g = s_.gravity;
  Vec3 f = Vec3::Zero(), t = Vec3::Zero();
  // Fixed order: own row, then the column, then the floor, then body forces.
  for (std::uint32_t e = row_start_[i]; e < row_start_[i + 1]; ++e)
    if (touching_[e]) {
      f += out_[e].force;
      t += out_[e].torque_i;
    }
  for (std::uint32_t q = col_start_[i]; q < col_start_[i + 1]; ++q) {
    const std::uint32_t e = col_entry_[q];
    if (touching_[e]) {
      f -= out_[e].force;
      t += out_[e].torque_j;
    }
  }
  if (s_.floor && wall_touching_[i]) {
    f += wall_out_[i].force;
    t += wall_out_[i].torque_i;
  }
  f += m_[i] * g;
  if (has_fext_) {
    f += fext_[i];
    t += text_[i];
  }
  f_[i] = f;
  t_[i] = t;
}

void Engine::forces_in_team(bool team, double kick) {
  const double start = team ? seconds_now() : 0;
  dispatch(pp_, [&]<bool A, bool D, bool S, bool R, bool T>() { pair_loop<A, D, S, R, T>(team); });
  if (s_.floor)
    dispatch(pw_, [&]<bool A, bool D, bool S, bool R, bool T>() { wall_loop<A, D, S, R, T>(team); });
  if (team) {  // every pair output written before any sum reads it
    PhaseTimes& mine = phase_times_[static_cast<std::size_t>(team_rank())];
    mine.pair += seconds_now() - start;
    step_barrier();
    mine.since = seconds_now();
  }
  // No barrier after the sums: the next drift of particle i (same thread, static
  // schedule) reads only its own force.
  for_live_in_team(team, [&](std::size_t i) {  // frozen spheres: no sum (update_live)
    accumulate(i);
    if (kick != 0) {
      v_[i] += kick * inv_m_[i] * f_[i];
      w_[i] += kick * inv_i_[i] * t_[i];
    }
  });
}

void Engine::compute_forces(double kick) {
  if (needs_rebuild()) build_neighbours();
  check_list();
  if (s_.threads > 1 && x_.size() >= parallel_min_) {
    prepare_team();
#pragma omp parallel num_threads(s_.threads)
    forces_in_team(true, kick);
  } else {
    forces_in_team(false, kick);
  }
  forces_valid_ = true;
}

bool Engine::drift(std::size_t i) {  // live spheres only (update_live)
  const double dt = s_.dt, h = 0.5 * dt;
  v_[i] += h * inv_m_[i] * f_[i];
  w_[i] += h * inv_i_[i] * t_[i];
  x_[i] += dt * v_[i];
  if (x_[i][2] > lid_ && v_[i][2] > 0) v_[i][2] = -v_[i][2];  // reflected by the lid
  if (s_.periodic_xy) {  // wrap into [0, L) along x and y
    // A step moves a sphere far less than L: one conditional shift (the same numbers as
    // x - L floor(x / L), without the division).
    auto wrap = [](double& c, double len) {
      if (c < 0) c += len;
      else if (c >= len) c -= len;
      if (c >= len) c -= len;  // round-off at the edge: -tiny + L == L
    };
    wrap(x_[i][0], s_.box_x);
    wrap(x_[i][1], s_.box_y);
  }
  // Half the skin: two particles approaching each other each move at most skin/2.
  return i >= x_ref_.size() || (x_[i] - x_ref_[i]).squaredNorm() > 0.25 * skin_ * skin_;
}

void Engine::run_steps(std::int64_t steps, bool team) {
  const int tid = team ? team_rank() : 0;
  const double h = 0.5 * s_.dt;
  PhaseTimes* mine = team ? &phase_times_[static_cast<std::size_t>(tid)] : nullptr;
  if (team) mine->since = seconds_now();
  int window = 0;
  for (std::int64_t k = 0; k < steps; ++k) {
    bool far = false;
    for_live_in_team(team, [&](std::size_t i) { far |= drift(i); });
    moved_far_[tid] = far ? 1 : 0;
    if (team) {
      mine->particles += seconds_now() - mine->since;  // the sums before and this drift
      step_barrier();
      if (++window == kBalanceSteps) {  // every thread counts the same steps
        window = 0;
        if (tid == 0) balance_shares();
        step_barrier();
      }
    }
    // Every thread reads the same flags: the same decision, no extra barrier.
    bool rebuild = rebuild_pending_;
    for (unsigned char m : moved_far_) rebuild |= m != 0;
    if (rebuild) build_neighbours();  // by the whole team; ends with a barrier
    forces_in_team(team, h);
    if (team) {
      // The flags are rewritten at the next drift only after every thread has passed the
      // sums' last read of the pair outputs: the barrier at the end of the floor loop.
#pragma omp single nowait
      {
        time_ += s_.dt;
        ++step_;
      }
    } else {
      time_ += s_.dt;
      ++step_;
    }
  }
}

void Engine::advance(std::int64_t steps) {
  if (steps <= 0) return;
  if (!forces_valid_) compute_forces(0.0);
  const bool team = s_.threads > 1 && x_.size() >= parallel_min_;
  moved_far_.assign(team ? static_cast<std::size_t>(s_.threads) : 1, 0);
  if (team) {
    prepare_team();
#pragma omp parallel num_threads(s_.threads)
    run_steps(steps, true);
  } else {
    run_steps(steps, false);
  }
  forces_valid_ = true;
  check_list();
}

void Engine::check_list() const {
  // Raised here, outside the parallel region (an exception must not leave one).
  if (lost_contact_)
    throw InternalError("neighbour rebuild lost an active contact at step " + std::to_string(step_));
}

std::size_t Engine::update_frozen(double depth, double displacement) {
  const std::size_t n = x_.size();
  const double d2 = displacement * displacement;
  double z_low = INFINITY;
  std::vector<std::uint8_t> moving(n, 1);
  for (std::size_t i = 0; i < n; ++i) {
    if (i < x_check_.size()) moving[i] = min_image(x_[i] - x_check_[i]).squaredNorm() >= d2;
    if (moving[i] && !frozen_[i] && inv_m_[i] > 0) z_low = std::min(z_low, x_[i][2]);
  }
  x_check_ = x_;
  const double z_cut = z_low - depth;
  for (std::size_t i = 0; i < n; ++i) {
    if (frozen_[i]) {
      if (x_[i][2] >= z_cut) {
        frozen_[i] = 0;
        --n_frozen_;
        // The force for its next half kick, from the stored pair outputs (recomputing
        // the pairs would advance their history a second time in this step).
        accumulate(i);
      }
    } else if (inv_m_[i] > 0 && !moving[i] && x_[i][2] < z_cut) {
      frozen_[i] = 1;
      ++n_frozen_;
      v_[i].setZero();
      w_[i].setZero();
    }
  }
  update_live();
  return n_frozen_;
}

std::size_t Engine::freeze(const std::vector<std::uint8_t>& mask) {
  for (std::size_t i = 0; i < x_.size() && i < mask.size(); ++i)
    if (mask[i] && !frozen_[i] && inv_m_[i] > 0) {
      frozen_[i] = 1;
      ++n_frozen_;
    }
  update_live();
  return n_frozen_;
}

void Engine::wake_all() {
  if (n_frozen_ == 0) return;
  std::fill(frozen_.begin(), frozen_.end(), 0);
  n_frozen_ = 0;
  update_live();
  // Sums from the stored pair outputs (a list not yet rebuilt means forces are recomputed
  // at the next step anyway).
  if (forces_valid_ && row_start_.size() == x_.size() + 1)
    for (std::size_t i = 0; i < x_.size(); ++i) accumulate(i);
}

void Engine::check_finite() const {
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (!x_[i].allFinite() || !v_[i].allFinite() || !w_[i].allFinite())
      throw NumericalError("particle " + std::to_string(i) + " has a non-finite position or "
                           "velocity at step " + std::to_string(step_) +
                           " (time step too large?)");
}

std::vector<std::uint8_t> Engine::held_by_floor() const {
  // Union-find over the active contacts with the floor as node n.
  const std::size_t n = x_.size();
  std::vector<std::uint32_t> root(n + 1);
  for (std::size_t i = 0; i <= n; ++i) root[i] = static_cast<std::uint32_t>(i);
  auto find = [&](std::uint32_t i) {
    while (root[i] != i) i = root[i] = root[root[i]];
    return i;
  };
  auto unite = [&](std::uint32_t i, std::uint32_t j) { root[find(i)] = find(j); };
  for (std::size_t i = 0; i < n; ++i)
    if (wall_touching_[i]) unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(n));
  if (row_start_.size() == n + 1)
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t e = row_start_[i]; e < row_start_[i + 1]; ++e)
        if (touching_[e]) unite(static_cast<std::uint32_t>(i), nbr_[e]);
  std::vector<std::uint8_t> held(n);
  const std::uint32_t floor = find(static_cast<std::uint32_t>(n));
  for (std::size_t i = 0; i < n; ++i) held[i] = find(static_cast<std::uint32_t>(i)) == floor ? 1 : 0;
  return held;
}

double Engine::pile_top() const {
  // Only spheres held by the floor are the pile: two that touch in flight (a rebounder that
  // caught a falling one) would lift the injection plane and the lid by up to H.
  const std::vector<std::uint8_t> held = held_by_floor();
  double top = 0;
  for (std::size_t i = 0; i < x_.size(); ++i)
    if (held[i]) top = std::max(top, x_[i][2] + r_[i]);
  return top;
}

EnergyReport Engine::energy() const {
  EnergyReport e;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    if (inv_m_[i] == 0) continue;
    e.kinetic_translation += translational_energy(i);
    e.kinetic_rotation += rotational_energy(i);
    e.max_speed = std::max(e.max_speed, v_[i].norm());
    e.max_surface_speed = std::max(e.max_surface_speed, w_[i].norm() * r_[i]);
  }
  return e;
}

std::vector<Contact> Engine::contacts() const {
  std::vector<Contact> out;
  auto fill = [&](std::size_t i, std::int64_t j, const Vec3& n, double delta, double l_i,
                  const PairState& st, const PairOut& o) {
    Contact c;
    c.i = static_cast<std::int64_t>(i);
    c.j = j;
    c.overlap = delta;
    c.contact_radius = st.a;
    c.flags = st.flags;
    c.age = st.age;
    c.normal_force = o.force.dot(n) * n;
    c.tangential_force = o.force - c.normal_force;
    c.twisting_torque = o.torque_i.dot(n) * n;
    c.rolling_torque = o.torque_i - c.twisting_torque - l_i * n.cross(c.tangential_force);
    out.push_back(c);
  };
  if (!forces_valid_) return out;
  for (std::size_t i = 0; i < x_.size(); ++i) {
    for (std::uint32_t e = row_start_[i]; e < row_start_[i + 1]; ++e) {
      if (!touching_[e]) continue;
      const std::uint32_t j = nbr_[e];
      const Vec3 d = min_image(x_[j] - x_[i]);
      const double r = d.norm(), delta = r_[i] + r_[j] - r;
      fill(i, j, d / r, delta, r_[i] - 0.5 * delta, state_[e], out_[e]);
    }
    if (s_.floor && wall_touching_[i]) {
      const double delta = r_[i] - x_[i][2];
      fill(i, kWallIndex, Vec3(0, 0, -1), delta, r_[i] - delta, wall_state_[i], wall_out_[i]);
    }
  }
  return out;
}

// ---------------------------------------------------------------- checkpoints
namespace {
// The last byte is the format: 5 added the contact age, 6 the JKR root and dashpot, 7 the
// scaled overlap's factor 1 / (6^(1/3) delta_C) in place of delta_C, 8 the touching masks
// beside the contact states.
constexpr char kMagic[8] = {'P', 'K', 'D', 'E', 'M', 'C', 'K', '8'};
template <class T>
void put(std::ostream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::ostream& o, const std::vector<T>& v) {
  const std::uint64_t n = v.size();
  put(o, n);
  if (n) o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
}
template <class T>
void get(std::istream& in, T& v, const std::string& where) {
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!in) throw InputError(where + ": checkpoint truncated");
}
template <class T>
void get_vec(std::istream& in, std::vector<T>& v, const std::string& where) {
  std::uint64_t n = 0;
  get(in, n, where);
  if (n > (1ull << 34)) throw InputError(where + ": checkpoint corrupt (array size)");
  v.resize(n);
  if (n) in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!in) throw InputError(where + ": checkpoint truncated");
}
}  // namespace

void Engine::save(std::ostream& o) const {
  o.write(kMagic, 8);
  put(o, s_.dt);
  put(o, s_.box_x);
  put(o, s_.box_y);
  put(o, time_);
  put(o, step_);
  put(o, rebuilds_);
  put(o, r_max_);
  put(o, skin_);
  put(o, cutoff_extra_);
  put(o, lid_);
  const std::uint8_t flags = (rebuild_pending_ ? 1 : 0) | (forces_valid_ ? 2 : 0) | (has_fext_ ? 4 : 0);
  put(o, flags);
  put_vec(o, x_); put_vec(o, v_); put_vec(o, w_); put_vec(o, f_); put_vec(o, t_);
  put_vec(o, fext_); put_vec(o, text_); put_vec(o, r_); put_vec(o, m_); put_vec(o, inv_m_); put_vec(o, inv_i_);
  put_vec(o, row_start_); put_vec(o, nbr_); put_vec(o, state_); put_vec(o, touching_); put_vec(o, out_);
  put_vec(o, col_start_); put_vec(o, col_entry_); put_vec(o, wall_state_); put_vec(o, wall_touching_);
  put_vec(o, wall_out_); put_vec(o, x_ref_); put_vec(o, frozen_); put_vec(o, x_check_);
}

void Engine::load(std::istream& in, const std::string& where) {
  char magic[8];
  in.read(magic, 8);
  if (in && std::memcmp(magic, kMagic, 7) == 0 && magic[7] != kMagic[7])
    throw InputError(where + ": checkpoint of another dem-pack version (format " + std::string(1, magic[7]) +
                     ", this one reads " + std::string(1, kMagic[7]) + "): resume it with the dem-pack that wrote it");
  if (!in || std::memcmp(magic, kMagic, 8) != 0)
    throw InputError(where + ": not a dem-pack checkpoint (bad magic)");
  double dt, bx, by;
  get(in, dt, where);
  get(in, bx, where);
  get(in, by, where);
  if (dt != s_.dt || bx != s_.box_x || by != s_.box_y)
    throw InputError(where + ": checkpoint was made with dt/box " + format_exact(dt) + "/" +
                     format_exact(bx) + " but the run has " + format_exact(s_.dt) + "/" +
                     format_exact(s_.box_x));
  get(in, time_, where);
  get(in, step_, where);
  get(in, rebuilds_, where);
  get(in, r_max_, where);
  get(in, skin_, where);
  get(in, cutoff_extra_, where);
  get(in, lid_, where);
  std::uint8_t flags;
  get(in, flags, where);
  rebuild_pending_ = flags & 1;
  forces_valid_ = flags & 2;
  has_fext_ = flags & 4;
  get_vec(in, x_, where); get_vec(in, v_, where); get_vec(in, w_, where);
  get_vec(in, f_, where); get_vec(in, t_, where); get_vec(in, fext_, where); get_vec(in, text_, where);
  get_vec(in, r_, where); get_vec(in, m_, where); get_vec(in, inv_m_, where);
  get_vec(in, inv_i_, where); get_vec(in, row_start_, where); get_vec(in, nbr_, where);
  get_vec(in, state_, where); get_vec(in, touching_, where); get_vec(in, out_, where);
  get_vec(in, col_start_, where); get_vec(in, col_entry_, where); get_vec(in, wall_state_, where);
  get_vec(in, wall_touching_, where); get_vec(in, wall_out_, where); get_vec(in, x_ref_, where); get_vec(in, frozen_, where);
  get_vec(in, x_check_, where);
  n_frozen_ = static_cast<std::size_t>(std::count(frozen_.begin(), frozen_.end(), 1));
  const std::size_t n = x_.size();
  if (v_.size() != n || r_.size() != n || wall_state_.size() != n ||
      wall_touching_.size() != n || frozen_.size() != n ||
      (!row_start_.empty() && row_start_.size() != n + 1) || state_.size() != nbr_.size() ||
      touching_.size() != nbr_.size())
    throw InputError(where + ": checkpoint corrupt (inconsistent array sizes)");
  update_live();
}

}  // namespace pack::dem
