"""State: shapes, dtypes, read-only views of one copy, every CSV column."""
import numpy as np
import pytest

import granular


@pytest.fixture(scope="module")
def state():
    return list(granular.run("seed"))[-1]  # nu = 0.90: jammed, with contacts


def test_particle_arrays(state):
    n = len(state.radii)
    assert state.n_free == 100 and n > 100  # free grains first, then the wall rows
    for name in ("positions", "velocities", "forces"):
        a = getattr(state, name)
        assert a.shape == (n, 2) and a.dtype == np.float64 and a.flags.c_contiguous
    for name in ("radii", "masses"):
        assert getattr(state, name).shape == (n,) and getattr(state, name).dtype == np.float64
    assert state.kinds.dtype == np.uint8 and set(np.unique(state.kinds)) == {0, 1, 2}
    assert (state.kinds[: state.n_free] == 0).all()
    assert state.rattlers.dtype == np.bool_ and state.rattlers.shape == (n,)
    assert not state.rattlers[state.n_free:].any()
    assert state.rattlers.sum() == state["rattlers"]


def test_views_not_copies(state):
    a, b = state.positions, state.positions
    assert np.shares_memory(a, b) and not a.flags.owndata and not a.flags.writeable
    with pytest.raises(ValueError):
        a[0, 0] = 1.0
    del state  # the arrays keep the State alive
    assert np.isfinite(a).all()


def test_contacts(state):
    c = state.contacts
    m = len(c)
    assert c.shape == (m, 2) and c.dtype == np.int32 and m == state["contacts"]
    assert (c[:, 0] < state.n_free).all() and (c[:, 0] < c[:, 1]).all()
    assert state.contact_forces.shape == (m,) and state.branch_vectors.shape == (m, 2)
    # Strided views of one contact list (interleaved fields: their bytes never overlap).
    assert np.may_share_memory(state.contacts, state.contact_forces) and not state.contacts.flags.owndata
    # A branch vector is the centres' difference (minimum image in x: the walls' box is periodic there).
    d = state.positions[c[:, 0]] - state.positions[c[:, 1]]
    d[:, 0] -= state.box.width * np.round(d[:, 0] / state.box.width)
    assert np.allclose(d, state.branch_vectors)
    assert np.allclose(np.hypot(*state.branch_vectors.T), state.radii[c[:, 0]] + state.radii[c[:, 1]] - state.overlaps)


def test_every_csv_column(state):
    names = granular.results_header().split(",")
    assert list(state.measurement) == names
    for name in names:
        if name not in ("contacts", "rattlers"):
            assert getattr(state, name) == state[name] or np.isnan(state[name])
    assert state.Z_rattler_free == state["Z_rattler_free"] and state.at_rest == 1
    assert state.nu == pytest.approx(0.90) and len(state.contacts) > 100
    with pytest.raises(KeyError):
        state["no_such_column"]
    assert "at rest" in repr(state)


def test_configuration_round_trip(state, tmp_path):
    state.to_configuration(tmp_path / "c.csv")
    back = granular.State.from_configuration(tmp_path / "c.csv", "seed")
    for name in ("positions", "velocities", "radii", "masses", "kinds"):
        assert np.array_equal(getattr(back, name), getattr(state, name)), name
    back.to_configuration(tmp_path / "d.csv")
    assert (tmp_path / "c.csv").read_bytes() == (tmp_path / "d.csv").read_bytes()
