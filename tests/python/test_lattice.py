"""Known answers on lattices: cell volumes and face counts of SC, BCC, FCC; Z of touching
spheres; the exact P_>(omega_s) of a cubic cell against an independent numpy estimate."""
import numpy as np
import pytest

import adhesive_packing as ap
from conftest import lattice


@pytest.mark.parametrize("kind, per_cell, faces", [("sc", 1, 6), ("bcc", 2, 14), ("fcc", 4, 12)])
def test_lattice_cells(kind, per_cell, faces):
    s = lattice(kind, 3, a=2.0)
    t = ap.tessellate(s)
    assert len(t) == len(s) == per_cell * 27
    np.testing.assert_allclose(t.volumes, 2.0**3 / per_cell, rtol=1e-12)
    assert set(t.face_counts.tolist()) == {faces}
    assert (t.flags == 0).all()
    assert t.volume_sum_error < 1e-12
    # Faces are shared: each pair once with i < j, and every face of the crystal appears.
    p = t.pairs()
    assert (p["i"] < p["j"]).all()
    assert len(p["i"]) == len(s) * faces // 2
    np.testing.assert_allclose(np.bincount(t.face_owner, minlength=len(s)), faces)


def test_fcc_phi_and_omega():
    s = lattice("fcc", 3)
    t = ap.tessellate(s)
    c = ap.cell_statistics(s, t)
    phi_fcc = np.pi / (3 * np.sqrt(2))
    assert c["phi_region"] == pytest.approx(phi_fcc, rel=1e-12)
    assert c["phi_cells"] == pytest.approx(phi_fcc, rel=1e-12)
    assert c["omega"] == pytest.approx(1 / phi_fcc - 1, rel=1e-12)
    np.testing.assert_allclose(ap.particle_omega(s, t), 1 / phi_fcc - 1, rtol=1e-12)


@pytest.mark.parametrize("kind, z", [("sc", 6), ("bcc", 8), ("fcc", 12)])
def test_touching_lattice_contacts(kind, z):
    s = lattice(kind, 3)
    net = ap.build_contacts(s)
    assert net.criterion.startswith("geometric")
    assert len(net) == len(s) * z // 2
    c = ap.coordination(net)
    assert c.Z == z and c.Z_err == 0
    assert c.P[z] == 1.0 and c.histogram[z] == len(s)
    np.testing.assert_array_equal(ap.contact_counts(net), z)


def cube_p_greater_numpy(x, h, r, n=400000, seed=5):
    """P_>(omega_s) of a cube cell of half-width h around a sphere of radius r, from
    uniform random directions: l = h / max|n_i|, omega_s = (l/r)^3 - 1."""
    rng = np.random.default_rng(seed)
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1)[:, None]
    omega_s = (h / np.abs(d).max(axis=1) / r) ** 3 - 1
    return (omega_s[None, :] > np.asarray(x)[:, None]).mean(axis=1)


def test_sc_omega_s_exact_and_sampled():
    a, r = 1.0, 0.4
    s = lattice("sc", 3, a=a, radius=r)
    t = ap.tessellate(s, polygons=True)
    grid = np.linspace(0.5, 8.0, 31)
    d = ap.omega_s_distribution(s, t, grid=grid)
    assert d.method == "exact" and d.n_used == len(s)
    ref = cube_p_greater_numpy(grid, a / 2, r)
    err = np.sqrt(ref * (1 - ref) / 400000)
    assert np.all(np.abs(d.P_greater - ref) <= 4 * err + 1e-12)
    # below (h/r)^3 - 1 every direction escapes; above (sqrt3 h/r)^3 - 1 none does
    lo, hi = (0.5 / r) ** 3 - 1, (np.sqrt(3) * 0.5 / r) ** 3 - 1
    np.testing.assert_allclose(d.P_greater[grid < lo], 1.0, rtol=0, atol=1e-13)
    np.testing.assert_allclose(d.P_greater[grid > hi], 0.0, rtol=0, atol=1e-13)
    # identity: mean omega_s = W/V - 1 (cube volume over sphere volume)
    assert d.mean == pytest.approx(a**3 / (4 / 3 * np.pi * r**3) - 1, rel=1e-9)
    assert d.mean_cell_omega == pytest.approx(d.mean, rel=1e-9)
    # sampled agrees with exact within its own standard error
    smp = ap.omega_s_distribution(s, t, grid=grid, method="sampled", samples=4000, seed=2)
    assert smp.method.startswith("sampled")
    assert np.all(np.abs(smp.P_greater - d.P_greater) <= 5 * smp.P_greater_err + 2e-3)
    # one cell alone gives the same survival function
    assert ap.cell_P_greater(s, t, 0, 2.0) == pytest.approx(np.interp(2.0, grid, d.P_greater), abs=0.02)


