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


def test_ensemble_equals_the_cli_tables(granular_binary, tmp_path):
    import subprocess
    subprocess.run([granular_binary, "ensemble", "seed", "--seeds", "1-2", "--jobs", "2", "--out", str(tmp_path / "e"),
                    "--quiet"], check=True, capture_output=True)
    e = granular.ensemble("seed", seeds=range(1, 3), jobs=2)
    for table, csv in (("members", "seeds.csv"), ("summary", "summary.csv")):
        lines = (tmp_path / "e" / csv).read_text().splitlines()
        header = lines[0].split(",")
        assert list(e[table]) == header
        for k, name in enumerate(header):
            if name == "seconds":  # wall time (the CSV rounds it to ms)
                continue
            expected = np.array([float(c.split(",")[k]) if c.split(",")[k] else np.nan for c in lines[1:]])
            assert np.array_equal(e[table][name].astype(float), expected, equal_nan=True), (table, name)
    assert len(e["sweeps"]) == 2 and e["sweeps"][0]["nu"][0] == pytest.approx(0.75)
    with pytest.raises(granular.SceneError, match="at least 10"):
        granular.ensemble("seed", seeds=[1], sizes=[5])
