"""The tutorial script of docs/python.md runs, and makes its pictures."""
import os
import pathlib
import subprocess
import sys

import numpy as np

import granular

HERE = pathlib.Path(__file__).resolve().parent


def test_tutorial_runs(tmp_path):
    script = HERE.parent / "examples" / "tutorial.py"
    out = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True, text=True,
                         env=dict(os.environ, MPLBACKEND="Agg"))
    assert out.returncode == 0, out.stderr
    assert "nu_J = " in out.stdout
    for png in ("z_and_p.png", "state_at_nu_J.png"):
        assert (tmp_path / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_render_image_and_file(tmp_path):
    state = next(granular.run("seed"))
    image = granular.render(state, width=320, height=240)
    assert image.shape == (240, 320, 4) and image.dtype == np.uint8 and (image[..., 3] == 255).all()
    assert image[..., :3].std() > 10  # not a blank picture
    r = granular.Renderer(320, 240)
    again = r.render(state)
    assert np.array_equal(again, image)  # the same picture from a kept context
    assert r.render(state, tmp_path / "s.png") is None
    assert (tmp_path / "s.png").read_bytes()[:4] == b"\x89PNG"
    import pytest
    with pytest.raises(ValueError, match="color_by"):
        granular.render(state, color_by="rainbow")


def test_the_docs_show_the_script_that_runs():
    doc = (HERE.parent.parent / "docs" / "python.md").read_text()
    script = (HERE.parent / "examples" / "tutorial.py").read_text()
    assert "```python\n" + script + "```" in doc