def test_theory_closed_forms():
    th = ap.theory
    assert th.coordination_number(0.0, 8.0, 10, 10, 0.98, 0.1, 2, 10, 1) == pytest.approx(6.0)
    assert th.phi_swm(6.0) == pytest.approx(6 / (6 + 2 * np.sqrt(3)))
    assert th.omega_swm(4.0) == pytest.approx(np.sqrt(3) / 2)
    mu = np.logspace(-5, 1, 7)
    z = th.coordination_number(mu, 8.0, 10, 10, 0.98, 0.1, 2, 10, 1)
    assert z.shape == mu.shape and np.all(np.diff(z) < 0)
    f = th.friction_function(mu, 10.0)
    g = th.adhesion_function(mu, 8.0, 0.98, 0.1, 2, 10, 1)
    np.testing.assert_allclose(z, th.counting_formula_z(f, f, g), rtol=1e-14)
    states = th.limit_states()
    assert states["RCP"]["Z"] == 6 and states["ALP"]["phi"] == pytest.approx(1 / 8)
    assert states["RLP"]["phi"] == pytest.approx(th.phi_swm(4.0))


def test_rattler_removal_on_a_lattice_with_a_vacancy():
    full = lattice("sc", 3)
    keep = np.arange(1, len(full))  # particle 0 removed: its 6 neighbours have 5 contacts
    s = ap.Snapshot(full.positions[keep], full.radii[keep], full.box)
    net = ap.build_contacts(s)
    five = ap.coordination(net, rattlers=5)
    assert five.n_rattlers == 0 and five.n_counted == len(s)
    assert five.histogram[5] == 6 and five.histogram[6] == len(s) - 6
    six = ap.coordination(net, rattlers=6)  # the vacancy's neighbours go, then theirs, ...: all
    assert six.rattlers_removed and six.n_rattlers == len(s) and six.n_counted == 0
    assert np.all(six.contacts_per_particle == -1)


def test_force_balance_counts_on_a_lattice():
    """Touching SC lattice, every contact loaded: N_n = N Z / 2 with Z = 6; sliding flags
    on a known share of the contacts; rolling and twisting torques present, none at its
    limit, so each contact adds 2 + 1 torque unknowns."""
    s0 = lattice("sc", 3)
    net = ap.build_contacts(s0)
    m = len(net)
    rng = np.random.default_rng(2)
    flags = np.where(np.arange(m) % 3 == 0, ap.CONTACT_SLIDING, 0)
    c = {"i": np.asarray(net.i), "j": np.asarray(net.j), "normal_force": rng.normal(size=(m, 3)),
         "tangential_force": rng.normal(size=(m, 3)), "rolling_torque": rng.normal(size=(m, 3)),
         "twisting_torque": rng.normal(size=(m, 3)), "flags": flags}
    s = ap.Snapshot(s0.positions, s0.radii, s0.box, contacts=c, metadata={"contact_flags": "1"})
    b = ap.force_balance(s, thresholds="flags")
    n = len(s)
    n_slide = np.count_nonzero(flags)
    assert b.has_forces and b.N_n == n * 6 / 2 == m
    assert b.N_t == 2 * (m - n_slide)
    assert b.N_T == 3 * m
    assert (b.E_f, b.E_t) == (3 * n, 3 * n)
    assert b.f_sliding == pytest.approx(n_slide / m)
    assert b.Z_measured == 6
    assert b.isostaticity == pytest.approx((b.N_n + b.N_t + b.N_T) / (6 * n))
    assert b.Z_predicted == pytest.approx(ap.theory.counting_formula_z(b.f1, b.f2, b.g))


@pytest.mark.parametrize("kind, q6", [("sc", 1 / np.sqrt(8)), ("fcc", 0.57452)])
def test_bond_order_of_lattices(kind, q6):
    """compute='order': Steinhardt q6 of the first shell; FCC is crystalline everywhere, SC
    (six neighbours, fewer than the eight solid bonds asked) nowhere."""
    r = ap.analyze(lattice(kind, 3), compute="order")
    assert r.summary["q6_mean"] == pytest.approx(q6, abs=5e-5)
    cols = r.per_particle()
    np.testing.assert_allclose(cols["q6"], q6, atol=5e-5)
    assert r.summary["crystalline_fraction"] == (1.0 if kind == "fcc" else 0.0)
    assert set(cols["crystalline"].tolist()) == {1.0 if kind == "fcc" else 0.0}
