"""The verification system: drive, 3 x 4 thermal actuator sets, 3 linear motors, the manipulator.

Components (in Gauss-Seidel order):
    Drive_<i>   (i = 1..3)     Drive of motor i: trajectory -> IK -> the four set currents I_k
    TA_<i>_<k>  (i = 1..3, k = 1..4)   ThermalActuator, the k-th actuator set of motor i
    LM_<i>                     LinearMotor of limb i
    Manipulator                the 3-PRRRR mechanism

Connections, per limb i and set k:
    Drive_i.I_k           -> TA_i_k.I
    TA_i_k.d_free         -> LM_i.d_free_k        TA_i_k.F_blocked -> LM_i.F_blocked_k
    LM_i.d_k              -> TA_i_k.d             (the yoke displacement the motor imposes)
    LM_i.x                -> Manipulator.P_i      P_i = P0 - x (LinearTransformation -1, P0)
    Manipulator.F_i       -> LM_i.F_load          (F_load = sign * F_i)

Sign convention (eq 3.32, NOTES.md section 2): P_i is the distance from the manipulator centre
to the slider end; the slider moving toward the platform (inward, s = P0 - P grows) lowers P_i.
The linear motor's x is that inward displacement s (forward = toward the mechanism; it starts at
x0 = P0 - P_i(t0) from the inverse kinematics of the first waypoint), so P_i = P0 - x:
LinearTransformation factor -1, offset P0 = L1 + L2 + L3 + 2 Lg + Lh. The mechanism's F_i is the
push the slider must give toward the platform, i.e. along +x: it enters the motor as the load
F_load = F_i (positive opposes forward motion), no transformation.
"""
from __future__ import annotations

from pathlib import Path
from dataclasses import dataclass, field
from typing import Any

from ligafab.errors import LigafabError

from .ssp import Component, Connection, Connector, System

LIMBS = (1, 2, 3)
SETS = (1, 2, 3, 4)
MODEL_FILES = {m: f"resources/{m}.fmu" for m in ("Drive", "ThermalActuator", "LinearMotor", "Manipulator")}


def drive_name(i: int) -> str:
    return f"Drive_{i}"


def ta_name(i: int, k: int) -> str:
    return f"TA_{i}_{k}"


def lm_name(i: int) -> str:
    return f"LM_{i}"


def _find(names: list[str], candidates: list[str], what: str, model: str) -> str:
    for c in candidates:
        if c in names:
            return c
    raise LigafabError(f"{model} FMU has no {what} (looked for {', '.join(candidates)}; "
                       f"outputs/inputs: {', '.join(names)})")


@dataclass
class Ports:
    """The variable names the system uses, resolved from the FMUs' model descriptions."""
    drive_current: dict = field(default_factory=dict)     # (i, k) -> output of Drive_i
    drive_x_cmd: dict = field(default_factory=dict)       # i -> output of Drive_i (slider command)
    drive_Q_cmd: tuple = ()                               # (X_cmd, Y_cmd, Z_cmd) or ()
    lm_d_free: dict = field(default_factory=dict)         # k -> LinearMotor input
    lm_F_blocked: dict = field(default_factory=dict)
    lm_d: dict = field(default_factory=dict)              # k -> LinearMotor output
    lm_x: str = "x"
    lm_F_load: str = "F_load"
    lm_F_avail: str | None = None
    lm_stall: str | None = None
    lm_v: str | None = None
    mp_P: dict = field(default_factory=dict)              # i -> Manipulator input
    mp_F: dict = field(default_factory=dict)              # i -> Manipulator output


def resolve_ports(mds: dict[str, Any]) -> Ports:
    """Find the connector names in the model descriptions (FMPy ModelDescription per model)."""
    def names(model, causality):
        return [v.name for v in mds[model].modelVariables if v.causality == causality]

    p = Ports()
    d_out = names("Drive", "output")
    for k in SETS:
        name = _find(d_out, [f"I_{k}", f"I{k}"], f"current output of set {k}", "Drive")
        for i in LIMBS:
            p.drive_current[(i, k)] = name
    cmd = next((c for c in ("x_cmd", "s_cmd") if c in d_out), None)
    for i in LIMBS:
        p.drive_x_cmd[i] = cmd
    for trio in (("X_cmd", "Y_cmd", "Z_cmd"), ("X", "Y", "Z")):
        if all(c in d_out for c in trio):
            p.drive_Q_cmd = trio
            break
    lm_in, lm_out = names("LinearMotor", "input"), names("LinearMotor", "output")
    for k in SETS:
        p.lm_d_free[k] = _find(lm_in, [f"d_free_{k}", f"d_free{k}"], f"input d_free of set {k}", "LinearMotor")
        p.lm_F_blocked[k] = _find(lm_in, [f"F_blocked_{k}", f"F_blocked{k}"], f"input F_blocked of set {k}",
                                  "LinearMotor")
        p.lm_d[k] = _find(lm_out, [f"d_{k}", f"d{k}"], f"output d of set {k}", "LinearMotor")
    p.lm_x = _find(lm_out, ["x"], "slider position output x", "LinearMotor")
    p.lm_F_load = _find(lm_in, ["F_load"], "load input F_load", "LinearMotor")
    p.lm_F_avail = next((c for c in ("F_avail", "F_available") if c in lm_out), None)
    p.lm_stall = next((c for c in ("stall", "stalled") if c in lm_out), None)
    p.lm_v = next((c for c in ("v",) if c in lm_out), None)
    mp_in, mp_out = names("Manipulator", "input"), names("Manipulator", "output")
    for i in LIMBS:
        p.mp_P[i] = _find(mp_in, [f"P{i}", f"P_{i}"], f"slider input P{i}", "Manipulator")
        p.mp_F[i] = _find(mp_out, [f"F{i}", f"F_{i}"], f"slider force output F{i}", "Manipulator")
    return p


