"""`ligafab verify`: masks, plan, FMUs and co-simulation of a design, judged against its targets.

Pipeline (each stage's output feeds the next; everything is built in a temporary sibling of the
output folder which then replaces it, so a killed run leaves the previous report or none):

1. load the design and its process recipe;
2. masks: write them and read the as-drawn geometry back (ligafab.layout), when available;
3. plating plan of the process for the masks' open areas (ligafab.process.planner);
4. as-fabricated parameters with their sources (ligafab.cosim.asfab);
5. FMUs (ligafab.fmus.package), cached by model sources + parameter values;
6. system.ssp: the drive, 12 thermal actuator sets, 3 linear motors and the manipulator;
7. co-simulation with ligafab's fixed-step Gauss-Seidel master (ligafab.cosim.master);
8. targets and verdict (ligafab.cosim.targets), workspace by Monte Carlo (ligafab.fmus.manipulator);
9. report.json, traces.csv, plots, report.html.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ligafab import __version__
from ligafab.errors import LigafabError

from . import asfab as asfab_mod
from . import targets as T
from .system import (LIMBS, MODEL_FILES, SETS, build_system, drive_name, expected_variables, lm_name,
                     ta_name)

REPORT_FORMAT = "ligafab.verify/1"
DEFAULT_STEP = 1e-3          # s, communication step (halving it moves every figure < 0.3 %)
SETTLE_TIME = 0.3            # s simulated after the last waypoint so the last cycle completes
WORKSPACE_SAMPLES = 200_000
WORKSPACE_SEED = 20261213
IC_CAP = 0.4975              # (I_c / I_m)^2 at most 0.995 / 2 (the drive's ideal case needs <= 1/2)
SIDES_PER_SET = 2            # a set = two inversely symmetric actuators, one ThermalActuator each side
MODELS = ("Drive", "ThermalActuator", "LinearMotor", "Manipulator")


def sha256_file(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()


def _round(obj, digits: int = 10):
    """Numbers to `digits` significant digits (stable JSON), recursively."""
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        v = float(obj)
        if not math.isfinite(v):
            return None
        return float(f"{v:.{digits}g}")
    if isinstance(obj, dict):
        return {str(k): _round(v, digits) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [_round(v, digits) for v in obj]
    return str(obj)


# ---------------------------------------------------------------------------------- FMU cache

def _fmu_source_digest() -> str:
    import ligafab.fmus as fmus_pkg
    root = Path(fmus_pkg.__file__).resolve().parent
    h = hashlib.sha256()
    files = sorted(p for p in (root / "c").rglob("*") if p.is_file() and p.suffix in (".c", ".h", ".yaml", ".txt"))
    files += [root / "package.py", root / "codegen.py"]
    for p in files:
        if p.exists():
            h.update(str(p.relative_to(root)).encode())
            h.update(b"\0")
            h.update(p.read_bytes())
    h.update(__version__.encode())
    return h.hexdigest()


def cached_fmu(model: str, start_values: dict[str, Any], cache: Path | None = None) -> Path:
    """The FMI 2.0 FMU of `model` with these start values, built once (cache keyed by the model
    sources and the values)."""
    from ligafab.fmus import package
    from ligafab.fmus.build import cache_root

    key = hashlib.sha256(json.dumps({"model": model, "src": _fmu_source_digest(),
                                     "start": _round(start_values, 17)}, sort_keys=True).encode()).hexdigest()
    folder = (cache or cache_root()) / "verify-fmus" / key[:24]
    path = folder / f"{model}.fmu"
    if not path.exists():
        package.build_fmu(model, path, fmi_version=2, start_values=start_values)
    return path


# ------------------------------------------------------------------------------- stages

@dataclass
class Stage:
    """What one run produced, for the report."""
    design: Any = None
    design_path: Path | None = None
    geometry: dict | None = None
    manifest: Any = None
    die_preview: bytes | str | None = None
    masks_note: str = ""
    plan: Any = None
    af: Any = None
    fmus: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)
    timings: dict = field(default_factory=dict)


def _masks(stage: Stage, workdir: Path) -> None:
    """Write the masks (ligafab.layout) and read the as-drawn geometry back when the layout
    offers a read-back (`measure`); the manifest's open areas feed the plating plan."""
    try:
        from ligafab.layout import masks as masks_mod
    except ModuleNotFoundError as exc:
        if not (exc.name or "").startswith("ligafab.layout"):
            raise
        stage.masks_note = "mask layout not available: geometry and open areas from the design"
        stage.notes.append(stage.masks_note)
        return
    from ligafab.process.manifest import load_manifest

    out = workdir / "masks"
    manifest = _cached_masks(stage.design, out, masks_mod)
    stage.manifest = load_manifest(out / "manifest.json")
    previews = manifest.get("previews", {})
    if previews.get("png") and (out / previews["png"]).exists():
        stage.die_preview = (out / previews["png"]).read_bytes()
    elif previews.get("svg") and (out / previews["svg"]).exists():
        stage.die_preview = (out / previews["svg"]).read_text(encoding="utf-8")
    measure = None
    for modname in ("ligafab.layout.measure", "ligafab.layout.masks", "ligafab.layout.writer"):
        try:
            mod = __import__(modname, fromlist=["measure"])
        except ModuleNotFoundError:
            continue
        measure = getattr(mod, "measure", None)
        if measure is not None:
            break
    if measure is None:
        stage.masks_note = ("masks written (open areas from the manifest); no geometry read-back "
                            "available: drawn dimensions taken from the design")
        stage.notes.append(stage.masks_note)
        return
    combined = out / manifest["combined"]["file"]
    geo = measure(combined)
    stage.geometry = {k: float(v) for k, v in dict(geo).items() if isinstance(v, (int, float))}
    stage.masks_note = "masks written and read back"


