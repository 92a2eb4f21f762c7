"""The sweep from Python is `granular run`'s, bit for bit."""
import numpy as np
import pytest

import granular


def test_seed_sweep_equals_the_cli_csv(cli_csv):
    reference = cli_csv("seed").splitlines()
    states = list(granular.run("seed"))
    lines = [granular.results_header()] + [s.csv_row() for s in states]
    assert lines == reference
    # The numbers themselves, not only their text: each value is the CSV's double.
    header = reference[0].split(",")
    for state, line in zip(states, reference[1:]):
        for name, text in zip(header, line.split(",")):
            value = state[name]
            if text == "":
                assert np.isnan(value), name
            else:
                assert value == (int(text) if isinstance(value, int) else float(text)), name


def test_periodic_sweep_equals_the_cli_csv(cli_csv):
    reference = cli_csv("periodic", "protocol.nu_end=0.84")
    r = granular.run(granular.Scene("periodic", **{"protocol.nu_end": 0.84}))
    lines = [granular.results_header()] + [s.csv_row() for s in r]
    assert "\n".join(lines) + "\n" == reference
    assert r.done
    rows = r.rows
    assert rows["nu"].dtype == np.float64 and rows["index"].dtype == np.int64
    assert len(rows["Z_rattler_free"]) == len(lines) - 1
    assert r.nu_c()["summary"].startswith("nu_c")


def test_jam_equals_the_cli(granular_binary, tmp_path):
    import re
    import subprocess
    out = subprocess.run([granular_binary, "jam", "periodic", "--quiet", "--out", str(tmp_path / "j.csv")],
                         check=True, capture_output=True, text=True).stdout
    nu_j, state = granular.jam("periodic")
    assert f"nu_J = {nu_j:.6f}" in out
    z = float(re.search(r"Z_rf = ([0-9.]+)", out).group(1))
    assert round(state.Z_rattler_free, 3) == z and state.at_rest == 1
    assert state.nu == pytest.approx(nu_j, rel=1e-12)  # measured from the box: to round-off
    # Its configuration file is the CLI's, byte for byte.
    state.to_configuration(tmp_path / "py.csv")
    assert (tmp_path / "py.csv").read_bytes() == (tmp_path / "j.csv").read_bytes()
