"""moduli() and modes() of a State: the engine's linear response, from Python."""
import numpy as np
import pytest

import granular


@pytest.fixture(scope="module")
def compressed():
    """The periodic scene's packing 0.01 above its jamming point, at rest."""
    nu_j, at_j = granular.jam("periodic")
    w = granular.World("periodic", state=at_j)
    w.compress_to(nu_j + 0.01)
    w.relax()
    return w.state


def test_moduli_of_a_jammed_periodic_state(compressed):
    m = granular.moduli(compressed)
    assert m["periodic"] and m["backbone"] > 0 and not m["singular"]
    assert m["bulk"] > 0 and m["shear_pure"] > 0
    assert m["bulk"] < m["bulk_affine"]  # the non-affine relaxation only softens
    assert np.isnan(m["wall_normal_stiffness"])
    assert m["force_balance_max"] <= 1e-7  # measured on a copy relaxed on (granular moduli's polish)
    as_is = granular.moduli(compressed, rest_tolerance=0)
    assert as_is["polish_steps"] == 0
    assert as_is["pressure"] == pytest.approx(compressed.P_virial, rel=1e-6)
    assert m["bulk"] == pytest.approx(as_is["bulk"], rel=1e-2)
    with pytest.raises(ValueError, match="solver"):
        granular.moduli(compressed, solver="nosuch")


def test_lowest_modes_are_the_full_spectrum_s(compressed):
    full = granular.modes(compressed)
    low = granular.modes(compressed, count=5, vectors=True)
    assert full["full"] and full["trivial_removed"] == 2
    assert np.all(np.diff(full["omega2"]) >= 0)
    assert np.allclose(low["omega2"], full["omega2"][:5], rtol=1e-8)
    assert low["displacements"].shape == (2 * len(low["grains"]), 5)
    assert ((low["participation"] > 0) & (low["participation"] <= 1)).all()


def test_moduli_take_the_scenes_force_floor(compressed):
    """The polish measures the force balance against the scene's
    protocol.force_floor where the contact forces are below it: a floor of 0.5
    (the contact forces here are ~1e-2) needs fewer FIRE steps to 1e-7 than the
    default floor does, and measures the same moduli."""
    default = granular.moduli(compressed)
    floored = granular.World(granular.Scene("periodic", **{"protocol.force_floor": 0.5}), state=compressed).state
    m = granular.moduli(floored)
    assert 0 < m["polish_steps"] < default["polish_steps"]
    assert m["bulk"] == pytest.approx(default["bulk"], rel=1e-2)
    assert m["shear_pure"] == pytest.approx(default["shear_pure"], rel=1e-2)