def _connectors(md) -> list[Connector]:
    out = []
    for v in md.modelVariables:
        if v.causality in ("input", "output") and v.type in ("Real", "Integer", "Boolean"):
            out.append(Connector(v.name, v.causality, v.type))
    return out


def build_system(name: str, mds: dict[str, Any], params: dict[str, dict[str, Any]],
                 P0: float, stop_time: float, step_size: float,
                 per_instance: dict[str, dict[str, Any]] | None = None) -> tuple[System, Ports]:
    """The SSP system of one design. `params` are the as-fabricated values per model (only the
    model's declared parameters are bound); `per_instance` adds values per component (e.g. the
    limb of each drive); `P0` the flat-pose slider position (limb length)."""
    ports = resolve_ports(mds)
    declared = {m: {v.name: v for v in md.modelVariables if v.causality == "parameter"}
                for m, md in mds.items()}

    def bound(model):
        vals = {}
        for k, v in params.get(model, {}).items():
            var = declared[model].get(k)
            if var is None:
                continue
            if var.type == "Integer":
                v = int(v)
            elif var.type == "Boolean":
                v = bool(v)
            else:
                v = float(v)
            vals[k] = v
        return vals

    system = System(name=name, stop_time=float(stop_time), step_size=float(step_size),
                    description="ligafab verification system: drive, thermal actuators, linear motors, manipulator")
    for i in LIMBS:
        system.components.append(Component(drive_name(i), MODEL_FILES["Drive"], _connectors(mds["Drive"]),
                                           bound("Drive")))
    ta_params = bound("ThermalActuator")
    for i in LIMBS:
        for k in SETS:
            system.components.append(Component(ta_name(i, k), MODEL_FILES["ThermalActuator"],
                                               _connectors(mds["ThermalActuator"]), dict(ta_params)))
    lm_params = bound("LinearMotor")
    for i in LIMBS:
        system.components.append(Component(lm_name(i), MODEL_FILES["LinearMotor"],
                                           _connectors(mds["LinearMotor"]), dict(lm_params)))
    system.components.append(Component("Manipulator", MODEL_FILES["Manipulator"],
                                       _connectors(mds["Manipulator"]), bound("Manipulator")))
    C = system.connections
    for i in LIMBS:
        for k in SETS:
            ta = ta_name(i, k)
            C.append(Connection(drive_name(i), ports.drive_current[(i, k)], ta, "I"))
            C.append(Connection(ta, "d_free", lm_name(i), ports.lm_d_free[k]))
            C.append(Connection(ta, "F_blocked", lm_name(i), ports.lm_F_blocked[k]))
            C.append(Connection(lm_name(i), ports.lm_d[k], ta, "d"))
        C.append(Connection(lm_name(i), ports.lm_x, "Manipulator", ports.mp_P[i],
                            factor=-1.0, offset=float(P0)))
        C.append(Connection("Manipulator", ports.mp_F[i], lm_name(i), ports.lm_F_load))
    for name, values in (per_instance or {}).items():
        comp = system.component(name)
        model = Path(comp.source).stem
        for k, v in values.items():
            var = declared[model].get(k)
            if var is None:
                raise LigafabError(f"{model} has no parameter {k!r} (for component {name})")
            comp.parameters[k] = int(v) if var.type == "Integer" else bool(v) if var.type == "Boolean" else float(v)
    return system, ports


def expected_variables(ports: Ports) -> dict[str, dict[str, str]]:
    """Per model the variables (and causality) a user FMU in place of ours must have."""
    exp = {
        "ThermalActuator": {"I": "input", "d": "input", "d_free": "output", "F_blocked": "output",
                            "T_max": "output", "P": "output", "V": "output"},
        "LinearMotor": {ports.lm_x: "output", ports.lm_F_load: "input"},
        "Manipulator": {"X": "output", "Y": "output", "Z": "output"},
        "Drive": {},
    }
    for k in SETS:
        exp["LinearMotor"][ports.lm_d_free[k]] = "input"
        exp["LinearMotor"][ports.lm_F_blocked[k]] = "input"
        exp["LinearMotor"][ports.lm_d[k]] = "output"
    for i in LIMBS:
        exp["Manipulator"][ports.mp_P[i]] = "input"
        exp["Manipulator"][ports.mp_F[i]] = "output"
    for k in SETS:
        exp["Drive"][ports.drive_current[(1, k)]] = "output"
    return exp
