"""Study documents: which design, which quantities vary and how, how many samples, which seed.

    kind: study
    name: process-variation
    design: micromanipulator          # a shipped design name, or a path relative to this file
    evaluator: verify                 # verify (default) | cheap | package.module:function
    samples: 200                      # Monte Carlo samples per grid point
    seed: 20261213
    vary:                             # Monte Carlo distributions over design paths
      metrology.thickness.L2: {distribution: normal, relative: true, mean: 1, std: 5 %}  # x plan
      metrology.thickness.L1: {distribution: normal, relative: true, std: 5 %}  # the gap under L2
      metrology.width_bias: {distribution: truncated_normal, mean: -0.3 um, std: 0.3 um,
                             low: -1.2 um, high: 0.6 um}
      motor.friction: {distribution: uniform, low: 0.35, high: 0.60}
      motor.tooth_angle: {distribution: lognormal, median: 30 deg, sigma: 0.02}
      actuator.beam_width: {distribution: normal, std: 0.3 um}           # mean = design value
    grid:                             # design sweep: the Cartesian product of the axes
      actuator.n_pairs: [1, 2, 3]
      actuator.beam_length: {start: 2800 um, stop: 3400 um, step: 100 um}

Distributions: normal (mean, std), uniform (low, high), lognormal (median, sigma = std of the
log), truncated_normal (mean, std, low, high). mean/median default to the design's value;
`relative: true` makes the parameters dimensionless factors on it (plating non-uniformity).
Plating non-uniformity from the masks' density maps: `density_map` on a layer thickness,

      metrology.thickness.L2: {distribution: normal, relative: true, mean: 1, std: 3 %, density_map: true}
      metrology.thickness.L1: {distribution: normal, relative: true, std: 3 %,
                               density_map: {radius: 20 mm}}   # die centre 20 mm off the wafer centre

makes sample thickness = nominal x local factor x draw (draw: the run-to-run factor; with
relative: false the draw is the Faraday-mean thickness and the factor multiplies it). The local
factor is ligafab.process.current_distribution.weighted_factor on the layer's own mask density map
(ligafab masks: 1 mm tiles), averaged over the tiles under the motors' V-beams weighted by the
V-beam area in each (ligafab.layout.masks.actuator_density; the test actuator is left out). The
masks are drawn once, when the study is loaded, never per sample; `density_map: {radius: r}` adds
the wafer-edge term (edge 1.2x the centre, NOTES.md section 3) for a die centred r from the
centre of the recipe's substrate (radius <= diameter / 2). Only `metrology.thickness.<layer>`
paths take density_map; the factor is part of the Varied record (Varied.factor), so a sample's
inputs still depend only on (seed, index).
Paths: see ligafab.cosim.study.paths; `process.*` paths vary the design's process recipe (e.g.
process.substrate.oxide.thickness, the gap of the one-layer process), and a sample's design file
then comes with its own copy of the recipe.

Every quantity is parsed with the design loader's units and ranges (ligafab.process.fields) in
SI base units and must have the dimension of the design field it varies. Sample i is grid point
i // samples with Monte Carlo replicate r = i % samples; replicate r's draw of quantity q comes from
numpy's PCG64 seeded with SeedSequence(seed, spawn_key=(r, q)) (= SeedSequence(seed).spawn()[r]
.spawn()[q]), so a sample's inputs depend only on (seed, i): never on the executor, the worker or
the order samples run in, and every grid point sees the same Monte Carlo realisations (common
random numbers: yield differences between grid points are not drowned in sampling noise).
Drawn values are rounded to the 12 significant digits the loader keeps, so the design file
written for a sample loads back to exactly its inputs.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
from pathlib import Path

import numpy as np

from ligafab.errors import InputError

from . import paths as design_paths

DISTRIBUTIONS = {
    "normal": ("mean", "std"),
    "uniform": ("low", "high"),
    "lognormal": ("median", "sigma"),
    "truncated_normal": ("mean", "std", "low", "high"),
}
# Parameters that default to the design's nominal value when omitted.
NOMINAL_DEFAULTS = {"normal": "mean", "lognormal": "median", "truncated_normal": "mean"}
LOCATION_PARAMS = {"mean", "median", "low", "high"}   # checked against the field's range
SPREAD_PARAMS = {"std"}                                # same unit as the field, > 0
TOP_KEYS = ("kind", "name", "title", "source", "description", "design", "evaluator", "samples",
            "seed", "vary", "grid")


@dataclasses.dataclass(frozen=True)
class Varied:
    """One Monte Carlo quantity: SI parameters, applied absolutely or as a factor on the nominal."""
    path: str
    distribution: str
    params: tuple  # ((name, SI float), ...) in DISTRIBUTIONS order
    relative: bool
    nominal: float
    integer: bool
    line: int
    factor: float = 1.0   # local plated-thickness factor (density_map), 1 without

    def draw(self, rng: np.random.Generator) -> float:
        p = dict(self.params)
        if self.distribution == "normal":
            x = rng.normal(p["mean"], p["std"])
        elif self.distribution == "uniform":
            x = rng.uniform(p["low"], p["high"])
        elif self.distribution == "lognormal":
            x = p["median"] * math.exp(p["sigma"] * rng.standard_normal())
        else:  # truncated normal by inversion: one uniform per draw, exact and order-free
            from scipy.special import ndtr, ndtri
            a = (p["low"] - p["mean"]) / p["std"]
            b = (p["high"] - p["mean"]) / p["std"]
            x = p["mean"] + p["std"] * float(ndtri(rng.uniform(ndtr(a), ndtr(b))))
            x = min(max(x, p["low"]), p["high"])
        x = float(x) * self.nominal if self.relative else float(x)
        x *= self.factor
        return float(round(x)) if self.integer else x


@dataclasses.dataclass(frozen=True)
class GridAxis:
    path: str
    values: tuple
    integer: bool
    line: int


@dataclasses.dataclass(frozen=True)
class Study:
    file: str
    name: str
    title: str
    design_file: str
    evaluator: str
    samples: int          # Monte Carlo replicates per grid point
    seed: int
    varied: tuple         # of Varied
    grid: tuple           # of GridAxis
    digest: str           # SHA-256 over study text, design text, evaluator: results belong to one study

    @property
    def grid_points(self) -> int:
        return math.prod(len(a.values) for a in self.grid) if self.grid else 1

    @property
    def size(self) -> int:
        return self.grid_points * self.samples

    @property
    def quantity_paths(self) -> list[str]:
        return [a.path for a in self.grid] + [v.path for v in self.varied]

    def inputs(self, index: int) -> dict:
        """The design overrides of sample `index` (path -> SI value); depends only on (seed, index)."""
        if not 0 <= index < self.size:
            raise InputError(f"sample {index} does not exist", file=self.file, field="--only",
                             allowed=f"0..{self.size - 1}")
        point, replicate = divmod(index, self.samples)
        out = {}
        if self.grid:
            shape = [len(a.values) for a in self.grid]
            for axis, k in zip(self.grid, np.unravel_index(point, shape)):
                out[axis.path] = axis.values[int(k)]
        from ligafab.process.units import tidy
        for q, v in enumerate(self.varied):
            rng = np.random.Generator(np.random.PCG64(
                np.random.SeedSequence(self.seed, spawn_key=(replicate, q))))
            # 12 significant digits, as the design loader keeps: a design file written for this
            # sample (worst/sample_<i>.yaml) loads back to the same values.
            out[v.path] = v.draw(rng) if v.integer else tidy(v.draw(rng))
        return out

    def rng_key(self, index: int) -> int:
        return index % self.samples


class _Doc:
    """Located access to the study document (ligafab.process.yamlsrc nodes) for messages."""

    def __init__(self, file):
        self.file = file

    def error(self, node_or_line, field, message, allowed=None):
        line = node_or_line if isinstance(node_or_line, int) or node_or_line is None else node_or_line.line
        return InputError(message, file=self.file, line=line, field=field, allowed=allowed)


def _plain(node):
    from ligafab.process.yamlsrc import Map, Seq
    if isinstance(node, Map):
        return {k: _plain(v) for k, (_, v) in node.items.items()}
    if isinstance(node, Seq):
        return [_plain(v) for v in node.items]
    return node.value


def resolve_design_file(ref, study_file: Path) -> Path:
    candidate = Path(str(ref))
    if not candidate.is_absolute():
        candidate = study_file.parent / candidate
    if candidate.is_file():
        return candidate.resolve()
    from ligafab.recipes import recipes_root
    shipped = Path(str(recipes_root())) / "designs" / f"{ref}.yaml"
    return shipped if shipped.is_file() else candidate


def load_study(path, *, evaluator: str | None = None) -> Study:
    """Read and check a study document against its design, before any sample runs."""
    from ligafab.process.recipes import _read_text
    from ligafab.process.yamlsrc import Map, Scalar, parse_document

    path = Path(path)
    if not path.is_file() and not path.suffix:
        from ligafab.recipes import recipes_root
        shipped = Path(str(recipes_root())) / "studies" / f"{path.name}.yaml"
        if shipped.is_file():
            path = shipped
    file = str(path)
    text = _read_text(path)  # InputError naming the file when missing or unreadable
    root = parse_document(text, file)
    doc = _Doc(file)
    items = root.items

    def scalar(key, default=None):
        if key not in items:
            return default, root.line
        line, node = items[key]
        if not isinstance(node, Scalar):
            raise doc.error(line, key, "expected a single value")
        return node.value, line

    for key, (line, _) in items.items():
        if key not in TOP_KEYS:
            raise doc.error(line, key, f"unknown key {key!r}", "keys " + ", ".join(TOP_KEYS))
    kind, line = scalar("kind")
    if kind != "study":
        raise doc.error(line, "kind", f"kind is {kind!r}", "'study'")
    for key in ("name", "design"):
        value, line = scalar(key)
        if not isinstance(value, str) or not value.strip():
            raise doc.error(line, key, "missing or empty", "a non-empty text")
    name, _ = scalar("name")
    samples, line = scalar("samples", 1)
    if isinstance(samples, bool) or not isinstance(samples, int) or not 1 <= samples <= 10_000_000:
        raise doc.error(line, "samples", f"{samples!r} is not a sample count",
                        "a whole number from 1 to 10000000 (Monte Carlo samples per grid point)")
    seed, line = scalar("seed")
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise doc.error(line, "seed", f"{seed!r} is not a seed",
                        "a whole number >= 0 (required, so results can be reproduced)")
    ev_value, ev_line = scalar("evaluator", "verify")
    evaluator = evaluator or ev_value
    from .evaluators import check_evaluator_name
    problem = check_evaluator_name(str(evaluator))
    if problem:
        raise doc.error(ev_line, "evaluator", problem, "verify, cheap or package.module:function")

    design_ref, design_line = scalar("design")
    design_file = resolve_design_file(design_ref, path)
    if not design_file.is_file():
        raise doc.error(design_line, "design", f"design {design_ref!r} not found",
                        "a shipped design name or a design file path relative to the study")
    design = design_paths.load_design_file(design_file)

    sections = {}
    for key in ("vary", "grid"):
        if key in items:
            line, node = items[key]
            if not isinstance(node, Map):
                raise doc.error(line, key, "expected a mapping of design path to "
                                + ("distribution" if key == "vary" else "values"))
            sections[key] = node.items
        else:
            sections[key] = {}
    if not sections["vary"] and not sections["grid"]:
        raise doc.error(root.line, "vary", "the study varies nothing",
                        "at least one design path under vary or grid")
    both = sorted(set(sections["vary"]) & set(sections["grid"]))
    if both:
        raise doc.error(sections["grid"][both[0]][0], f"grid.{both[0]}",
                        "varied both on a grid and by a distribution")
    axes = tuple(_grid_axis(doc, p, line, node, design) for p, (line, node) in sections["grid"].items())
    densities = _DensityCache(design)
    varied = tuple(_varied(doc, p, line, node, design, densities)
                   for p, (line, node) in sections["vary"].items())
    title, _ = scalar("title", name)
    study = Study(file=file, name=name, title=str(title), design_file=str(design_file),
                  evaluator=str(evaluator), samples=samples, seed=seed, varied=varied, grid=axes,
                  digest="")
    # Every override must apply to the design before any sample runs.
    design_paths.apply_overrides(design, study.inputs(0))
    process_text = Path(str(design.process.source_path)).read_text(encoding="utf-8")
    digest = study_digest(text, design_file.read_text(encoding="utf-8"), process_text, str(evaluator))
    return dataclasses.replace(study, digest=digest)


def study_digest(study_text: str, design_text: str, process_text: str, evaluator: str) -> str:
    """SHA-256 that binds results to one study: its text, the design's, the recipe's, the evaluator."""
    h = hashlib.sha256()
    for part in (study_text, design_text, process_text, evaluator):
        h.update(part.encode())
        h.update(b"\0")
    return h.hexdigest()


def _target(doc, section, path, line, design):
    """(declared Kind, nominal SI value, integer?) of the design quantity at `path`."""
    from ligafab.process import fields
    where = f"{section}.{path}"
    allowed = ", ".join(design_paths.numeric_paths(design)) + ", ..."
    try:
        kind = design_paths.field_kind(path)
        nominal = design_paths.nominal(design, path)
    except KeyError as exc:
        raise doc.error(line, where, f"the design has no quantity {path!r}: {exc.args[0]}", allowed) from None
    if not isinstance(kind, (fields.Quantity, fields.Integer)) or isinstance(nominal, bool) \
            or not isinstance(nominal, (int, float)):
        raise doc.error(line, where, f"{path!r} is not a number in the design ({nominal!r})", allowed)
    return kind, float(nominal), isinstance(kind, fields.Integer)


def _value(doc, kind, node, field, *, dimensionless=False, check_range=True):
    """A study value read with the units (and range) of the design field it varies."""
    from ligafab.process import fields
    from ligafab.process.yamlsrc import Scalar
    if not isinstance(node, Scalar):
        raise doc.error(node, field, "expected a single value", kind.allowed())
    if dimensionless:
        kind = fields.Quantity("dimensionless")
    elif isinstance(kind, fields.Integer):
        number = node.value
        if isinstance(number, bool) or not isinstance(number, (int, float)) or not math.isfinite(number):
            raise doc.error(node, field, f"expected a number, got {number!r}", kind.allowed())
        if check_range and ((kind.minimum is not None and number < kind.minimum)
                            or (kind.maximum is not None and number > kind.maximum)):
            raise doc.error(node, field, f"{number} is out of range", kind.allowed())
        return float(number)
    from ligafab.process.fields import Context
    if check_range:
        return kind.parse(node, Context(doc.file), field)
    unbounded = fields.Quantity(kind.dimension)
    return unbounded.parse(node, Context(doc.file), field)


class _DensityCache:
    """The design's mask density maps and V-beam tiles, drawn at most once per study."""

    def __init__(self, design):
        self.design, self._data = design, None

    def get(self):
        if self._data is None:
            from ligafab.layout import masks
            self._data = masks.actuator_density(self.design)
        return self._data


