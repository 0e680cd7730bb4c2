"""The worked examples in the docstrings run and print what they say, in every module."""
import doctest
import re
import importlib
import pkgutil

import pytest

import capstan_ocp

#: Every module of the package: a docstring example anywhere is run, so none can go stale.
MODULES = sorted(m.name for m in pkgutil.walk_packages(capstan_ocp.__path__, "capstan_ocp.")
                 if not m.name.endswith("__main__"))  # (running it is the CLI)

#: Modules whose docstrings hold worked examples, with how many at least (a guard against an
#: example that silently stops being collected, e.g. by a lost ``>>>``).
EXAMPLES = {"capstan_ocp.solver": 2, "capstan_ocp.sweeps": 2, "capstan_ocp.limits": 2, "capstan_ocp.routes": 2,
            "capstan_ocp.route_solver": 2, "capstan_ocp.solution": 2, "capstan_ocp.grids": 2,
            "capstan_ocp.errors": 1, "capstan_ocp.files": 1, "capstan_ocp.stability": 1,
            "capstan_ocp.route_sweeps": 2, "capstan_ocp.sweep_results": 2}
EXAMPLES.update({"capstan_ocp.drive_string": 1, "capstan_ocp.string_routes": 2})  # (issue 27's string drive)
EXAMPLES.update({"capstan_ocp.drives": 1, "capstan_ocp.drive_sweeps": 1, "capstan_ocp.drive_units": 1})  # (its file, sweep, SI)
EXAMPLES.update({"capstan_ocp.drive_bending": 1})  # (issue 27's drive with bending)
EXAMPLES.update({"capstan_ocp.roots": 1})  # (the crossings' root finder)


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    # Each example starts from its own imports, as a reader copying it would (no module globals).
    finder, runner = doctest.DocTestFinder(), doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    tests = finder.find(module, globs={})
    for test in tests:
        runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.failed == 0
    assert result.attempted >= EXAMPLES.get(name, 0)


def test_every_module_with_examples_is_counted():
    """The table of modules with examples is the package's: an example added elsewhere joins it."""
    finder = doctest.DocTestFinder()
    with_examples = {name for name in MODULES
                     if any(t.examples for t in finder.find(importlib.import_module(name), globs={}))}
    assert with_examples == set(EXAMPLES)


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
    # The docstrings' Sphinx roles render as links (docs/_griffe/sphinx_roles.py), not as literal text.
    assert not re.search(r":(func|class|meth|mod|attr|data|exc):", api)
    assert 'href="#capstan_ocp.solve_route"' in api and 'href="#capstan_ocp.errors.NoEquilibriumError"' in api
    for page in ("model", "regimes", "limits", "guide", "examples", "string_limit", "accuracy"):
        assert (tmp_path / "site" / page / "index.html").exists()


def test_readme_links_point_at_files():
    text = (ROOT / "README.md").read_text()
    links = re.findall(r"\]\(([^)#]+)\)", text)
    assert links and all((ROOT / link).exists() for link in links if "://" not in link), links


def test_nothing_cites_the_formulation_file_outside_the_project():
    """The model is documented in docs/ (the project's own pages), not in a file the repository lacks."""
    for path in [*ROOT.glob("capstan_ocp/**/*.py"), *ROOT.glob("tests/*.py"), ROOT / "README.md",
                 *ROOT.glob("docs/*.md")]:
        if path.name != "test_docs.py":
            assert "FORMULATION" not in path.read_text(), path