def _layout_digest(design) -> str:
    import ligafab.layout as layout_pkg
    h = hashlib.sha256()
    for p in sorted(Path(layout_pkg.__file__).resolve().parent.glob("*.py")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    h.update(Path(design.source_path).read_bytes())
    h.update(Path(design.process.source_path).read_bytes())
    h.update(__version__.encode())
    return h.hexdigest()


def _cached_masks(design, out: Path, masks_mod) -> dict:
    """The mask set of the design (written once per design, process and layout code)."""
    from ligafab.fmus.build import cache_root
    cached = cache_root() / "verify-masks" / _layout_digest(design)[:24]
    if not (cached / "manifest.json").exists():
        masks_mod.write_mask_set(design, cached, run_drc=False)
    shutil.copytree(cached, out)
    return json.loads((out / "manifest.json").read_text(encoding="utf-8"))


def _plan(stage: Stage) -> None:
    from ligafab.process.planner import plan_design
    manifest = stage.manifest
    if manifest is not None and not hasattr(manifest, "open_areas"):
        manifest = None
    stage.plan = plan_design(stage.design, manifest)


def slider_start(design, mech) -> np.ndarray:
    """Slider positions P_i at the first waypoint (inverse kinematics, eqs 3.34-3.41)."""
    from ligafab.fmus import manipulator as mp
    q0 = np.asarray(design.trajectory.waypoints[0], dtype=float)
    ik = mp.inverse_kinematics(mech, q0)
    if not ik.reachable[0]:
        raise LigafabError(f"{design.name}: the first waypoint {tuple(q0 * 1e6)} um is not reachable")
    return ik.P[0]


def mechanism_of(params: dict) -> Any:
    from ligafab.fmus import manipulator as mp
    fields = {f: params[f] for f in ("L1", "L2", "L3", "Lg", "Lh", "a", "t_p", "gamma", "K_theta", "E", "I",
                                     "m_p", "m_c", "m_s", "g", "phi1", "phi2", "phi3") if f in params}
    return mp.Mechanism(**fields)


def limits_of(params: dict) -> Any:
    from ligafab.fmus import manipulator as mp
    keys = ("s_min", "s_max", "theta1_min", "theta1_max", "theta2_min", "theta2_max")
    return mp.Limits(**{k: params[k] for k in keys if k in params})


COOL_STEP = 1e-4     # s, time step of the cooling transient (the slowest mode is ~10 ms, eq 3.22)


def cool_time(vb, I: float, gap: float, t_max: float = 1.0) -> float | None:
    """Time a set released from the steady state at current I (its state at the tooth root) takes
    at 0 A until its free displacement is below the engagement gap: its tip is then back above the
    tooth-tip line and clear of the tooth (ThermalActuator transient, eq 3.2 with its time term).
    None when it does not cool below the gap within t_max."""
    from ligafab.fmus import thermal

    _, T0 = thermal.profile(vb, I)
    t = np.arange(0.0, t_max + COOL_STEP / 2, COOL_STEP)
    tr = thermal.transient(vb, t, 0.0, T0=T0)
    below = np.nonzero(tr.d_free < gap)[0]
    if below.size == 0:
        return None
    k = int(below[0])
    if k == 0:
        return 0.0
    # linear interpolation of d_free between the samples around the crossing
    d0, d1 = float(tr.d_free[k - 1]), float(tr.d_free[k])
    return float(t[k - 1] + (d0 - gap) / (d0 - d1) * (t[k] - t[k - 1]))


def static_actuator(design, af) -> dict:
    """Steady-state figures of one actuator set at the drive current (ThermalActuator Python API):
    what a designer checks first, and the reason behind a thermal failure."""
    import warnings
    from ligafab.fmus import thermal

    ta = af.parameters["ThermalActuator"]
    kw = {k: ta[k] for k in ("L", "w", "h", "beta", "gap", "n_pairs", "T_ambient") if k in ta}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        vb = thermal.VBeam(**kw)
        I = float(design.actuator.drive_current)
        d_req = float(design.motor.engagement_gap) + float(design.motor.tooth_travel) / math.tan(
            float(design.motor.tooth_angle))
        out: dict[str, Any] = {"current": I, "required_deflection": d_req}
        try:
            r = thermal.steady(vb, I, d_req)
            out.update(T_max=float(r.T_max), d_free=float(r.d_free), F_at_required=float(r.F),
                       F_blocked=float(r.F_blocked), P=float(r.P), V=float(r.V), runaway=False)
        except ValueError as exc:
            out.update(runaway=True, message=str(exc))
        gap = float(design.motor.engagement_gap)
        out["contact_current"] = contact_current(vb, gap, I)
        if not out["runaway"]:
            out["cool_time"] = cool_time(vb, I, gap)
        # drive levels from the steady characteristic (one side of a set) and the largest
        # slider force of the required path (manipulator API, eqs 3.42-3.76)
        try:
            from ligafab.fmus import drive as dr_api
            from ligafab.fmus import manipulator as mp_api
            mech = mechanism_of(af.parameters["Manipulator"])
            tt = np.linspace(0.0, float(sum(design.trajectory.durations)), 800)
            Q, Qd, Qdd = mp_api.trajectory(design.trajectory.waypoints, design.trajectory.durations,
                                           float(design.trajectory.acceleration), tt)
            F_path = float(np.abs(mp_api.slider_forces(mech, tt, Q, Qd, Qdd)).max())
            grid, dfs, fbs = [], [], []
            for Ik in np.linspace(0.0, 1.5 * I, 61)[1:]:
                try:
                    rk = thermal.steady(vb, float(Ik))
                except ValueError:
                    break
                grid.append(float(Ik))
                dfs.append(float(rk.d_free))
                fbs.append(float(rk.F_blocked))
            lm_k = af.parameters["LinearMotor"].get("k_beam", 0.0)
            I_m_need, I_c = dr_api.levels_for_actuator(
                grid, dfs, fbs, F_path, gap, float(design.motor.tooth_travel),
                float(design.motor.tooth_angle), float(design.motor.friction), lm_k, 2.0)
            out.update(drive_I_c=float(I_c), drive_I_m_needed=float(I_m_need), path_load=F_path)
            lock = getattr(dr_api, "lock_contact_current", None)
            if lock is not None:
                out["drive_I_c_lock"] = float(lock(grid, dfs, fbs, gap, float(design.motor.tooth_travel),
                                                   float(design.motor.tooth_angle), lm_k))
        except (ValueError, ImportError) as exc:
            out["drive_I_c"] = None
            out["drive_levels_message"] = str(exc)
        try:
            out["current_for_limit"] = float(thermal.current_for_temperature(
                vb, float(design.targets.beam_temperature)))
        except ValueError as exc:
            out["current_for_limit"] = None
            out["current_for_limit_message"] = str(exc)
    out["warnings"] = sorted({str(w.message) for w in caught})
    return out


def contact_current(vb, gap: float, I_max: float) -> float | None:
    """Current at which the free yoke displacement reaches the engagement gap (first contact of
    the impactor with the teeth: I_c of the drive, Vc of ch. 5.2): bisection on the steady state."""
    from ligafab.fmus import thermal

    def d_free(I):
        try:
            return float(thermal.steady(vb, I).d_free)
        except ValueError:
            return math.inf          # runaway: beyond any gap
    lo, hi = 0.0, float(I_max)
    if d_free(hi) < gap:
        return None
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if d_free(mid) < gap:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-9 * I_max:
            break
    return 0.5 * (lo + hi)


# ------------------------------------------------------------------------------- the run

def _manipulator_api_figures(design, af, mech, limits):
    from ligafab.fmus import manipulator as mp
    ws = mp.workspace_run(mech, WORKSPACE_SAMPLES, seed=WORKSPACE_SEED, limits=limits, max_points=8000)
    pts = [tuple(p) for p in (design.targets.reachable_points or ())]
    reach = []
    if pts:
        ik = mp.inverse_kinematics(mech, np.asarray(pts, dtype=float))
        s = mech.P0 - ik.P
        for n in range(len(pts)):
            ok = bool(ik.reachable[n])
            if ok:
                ok = bool(np.all(s[n] >= limits.s_min - 1e-12) and np.all(s[n] <= limits.s_max + 1e-12)
                          and np.all(ik.theta1[n] >= limits.theta1_min - 1e-12)
                          and np.all(ik.theta1[n] <= limits.theta1_max + 1e-12)
                          and np.all(ik.theta2[n] >= limits.theta2_min - 1e-12)
                          and np.all(ik.theta2[n] <= limits.theta2_max + 1e-12))
            reach.append(ok)
    return ws, pts, reach


def evaluate_targets(design, res, ports, static: dict, ws, pts, reach, af, stop_path: float) -> list:
    """The design's targets from the co-simulation traces and the manipulator API figures."""
    tg = design.targets
    out = []
    t = res.time
    # --- tracking: platform at each waypoint time vs the waypoint
    wp = np.asarray(design.trajectory.waypoints, dtype=float)
    knots = np.concatenate([[0.0], np.cumsum(design.trajectory.durations)])
    Q = np.column_stack([res["Manipulator.X"], res["Manipulator.Y"], res["Manipulator.Z"]])
    times = list(knots[1:-1]) + [knots[-1] + SETTLE_TIME * 0.999]
    errs = T.point_errors(t, Q, times, wp[1:])
    k = int(np.argmax(errs))
    out.append(T.upper("tracking_error", tg.tracking_error, float(errs[k]), "m",
                       "platform position error", f"at waypoint {k + 2} ({_pt(wp[k + 1])})",
                       "the sliders do not land the platform on the required point",
                       {"per_waypoint": [float(e) for e in errs]}))
    # --- force margin along the whole path. Available: what a seated set pushes at the tooth
    # root at the drive current (steady state, eq 3.15) through the wedge with friction
    # (eq 3.25, both sides of the set); required: the slider force the mechanism needs at every
    # instant of the co-simulated path (eqs 3.42-3.76). The co-simulation's own per-cycle peak of
    # the motor's available force is kept as a detail (it resolves spikes with the step size).
    F_req = np.column_stack([res[f"Manipulator.{ports.mp_F[i]}"] for i in LIMBS])
    need = float(np.abs(F_req).max())
    j_need = int(np.argmax(np.abs(F_req).max(axis=0)))
    n_need = int(np.argmax(np.abs(F_req[:, j_need])))
    detail = {}
    if ports.lm_F_avail:
        worst = (math.inf, 0.0, 0)
        for j, i in enumerate(LIMBS):
            F_av = res[f"{lm_name(i)}.{ports.lm_F_avail}"]
            if f"{drive_name(i)}.psi" not in res or f"{drive_name(i)}.v_cmd" not in res:
                continue
            psi, v = res[f"{drive_name(i)}.psi"], res[f"{drive_name(i)}.v_cmd"]
            fwd = (v > 0) & (F_req[:, j] > 0)
            cyc = np.floor(psi + 1e-9)
            for c in np.unique(cyc[fwd]):
                sel = fwd & (cyc == c)
                if sel.sum() >= 3:
                    ratio = float(F_av[sel].max() / F_req[sel, j].max())
                    if ratio < worst[0]:
                        worst = (ratio, float(t[sel][0]), i)
        if math.isfinite(worst[0]):
            detail["cosim_peak_per_cycle"] = {"ratio": worst[0], "t": worst[1], "motor": worst[2]}
        if ports.lm_stall:
            detail["stall_fraction"] = {i: float(res[f"{lm_name(i)}.{ports.lm_stall}"].mean()) for i in LIMBS}
    F_set = static.get("F_at_required")
    if F_set is None or need <= 0:
        why = ("the actuator has no steady state at the drive current (thermal runaway)"
               if static.get("runaway") else "no slider force required along the path")
        out.append(T.not_evaluated("force_margin", tg.force_margin, "1", why, "lower"))
    else:
        from ligafab.fmus import motor as lm_api
        r_f, _ = lm_api.wedge_ratios(float(design.motor.tooth_angle), float(design.motor.friction))
        avail = 2.0 * r_f * max(F_set, 0.0)
        detail.update(available_slider_force=avail, required_slider_force=need,
                      set_force_at_root=F_set, wedge_ratio=r_f)
        out.append(T.lower(
            "force_margin", tg.force_margin, avail / need, "1",
            f"available slider force {T.fmt(avail, 'N')} (a seated set at the tooth root, "
            f"{T.fmt(static['required_deflection'], 'm')} deflection, through the wedge) over the "
            f"largest required {T.fmt(need, 'N')}: margin",
            f"(limb {j_need + 1} at t = {t[n_need]:.3g} s)",
            "the motor cannot push the mechanism along the path: raise the drive current, add pairs "
            "or lengthen the beams", detail))
    # --- temperature
    T_all = np.column_stack([res[f"{ta_name(i, k)}.T_max"] for i in LIMBS for k in SETS])
    n, c = np.unravel_index(int(np.argmax(T_all)), T_all.shape)
    i_lim, k_set = LIMBS[c // len(SETS)], SETS[c % len(SETS)]
    out.append(T.upper("beam_temperature", tg.beam_temperature, float(T_all[n, c]), "K",
                       "peak V-beam temperature", f"(motor {i_lim} set {k_set}, t = {t[n]:.3g} s)",
                       _thermal_hint(static, af, design)))
    # --- power: each ThermalActuator instance is one side of a set; both sides of a set carry
    # the set's current in series (the LinearMotor's "wired as one"), so a set draws 2 P at 2 V
    P_sets = {(i, k): SIDES_PER_SET * res[f"{ta_name(i, k)}.P"] for i in LIMBS for k in SETS}
    P_total = sum(P_sets.values())
    limit_total = min(tg.power_total, design.supply.power_max) if design.supply else tg.power_total
    n = int(np.argmax(P_total))
    out.append(T.upper("power_total", limit_total, float(P_total[n]), "W", "total actuation power",
                       f"(t = {t[n]:.3g} s, all 12 sets, both sides)", "the supply cannot deliver it"))
    P_motor = np.column_stack([sum(P_sets[(i, k)] for k in SETS) for i in LIMBS])
    n, j = np.unravel_index(int(np.argmax(P_motor)), P_motor.shape)
    out.append(T.upper("power_per_motor", tg.power_per_motor, float(P_motor[n, j]), "W",
                       "power of one motor", f"(motor {j + 1}, t = {t[n]:.3g} s)",
                       "the motor's drive channel is overloaded"))
    if design.supply:
        V_all = np.column_stack([SIDES_PER_SET * res[f"{ta_name(i, k)}.V"] for i in LIMBS for k in SETS])
        n, c = np.unravel_index(int(np.argmax(V_all)), V_all.shape)
        out.append(T.upper("supply_voltage", design.supply.voltage_max, float(V_all[n, c]), "V",
                           "highest voltage across one actuator set (both sides)",
                           f"(motor {LIMBS[c // len(SETS)]} set {SETS[c % len(SETS)]})",
                           "the supply cannot drive the set"))
        I_all = np.column_stack([res[f"{drive_name(i)}.{ports.drive_current[(i, k)]}"]
                                 for i in LIMBS for k in SETS])
        n, c = np.unravel_index(int(np.argmax(np.abs(I_all))), I_all.shape)
        out.append(T.upper("supply_current", design.supply.current_max, float(abs(I_all[n, c])), "A",
                           "highest drive current of one actuator set (ch. 4.3: n_pairs x pair current)",
                           f"(motor {LIMBS[c // len(SETS)]} set {SETS[c % len(SETS)]})",
                           "above the supply's current limit"))
    # --- workspace and named points
    out.append(T.lower("workspace_pi", tg.workspace_pi, ws.pi, "1", "workspace performance index (eq 4.2)",
                       f"({ws.n_in} of {ws.n} Monte Carlo samples inside the limits)",
                       "the mechanism's joint and slider limits leave too small a workspace"))
    if pts:
        bad = [p for p, ok in zip(pts, reach) if not ok]
        tgt = T.lower("reachable_points", len(pts), len(pts) - len(bad), "1",
                      "reachable named points", f"of {len(pts)}",
                      "unreachable within the joint and slider limits: " + "; ".join(_pt(p) for p in bad))
        tgt.detail = {"points": [list(p) for p in pts], "reachable": reach}
        out.append(tgt)
    # --- slider travel vs the motor's travel and the slider length
    xs = np.column_stack([res[f"{lm_name(i)}.{ports.lm_x}"] for i in LIMBS])
    excursion = float((xs.max(axis=0) - xs.min(axis=0)).max())
    j = int(np.argmax(xs.max(axis=0) - xs.min(axis=0)))
    avail = min(float(design.motor.travel), float(design.motor.slider_length))
    out.append(T.upper("slider_travel", avail, excursion, "m", "slider excursion along the path",
                       f"(motor {j + 1})", "the slider would leave its teeth/guides"))
    # --- joint limits along the path
    if "Manipulator.within_limits" in res:
        wl = res["Manipulator.within_limits"]
        outside = wl < 0.5
        frac = float(outside.mean())
        tgt = T.upper("joint_limits", 0.0, frac, "1", "fraction of the path outside the joint/slider limits",
                      "", "the path leaves the workspace")
        tgt.margin = 0.0 if frac == 0 else -1.0
        tgt.reason = ("every joint and slider stays within its limits along the path" if frac == 0 else
                      f"{frac:.1%} of the path is outside the joint/slider limits (from t = "
                      f"{t[int(np.argmax(outside))]:.3g} s)")
        out.append(tgt)
    return out


def _group_warnings(messages: list[str]) -> list[str]:
    """'TA_1_1: msg' x 12 -> 'msg (TA_1_1, TA_1_2, ...)': one line per distinct message."""
    by_msg: dict[str, list[str]] = {}
    for m in messages:
        inst, _, text = m.partition(": ")
        by_msg.setdefault(text or m, [])
        if inst not in by_msg[text or m]:
            by_msg[text or m].append(inst)
    return [f"{text} ({', '.join(sorted(insts))})" for text, insts in sorted(by_msg.items())][:50]


def _pt(p) -> str:
    return "(" + ", ".join(f"{v * 1e6:.4g}" for v in p) + ") um"


def _thermal_hint(static: dict, af, design) -> str:
    ta = af.parameters["ThermalActuator"]
    src_h = af.source_of("ThermalActuator", "h")
    src_g = af.source_of("ThermalActuator", "gap")
    parts = [f"as fabricated the V-beams are {ta['h'] * 1e6:.3g} um thick ({src_h}) over a "
             f"{ta['gap'] * 1e6:.3g} um air gap ({src_g})"]
    if static.get("runaway"):
        parts.append(f"at the {design.actuator.drive_current:g} A drive current they have no steady state "
                     "(thermal runaway: Joule heating outgrows the losses)")
    elif static.get("T_max") is not None:
        parts.append(f"at {design.actuator.drive_current:g} A the steady peak is {static['T_max']:.0f} K")
    if static.get("current_for_limit"):
        parts.append(f"{design.targets.beam_temperature:g} K is reached at "
                     f"{static['current_for_limit']:.3g} A")
    if ta["h"] < 39e-6 or ta["gap"] > 2.5e-6:
        parts.append("the ch. 4.3 sizing (0.485 A for 600 K at L = 3300 um) assumes a 40 um thick "
                     "beam over the 2 um oxide gap; a thinner beam carries a higher current density "
                     "and a wider gap conducts less heat to the substrate")
    return "; ".join(parts)


def run(design_path: str | Path | None = None, out_dir: str | Path | None = None,
        step: float | None = None, progress: bool = True, fmu_overrides: dict | None = None,
        ecos: bool = False, log=print, outputs: bool = True) -> dict:
    """Verify one design; returns the report (also written to out_dir/report.json).

    outputs=False writes report.json and system.ssp only (no traces, plots, HTML: for studies)."""
    from ligafab.process import recipes

    t_start = time.perf_counter()
    stage = Stage()
    stage.design_path = Path(design_path) if design_path else Path(recipes.default_design_path())
    stage.design = design = recipes.load_design(stage.design_path)
    if design.trajectory is None or design.targets is None:
        raise LigafabError(f"{stage.design_path}: a design to verify needs `trajectory` and `targets`")
    out = Path(out_dir) if out_dir else Path.cwd() / "ligafab-out" / design.name
    out = out.resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{out.name}.tmp-", dir=out.parent))
    try:
        report = _run_in(stage, work, step, progress, fmu_overrides or {}, ecos, log, t_start, outputs)
        _swap_in(work, out)
    except BaseException:
        shutil.rmtree(work, ignore_errors=True)
        raise
    report["_out"] = str(out)
    return report


def _swap_in(work: Path, out: Path) -> None:
    """Replace `out` by `work`: the old report stays until the new one is complete."""
    if out.exists():
        old = out.parent / f".{out.name}.old-{os.getpid()}"
        os.replace(out, old)
        os.replace(work, out)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(work, out)


@dataclass
class Prepared:
    """A design turned into a runnable system.ssp (and what the targets need besides)."""
    stage: Stage
    ssp_path: Path
    ports: Any
    fmu_paths: dict
    mech: Any
    limits: Any
    static: dict
    step: float
    stop: float
    stop_path: float
    system: Any


def prepare(stage: Stage, work: Path, step: float | None = None,
            fmu_overrides: dict | None = None) -> Prepared:
    """Masks, plan, as-fabricated parameters, FMUs and system.ssp in `work`."""
    from fmpy import read_model_description

    from .ssp import write_ssp

    design = stage.design
    fmu_overrides = fmu_overrides or {}
    tic = time.perf_counter()
    _masks(stage, work)
    stage.timings["masks"] = time.perf_counter() - tic
    tic = time.perf_counter()
    _plan(stage)
    stage.timings["plan"] = time.perf_counter() - tic
    af = asfab_mod.as_fabricated(design, plan=stage.plan, geometry=stage.geometry)
    declared = asfab_mod.declared_parameters()
    mech, limits, P_start, static, motor_params = derive_system_values(design, af)
    af = af.restrict(declared)
    stage.af = af

    tic = time.perf_counter()
    ours = {model: cached_fmu(model, af.parameters.get(model, {})) for model in MODELS}
    stage.timings["fmus"] = time.perf_counter() - tic
    fmu_paths = dict(ours)
    if fmu_overrides:
        # a user's FMU in place of ours must offer the variables the system connects
        from .fmucheck import check_fmu
        from .system import resolve_ports
        need = expected_variables(resolve_ports({m: read_model_description(str(p)) for m, p in ours.items()}))
        for model, path in fmu_overrides.items():
            if model not in MODELS:
                raise LigafabError(f"unknown model {model!r} for a user FMU (allowed: {', '.join(MODELS)})")
            check_fmu(path, expected=need[model])
            fmu_paths[model] = Path(path)
            stage.notes.append(f"user FMU for {model}: {path}")
    mds = {m: read_model_description(str(p)) for m, p in fmu_paths.items()}
    h = float(step or DEFAULT_STEP)
    stop_path = float(sum(design.trajectory.durations))
    stop = stop_path + SETTLE_TIME
    system, ports = build_system(design.name, mds, af.parameters, mech.P0, stop, h,
                                 per_instance={drive_name(i): {"limb": i} for i in LIMBS})
    lm_vars = {vv.name for vv in mds["LinearMotor"].modelVariables if vv.causality == "parameter"}
    for i in LIMBS:
        comp = system.component(lm_name(i))
        for k, (v, unit, src, note) in motor_params[lm_name(i)].items():
            if k in lm_vars:
                comp.parameters[k] = v
    ssp_path = work / "system.ssp"
    write_ssp(ssp_path, system, {MODEL_FILES[m]: fmu_paths[m] for m in MODELS})
    return Prepared(stage, ssp_path, ports, fmu_paths, mech, limits, static, h, stop, stop_path, system)


DRIVE_SEQUENCE = 2   # four pairs backward only: under front loading the backward motion needs the lock
INIT_SWEEPS = 2   # Gauss-Seidel exchanges in initialization mode (the loop settles in two)
CHAIN = 3   # connections from the drive to the mechanism: Jacobi lags Gauss-Seidel by <= 1 step each
COMPARE_SIGNALS = ["Manipulator.X", "Manipulator.Y", "Manipulator.Z", "Manipulator.F1", "Manipulator.F2",
                   "Manipulator.F3", "LM_1.x", "LM_2.x", "LM_3.x", "TA_1_2.T_max", "TA_2_1.T_max"]


def ecos_comparison(prep: Prepared) -> dict:
    """Run the system (the same system.ssp verify runs) in Ecos and in ligafab's master
    (Gauss-Seidel and Jacobi) and compare: the largest difference per signal against the largest
    change of that signal over one communication step (the coupling error scale of the step).
    Both importers exchange the connected values in initialization mode, so the actuators start
    at the steady state of their t0 currents (start_steady) in both. Jacobi coupling (Ecos) lags
    Gauss-Seidel by up to one step per connection along the chain Drive -> ThermalActuator ->
    LinearMotor -> Manipulator, so the bound is CHAIN = 3 steps."""
    from .ecos import ecos_version, run_ecos
    from .master import simulate

    ssp = prep.ssp_path
    ecos = run_ecos(ssp, COMPARE_SIGNALS)
    gs = simulate(ssp, record=COMPARE_SIGNALS, init_sweeps=INIT_SWEEPS)
    jac = simulate(ssp, record=COMPARE_SIGNALS, algorithm="jacobi", init_sweeps=INIT_SWEEPS)
    rows = {}
    for name in COMPARE_SIGNALS:
        e, g, j = ecos[name], gs[name], jac[name]
        rows[name] = {"max_abs_ecos_minus_gauss_seidel": float(np.abs(e - g).max()),
                      "max_abs_ecos_minus_jacobi": float(np.abs(e - j).max()),
                      "max_change_per_step": float(np.abs(np.diff(g)).max()),
                      "scale": float(np.abs(g).max())}
    ok = all(r["max_abs_ecos_minus_gauss_seidel"] <= CHAIN * r["max_change_per_step"] + 1e-9 * r["scale"]
             for r in rows.values())
    return {"ssp": ssp.name, "ecos": ecos_version(), "stop_time": float(ecos.time[-1]),
            "step_size": prep.step, "within_coupling_error": bool(ok), "signals": rows}


def _run_in(stage: Stage, work: Path, step, progress, fmu_overrides, ecos, log, t_start,
            outputs: bool = True) -> dict:
    from . import report as R
    from .master import Master

    design = stage.design
    prep = prepare(stage, work, step, fmu_overrides)
    ssp_path, ports, fmu_paths = prep.ssp_path, prep.ports, prep.fmu_paths
    mech, limits, static, h, stop, stop_path = (prep.mech, prep.limits, prep.static, prep.step,
                                               prep.stop, prep.stop_path)
    system, af = prep.system, stage.af

    # --- co-simulation
    tic = time.perf_counter()
    from .master import SimulationError
    stopped = None
    discrete = [f"{lm_name(i)}.{ports.lm_stall}" for i in LIMBS if ports.lm_stall]
    discrete += ["Manipulator.within_limits", "Manipulator.singular"]
    with Master(ssp_path, algorithm="gauss-seidel", expected=expected_variables(ports),
                init_sweeps=INIT_SWEEPS, discrete=discrete) as master:
        try:
            res = master.run(progress=progress, description=f"verify {design.name}")
        except SimulationError as exc:
            # a model left its valid domain mid-run (e.g. a slider slipped out of the workspace,
            # a beam ran away thermally): the run stops there; the design fails with that reason
            if exc.partial is None or len(exc.partial.time) < 1 or exc.status >= 4:
                raise
            stopped, res = exc, exc.partial
    stage.timings["cosim"] = time.perf_counter() - tic

    tic = time.perf_counter()
    ws, pts, reach = _manipulator_api_figures(design, af, mech, limits)
    targets = evaluate_targets(design, res, ports, static, ws, pts, reach, af, stop_path)
    if stopped is not None:
        tgt = T.Target("trajectory_completed", stop, float(stopped.time), -1.0, False,
                       f"the co-simulation stopped at t = {stopped.time:.4g} s of {stop:.4g} s: "
                       f"{stopped.instance} ({stopped.function}) reported: {stopped.message}; "
                       "the other figures cover the completed part only", "s", "lower",
                       {"instance": stopped.instance, "time": stopped.time, "message": stopped.message})
        targets.insert(0, tgt)
    verdict = T.verdict(targets)
    stage.timings["targets"] = time.perf_counter() - tic

    # --- outputs
    tic = time.perf_counter()
    from ligafab.atomic import write_text
    plots = {}
    if outputs:
        write_text(work / "traces.csv", R.traces_csv(res.names, res.time, res.values))
        F_req = np.column_stack([res[f"Manipulator.{ports.mp_F[i]}"] for i in LIMBS])
        F_av = (np.column_stack([res[f"{lm_name(i)}.{ports.lm_F_avail}"] for i in LIMBS])
                if ports.lm_F_avail else None)
        plots["forces"] = R.plot_forces(res.time, F_req, F_av, work / "forces.png", design.targets.force_margin)
        plots["temperatures"] = R.plot_temperatures(
            res.time, {f"{i}.{k}": res[f"{ta_name(i, k)}.T_max"] for i in LIMBS for k in SETS},
            design.targets.beam_temperature, work / "temperatures.png")
        xs = np.column_stack([res[f"{lm_name(i)}.{ports.lm_x}"] for i in LIMBS])
        x_cmd = None
        if all(ports.drive_x_cmd.get(i) for i in LIMBS):
            x_cmd = np.column_stack([res[f"{drive_name(i)}.{ports.drive_x_cmd[i]}"] for i in LIMBS])
        plots["sliders"] = R.plot_sliders(res.time, xs, x_cmd, work / "sliders.png")
        Q = np.column_stack([res["Manipulator.X"], res["Manipulator.Y"], res["Manipulator.Z"]])
        Q_cmd = (np.column_stack([res[f"{drive_name(1)}.{n}"] for n in ports.drive_Q_cmd])
                 if ports.drive_Q_cmd else None)
        plots["platform path"] = R.plot_path(Q, Q_cmd, design.trajectory.waypoints, work / "path.png")
        plots["workspace"] = R.plot_workspace(ws.points, pts, reach, work / "workspace.png", ws.pi)

    comparison = None
    if ecos:
        comparison = ecos_comparison(prep)
        write_text(work / "ecos.json", json.dumps(_round(comparison), indent=1, sort_keys=True) + "\n")
    prov = provenance(stage, fmu_paths, ssp_path, work)
    report = {
        "format": REPORT_FORMAT,
        "design": design.name,
        "title": design.title,
        "process": design.process.name,
        "verdict": verdict,
        "targets": [t.as_dict() for t in targets],
        "failed": [t.name for t in targets if not t.passed],
        "static_actuator": static,
        "simulation": {"master": "ligafab fixed-step (FMPy)", "coupling": res.algorithm,
                       "step_size": h, "stop_time": stop, "steps": res.steps,
                       "components": len(system.components), "connections": len(system.connections),
                       "fmu_warnings": _group_warnings(res.warnings)},
        "workspace": {"pi": ws.pi, "samples": ws.n, "inside": ws.n_in, "seed": WORKSPACE_SEED},
        "notes": stage.notes,
        "provenance": prov,
    }
    if comparison is not None:
        report["ecos_comparison"] = comparison
    report = _round(report)
    write_text(work / "report.json", json.dumps(report, indent=1, sort_keys=True) + "\n")
    if outputs:
        write_text(work / "report.html", R.html_report(report, plots, stage.die_preview))
    stage.timings["report"] = time.perf_counter() - tic
    stage.timings["total"] = time.perf_counter() - t_start
    report["_timings"] = dict(stage.timings)
    report["_result"] = res
    return report


def provenance(stage: Stage, fmu_paths: dict, ssp_path: Path, work: Path) -> dict:
    import fmpy
    import matplotlib
    sha = {}
    design = stage.design
    sha[f"recipes/designs/{Path(design.source_path).name}"] = sha256_file(design.source_path)
    if getattr(design.process, "source_path", None):
        sha[f"recipes/process/{Path(design.process.source_path).name}"] = sha256_file(design.process.source_path)
    masks = work / "masks"
    if masks.exists():
        for p in sorted(masks.rglob("*")):
            if p.is_file():
                sha[f"masks/{p.relative_to(masks)}"] = sha256_file(p)
    for m, p in sorted(fmu_paths.items()):
        sha[f"fmus/{m}.fmu"] = sha256_file(p)
    sha["system.ssp"] = sha256_file(ssp_path)
    tools = {"ligafab": __version__, "python": sys.version.split()[0], "fmpy": fmpy.__version__,
             "numpy": np.__version__, "matplotlib": matplotlib.__version__}
    try:
        import gdstk
        tools["gdstk"] = getattr(gdstk, "__version__", "?")
    except ImportError:
        pass
    return {"sha256": sha, "tools": tools, "parameters": stage.af.table(),
            "masks": stage.masks_note or "masks written and read back",
            "plan_open_areas": ("mask manifest masks/manifest.json" if stage.manifest is not None
                                else getattr(stage.plan, "open_area_source", None))}


# --------------------------------------------------------------- motor and drive parameters

def derive_system_values(design, af):
    """Add to `af` what the system needs beyond the drawn and plated geometry: the linear
    motors' start and stops (limb 1's in the table, every limb's in the returned dict), the
    unpowered stiffness, and the drive levels from the steady actuator characteristic.
    Returns (mechanism, limits, P_start, static actuator figures, per-limb motor values)."""
    mech = mechanism_of(af.parameters["Manipulator"])
    limits = limits_of(af.parameters["Manipulator"])
    P_start = slider_start(design, mech)
    static = static_actuator(design, af)
    motor_params = motor_parameters(design, af, mech, limits, P_start, static)
    for k, (v, unit, src, note) in motor_params[lm_name(1)].items():
        af.set("LinearMotor", k, v, unit, src, note + (" (limb 1; per limb in the .ssv)" if k == "x0" else ""))
    drive_params(design, af, static)
    # the device is holding its start position at t0: every set's field starts at the steady state
    # of its t0 drive current (the importer exchanges the drive currents in initialization mode)
    af.set("ThermalActuator", "start_steady", True, "1", "verify: held start (steady at the t0 currents)",
           "initial temperature field")
    return mech, limits, P_start, static, motor_params


def motor_parameters(design, af, mech, limits, P_start, static: dict) -> dict[str, dict[str, tuple]]:
    """LinearMotor parameters per limb: {LM_i: {name: (value, unit, source, note)}}.

    The motor's x is the manipulator's inward slider displacement s = P0 - P (eq 3.32, NOTES.md
    section 2): it starts at s(t0) from the inverse kinematics of the first waypoint, and its
    travel stops are the mechanism's slider limits."""
    out = {}
    k_thermal = None
    if static.get("d_free") and static.get("F_blocked") and static["d_free"] > 1e-9:
        k_thermal = static["F_blocked"] / static["d_free"]
    for i in LIMBS:
        s0 = mech.P0 - float(P_start[i - 1])
        vals = {
            "x0": (s0, "m", "derived: P0 - P_i at the first waypoint (IK, eqs 3.34-3.41)",
                   "inward slider displacement at t0"),
            "x_min": (float(limits.s_min), "m", "design: mechanism.limits.slider.min", "rear stop"),
            "x_max": (float(limits.s_max), "m", "design: mechanism.limits.slider.max", "front stop"),
        }
        if k_thermal is not None:
            vals["k_thermal"] = (k_thermal, "N/m", "derived: F_blocked / d_free at the drive current",
                                 "actuator stiffness when unpowered")
        out[lm_name(i)] = vals
    return out


def drive_params(design, af, static: dict) -> None:
    """Drive parameters that come from the actuator analysis (ligafab.fmus.drive
    levels_for_actuator on the steady ThermalActuator characteristic): I_c, the current at
    which the incoming set carries the largest path load at first contact half way down a flank
    (eq 3.25); the drive's I_m is the design's drive current (static_actuator says whether it
    reaches the tooth root under that load). The signal law is triangular Joule power
    (exponent 2): a V-beam's free displacement grows about as I^2."""
    I_m = float(design.actuator.drive_current)
    I_c = static.get("drive_I_c")
    if I_c is None:
        raise LigafabError(f"{design.name}: no drive levels for this actuator: "
                           f"{static.get('drive_levels_message', 'no steady characteristic')}")
    cap = math.sqrt(IC_CAP) * I_m
    src = "derived: levels_for_actuator (load carried at first flank contact, eq 3.25)"
    if I_c > cap:
        src = (f"derived: capped at I_m sqrt(0.4975) (eqs 5.5-5.7 need (I_c/I_m)^2 <= 1/2); carrying the "
               f"load at first contact needs {I_c:.3g} A")
        I_c = cap
    af.set("Drive", "I_c", float(I_c), "A", src, "current at first contact (the thesis's Vc)")
    if static.get("drive_I_c_lock") is not None:
        af.set("Drive", "I_c_lock", min(float(static["drive_I_c_lock"]), float(I_c)), "A",
               "derived: lock_contact_current (no-load first flank contact)", "lock-role contact level")
    af.set("Drive", "exponent", 2.0, "1", "verify: triangular Joule power (d_free ~ I^2)",
           "signal law I = I_m L^(1/2)")
    if static.get("cool_time") is not None:
        af.set("Drive", "rest_time", float(static["cool_time"]), "s",
               "derived: cool_time (ThermalActuator transient at 0 A from the drive current's steady "
               "state until d_free < engagement gap)", "a released driver stays at 0 A this long")
    af.set("Drive", "sequence", DRIVE_SEQUENCE, "1", "verify: ch. 5.2.1 (lock motion backward)",
           "forward with sets 1-2, backward with all four: the forward sets lock against the load")
