"""A belt drive with bending along its load: from zero torque to the given torques, and on to gross slip.

The steps of :func:`capstan_ocp.drive_bending.solve_drive` (docs/drives.md, "With bending"):
:func:`start_at_zero_torque` solves the loop at zero torque from the string loop (B8), where every
pulley sticks; :func:`march` continues in the factor on the load torques, switching each pulley
between its regimes where its solution leaves one (B6, B10, B14, B15) and checking every sign
condition; :func:`locate_gross_slip` marches on until a pulley's hold is nearly exhausted and
solves for the factor at which it is (B13).
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from .drive_bending_nlp import (POINTS, Structure, loop_nlp, loop_parameters, solve_once, string_start,
                                string_walk, two_sided_widths)
from .errors import ConvergenceError, NoEquilibriumError

__all__ = ["start_at_zero_torque", "march", "locate_gross_slip", "refuse_frictionless", "tension_signs"]

#: Margins below this are violations (the sign conditions are scaled to order one).
MARGIN_TOL = -1e-9
#: How negative a slip arc (rad) may come out and count as none: the discretisation's error in a
#: torque that is exactly 0 (the driver's at zero load) makes it about +-1e-8 rad on small pulleys.
SLIP_TOL = 1e-6


def refuse_frictionless(drive) -> None:
    """NoEquilibriumError where a pulley that must carry a torque (a load, or the driver of loads) has mu = 0."""
    loaded = drive.driver_torque != 0
    for i, q in enumerate(drive.pulleys):
        if q.mu == 0 and (q.torque != 0 or (i == drive.driver and loaded)):
            raise NoEquilibriumError(f"gross slip: pulley {i} cannot transmit its torque, it has no friction (mu = 0)")


def tension_signs(drive) -> tuple:
    """``s_i``: +1 where the tension rises along travel (a load, an idler), -1 where it falls (the driver)."""
    out = []
    for i, q in enumerate(drive.pulleys):
        Q = -drive.driver_torque if i == drive.driver else q.torque
        out.append(-1 if (Q < 0 or (i == drive.driver and Q == 0)) else 1)
    return tuple(out)


def start_at_zero_torque(drive, xi, mesh, T0):
    """The system for this drive and mesh, solved at zero torque (B8): ``(ctx, w)``."""
    p, N, d = drive.pulleys, len(drive.pulleys), drive.driver
    R = np.array([q.R for q in p])
    ell = math.sqrt(xi / T0)
    ab, ac, th, offset = string_walk(drive)
    spans = drive.loop.spans
    # The first and last intervals a quarter of the elastica length at mesh = 48, shrinking as 1 / mesh.
    widths = tuple(tuple(two_sided_widths(mesh, min(1.0 / mesh, 12.0 / mesh * ell / max(L, 1e-9)))) for L in spans)
    # An idler is one frictionless arc, a load or the driver an arc; wrapped by less than the elastica can
    # follow (2 l / R), a point (B10): an idler's frictionless, a loaded one's with its friction.
    small = [drive.loop.wraps[i] < 2 * ell / q.R for i, q in enumerate(p)]
    kinds = tuple(("point" if small[i] else "idler") if (i != d and q.torque == 0)
                  else ("loaded_point" if small[i] else "arc") for i, q in enumerate(p))
    ls = float(max(spans.max(), R.max()))
    ks = float(1 / R.min())
    switched = set()
    for _attempt in range(N + 1):
        st = Structure(tuple(float(q.sigma) for q in p), tension_signs(drive), tuple([0.0] * (N - 1) + [offset]), widths,
                        8, d, kinds)
        nlp = loop_nlp(st)
        slip = np.array([0.0 if (s > 0) else 1.0 for s in st.signs])
        # (1) zero torque, span 0 at the pretension (mode 0): its length is L0.
        par = loop_parameters(nlp, drive, xi, 1.0, T0, 0.0, 0.0, slip, ls, ks)
        w = solve_once(nlp, string_start(drive, nlp, st, par, xi, T0, ab, ac, th), par)
        v = nlp.values(w, par)
        # An arc that comes out negative at zero torque is a point after all (an idler's, or a loaded one's);
        # a point that would bend the belt into its pulley there is an arc (each pulley switched once).
        flat = [i for i in range(N) if kinds[i] in ("idler", "arc") and v[f"wa{i}"] < 0 and i not in switched]
        m = nlp.margins(w, par)
        bent = [i for i in range(N) if kinds[i] in POINTS and m[f"curvature{i}"] < MARGIN_TOL and i not in switched]
        if not flat and not bent:
            break
        k = (flat + bent)[0]
        switched.add(k)
        swap = {"idler": "point", "arc": "loaded_point", "point": "idler", "loaded_point": "arc"}
        kinds = tuple(swap[kind] if j == k else kind for j, kind in enumerate(kinds))
    ctx = dict(nlp=nlp, drive=drive, xi=xi, T0=T0, slip=slip, ls=ls, ks=ks, st=st)
    _check(nlp, w, par, st, "at zero torque")
    L0 = float(nlp.values(w, par)["L"]) if drive.length is None else float(drive.length)
    ctx["L0"] = L0
    if drive.length is not None:
        w = solve_once(nlp, w, loop_parameters(nlp, drive, xi, L0, T0, 1.0, 0.0, slip, ls, ks))
    return ctx, w


def march(ctx, w, lam, target, steps, check=True):
    """Continuation in the load factor from ``lam`` to ``target`` (steps halved on a failure), each
    rising pulley switched between sticking and slipping where it leaves its regime (B6).

    Returns the solution and its parameters at ``target``; raises NoEquilibriumError where a margin
    fails (``check``), ConvergenceError where the steps shrink below 1e-3 of the way.
    """
    nlp, st, slip, N = ctx["nlp"], ctx["st"], ctx["slip"], len(ctx["st"].signs)
    step = (target - lam) / steps
    par = loop_parameters(nlp, ctx["drive"], ctx["xi"], ctx["L0"], ctx["T0"], 1.0, lam, slip, ctx["ls"], ctx["ks"])
    while (target - lam) * step > 0:
        nxt = target if abs(target - lam) <= abs(step) * (1 + 1e-12) else lam + step
        for _switch in range(2 * N + 1):
            par = loop_parameters(nlp, ctx["drive"], ctx["xi"], ctx["L0"], ctx["T0"], 1.0, nxt, slip, ctx["ls"], ctx["ks"])
            try:
                w1 = solve_once(nlp, w, par)
            except ConvergenceError:
                w1 = None
                break
            m = nlp.margins(w1, par)
            bent = _bent_points(st, m)
            if bent:  # (B10) the point would bend the belt into the pulley: it becomes an arc
                w = _point_to_arc(ctx, w1, par, bent[0])
                nlp, st = ctx["nlp"], ctx["st"]
                continue
            if not _switch_regimes(nlp, w1, par, st, slip, ctx["drive"].pulleys):
                break
        if w1 is None:
            step /= 2
            if abs(step) < 1e-3 * abs(target):
                raise ConvergenceError(f"solve_drive: IPOPT failed along the load torques at {lam:.4g} times them "
                                       f"(the step was halved to {step:.1e})")
            continue
        w, lam = w1, nxt
        if check:
            _check(nlp, w, par, st, "at the given torques" if lam == 1 else f"at {lam:.4g} times the load torques")
    return w, par


def _bent_points(st, m) -> list:
    """The point contacts whose curvature margin fails (B10): each becomes an arc (:func:`_point_to_arc`)."""
    return [i for i, k in enumerate(st.kinds) if k in POINTS and m[f"curvature{i}"] < MARGIN_TOL]


def _point_to_arc(ctx, w, par, i):
    """The structure with pulley i's point contact made an arc (B10), and the start on it from a point
    solution ``w``: an arc of 1e-3 rad centred on the point, its normal force split between its two
    ends, the spans unchanged. An idler's arc is frictionless; a load's sticks (B6), its lift-off's
    friction the point's, ``f = Q / (R - 1/2)`` both; the driver's is past its adhesion arc (B14), a slip
    arc of 1e-3 rad after its touch-down's friction ``f_b = -f`` (the point's, which drags the belt)."""
    nlp, st = ctx["nlp"], ctx["st"]
    scale = np.asarray(nlp.scales(par)).ravel()
    vals = {}
    for b in nlp.U.blocks:
        block = b.view(w * scale)
        for r, name in enumerate(b.physical):
            vals[name] = block[r] if b.cols > 1 else float(block[r, 0])
    out = nlp.values(w, par)
    q = ctx["drive"].pulleys[i]
    sg, eps, j = q.sigma, 1e-3, (i - 1) % len(st.kinds)
    alpha = vals.pop(f"ab{i}")
    lam = vals.pop(f"lb{i}")
    loaded = st.kinds[i] == "loaded_point"
    friction = vals.pop(f"fp{i}") if loaded else 0.0
    for k in (f"kp{i}", f"noutx{i}", f"nouty{i}"):
        vals.pop(k)
    th = alpha - sg * np.pi / 2
    n1_in = float(out[f"nx{j}"] * math.cos(th) + out[f"ny{j}"] * math.sin(th))  # the arriving span's strain
    if loaded and st.signs[i] < 0:
        vals.update({f"ab{i}": alpha + sg * eps / 2, f"wa{i}": 0.0, f"ws{i}": eps, f"lb{i}": lam / 2,
                     f"n1a{i}": n1_in + friction, f"n1e{i}": n1_in + friction, f"nte{i}": lam / 2, f"fb{i}": -friction})
        ctx["slip"][i] = 2.0  # past its adhesion arc: the march switches it back where f_b would turn negative
    else:
        vals.update({f"ab{i}": alpha + sg * eps / 2, f"wa{i}": eps, f"ws{i}": 0.0, f"lb{i}": lam / 2,
                     f"lc{i}": lam / 2, f"fc{i}": friction, f"n2s{i}": 0.0, f"n1a{i}": n1_in})
        if loaded:
            ctx["slip"][i] = 0.0  # a load's arc, sticking (B6): the march switches it on where it slips
    kinds = tuple(("arc" if loaded else "idler") if k == i else kind for k, kind in enumerate(st.kinds))
    st = replace(st, kinds=kinds)
    nlp = loop_nlp(st)
    ctx.update(nlp=nlp, st=st)
    return nlp.U.pack(vals, np.asarray(nlp.scales(par)).ravel())


def locate_gross_slip(ctx, w, sol):
    """(B13) The factor lam* on the load torques at gross slip, and the pulley that slips first.

    March past the drive's factor (``sol.drive.factor``, where ``w`` is solved) toward creep theory's
    lam* (halving the step) until one more step would
    exhaust a pulley (:func:`_exhaustion` < 0) or fail; take the pulley nearest to exhaustion; solve
    for lam with its exhaustion = 0 (``gross``); check every other margin there. An idler's point
    contact that the belt would be bent into there (B10) becomes an arc, and the limit is solved
    again on that structure (the march switches it so too, where it meets the switch on its way).
    """
    drive = ctx["drive"]
    string_factor = sol.string.max_factor if sol.string is not None and sol.string.max_factor else 2.0
    lam = float(sol.drive.factor)
    par = loop_parameters(ctx["nlp"], drive, ctx["xi"], ctx["L0"], ctx["T0"], 1.0, lam, ctx["slip"], ctx["ls"],
                          ctx["ks"])
    step = max(string_factor - lam, 0.05) / 4
    while step > 1e-3:
        saved = (ctx["nlp"], ctx["st"], ctx["slip"].copy())
        try:
            w1, par1 = march(ctx, w, lam, lam + step, 1, check=False)
        except ConvergenceError:
            w1 = None
        if w1 is None or min(_exhaustion(ctx["nlp"], w1, par1, ctx["st"]).values()) < 0:
            ctx["nlp"], ctx["st"] = saved[:2]  # (the march may have made a point an arc on its way)
            ctx["slip"][:] = saved[2]
            step /= 2
            continue
        w, lam, par = w1, lam + step, par1
    nlp, st = ctx["nlp"], ctx["st"]
    left = _exhaustion(nlp, w, par, st)
    first = min(left, key=left.get)
    gpar = loop_parameters(nlp, drive, ctx["xi"], ctx["L0"], ctx["T0"], 1.0, lam, ctx["slip"], ctx["ls"], ctx["ks"],
                           gross=first)
    wg = solve_once(nlp, w, gpar)
    for _point in range(len(st.kinds)):
        m = nlp.margins(wg, gpar)
        bent = _bent_points(st, m)
        if not bent:
            break
        wg = solve_once(ctx["nlp"], _point_to_arc(ctx, wg, gpar, bent[0]), gpar)  # (B10), between lam and lam*
        nlp, st = ctx["nlp"], ctx["st"]
    _check(nlp, wg, gpar, st, "at the gross-slip limit")
    factor = float(nlp.values(wg, gpar)["lam"])
    return factor, first, wg, gpar


def _switch_regimes(nlp, w, par, st, slip, pulleys) -> bool:
    """Switch each pulley's regime where its solution leaves it: a rising one between sticking (0) and
    slipping (1) (B6); a falling one from its adhesion arc (1) to its touch-down's point friction (2)
    where the adhesion arc would turn negative, and back where that friction would (B14)."""
    v = nlp.values(w, par)
    changed = False
    for i, s in enumerate(st.signs):
        if st.kinds[i] != "arc":
            continue
        if s < 0:
            if slip[i] == 1 and v[f"wa{i}"] < 0:
                slip[i], changed = 2.0, True
            elif slip[i] == 2 and v[f"fb{i}"] < 0:
                slip[i], changed = 1.0, True
            continue
        mu = pulleys[i].mu
        if slip[i] == 0 and v[f"fc{i}"] > mu * v[f"lc{i}"] * (1 + 1e-12):
            slip[i], changed = 1.0, True
        elif slip[i] == 1 and v[f"ws{i}"] < 0:
            slip[i], changed = 0.0, True
        elif slip[i] == 1 and v[f"wa{i}"] < 0:
            slip[i], changed = 2.0, True
        elif slip[i] == 2 and v[f"lab{i}"] < 0:
            slip[i], changed = 1.0, True
    return changed


def _exhaustion(nlp, w, par, st) -> dict:
    """Each arc pulley's remaining hold, normalised, <= 0 at gross slip (B13, B14): a rising pulley's
    adhesion arc (rad); a falling one's ``1 - fb / (mu lb)`` once its adhesion arc is gone (1 before)."""
    v = nlp.values(w, par)
    out = {}
    for i, s in enumerate(st.signs):
        if st.kinds[i] == "loaded_point":  # (B10) the point's friction against its limit mu lambda
            mu = par[nlp.param_names.index(f"mu{i}")]
            out[i] = float(1 - s * v[f"fc{i}"] / (mu * v[f"lb{i}"]))
            continue
        if st.kinds[i] != "arc":
            continue
        if s > 0 and par[nlp.param_names.index(f"td{i}")] == 1:
            out[i] = float(v[f"lb{i}"] / (v[f"lb{i}"] + v[f"lab{i}"]))
        elif s > 0:
            out[i] = 1.0 + float(v[f"wa{i}"])
        elif par[nlp.param_names.index(f"td{i}")] == 1:
            mu = par[nlp.param_names.index(f"mu{i}")]
            out[i] = float(1 - v[f"fb{i}"] / (mu * (v[f"lb{i}"] + v[f"lab{i}"]))) if mu > 0 else -1.0
        else:
            out[i] = 1.0 + float(v[f"wa{i}"])
    return out


