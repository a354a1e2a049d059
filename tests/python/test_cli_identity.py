"""The module gives what the command-line tools give on the same input: voro-analyze's
summary, per-particle cells and P_>(omega_s) table, and fit-eos's fitted parameters,
errors and covariance, compared number for number (the tools print 17 significant
digits, so equal text means equal doubles)."""
import csv
import json

import numpy as np
import pytest

import adhesive_packing as ap
from conftest import SOURCE_DIR, random_packing, run_tool


def read_table(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {k: [r[k] for r in rows] for k in rows[0]}


def with_contacts(s, seed=4):
    """A copy of s with a contact list (geometric pairs) carrying forces and flags, so
    that the force-balance counts have something to count."""
    net = ap.build_contacts(s, contacts="geometric", contact_tol=0.3)
    rng = np.random.default_rng(seed)
    m = len(net)
    c = {"i": np.asarray(net.i), "j": np.asarray(net.j),
         "normal_force": rng.normal(size=(m, 3)), "tangential_force": rng.normal(size=(m, 3)),
         "rolling_torque": rng.normal(size=(m, 3)), "twisting_torque": rng.normal(size=(m, 3)),
         "overlap": rng.uniform(0, 1e-3, m), "contact_radius": rng.uniform(0.01, 0.1, m),
         "flags": rng.integers(0, 8, m)}
    meta = {k: s.meta(k) for k in ("mu_f", "Ad", "w", "r_p", "rho_p", "U0")}
    meta["contact_flags"] = "1"
    return ap.Snapshot(s.positions, s.radii, s.box, ids=s.ids, step=s.step, metadata=meta, contacts=c)


def drop_timings(d):
    return {k: v for k, v in d.items() if not k.endswith("_seconds")}


@pytest.mark.parametrize("periodic, args", [
    ((True, True, True), ["--compute", "all"]),
    ((True, True, False), ["--compute", "all", "--bulk", "2"]),
    ((True, True, False), ["--compute", "volumes,contacts,omega_s", "--omega-s-method", "sampled", "--seed", "3",
                           "--omega-s-samples", "200", "--threads", "2", "--region", "2:9", "--rattlers", "2"]),
])
def test_voro_analyze_same_results(tmp_path, periodic, args):
    s = with_contacts(random_packing(300, periodic=periodic))
    path = str(tmp_path / "in.h5")
    ap.write_h5md(path, s)
    cells, table = tmp_path / "cells.csv", tmp_path / "pgt.csv"
    r = run_tool("voro-analyze", path, *args, "--json", "-", "--per-particle", cells, "--omega-s-table", table)
    cli = json.loads(r.stdout)

    opt = dict(zip(args[::2], args[1::2]))
    kw = dict(compute=opt["--compute"], file=path)
    if "--bulk" in opt:
        kw["bulk"] = float(opt["--bulk"])
    if "--region" in opt:
        kw["region"] = opt["--region"]
    if "--omega-s-method" in opt:
        kw.update(omega_s_method=opt["--omega-s-method"], seed=int(opt["--seed"]),
                  omega_s_samples=int(opt["--omega-s-samples"]),
                  threads=int(opt["--threads"]))
    if "--rattlers" in opt:
        kw["rattlers"] = int(opt["--rattlers"])
    fr = ap.analyze(ap.read_snapshot(path), **kw)
    assert drop_timings(fr.summary) == drop_timings(cli)
    assert drop_timings(json.loads(fr.summary_json())) == drop_timings(cli)

    # per-particle columns of -o, value for value
    t = read_table(cells)
    cols = fr.per_particle()
    for name in ("cell_volume", "omega", "faces", "Z"):
        np.testing.assert_array_equal(np.array(t[name], dtype=float), cols[name], err_msg=name)
    np.testing.assert_array_equal(np.array(t["cell_volume"], dtype=float), fr.cells.volumes)

    # the P_> table
    p = read_table(table)
    np.testing.assert_array_equal(np.array(p["omega_s"], dtype=float), fr.omega_s.grid)
    np.testing.assert_array_equal(np.array(p["P_greater"], dtype=float), fr.omega_s.P_greater)
    np.testing.assert_array_equal(np.array(p["P_greater_err"], dtype=float), fr.omega_s.P_greater_err)


def test_height_profile_matches_the_tool(tmp_path):
    """FrameAnalysis.height_profile gives voro-analyze --profile value for value."""
    s = random_packing(300, periodic=(True, True, False))
    path = str(tmp_path / "in.h5")
    ap.write_h5md(path, s)
    prof = tmp_path / "profile.csv"
    run_tool("voro-analyze", path, "--compute", "volumes,contacts,order", "--bulk", "2", "--rattlers", "2",
             "--profile", prof, "--profile-slab", "1.5", "-q")
    fr = ap.analyze(ap.read_snapshot(path), compute="volumes,contacts,order", bulk=2.0, rattlers=2, file=path)
    p = fr.height_profile(slab=1.5)
    t = read_table(prof)
    assert len(p["n"]) == len(t["n"]) > 3
    assert p["n"].sum() == len(s.radii)
    for name in ("z_lo", "z_hi", "n", "n_region", "phi", "phi_cells", "omega", "Z", "Z_err", "n_Z", "q6_mean",
                 "crystalline_fraction"):
        cli = np.array([float(v) if v != "" else 0.0 for v in t[name]])
        np.testing.assert_array_equal(cli, p[name], err_msg=name)
    with pytest.raises(ValueError, match="positive number of mean radii"):
        fr.height_profile(slab=0)


def test_low_level_calls_match_the_tool(tmp_path):
    """tessellate / omega_s_distribution / build_contacts / force_balance called one by one
    give the numbers of voro-analyze (periodic box: no top-wall lowering)."""
    s = with_contacts(random_packing(300))
    path = str(tmp_path / "in.h5")
    ap.write_h5md(path, s)
    cells, table = tmp_path / "cells.csv", tmp_path / "pgt.csv"
    cli = json.loads(run_tool("voro-analyze", path, "--compute", "all", "--json", "-", "--per-particle", cells,
                              "--omega-s-table", table, "--threads", "2").stdout)
    s = ap.read_snapshot(path)
    t = ap.tessellate(s, polygons=True, threads=2)
    np.testing.assert_array_equal(np.array(read_table(cells)["cell_volume"], dtype=float), t.volumes)
    np.testing.assert_array_equal(np.array(read_table(cells)["faces"], dtype=float), t.face_counts)
    c = ap.cell_statistics(s, t)
    assert c["phi_region"] == pytest.approx(cli["phi"], rel=1e-14)  # same sum, other order
    for k in ("phi_cells", "omega", "mean_W", "std_W", "mean_faces"):
        assert c[k] == cli[k], k
    d = ap.omega_s_distribution(s, t)
    np.testing.assert_array_equal(np.array(read_table(table)["P_greater"], dtype=float), d.P_greater)
    assert d.mean == cli["omega_s_mean"]
    z = ap.coordination(ap.build_contacts(s))
    assert (z.Z, z.Z_err, z.n0, z.n1, z.n2) == (cli["Z"], cli["Z_err"], cli["n_Z0"], cli["n_Z1"], cli["n_Z2"])
    b = ap.force_balance(s)
    assert b.has_forces
    assert (b.N_n, b.N_t, b.N_T, b.E_f, b.E_t) == (cli["N_n"], cli["N_t"], cli["N_T"], cli["E_f"], cli["E_t"])
    assert (b.f_sliding, b.f1, b.f2, b.g, b.Z_predicted) == (
        cli["f_sliding"], cli["f1"], cli["f2"], cli["g"], cli["Z_predicted"])


def test_fit_eos_same_results(tmp_path):
    results = str(SOURCE_DIR / "sample_data" / "results_synthetic.csv")
    pgt = str(SOURCE_DIR / "sample_data" / "results_pgt_synthetic.csv")
    out = tmp_path / "fits.json"
    run_tool("fit-eos", results, "--omega-s-curves", pgt, "--json", out)
    cli = json.loads(out.read_text())
    data = ap.read_results([results])
    rep = ap.run_fits(data, ap.read_distributions(pgt))
    mine = rep.all()
    assert [f.fit for f in mine] == [f["fit"] for f in cli["fits"]]
    for f, g in zip(mine, cli["fits"]):
        assert f.group == g["group"]
        assert [p.name for p in f.params] == [p["name"] for p in g["parameters"]]
        for p, q in zip(f.params, g["parameters"]):
            assert p.value == q["value"], (f.fit, p.name)
            assert (p.std_error if p.has_error else None) == q["std_error"], (f.fit, p.name)
        np.testing.assert_array_equal(f.covariance, np.array(g["covariance"], dtype=float).reshape(f.covariance.shape))
        assert f.chi2 == g["chi2"] and f.usable == g["usable"]
    # and the module's own JSON writer is the tool's
    ap.write_fit_json(str(tmp_path / "mine.json"), data, rep)
    assert json.loads((tmp_path / "mine.json").read_text())["fits"] == cli["fits"]
