"""granular: a 2D granular-jamming simulator, scripted from Python.

    import granular
    for state in granular.run("seed"):      # the sweep, as `granular run seed`
        print(state.nu, state.Z_rattler_free, state.P_virial)
    nu_j, at_j = granular.jam("periodic")    # as `granular jam periodic`

docs/python.md has the tutorial and the reference.
"""
import tomllib as _tomllib

from ._granular import (  # noqa: F401
    Box,
    DivergenceError,
    Error,
    GraphicsError,
    InputError,
    NotAtRestError,
    OutputError,
    Renderer,
    Run,
    Scene,
    SceneError,
    State,
    World,
    __commit__,
    ensemble,
    jam,
    moduli,
    modes,
    render,
    results_header,
    run,
)


def _scene_item(self, key):
    """A scene key's value, dotted as in the file: scene["protocol.nu_end"]."""
    if key not in Scene.keys():
        raise KeyError(f"'{key}' is not a scene key (Scene.keys() lists them)")
    node = _tomllib.loads(self.to_toml())
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return None  # a key the file leaves out (an optional path, time.dt when derived)
        node = node[part]
    return node


def _scene_save(self, path):
    """Write the scene as a TOML file that Scene(path) reads back."""
    with open(path, "w") as f:
        f.write(self.to_toml())


Scene.__getitem__ = _scene_item
Scene.save = _scene_save

__all__ = [
    "Box", "DivergenceError", "Error", "GraphicsError", "InputError", "NotAtRestError", "OutputError",
    "Renderer", "Run", "Scene", "SceneError", "State", "World", "ensemble", "jam", "moduli", "modes", "render", "results_header", "run",
]
