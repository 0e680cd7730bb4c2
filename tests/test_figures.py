"""Every figure script's main() runs under the Agg backend on a reduced grid and writes a PNG."""
import importlib

import matplotlib
import pytest

import problems

matplotlib.use("Agg")


@pytest.mark.parametrize("name", problems.SCRIPTS)
def test_figure_script_main(tmp_path, name):
    path = importlib.import_module(f"problems.{name}").main(out_dir=tmp_path, quick=True)
    assert path.parent == tmp_path and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert path.stat().st_size > 10_000