def _density_factor(doc, path, spec, where, design, densities) -> float:
    """The local plated-thickness factor at the V-beams for a `density_map` entry (1.0 without)."""
    from ligafab.process import current_distribution as cd
    from ligafab.process import fields
    from ligafab.process.yamlsrc import Map
    dline, dnode = spec["density_map"]
    field = where + ".density_map"
    allowed = "true, false or {radius: <die centre's distance from the wafer centre>}"
    radius = None
    if isinstance(dnode, Map):
        for key, (kline, _) in dnode.items.items():
            if key != "radius":
                raise doc.error(kline, f"{field}.{key}", f"unknown key {key!r}", allowed)
        if "radius" not in dnode.items:
            raise doc.error(dline, field, "a mapping needs radius", allowed)
        radius = _value(doc, fields.Quantity("length", lower=0.0), dnode.items["radius"][1],
                        field + ".radius")
    else:
        flag = _plain(dnode)
        if not isinstance(flag, bool):
            raise doc.error(dline, field, f"{flag!r}", allowed)
        if not flag:
            return 1.0
    parts = design_paths.split(path)
    if len(parts) != 3 or parts[:2] != ["metrology", "thickness"]:
        raise doc.error(dline, field, f"density_map applies to a layer's plated thickness, not {path!r}",
                        "metrology.thickness.<layer> ("
                        + ", ".join(f"metrology.thickness.{n}" for n in design_paths._layer_names(design))
                        + ")")
    layer = parts[2]
    data = densities.get()
    if layer not in data["maps"]:
        raise doc.error(dline, field, f"the masks have no layer {layer!r}", ", ".join(data["maps"]))
    wafer_radius = None
    if radius is not None:
        wafer_radius = design.process.substrate.diameter / 2
        if radius > wafer_radius:
            raise doc.error(dnode.items["radius"][0], field + ".radius",
                            f"{radius * 1e3:g} mm is off the {wafer_radius * 2e3:g} mm wafer",
                            f"0 .. {wafer_radius * 1e3:g} mm")
    try:
        return cd.weighted_factor(data["maps"][layer], data["vbeam_area_m2"],
                                  tile_areas=data["tile_areas_m2"], radius=radius or 0.0,
                                  wafer_radius=wafer_radius)
    except ValueError as exc:
        raise doc.error(dline, field, f"mask {layer} at the V-beams: {exc}",
                        "a layer whose mask is open in every tile under the V-beams") from None


