"""Verification targets: each compares one achieved figure with what the design requires.

A target is "upper" (achieved must not exceed the limit: temperature, power, error, travel) or
"lower" (achieved must reach the requirement: force margin, workspace PI, reachable points).
`margin` is the signed relative headroom: (limit - achieved) / limit for upper targets,
(achieved - required) / required for lower ones; a target passes when margin >= 0. Every target
carries a `reason` in a designer's words: what was measured, where, and (on a fail) what it
means for the device.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

_UNITS = {  # display scale per SI unit
    "m": [(1e-3, "mm"), (1e-6, "um"), (1e-9, "nm")],
    "N": [(1.0, "N"), (1e-3, "mN"), (1e-6, "uN")],
    "W": [(1.0, "W"), (1e-3, "mW")],
    "A": [(1.0, "A"), (1e-3, "mA")],
    "V": [(1.0, "V"), (1e-3, "mV")],
}


def fmt(value: float, unit: str = "", digits: int = 3) -> str:
    """A number with a readable unit: fmt(2.3e-3, "N") -> "2.3 mN"."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a" if value is None else str(value)
    scales = _UNITS.get(unit)
    if scales:
        mag = abs(value)
        for scale, name in scales:
            if mag >= scale * 0.9995 or scale == scales[-1][0]:
                return f"{value / scale:.{digits}g} {name}"
    text = f"{value:.{digits}g}"
    return f"{text} {unit}".rstrip() if unit not in ("", "1") else text


@dataclass
class Target:
    name: str
    required: Any
    achieved: Any
    margin: float
    passed: bool
    reason: str
    unit: str = ""
    sense: str = "upper"       # upper: achieved <= required; lower: achieved >= required
    detail: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        d = asdict(self)
        d["pass"] = d.pop("passed")
        return d


def _finite(x: float) -> float:
    return float(x) if x is not None and math.isfinite(float(x)) else float("inf")


def upper(name: str, limit: float, achieved: float, unit: str, what: str, where: str = "",
          fail_hint: str = "", detail: dict | None = None) -> Target:
    """Target `achieved <= limit`."""
    a = float(achieved)
    margin = (limit - a) / limit if limit else (-math.inf if a > 0 else 0.0)
    ok = bool(math.isfinite(a) and a <= limit)
    where_txt = f" {where}" if where else ""
    if ok:
        reason = f"{what} {fmt(a, unit)}{where_txt} is within the {fmt(limit, unit)} limit ({margin:.0%} headroom)"
    else:
        over = "infinitely" if not math.isfinite(a) else f"{a / limit:.2g}x" if limit else ""
        reason = (f"{what} {fmt(a, unit)}{where_txt} exceeds the {fmt(limit, unit)} limit "
                  f"({over} the limit)")
        if fail_hint:
            reason += f": {fail_hint}"
    return Target(name, float(limit), a if math.isfinite(a) else None, float(margin) if math.isfinite(margin) else -1e308,
                  ok, reason, unit, "upper", detail or {})


def lower(name: str, required: float, achieved: float, unit: str, what: str, where: str = "",
          fail_hint: str = "", detail: dict | None = None) -> Target:
    """Target `achieved >= required`."""
    a = float(achieved)
    margin = (a - required) / required if required else (math.inf if a > 0 else 0.0)
    ok = bool(math.isfinite(a) and a >= required) or (a == math.inf)
    where_txt = f" {where}" if where else ""
    if ok:
        reason = f"{what} {fmt(a, unit)}{where_txt} meets the required {fmt(required, unit)}"
    else:
        reason = f"{what} {fmt(a, unit)}{where_txt} is below the required {fmt(required, unit)}"
        if fail_hint:
            reason += f": {fail_hint}"
    return Target(name, float(required), a if math.isfinite(a) else None,
                  float(margin) if math.isfinite(margin) else (1e308 if margin > 0 else -1e308),
                  ok, reason, unit, "lower", detail or {})


def not_evaluated(name: str, required: float, unit: str, why: str, sense: str = "upper") -> Target:
    """A target the run could not evaluate: fails, with the reason."""
    return Target(name, float(required), None, -1e308, False, f"not evaluated: {why}", unit, sense)


def verdict(targets: list[Target]) -> str:
    return "pass" if targets and all(t.passed for t in targets) else "fail"


# ------------------------------------------------------------------------------ figure helpers

def force_margin(F_avail: np.ndarray, F_req: np.ndarray, threshold: float = 1e-9):
    """min over time and limbs of available / required slider force, where force is required.

    F_avail, F_req: (n, limbs). Returns (margin, time index, limb index)."""
    F_avail = np.asarray(F_avail, dtype=float)
    F_req = np.asarray(F_req, dtype=float)
    need = np.abs(F_req) > threshold
    if not need.any():
        return math.inf, 0, 0
    ratio = np.full(F_req.shape, np.inf)
    ratio[need] = F_avail[need] / np.abs(F_req[need])
    k = int(np.argmin(ratio))
    i, j = np.unravel_index(k, ratio.shape)
    return float(ratio[i, j]), int(i), int(j)


def point_errors(t: np.ndarray, Q: np.ndarray, times, points) -> np.ndarray:
    """|Q(t_k) - point_k| for each (time, point) pair, Q sampled at t (linear interpolation)."""
    t = np.asarray(t, dtype=float)
    Q = np.asarray(Q, dtype=float)
    out = []
    for tk, pk in zip(times, points):
        q = np.array([np.interp(tk, t, Q[:, c]) for c in range(3)])
        out.append(float(np.linalg.norm(q - np.asarray(pk, dtype=float))))
    return np.array(out)
