#!/usr/bin/python3
"""The tutorial of docs/python.md: the periodic scene compressed, its jamming
point found, Z and P plotted against nu - nu_J, the state at nu_J drawn.

    PYTHONPATH=build/release/python /usr/bin/python3 python/examples/tutorial.py [OUT_DIR]

The tests run it (python/tests/test_tutorial.py), so it cannot rot.
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files, no window
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import granular  # noqa: E402

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

# 1. The periodic preset (500 grains), its sweep from nu = 0.80 to 0.88: one
#    State per packing at rest, the rows `granular run periodic` writes.
scene = granular.Scene("periodic")
sweep = granular.run(scene)
for state in sweep:
    print(f"nu = {state.nu:.2f}  Z_rf = {state.Z_rattler_free:.3f}  P = {state.P_virial:.3g}")
rows = sweep.rows  # every CSV column as a numpy array

# 2. The jamming point of the packing at nu_start, as `granular jam periodic`.
nu_j, at_j = granular.jam(scene, tolerance=1e-4)
print(f"nu_J = {nu_j:.6f}: Z_rf = {at_j.Z_rattler_free:.3f}, {at_j['rattlers']} rattlers")

# 3. Above nu_J: the jammed state compressed step by step and relaxed to rest,
#    as an ensemble member does (O'Hern et al. 2003).
world = granular.World(scene, state=at_j)
dnu = np.logspace(-4, -1.5, 6)
z_above, p_above = [], []
for d in dnu:
    world.compress_to(nu_j + d)
    world.relax()
    s = world.state
    z_above.append(s.Z_rattler_free)
    p_above.append(s.P_virial)
    print(f"nu - nu_J = {d:.2e}  Z_rf - Z_c = {s.Z_rattler_free - at_j.Z_rattler_free:.3f}  P = {s.P_virial:.3g}")

# 4. Z and P against nu - nu_J.
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.6))
left.plot(rows["nu"] - nu_j, rows["Z_rattler_free"], "o-", label="sweep (steps of 0.01)")
left.plot(dnu, z_above, "s-", label="from the state at nu_J")
left.axvline(0.0, color="grey", lw=0.8)
left.set_xlabel(r"$\nu - \nu_J$")
left.set_ylabel(r"$Z$ (rattler-free)")
left.legend()
right.loglog(dnu, p_above, "s-", label="P")
right.loglog(dnu, p_above[-1] * dnu / dnu[-1], "--", color="grey", label=r"$\propto (\nu - \nu_J)$")
right.set_xlabel(r"$\nu - \nu_J$")
right.set_ylabel(r"$P$ (virial)")
right.legend()
fig.suptitle(f"{scene.name}: {scene.grains} grains, nu_J = {nu_j:.4f}")
fig.tight_layout()
fig.savefig(out / "z_and_p.png", dpi=100)

# 5. The state at nu_J, drawn by the renderer `granular render` uses.
granular.render(at_j, out / "state_at_nu_J.png", width=600, height=600, color_by="force")
image = granular.render(at_j, width=200, height=200)  # or as an H x W x 4 array
print(f"wrote {out / 'z_and_p.png'} and {out / 'state_at_nu_J.png'}; image {image.shape}")