def _varied(doc, path, line, node, design, densities=None) -> Varied:
    from ligafab.process.yamlsrc import Map
    kind, nominal, integer = _target(doc, "vary", path, line, design)
    where = f"vary.{path}"
    shapes = "{distribution: " + " | ".join(DISTRIBUTIONS) + ", parameters...}"
    if not isinstance(node, Map) or "distribution" not in node.items:
        raise doc.error(line, where, "needs a distribution", shapes)
    spec = node.items
    dist = _plain(spec["distribution"][1])
    if dist not in DISTRIBUTIONS:
        raise doc.error(spec["distribution"][0], where + ".distribution",
                        f"unknown distribution {dist!r}", ", ".join(DISTRIBUTIONS))
    relative = _plain(spec["relative"][1]) if "relative" in spec else False
    if not isinstance(relative, bool):
        raise doc.error(spec["relative"][0], where + ".relative", f"{relative!r}", "true or false")
    names = DISTRIBUTIONS[dist]
    for key, (kline, _) in spec.items():
        if key not in (*names, "distribution", "relative", "density_map"):
            raise doc.error(kline, f"{where}.{key}", f"not a parameter of {dist}",
                            ", ".join(names) + ", relative, density_map")
    factor = 1.0
    if "density_map" in spec:
        factor = _density_factor(doc, path, spec, where, design, densities or _DensityCache(design))
    p = {}
    for pname in names:
        if pname not in spec:
            if NOMINAL_DEFAULTS.get(dist) == pname:
                p[pname] = 1.0 if relative else nominal
                continue
            raise doc.error(line, where, f"{dist} needs {pname!r}", ", ".join(names))
        pline, pnode = spec[pname]
        dimless = relative or pname == "sigma"
        p[pname] = _value(doc, kind, pnode, f"{where}.{pname}", dimensionless=dimless,
                          check_range=pname in LOCATION_PARAMS and not relative)

    def bad(pname, message, allowed):
        at = spec[pname][0] if pname in spec else line
        return doc.error(at, f"{where}.{pname}", message, allowed)

    if dist in ("normal", "truncated_normal") and not p["std"] > 0:
        raise bad("std", f"std must be > 0, got {_plain(spec['std'][1])!r}", "std > 0")
    if dist == "uniform" and not p["low"] < p["high"]:
        raise bad("high", "high must exceed low", "low < high")
    if dist == "lognormal":
        if not p["median"] > 0:
            raise bad("median", "median must be > 0", "median > 0")
        if not p["sigma"] > 0:
            raise bad("sigma", f"sigma must be > 0, got {_plain(spec['sigma'][1])!r}",
                      "sigma > 0 (std of the log)")
    if dist == "truncated_normal":
        if not p["low"] < p["high"]:
            raise bad("high", "high must exceed low", "low < high")
        from scipy.special import ndtr
        mass = ndtr((p["high"] - p["mean"]) / p["std"]) - ndtr((p["low"] - p["mean"]) / p["std"])
        if not mass > 1e-9:
            raise bad("low", f"[low, high] holds no probability of the normal (mass {mass:.3g})",
                      "an interval within a few std of the mean")
    return Varied(path=path, distribution=dist, params=tuple((n, p[n]) for n in names),
                  relative=relative, nominal=nominal, integer=integer, line=line, factor=factor)


