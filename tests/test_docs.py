"""The worked examples in the docstrings run and print what they say."""
import doctest

import pytest

import capstan_ocp.limits
import capstan_ocp.route_solver
import capstan_ocp.routes
import capstan_ocp.solver
import capstan_ocp.sweeps


@pytest.mark.parametrize("module,least", [(capstan_ocp.solver, 2), (capstan_ocp.sweeps, 2), (capstan_ocp.limits, 2),
                                         (capstan_ocp.routes, 2), (capstan_ocp.route_solver, 2)])
def test_docstring_examples(module, least):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted >= least and result.failed == 0


ROOT = __import__("pathlib").Path(__file__).resolve().parents[1]


def test_documentation_site_builds_strictly(tmp_path):
    """mkdocs in strict mode: a broken link, a missing page or an API reference to an object that
    does not exist fails the build (and so this test)."""
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(tmp_path / "site")],
                          cwd=ROOT, capture_output=True, text=True, env={**__import__("os").environ,
                                                                          "NO_MKDOCS_2_WARNING": "1"})
    assert proc.returncode == 0, proc.stderr[-3000:]
    api = (tmp_path / "site" / "api" / "index.html").read_text()
    for name in ("capstan_ocp.solve", "capstan_ocp.Solution", "capstan_ocp.sweep_grid", "capstan_ocp.Belt"):
        assert f'id="{name}"' in api, name  # each documented object has its anchor
    for page in ("model", "regimes", "limits", "guide", "examples", "string_limit", "accuracy"):
        assert (tmp_path / "site" / page / "index.html").exists()


def test_readme_links_point_at_files():
    import re

    text = (ROOT / "README.md").read_text()
    links = re.findall(r"\]\(([^)#]+)\)", text)
    assert links and all((ROOT / link).exists() for link in links if "://" not in link), links


def test_nothing_cites_the_formulation_file_outside_the_project():
    """The model is documented in docs/ (the project's own pages), not in a file the repository lacks."""
    for path in [*ROOT.glob("capstan_ocp/**/*.py"), *ROOT.glob("tests/*.py"), ROOT / "README.md",
                 *ROOT.glob("docs/*.md")]:
        if path.name != "test_docs.py":
            assert "FORMULATION" not in path.read_text(), path
