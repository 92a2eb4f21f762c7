"""Shared by the tests: the command line's binary (the reference for the CSV)."""
import os
import subprocess

import pytest


@pytest.fixture(scope="session")
def granular_binary():
    path = os.environ.get("GRANULAR_BINARY")
    if not path:
        pytest.fail("GRANULAR_BINARY is not set: run the tests through ctest (-R python), which sets it")
    return path


@pytest.fixture(scope="session")
def cli_csv(granular_binary, tmp_path_factory):
    """The results CSV `granular run SCENE --quiet` writes, by scene name."""
    made = {}

    def csv(scene, *sets):
        key = (scene, sets)
        if key not in made:
            out = tmp_path_factory.mktemp("cli") / "r.csv"
            args = [granular_binary, "run", scene, "--quiet", "--out", str(out)]
            for s in sets:
                args += ["--set", s]
            subprocess.run(args, check=True, capture_output=True)
            made[key] = out.read_text()
        return made[key]

    return csv
