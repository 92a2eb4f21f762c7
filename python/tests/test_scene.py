"""Scenes and errors: the command line's messages, one class per exit code."""
import pickle

import pytest

import granular


def test_presets_and_overrides():
    assert "seed" in granular.Scene.presets() and "periodic" in granular.Scene.presets()
    s = granular.Scene("periodic", seed=3, **{"protocol.nu_end": 0.86})
    assert s.name == "periodic" and s.seed == 3 and s.periodic
    assert s["protocol.nu_end"] == 0.86
    assert s["grains.count"] == 500
    assert "periodic" in repr(s)
    t = s.replace(**{"grains.count": 200})
    assert t["grains.count"] == 200 and s["grains.count"] == 500
    assert pickle.loads(pickle.dumps(s)) == s


def test_toml_round_trip(tmp_path):
    s = granular.Scene("seed", **{"contact.gamma_n": 0.1 + 0.2})  # not a short decimal: every bit counts
    s.save(tmp_path / "s.toml")
    back = granular.Scene(tmp_path / "s.toml")
    assert back == s and back["contact.gamma_n"] == 0.1 + 0.2


def test_error_classes_carry_exit_codes():
    assert issubclass(granular.SceneError, granular.Error) and issubclass(granular.SceneError, ValueError)
    codes = {granular.SceneError: 2, granular.InputError: 3, granular.OutputError: 4, granular.DivergenceError: 5,
             granular.NotAtRestError: 6, granular.GraphicsError: 7}
    for cls, code in codes.items():
        assert cls.exit_code == code


def test_bad_key_is_a_scene_error_with_the_cli_message():
    with pytest.raises(granular.SceneError, match="protocol.nu_ed") as e:
        granular.Scene("seed", **{"protocol.nu_ed": 0.8})
    assert "nu_end" in str(e.value)  # did you mean
    assert e.value.exit_code == 2


def test_bad_value_and_bad_seed():
    with pytest.raises(granular.SceneError, match="grains.count"):
        granular.Scene("seed", **{"grains.count": -5})
    with pytest.raises(granular.SceneError, match="is not a seed"):
        granular.Scene("seed", seed=-1)
    with pytest.raises(TypeError):
        granular.Scene("seed", **{"box.width": [1, 2]})


def test_missing_file_is_an_input_error():
    with pytest.raises(granular.InputError, match="no_such_scene.toml") as e:
        granular.Scene("no_such_scene.toml")
    assert e.value.exit_code == 3


def test_unstable_dt_is_a_scene_error():
    with pytest.raises(granular.SceneError, match="time.dt = 2"):
        granular.World(granular.Scene("seed", **{"time.dt": 2}))


def test_divergence_error():
    # The command line's runaway_divergence case (tests/cli/cli_test.sh).
    scene = granular.Scene("seed", **{"protocol.step": 0.1, "protocol.nu_end": 0.95, "time.dt_fraction": 0.12})
    with pytest.raises(granular.DivergenceError, match=r"step [0-9]+ \(t = ") as e:
        for _ in granular.run(scene):
            pass
    assert e.value.exit_code == 5


def test_not_at_rest_error():
    scene = granular.Scene("seed", **{"protocol.relaxation_threshold": 1e-14, "protocol.max_relax_steps": 3000})
    with pytest.raises(granular.NotAtRestError, match="protocol.max_relax_steps = 3000"):
        next(granular.run(scene))


def test_output_error(tmp_path):
    (state,) = [next(granular.run("seed"))]
    with pytest.raises(granular.OutputError):
        state.to_configuration(tmp_path / "no" / "such" / "folder.csv")
