"""Snapshots through files: an H5MD round trip from arrays (bit-exact, checked again with
h5py where installed), LAMMPS dumps, frames, views and their lifetime."""
import gc

import numpy as np
import pytest

import adhesive_packing as ap


def full_snapshot(n=50, seed=1):
    rng = np.random.default_rng(seed)
    pos = rng.uniform(0, 10, (n, 3))
    pos[:, 2] *= 0.5
    m = 12
    contacts = {
        "i": np.arange(m),
        "j": np.r_[np.arange(1, m), -1],
        "normal_force": rng.normal(size=(m, 3)),
        "tangential_force": rng.normal(size=(m, 3)),
        "rolling_torque": rng.normal(size=(m, 3)),
        "twisting_torque": rng.normal(size=(m, 3)),
        "overlap": rng.uniform(-1e-3, 1e-3, m),
        "contact_radius": rng.uniform(0, 0.1, m),
        "flags": rng.integers(0, 16, m),
        "age": rng.uniform(0, 1e-5, m),
    }
    return ap.Snapshot(
        pos, rng.uniform(0.3, 0.6, n), ap.Box((0, 0, 0), (10, 10, 8), (True, True, False)),
        ids=np.arange(100, 100 + n), types=rng.integers(1, 3, n), velocities=rng.normal(size=(n, 3)),
        angular_velocities=rng.normal(size=(n, 3)), step=1234, time=0.5,
        metadata={"mu_f": 0.1, "Ad": 8.0, "protocol": "test"}, contacts=contacts)


def assert_same(a, b):
    for name in ("positions", "radii", "ids", "types", "velocities", "angular_velocities"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert a.box.lo == b.box.lo and a.box.hi == b.box.hi and a.box.periodic == b.box.periodic
    assert a.step == b.step and a.time == b.time
    for k, v in a.metadata.items():
        assert b.metadata[k] == v
    ca, cb = a.contacts, b.contacts
    assert set(ca) == set(cb)
    for k in ca:
        np.testing.assert_array_equal(ca[k], cb[k], err_msg=k)


def test_h5md_round_trip(tmp_path):
    s = full_snapshot()
    extra = {"volume": np.linspace(1, 2, len(s)), "label": np.arange(len(s), dtype=float)}
    path = tmp_path / "s.h5"
    ap.write_h5md(str(path), s, extra=extra)
    assert ap.detect_format(str(path)) == "h5md"
    back, extras = ap.read_snapshot_with_extras(str(path))
    assert_same(s, back)
    assert set(extras) == set(extra)
    for k in extra:
        np.testing.assert_array_equal(extras[k], extra[k])
    assert back.meta("mu_f") == 0.1 and back.meta("absent") is None
    assert ap.list_timesteps(str(path)) == [1234]


def test_h5md_layout_with_h5py(tmp_path):
    h5py = pytest.importorskip("h5py")
    s = full_snapshot()
    path = tmp_path / "s.h5"
    ap.write_h5md(str(path), s, extra={"volume": np.ones(len(s))})
    with h5py.File(path, "r") as f:
        p = f["particles/all"]
        np.testing.assert_array_equal(p["position/value"][0], s.positions)
        np.testing.assert_array_equal(p["radius/value"][0], s.radii)
        np.testing.assert_array_equal(p["id/value"][0], s.ids)
        np.testing.assert_array_equal(p["species/value"][0], s.types)
        np.testing.assert_array_equal(p["volume/value"][0], np.ones(len(s)))
        np.testing.assert_array_equal(p["box/edges"][()], [10, 10, 8])
        assert p["position/step"][0] == 1234
        np.testing.assert_array_equal(f["contacts/i"][()], s.contacts["i"])
        np.testing.assert_array_equal(f["contacts/normal_force"][()], s.contacts["normal_force"])
        np.testing.assert_array_equal(f["contacts/age"][()], s.contacts["age"])
        assert f["contacts/age"].attrs["unit"] in (b"s", "s")
        assert f["parameters"].attrs["protocol"] in (b"test", "test")


def test_lammps_dump_round_trip(tmp_path):
    s = full_snapshot()
    path = tmp_path / "s.dump"
    ap.write_lammps_dump(str(path), s, extra={"c_vor[1]": np.arange(len(s), dtype=float)})
    assert ap.detect_format(str(path)) == "lammps-dump"
    back, extras = ap.read_snapshot_with_extras(str(path))
    for name in ("positions", "radii", "ids", "types", "velocities"):
        np.testing.assert_array_equal(getattr(s, name), getattr(back, name), err_msg=name)
    assert back.step == 1234 and not back.has_contacts
    np.testing.assert_array_equal(extras["c_vor[1]"], np.arange(len(s)))


def test_frames(tmp_path):
    frames = ap.read_snapshots(str(ap_data("io/two_frames.lmp")))
    assert len(frames) == 2
    last = ap.read_snapshot(str(ap_data("io/two_frames.lmp")))
    first = ap.read_snapshot(str(ap_data("io/two_frames.lmp")), frame=0)
    assert last.frame_index == 1 and first.frame_index == 0
    by_step = ap.read_snapshot(str(ap_data("io/two_frames.lmp")), timestep=first.step)
    np.testing.assert_array_equal(by_step.positions, first.positions)


def ap_data(rel):
    from conftest import SOURCE_DIR
    return SOURCE_DIR / "tests" / "data" / rel


def test_views_are_read_only_views_that_keep_their_owner():
    s = full_snapshot()
    pos = s.positions
    assert pos.shape == (len(s), 3) and pos.dtype == np.float64
    assert not pos.flags.writeable
    with pytest.raises(ValueError):
        pos[0, 0] = 1.0
    assert np.shares_memory(pos, s.positions)  # the same storage, no copy
    f = s.contacts["normal_force"]
    assert f.strides[1] == 8 and f.strides[0] > 24  # strided view into the contact records
    expected = pos.copy()
    del s
    gc.collect()
    np.testing.assert_array_equal(pos, expected)  # still valid: the view owns a reference
    t = ap.tessellate(ap.Snapshot(expected, np.full(len(expected), 0.4), ap.Box((0, 0, 0), (10, 10, 8))))
    vol = t.volumes
    del t
    gc.collect()
    assert np.isfinite(vol).all() and vol.sum() == pytest.approx(800.0)


def test_empty_contact_list_is_not_no_list(tmp_path):
    box = ap.Box((0, 0, 0), (4, 4, 4))
    s = ap.Snapshot(np.full((2, 3), 1.0) + [[0, 0, 0], [1, 0, 0]], [0.5, 0.5], box, contacts={"i": [], "j": []})
    assert s.has_contacts and all(len(v) == 0 for v in s.contacts.values())
    assert s.contacts["normal_force"].shape == (0, 3)
    path = str(tmp_path / "e.h5")
    ap.write_h5md(path, s)
    back = ap.read_snapshot(path)
    assert back.has_contacts and len(back.contacts["i"]) == 0
    bare = ap.Snapshot(s.positions, s.radii, box)
    assert not bare.has_contacts and bare.contacts is None
    assert ap.coordination(ap.build_contacts(s)).Z == 0.0  # the (empty) list is used, not geometry
    assert ap.coordination(ap.build_contacts(s, contacts="geometric")).Z == 1.0  # the two touch
