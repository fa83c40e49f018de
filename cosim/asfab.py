"""As-fabricated model parameters: the design as drawn (mask read-back) and as plated (plan).

`as_fabricated(design, plan=None, geometry=None)` turns a loaded design (frozen dataclasses, SI
floats, field names = YAML keys), the plating plan of its process and the geometry read back from
its masks into the parameter values of every model of the verification system, and records for
each value where it came from:

  "design"                       the value as written in the design document
  "masks: read-back"             measured on the drawn mask geometry (ligafab.layout.measure)
  "plan: L2 plated thickness"    the layer thickness after CMP from the plating plan
  "process: ..."                 a process-recipe value (e.g. the oxide under a one-layer device)
  "metrology"                    a measured value stated in the design's optional `metrology`
  "derived: ..."                 computed from other values by a named equation
  "default"                      a physical default (e.g. T_ambient = 298 K, NOTES.md section 1)

Rules (issue 4):
- V-beam thickness h = nickel thickness of the actuator's layer after CMP (plan), unless the
  design's metrology states a measured thickness for that layer.
- Gap under the V-beams = the sacrificial material beneath the actuator layer: the thickness of
  every layer below it (their molds are stripped at release, layer L1 for the four-layer stack),
  plus the substrate oxide when the process removes it (the 2 um SiO2 of the one-layer process).
- Width as drawn (read-back) plus the metrology width bias (e.g. -0.6 um undercut).
- Mechanism lengths from the read-back; b..f from eqs 3.37-3.41; the out-of-plane joint's second
  moment I = w t^3 / 12 with t the plated thickness of the joint layer (table 3.2: 240 um x 5 um ->
  2500 um^4).

Metrology (optional, in the design):
    metrology:
      thickness: {L2: 19.4 um}     # measured nickel thickness per layer
      width_bias: -0.6 um          # measured minus drawn line width (all layers)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping

from ligafab.errors import LigafabError

T_AMBIENT = 298.0  # K: T_inf of the 4.3 design example (NOTES.md section 1)

MODELS = ("ThermalActuator", "LinearMotor", "Manipulator", "Drive")


# ----------------------------------------------------------------------------------------------
# tolerant access to the loaded documents (frozen dataclasses or plain mappings)

_MISSING = object()


def get(obj: Any, path: str, default: Any = _MISSING) -> Any:
    """`obj.a.b` or `obj["a"]["b"]` for path "a.b"; `default` (or LigafabError) if absent."""
    cur = obj
    for part in path.split("."):
        if cur is None:
            nxt = _MISSING
        elif isinstance(cur, Mapping):
            nxt = cur.get(part, _MISSING)
        elif isinstance(cur, (list, tuple)) and part.isdigit():
            idx = int(part)
            nxt = cur[idx] if idx < len(cur) else _MISSING
        else:
            nxt = getattr(cur, part, _MISSING)
        if nxt is _MISSING:
            if default is _MISSING:
                name = get(obj, "name", "design") if path != "name" else "design"
                raise LigafabError(f"{name}: missing field '{path}' needed for the as-fabricated model")
            return default
        cur = nxt
    return cur


def _layers(doc: Any) -> list:
    layers = get(doc, "layers", None)
    if layers is None:
        return []
    if isinstance(layers, Mapping):
        out = []
        for name, layer in layers.items():
            out.append(layer if get(layer, "name", None) else {"name": name, **dict(layer)})
        return out
    return list(layers)


def _layer_names(process: Any) -> list[str]:
    return [str(get(layer, "name")) for layer in _layers(process)]


def _layer(process: Any, name: str) -> Any:
    for layer in _layers(process):
        if get(layer, "name") == name:
            return layer
    raise LigafabError(f"process {get(process, 'name', '?')}: no layer named {name!r} "
                       f"(layers: {', '.join(_layer_names(process))})")


# ----------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Value:
    """One model parameter with its unit and where it came from."""
    model: str
    name: str
    value: Any
    unit: str
    source: str
    note: str = ""

    def as_row(self) -> dict:
        return {"model": self.model, "name": self.name, "value": self.value, "unit": self.unit,
                "source": self.source, "note": self.note}


@dataclass
class AsFabricated:
    """Parameter values per model plus one provenance row per value."""
    parameters: dict[str, dict[str, Any]] = field(default_factory=lambda: {m: {} for m in MODELS})
    provenance: list[Value] = field(default_factory=list)

    def set(self, model: str, name: str, value: Any, unit: str, source: str, note: str = ""):
        if isinstance(value, float) and not math.isfinite(value):
            raise LigafabError(f"as-fabricated {model}.{name} is not finite ({value}) from {source}")
        self.parameters[model][name] = value
        self.provenance = [v for v in self.provenance if not (v.model == model and v.name == name)]
        self.provenance.append(Value(model, name, value, unit, source, note))

    def source_of(self, model: str, name: str) -> str:
        for v in self.provenance:
            if v.model == model and v.name == name:
                return v.source
        raise KeyError(f"{model}.{name}")

    def table(self) -> list[dict]:
        return [v.as_row() for v in self.provenance]

    def restrict(self, declared: Mapping[str, Iterable[str]]) -> "AsFabricated":
        """Keep only the values whose model declares a variable of that name."""
        out = AsFabricated()
        for v in self.provenance:
            names = declared.get(v.model)
            if names is None or v.name in set(names):
                out.set(v.model, v.name, v.value, v.unit, v.source, v.note)
        return out


def _process_of(design: Any, process: Any = None) -> Any:
    if process is not None:
        return process
    proc = get(design, "process")
    if isinstance(proc, str):
        from ligafab.process import recipes  # loaded lazily: process never imports cosim
        loader = getattr(recipes, "load_process", None)
        if loader is None:
            raise LigafabError(f"cannot load process {proc!r}: ligafab.process.recipes.load_process missing")
        return loader(proc)
    return proc


def _plan_layer_thickness(plan: Any, layer: str) -> float | None:
    """Layer nickel thickness after CMP from a plating plan, whatever its shape."""
    if plan is None:
        return None
    rows = get(plan, "layers", None)
    if rows is None and isinstance(plan, Mapping):
        rows = plan
    if rows is None:
        return None
    if isinstance(rows, Mapping):
        row = rows.get(layer)
    else:
        row = next((r for r in rows if get(r, "name", get(r, "layer", None)) == layer), None)
    if row is None:
        return None
    if isinstance(row, (int, float)):
        return float(row)
    for key in ("thickness_after_cmp", "final_thickness", "nickel_thickness", "thickness"):
        val = get(row, key, None)
        if val is not None:
            return float(val)
    return None


class _Stack:
    """Layer thicknesses after CMP with their sources (metrology > plan > process recipe)."""

    def __init__(self, design: Any, process: Any, plan: Any):
        self.process = process
        self.names = _layer_names(process)
        measured = get(design, "metrology.thickness", None) or {}
        self.thickness: dict[str, tuple[float, str]] = {}
        for name in self.names:
            if name in measured:
                self.thickness[name] = (float(measured[name]), "metrology")
                continue
            planned = _plan_layer_thickness(plan, name)
            if planned is not None:
                self.thickness[name] = (planned, f"plan: {name} plated thickness")
            else:
                self.thickness[name] = (float(get(_layer(process, name), "nickel_thickness")),
                                        f"process: {name} nickel_thickness")

    def of(self, layer: str) -> tuple[float, str]:
        if layer not in self.thickness:
            raise LigafabError(f"layer {layer!r} is not in process {get(self.process, 'name', '?')} "
                               f"(layers: {', '.join(self.names)})")
        return self.thickness[layer]

    def gap_under(self, layer: str) -> tuple[float, str]:
        """Sacrificial thickness beneath `layer`: all lower layers, plus a removed oxide."""
        self.of(layer)
        below = self.names[: self.names.index(layer)]
        total, parts = 0.0, []
        for name in below:
            t, src = self.thickness[name]
            total += t
            parts.append(src)
        if get(self.process, "removes_oxide", False):
            ox = get(self.process, "substrate.oxide.thickness", None)
            if ox is None:
                raise LigafabError(f"process {get(self.process, 'name', '?')}: removes_oxide is set "
                                   "but substrate.oxide.thickness is missing")
            total += float(ox)
            parts.append("process: substrate oxide (removed at release)")
        if total <= 0.0:
            raise LigafabError(
                f"process {get(self.process, 'name', '?')}: nothing sacrificial under layer {layer} "
                "(no layer below it and removes_oxide is false): the V-beams would not be released")
        src = " + ".join(parts)
        return total, src


# the read-back resolves the 1 nm database unit: lengths to a few nm, angles to ~1e-6 rad over
# the arm of a V-beam; within that the drawn value IS the design value (no spurious deviations,
# e.g. beta = 2.99999 deg tripping the model's "below 3 deg" warning)
READ_BACK_TOL = {"beta": 2e-6, "tooth_angle": 2e-6, "n_pairs": 0.0}
READ_BACK_TOL_LENGTH = 5e-9


def _geom(geometry: Mapping | None, key: str, design_value: float) -> tuple[float, str]:
    if geometry is not None and key in geometry and geometry[key] is not None:
        drawn = float(geometry[key])
        tol = READ_BACK_TOL.get(key, READ_BACK_TOL_LENGTH)
        if abs(drawn - float(design_value)) <= tol:
            return float(design_value), "masks: read-back (= design within the drawing grid)"
        return drawn, "masks: read-back"
    return float(design_value), "design"


def as_fabricated(design: Any, plan: Any = None, geometry: Mapping | None = None,
                  process: Any = None) -> AsFabricated:
    """Every model parameter of the verification system with its source (see module doc)."""
    proc = _process_of(design, process)
    stack = _Stack(design, proc, plan)
    out = AsFabricated()
    bias = get(design, "metrology.width_bias", None)

    # --- ThermalActuator: one actuator set = n_pairs V-beams (ch. 3.1.1) ---------------------
    TA = "ThermalActuator"
    act_layer = str(get(design, "actuator.layer", "L2"))
    L, src = _geom(geometry, "beam_length", get(design, "actuator.beam_length"))
    out.set(TA, "L", L, "m", src, "full anchor-to-anchor beam length")
    w, src = _geom(geometry, "beam_width", get(design, "actuator.beam_width"))
    if bias is not None:
        w, src = w + float(bias), "metrology" if src == "design" else f"{src} + metrology width bias"
    if w <= 0.0:
        raise LigafabError(f"{get(design, 'name', 'design')}: as-fabricated beam width {w * 1e6:g} um "
                           "is not positive (drawn width plus metrology.width_bias)")
    out.set(TA, "w", w, "m", src, "beam width")
    h, src = stack.of(act_layer)
    out.set(TA, "h", h, "m", src, f"beam thickness = {act_layer} nickel after CMP")
    beta, src = _geom(geometry, "beta", get(design, "actuator.beta"))
    out.set(TA, "beta", beta, "rad", src, "V-beam offset angle")
    gap, src = stack.gap_under(act_layer)
    out.set(TA, "gap", gap, "m", src, f"air gap under the V-beams (sacrificial layer below {act_layer})")
    n_pairs, src = _geom(geometry, "n_pairs", get(design, "actuator.n_pairs"))
    out.set(TA, "n_pairs", int(round(n_pairs)), "1", src, "V-beams per actuator set")
    n_el = get(design, "actuator.n_elements", None)
    if n_el is not None:
        out.set(TA, "n_elements", int(n_el), "1", "design")
    out.set(TA, "T_ambient", float(get(design, "actuator.T_ambient", T_AMBIENT)), "K",
            "design" if get(design, "actuator.T_ambient", None) is not None else "default",
            "substrate / ambient temperature T_inf (ch. 4.3)")

    # --- LinearMotor (ch. 3.4, 5.2.1) --------------------------------------------------------
    LM = "LinearMotor"
    theta, src = _geom(geometry, "tooth_angle", get(design, "motor.tooth_angle"))
    out.set(LM, "theta", theta, "rad", src, "wedge (tooth) angle")
    travel, src = _geom(geometry, "tooth_travel", get(design, "motor.tooth_travel"))
    out.set(LM, "tooth", travel, "m", src, "slider advance per tooth")
    out.set(LM, "mu", float(get(design, "motor.friction")), "1", "design", "tooth friction (eq 3.25)")
    out.set(LM, "gap", float(get(design, "motor.engagement_gap")), "m", "design",
            "impactor-to-tooth clearance at rest")
    # sets 1 and 3 seated half a tooth from sets 2 and 4 (figs 5.3-5.4; the drive's psi = 0 has
    # sets 2 and 4 seated)
    for k, ph in ((1, 0.5), (2, 0.0), (3, 0.5), (4, 0.0)):
        out.set(LM, f"phase_{k}", ph * travel, "m", f"derived: {ph:g} tooth (figs 5.3-5.4)")
    out.set(LM, "mass", float(get(design, "mechanism.m_s")), "kg", "design", "slider mass m_s")
    # elastic stiffness of one side's V-beams, eq 3.14 linearised: n 64 E I K_Theta / (gamma L^3)
    # with the in-plane second moment I = h w^3 / 12 of the as-fabricated beam
    E_ni = float(get(design, "mechanism.E"))
    K_th = float(get(design, "mechanism.K_theta"))
    gam = float(get(design, "mechanism.gamma"))
    I_beam = h * w ** 3 / 12.0
    k_beam = int(round(n_pairs)) * 64.0 * E_ni * I_beam * K_th / (gam * L ** 3)
    out.set(LM, "k_beam", k_beam, "N/m", "derived: eq 3.14 linearised, I = h w^3/12 as fabricated")

    # --- Manipulator (table 3.2, eqs 3.37-3.41) ----------------------------------------------
    MP = "Manipulator"
    mech = "mechanism"
    lengths = {}
    for key in ("L1", "L2", "L3", "Lg", "Lh"):
        val, src = _geom(geometry, key, get(design, f"{mech}.{key}"))
        lengths[key] = val
        out.set(MP, key, val, "m", src)
    gamma = float(get(design, f"{mech}.gamma"))
    out.set(MP, "gamma", gamma, "1", "design", "characteristic radius factor")
    derived = {
        "b": ((1 - gamma) * lengths["L1"], "eq 3.37"),
        "c": (gamma * lengths["L1"] + lengths["Lg"] + (1 - gamma) * lengths["L2"] / 2, "eq 3.38"),
        "d": (gamma * lengths["L2"], "eq 3.39"),
        "e": (gamma * lengths["L3"] + lengths["Lg"] + (1 - gamma) * lengths["L2"] / 2, "eq 3.40"),
        "f": (lengths["Lh"] + (1 - gamma) * lengths["L3"], "eq 3.41"),
    }
    geometric = geometry is not None and any(k in geometry for k in lengths)
    for key, (val, eq) in derived.items():
        if geometric or get(design, f"{mech}.{key}", None) is None:
            out.set(MP, key, val, "m", f"derived: {eq}")
        else:
            stated = float(get(design, f"{mech}.{key}"))
            if abs(stated - val) > 1e-3 * max(abs(val), 1e-12):
                raise LigafabError(
                    f"{get(design, 'name', 'design')}: mechanism.{key} = {stated * 1e6:g} um contradicts "
                    f"{eq} ({val * 1e6:g} um from L1, L2, L3, Lg, Lh, gamma)")
            out.set(MP, key, stated, "m", "design", eq)
    out.set(MP, "a", float(get(design, f"{mech}.a")), "m", "design", "prismatic joint thickness")
    if get(design, f"{mech}.t_p", None) is not None:
        out.set(MP, "t_p", float(get(design, f"{mech}.t_p")), "m", "design", "platform thickness")
    for key, unit in (("K_theta", "1"), ("E", "Pa"), ("m_p", "kg"), ("m_c", "kg"), ("m_s", "kg"),
                      ("g", "m/s^2")):
        out.set(MP, key, float(get(design, f"{mech}.{key}")), unit, "design")
    # out-of-plane joint second moment from the plated thickness of its layer
    joint_layer = get(design, f"{mech}.joints.out_of_plane.layer", None)
    joint_width = get(design, f"{mech}.joints.out_of_plane.width", None)
    if joint_layer is not None and joint_width is not None:
        t, tsrc = stack.of(str(joint_layer))
        out.set(MP, "I", float(joint_width) * t ** 3 / 12.0, "m^4",
                f"derived: w t^3/12, t = {tsrc}", f"out-of-plane joint in {joint_layer}")
    else:
        out.set(MP, "I", float(get(design, f"{mech}.I")), "m^4", "design")
    phis = list(get(design, f"{mech}.phi"))
    for i, phi in enumerate(phis, start=1):
        out.set(MP, f"phi{i}", float(phi), "rad", "design", f"limb {i} direction")
    for key, (lo, hi) in {"slider": ("s_min", "s_max"), "out_of_plane": ("theta1_min", "theta1_max"),
                          "in_plane": ("theta2_min", "theta2_max")}.items():
        lim = get(design, f"{mech}.limits.{key}", None)
        if lim is not None:
            unit = "m" if key == "slider" else "rad"
            out.set(MP, lo, float(get(lim, "min")), unit, "design", f"{key} limit")
            out.set(MP, hi, float(get(lim, "max")), unit, "design", f"{key} limit")

    # --- Drive (ch. 5.2) ---------------------------------------------------------------------
    DR = "Drive"
    out.set(DR, "I_m", float(get(design, "actuator.drive_current")), "A", "design: actuator.drive_current",
            "current at which a set reaches the tooth root (the thesis's Vm)")
    out.set(DR, "tooth", out.parameters[LM]["tooth"], "m", out.source_of(LM, "tooth"))
    for key in ("L1", "L2", "L3", "Lg", "Lh", "a", "gamma"):
        out.set(DR, key, out.parameters[MP][key], "m" if key != "gamma" else "1",
                out.source_of(MP, key))
    for i in range(1, len(phis) + 1):
        out.set(DR, f"phi{i}", out.parameters[MP][f"phi{i}"], "rad", "design")
    waypoints = list(get(design, "trajectory.waypoints"))
    durations = list(get(design, "trajectory.durations"))
    if len(durations) != len(waypoints) - 1:
        raise LigafabError(f"{get(design, 'name', 'design')}: trajectory has {len(waypoints)} waypoints "
                           f"but {len(durations)} durations (need one per segment)")
    out.set(DR, "n_waypoints", len(waypoints), "1", "design")
    for i, wp in enumerate(waypoints):
        for axis, val in zip("XYZ", wp):
            out.set(DR, f"{axis}_{i}", float(val), "m", "design", f"waypoint {i}")
    for i, dur in enumerate(durations):
        out.set(DR, f"T_{i}", float(dur), "s", "design", f"segment {i} duration")
    out.set(DR, "acceleration", float(get(design, "trajectory.acceleration")), "m/s^2", "design")
    return out


def declared_parameters() -> dict[str, set[str]]:
    """Parameter names each model's variables.yaml declares (models not yet present are absent)."""
    import yaml
    from pathlib import Path
    import ligafab.fmus as fmus_pkg

    out: dict[str, set[str]] = {}
    root = Path(fmus_pkg.__file__).resolve().parent / "c" / "models"
    for path in sorted(root.glob("*/variables.yaml")):
        try:
            doc = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
        except (OSError, yaml.YAMLError):
            continue  # a table being edited: do not filter that model

        names = {v["name"] for v in doc.get("variables", []) if v.get("causality") == "parameter"}
        out[str(doc.get("model", path.parent.name))] = names
    return out


def as_fabricated_parameters(design: Any, plan: Any = None, geometry: Mapping | None = None,
                             process: Any = None, declared_only: bool = True,
                             system_values: bool = True) -> dict[str, dict[str, Any]]:
    """{"ThermalActuator": {var: value}, "LinearMotor": {...}, "Manipulator": {...}, "Drive": {...}}.

    The values are SI floats (ints for counts); `as_fabricated()` gives the same values together
    with their sources. Used by `ligafab fmus` for the FMUs' parameter start values. With
    `declared_only` (default) each model's dict holds only the parameters its variables.yaml
    declares (a model without a variables.yaml yet keeps every value). With `system_values`
    (default) the values the verification system derives are included too: the LinearMotor's
    start position, stops and unpowered stiffness (limb 1), the Drive's I_c, I_c_lock, signal law
    and sequence, so the FMUs of `ligafab fmus` run as they do in `ligafab verify`.
    """
    af = as_fabricated(design, plan=plan, geometry=geometry, process=process)
    if system_values:
        # the motors' start/stops and the drive levels the verification system uses (limb 1)
        from .verify import derive_system_values
        derive_system_values(design, af)
    if declared_only:
        af = af.restrict(declared_parameters())
    return af.parameters
