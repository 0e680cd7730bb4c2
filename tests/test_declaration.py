"""Each scene parameter is declared once, in Scene's fields; the sweeps, the tables, the command
line and the design maps are derived from that declaration."""
from dataclasses import fields

import numpy as np

import capstan_ocp as co
from capstan_ocp import cli_parser, scene, sweeps


def test_the_scene_declares_its_parameters():
    names = tuple(f.name for f in fields(co.Scene))
    assert scene.SCENE_FIELDS == names == ("f0", "d", "mu", "xi", "ell", "phi", "extensible")
    assert scene.SCALARS == names[:-1]
    sc = co.Scene(0.02, 5.0, 0.35)
    assert {k: getattr(sc, k) for k in scene.DEFAULTS} == scene.DEFAULTS  # the defaults are the Scene's own
    assert set(scene.HELP) == set(names) and scene.ANGLES == ("phi",)


def test_sweeps_and_tables_follow_the_declaration():
    assert sweeps.VARY == scene.SCALARS
    assert sweeps.COLUMNS[:len(scene.SCENE_FIELDS)] == scene.SCENE_FIELDS
    res = co.sweep([0.02], 5.0, 0.35, error=False)
    row = res.rows()[0]
    assert all(row[k] == getattr(res.scene, k) for k in scene.SCENE_FIELDS)
    assert all(res[0].as_dict()[k] == getattr(res.scene, k) for k in scene.SCENE_FIELDS)
    # A parameter left out of a sweep takes the Scene's default.
    assert all(getattr(res.scene, k) == v for k, v in scene.DEFAULTS.items())
    by_xi = co.sweep(np.array([1 / 12, 1 / 16]), 5.0, 0.35, vary="xi", f0=0.02, error=False)
    assert [s.scene.xi for s in by_xi] == [1 / 12, 1 / 16]


def test_the_command_line_follows_the_declaration():
    parser = cli_parser.build_parser()
    solve = parser._subparsers._group_actions[0].choices["solve"]
    positional = [a.dest for a in solve._actions if not a.option_strings]
    options = {a.dest: a for a in solve._actions if a.option_strings}
    assert positional == [k for k in scene.SCENE_FIELDS if k not in scene.DEFAULTS]
    for k, v in scene.DEFAULTS.items():
        assert k in options and options[k].help == scene.HELP[k]
        assert options[k].default == v or (k == "extensible" and options[k].default is False)
    sweep = parser._subparsers._group_actions[0].choices["sweep"]
    vary = [a for a in sweep._actions if a.dest == "vary"][0]
    assert tuple(vary.choices) == sweeps.VARY
