#!/usr/bin/python3
# Writes the colour maps the renderer embeds (app/render/colormap.cpp): 256 entries
# each, "r,g,b" in [0, 1], from matplotlib's perceptually uniform maps. Run once;
# the CSVs are committed as data so the build needs no Python.
#   /usr/bin/python3 assets/colormaps/make_colormaps.py
import os
import matplotlib

here = os.path.dirname(os.path.abspath(__file__))
for name in ("viridis", "magma", "cividis"):
    cmap = matplotlib.colormaps[name].resampled(256)
    with open(os.path.join(here, name + ".csv"), "w") as f:
        f.write("r,g,b\n")
        for i in range(256):
            r, g, b, _ = cmap(i)
            f.write(f"{r:.6f},{g:.6f},{b:.6f}\n")