def _check(nlp, w, par, st, where):
    """Raise NoEquilibriumError where a sign condition fails: gross slip first, then any other."""
    m = nlp.margins(w, par)
    for i in range(len(st.signs)):
        if st.kinds[i] == "loaded_point" and m[f"friction_limit_point{i}"] < MARGIN_TOL:
            raise NoEquilibriumError(f"gross slip {where}: the point contact of pulley {i} slides whole (its friction "
                                     f"would pass mu times its normal force: margin "
                                     f"{m[f'friction_limit_point{i}']:.3g} T0), friction cannot hold the torques")
        if st.kinds[i] == "arc" and st.signs[i] > 0 and m[f"lambda_b{i}"] < MARGIN_TOL:
            raise NoEquilibriumError(f"gross slip {where}: the whole contact of pulley {i} slides (its slip arc "
                                     f"fills it and its touch-down's normal force would pull), friction cannot "
                                     f"hold the torques")
        if st.kinds[i] == "arc" and st.signs[i] < 0 and m[f"friction_limit_touchdown{i}"] < MARGIN_TOL:
            raise NoEquilibriumError(f"gross slip {where}: the whole contact of pulley {i} slides (its touch-down's "
                                     f"friction would pass mu times its normal force), friction cannot hold "
                                     f"the torques")
        if st.kinds[i] == "loaded_point" and m[f"curvature{i}"] < MARGIN_TOL:
            # (B10) The belt would bend into the pulley beside the point (the march makes such a point an
            # arc; this is where that arc was not found, at zero torque).
            raise NoEquilibriumError(f"solve_drive: no admissible equilibrium {where}: the point contact of pulley {i} "
                                     f"would bend the belt into it (curvature margin {m[f'curvature{i}']:.3g}), and "
                                     f"no arc was found in its place")
    # A slip arc's wrap is held to SLIP_TOL rad: at zero torque the driver's is the discretisation's
    # error in its torque (about 1e-8 rad on small pulleys), of either sign; so is the sign of a driver's
    # point friction, s f / T0 (about 1e-9 at mesh 48).
    held = ("wrap_slip", "friction_sign")
    bad = [k for k, v in m.items() if v < (-SLIP_TOL if k.startswith(held) else MARGIN_TOL)]
    # No penetration: every span's nodes stay outside every pulley's contact circle.
    v = nlp.values(w, par)
    names = nlp.param_names
    for j in range(len(st.signs)):
        x, y = v[f"x{j}"], v[f"y{j}"]
        for i in range(len(st.signs)):
            R, cx, cy = (par[names.index(f"{k}{i}")] for k in ("R", "cx", "cy"))
            if np.min(np.hypot(x - cx, y - cy) - R) / R < MARGIN_TOL:
                bad.append(f"clearance of span {j} from pulley {i}")
    if bad:
        raise NoEquilibriumError(f"solve_drive: no admissible equilibrium of this contact structure {where}: "
                                 f"{', '.join(bad)} < 0")
