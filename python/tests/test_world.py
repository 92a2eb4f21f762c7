"""World: steps, relaxation, compression, live parameters, Ctrl-C, threads."""
import concurrent.futures
import os
import signal
import threading
import time

import numpy as np
import pytest

import granular


def test_step_relax_compress():
    w = granular.World("seed")
    assert w.nu == pytest.approx(0.45) and w.steps == 0
    w.step(10)
    assert w.steps == 10
    w.compress_to(0.8)
    assert w.nu == pytest.approx(0.8, rel=1e-12)
    steps = w.relax()
    s = w.state
    assert steps > 0 and s.at_rest == 1 and s.nu == pytest.approx(0.8, rel=1e-12)
    assert s.step == w.steps
    with pytest.raises(ValueError):
        w.compress_to(1.5)


def test_live_parameters():
    w = granular.World("seed")
    w["contact.gamma_n"] = 0.5
    assert w["contact.gamma_n"] == 0.5 and w.scene["contact.gamma_n"] == 0.5
    assert w["box.width"] == 10.0  # any scene key reads
    keys = [p["key"] for p in w.live_parameters()]
    assert "contact.gamma_n" in keys
    with pytest.raises(granular.SceneError, match="not a live parameter"):
        w["box.width"] = 12.0
    with pytest.raises(granular.SceneError, match="time.dt"):
        w["time.dt"] = 5.0  # past the stability bound, as the slider refuses it
    assert w["contact.gamma_n"] == 0.5  # a refused change changes nothing


def test_poke():
    w = granular.World("seed")
    w.compress_to(0.8)
    w.relax()
    x, y = w.state.positions[0]
    w.poke(0, x + 0.5, y, stiffness=0.1)
    w.step(100)
    assert w.poke_force > 0 and w.state.positions[0, 0] > x
    w.poke(0, x + 5.0, y, stiffness=0.1, max_force=0.01)  # far: the force stays at its bound
    assert abs(w.poke_force - 0.01) < 1e-12
    w.release()
    assert w.poke_force == 0
    with pytest.raises(granular.SceneError):
        w.poke(100000, 0, 0)


def test_continue_from_a_state():
    w = granular.World("seed")
    w.compress_to(0.8)
    w.relax()
    s = w.state
    v = granular.World("seed", state=s)
    assert np.array_equal(v.state.positions, s.positions)
    w.step(50)
    v.step(50)
    assert np.array_equal(v.state.positions, w.state.positions)  # the same steps, bit for bit


def interrupt_after(seconds):
    main = threading.main_thread().ident
    timer = threading.Timer(seconds, lambda: signal.pthread_kill(main, signal.SIGINT))
    timer.start()
    return timer


def test_keyboard_interrupt_stops_steps_and_leaves_the_world_usable():
    w = granular.World("teaching")
    w.compress_to(0.8)
    timer = interrupt_after(0.3)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        w.step(10**9)
    waited = time.monotonic() - start
    timer.join()
    assert waited < 1.3  # 0.3 s, and then within a second
    done = w.steps
    assert 0 < done < 10**9
    w.step(10)
    assert w.steps == done + 10
    assert w.relax() > 0 and w.state.at_rest == 1


def test_keyboard_interrupt_in_a_sweep_then_it_goes_on(cli_csv):
    reference = cli_csv("teaching").splitlines()
    r = granular.run("teaching")
    rows = [next(r)]
    timer = interrupt_after(0.2)
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        for _ in range(10**6):  # rows until the signal lands
            rows.append(next(r))
    timer.join()
    assert time.monotonic() - start < 1.2
    assert not r.done
    rows += list(r)  # the sweep goes on from where it stopped
    assert rows[-1].csv_row() == reference[-1]
    # Every row the sweep recorded is the CLI's, to the bit (r.rows loses none, even
    # to a signal that landed between next() and append()).
    header = reference[0].split(",")
    cells = [line.split(",") for line in reference[1:]]
    for k, name in enumerate(header):
        expected = np.array([float(c[k]) if c[k] else np.nan for c in cells])
        assert np.array_equal(r.rows[name].astype(float), expected, equal_nan=True), name


def sweep_rows(seed):
    w = granular.World(granular.Scene("seed", seed=seed))
    rows = []
    for nu in (0.78, 0.82, 0.86):
        w.compress_to(nu)
        w.relax()
        rows.append(w.state.csv_row())
    return rows


def test_two_worlds_in_two_threads():
    alone = [sweep_rows(1), sweep_rows(2)]
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        together = list(pool.map(sweep_rows, [1, 2]))
    assert together == alone


def test_one_world_in_two_threads_is_refused():
    w = granular.World("teaching")
    errors = []

    def other():
        time.sleep(0.1)
        try:
            w.step(1)
        except RuntimeError as e:
            errors.append(str(e))
    t = threading.Thread(target=other)
    t.start()
    w.step(30000)
    t.join()
    assert errors and "another thread" in errors[0]