def _grid_axis(doc, path, line, node, design) -> GridAxis:
    from ligafab.process.yamlsrc import Map, Seq
    kind, _nominal, integer = _target(doc, "grid", path, line, design)
    where = f"grid.{path}"
    allowed = "a list of values, or {start, stop, step} / {start, stop, num}"
    if isinstance(node, Seq):
        if not node.items:
            raise doc.error(line, where, "empty grid", allowed)
        values = [_value(doc, kind, item, f"{where}[{k}]") for k, item in enumerate(node.items)]
    elif isinstance(node, Map):
        spec = node.items
        if set(spec) - {"start", "stop", "step", "num"} or "start" not in spec or "stop" not in spec \
                or ("step" in spec) == ("num" in spec):
            raise doc.error(line, where, "a range needs start, stop and one of step or num", allowed)
        start = _value(doc, kind, spec["start"][1], f"{where}.start")
        stop = _value(doc, kind, spec["stop"][1], f"{where}.stop")
        if "num" in spec:
            num = _plain(spec["num"][1])
            if isinstance(num, bool) or not isinstance(num, int) or not 1 <= num <= 100000:
                raise doc.error(spec["num"][0], f"{where}.num", f"{num!r}", "a whole number 1..100000")
            values = [float(v) for v in np.linspace(start, stop, num)] if num > 1 else [start]
        else:
            step = _value(doc, kind, spec["step"][1], f"{where}.step", check_range=False)
            if not step > 0 or stop < start:
                raise doc.error(spec["step"][0], f"{where}.step", "needs step > 0 and stop >= start", allowed)
            count = int(math.floor((stop - start) / step + 1e-9)) + 1
            if count > 100000:
                raise doc.error(line, where, f"{count} grid values", "at most 100000")
            values = [start + k * step for k in range(count)]
    else:
        raise doc.error(line, where, "expected a list or a range", allowed)
    if integer:
        for v in values:
            if abs(v - round(v)) > 1e-9:
                raise doc.error(line, where, f"{path} is a whole number in the design, not {v!r}",
                                "whole numbers")
        values = [int(round(v)) for v in values]
    else:
        from ligafab.process.units import tidy
        values = [tidy(float(v)) for v in values]
    if len(set(values)) != len(values):
        raise doc.error(line, where, "repeated grid values", "distinct values")
    return GridAxis(path=path, values=tuple(values), integer=integer, line=line)


__all__ = ["Study", "Varied", "GridAxis", "load_study", "DISTRIBUTIONS"]
