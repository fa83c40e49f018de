"""Code generation from a model's one variable table (fmus/c/models/<m>/variables.yaml).

From the table (plus optional start-value overrides) this module writes
- model_vars.h: struct lf_vars (one field per variable in table order), VR_<name>, LF_MODEL_IDENTIFIER;
- model_vars.c: the table the FMI layer uses (vr, name, type, causality, variability, offset, start),
  the struct size, the model identifier and the instantiation token;
- modelDescription.xml for FMI 2.0 and FMI 3.0 (Co-Simulation), and the FMI 3.0 buildDescription.xml.

The start values in model_vars.c and in modelDescription.xml come from the same Python floats
(written with repr, which round-trips), so binary and XML agree exactly. Value references are
1, 2, ... in table order; 0 is the independent variable `time`.

API:
    load_spec(path_or_dir, models_root=None) -> ModelSpec        (validates; InputError on bad YAML)
    ModelSpec.with_start_values({name: value}) -> ModelSpec      (validated overrides)
    instantiation_token(spec, source_digest) -> "{xxxxxxxx-...}"  (deterministic)
    model_vars_h(spec), model_vars_c(spec, token), model_description(spec, fmi_version, token, files),
    build_description(spec, files) -> str
"""
from __future__ import annotations

import hashlib
import json
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping
from xml.sax.saxutils import escape, quoteattr

import yaml

from ligafab.errors import InputError

TYPES = ("Real", "Integer", "Boolean")
CAUSALITIES = ("parameter", "calculatedParameter", "input", "output", "local")
VARIABILITIES = ("constant", "fixed", "tunable", "discrete", "continuous")
ALLOWED_VARIABILITY = {
    "parameter": ("fixed", "tunable"),
    "calculatedParameter": ("fixed", "tunable"),
    "input": ("discrete", "continuous"),
    "output": ("constant", "discrete", "continuous"),
    "local": ("constant", "fixed", "tunable", "discrete", "continuous"),
}
C_TYPES = {"Real": "double", "Integer": "int", "Boolean": "int"}
FMI3_TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
C_KEYWORDS = set("""auto break case char const continue default do double else enum extern float for goto if
inline int long register restrict return short signed sizeof static struct switch typedef union unsigned void
volatile while _Bool _Complex _Imaginary bool true false""".split())
IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
INT32 = (-2**31, 2**31 - 1)

LOG_CATEGORIES = [
    ("logStatusWarning", "Warnings: values the model computes but the dissertation does not back"),
    ("logStatusDiscard", "Discarded steps"),
    ("logStatusError", "Errors: non-physical parameters or inputs, illegal call sequences"),
    ("logStatusFatal", "Fatal errors"),
    ("logCalls", "A trace of instantiate, initialization, doStep, terminate and reset"),
]

# SI base-unit exponents for FMI <BaseUnit>: kg m s A K mol cd rad
BASE_ORDER = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
_UNIT_ATOMS: dict[str, dict[str, int]] = {
    "kg": {"kg": 1}, "m": {"m": 1}, "s": {"s": 1}, "A": {"A": 1}, "K": {"K": 1}, "mol": {"mol": 1},
    "cd": {"cd": 1}, "rad": {"rad": 1},
    "N": {"kg": 1, "m": 1, "s": -2}, "J": {"kg": 1, "m": 2, "s": -2}, "W": {"kg": 1, "m": 2, "s": -3},
    "Pa": {"kg": 1, "m": -1, "s": -2}, "Hz": {"s": -1}, "C": {"A": 1, "s": 1},
    "V": {"kg": 1, "m": 2, "s": -3, "A": -1}, "Ohm": {"kg": 1, "m": 2, "s": -3, "A": -2},
    "ohm": {"kg": 1, "m": 2, "s": -3, "A": -2}, "S": {"kg": -1, "m": -2, "s": 3, "A": 2},
    "F": {"kg": -1, "m": -2, "s": 4, "A": 2}, "H": {"kg": 1, "m": 2, "s": -2, "A": -2},
    "T": {"kg": 1, "s": -2, "A": -1}, "Wb": {"kg": 1, "m": 2, "s": -2, "A": -1}, "1": {},
}


@dataclass(frozen=True)
class Variable:
    name: str
    type: str
    causality: str
    variability: str
    vr: int
    start: Any = None          # float / int / bool, or None (calculated)
    unit: str | None = None
    description: str | None = None
    dependencies: tuple[str, ...] | None = None   # outputs only: the inputs they depend on
    line: int | None = None

    @property
    def has_start(self) -> bool:
        return self.start is not None


@dataclass(frozen=True)
class ModelSpec:
    folder: str                # model folder name (thermal_actuator)
    path: Path                 # the variables.yaml
    model: str                 # model identifier (ThermalActuator)
    description: str
    cores: tuple[str, ...]
    default_experiment: tuple[float, float, float]   # start, stop, step
    variables: tuple[Variable, ...]
    models_root: Path = field(default=None)

    def variable(self, name: str) -> Variable:
        for v in self.variables:
            if v.name == name:
                return v
        raise KeyError(name)

    def core_dirs(self) -> list[Path]:
        return [self.models_root / c for c in self.cores]

    def with_start_values(self, overrides: Mapping[str, Any] | None, source: str = "start values") -> "ModelSpec":
        """A copy with the given start values (validated: known name, has a start, right type)."""
        if not overrides:
            return self
        by_name = {v.name: v for v in self.variables}
        new = dict(by_name)
        for name, value in sorted(overrides.items()):
            if name not in by_name:
                raise InputError(f"{self.model} has no variable {name!r}", file=source, field=name,
                                 allowed=", ".join(v.name for v in self.variables if v.has_start))
            var = by_name[name]
            if not var.has_start:
                raise InputError(f"{self.model}.{name} is a {var.causality} without a start value; it cannot "
                                 "be given one", file=source, field=name)
            new[name] = replace(var, start=_check_value(var.type, value, source, name))
        return replace(self, variables=tuple(new[v.name] for v in self.variables))

    def canonical(self) -> str:
        """A canonical text of everything that defines the FMU interface and its start values."""
        data = {
            "model": self.model, "description": self.description, "cores": list(self.cores),
            "default_experiment": list(self.default_experiment),
            "variables": [[v.name, v.type, v.causality, v.variability, v.vr, _start_text(v), v.unit,
                           v.description, list(v.dependencies) if v.dependencies is not None else None]
                          for v in self.variables],
        }
        return json.dumps(data, sort_keys=True, separators=(",", ":"))


# ---- YAML loading with line numbers ---------------------------------------------------------

class _LineDict(dict):
    line: int | None = None


class _LineLoader(yaml.SafeLoader):
    pass


def _construct_mapping(loader, node):
    loader.flatten_mapping(node)
    mapping = _LineDict(loader.construct_pairs(node, deep=True))
    mapping.line = node.start_mark.line + 1
    return mapping


_LineLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


def _num(value: Any) -> float | None:
    """A YAML number, also one PyYAML reads as a string (YAML 1.1 needs a dot: '1e-4')."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return float(value)
    if isinstance(value, str):
        try:
            return float(value)
        except ValueError:
            return None
    return None


def _check_value(type_: str, value: Any, file: str, field_: str, line: int | None = None):
    if type_ == "Real":
        x = _num(value)
        if x is None or not math.isfinite(x):
            raise InputError(f"{value!r} is not a finite number", file=file, line=line, field=field_,
                             allowed="a finite Real")
        return x
    if type_ == "Integer":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or float(value) != int(value):
            raise InputError(f"{value!r} is not an integer", file=file, line=line, field=field_,
                             allowed=f"an Integer in [{INT32[0]}, {INT32[1]}]")
        if not INT32[0] <= int(value) <= INT32[1]:
            raise InputError(f"{value!r} is out of the 32-bit range", file=file, line=line, field=field_,
                             allowed=f"[{INT32[0]}, {INT32[1]}]")
        return int(value)
    if not isinstance(value, bool) and not (isinstance(value, int) and value in (0, 1)):
        raise InputError(f"{value!r} is not a Boolean", file=file, line=line, field=field_, allowed="true, false")
    return bool(value)


def _start_text(v: Variable) -> str | None:
    if v.start is None:
        return None
    if v.type == "Real":
        return repr(float(v.start))
    if v.type == "Integer":
        return str(int(v.start))
    return "true" if v.start else "false"


def parse_unit(text: str) -> dict[str, int]:
    """'W/(m*K)' -> {'kg': 1, 'm': 1, 's': -3, 'K': -1} (SI base-unit exponents). ValueError if unknown."""
    tokens = re.findall(r"[A-Za-z]+|\d+|-\d+|[*/^().]|\S", text.replace(" ", ""))
    pos = 0

    def peek():
        return tokens[pos] if pos < len(tokens) else None

    def atom():
        nonlocal pos
        tok = peek()
        if tok == "(":
            pos += 1
            result = term()
            if peek() != ")":
                raise ValueError("unbalanced parentheses")
            pos += 1
        elif tok in _UNIT_ATOMS:
            pos += 1
            result = dict(_UNIT_ATOMS[tok])
        else:
            raise ValueError(f"unknown unit symbol {tok!r}")
        if peek() == "^" or (peek() or "").lstrip("-").isdigit():   # m^4, or Modelica style m4
            if peek() == "^":
                pos += 1
            exp = peek()
            if exp is None or not re.fullmatch(r"-?\d+", exp):
                raise ValueError("'^' needs an integer exponent")
            pos += 1
            result = {k: e * int(exp) for k, e in result.items()}
        return result

    def term():
        nonlocal pos
        result = atom()
        while peek() in ("*", "/", "."):
            op = "*" if tokens[pos] == "." else tokens[pos]
            pos += 1
            other = atom()
            for k, e in other.items():
                result[k] = result.get(k, 0) + (e if op == "*" else -e)
        return result

    if not tokens:
        raise ValueError("empty unit")
    exps = term()
    if pos != len(tokens):
        raise ValueError(f"unexpected {tokens[pos]!r}")
    return {k: exps[k] for k in BASE_ORDER if exps.get(k)}


def find_model_dirs(models_root: Path) -> list[Path]:
    """Model folders with a variables.yaml and a model.c (an FMU can be built from them)."""
    return sorted(p.parent for p in models_root.glob("*/variables.yaml") if (p.parent / "model.c").is_file())


def incomplete_model_dirs(models_root: Path) -> list[Path]:
    """Model folders with a variables.yaml but no model.c yet."""
    return sorted(p.parent for p in models_root.glob("*/variables.yaml") if not (p.parent / "model.c").is_file())


def load_spec(path: str | Path, models_root: Path | None = None) -> ModelSpec:
    """Read and validate a variables.yaml (or the model folder holding one)."""
    path = Path(path)
    if path.is_dir():
        path = path / "variables.yaml"
    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read the variable table: {exc.strerror}", file=file) from None
    try:
        doc = yaml.load(text, Loader=_LineLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        raise InputError(f"not valid YAML: {getattr(exc, 'problem', exc)}", file=file,
                         line=mark.line + 1 if mark else None) from None
    if not isinstance(doc, dict):
        raise InputError("the document must be a mapping with model, cores, default_experiment, variables",
                         file=file)
    root = models_root or path.parent.parent
    folder = path.parent.name

    def need(mapping, key, where=""):
        if key not in mapping:
            raise InputError("missing", file=file, line=getattr(mapping, "line", None), field=where + key)
        return mapping[key]

    known = {"model", "description", "cores", "default_experiment", "variables"}
    for key in doc:
        if key not in known:
            raise InputError("unknown key", file=file, line=doc.line, field=str(key), allowed=", ".join(sorted(known)))
    model = need(doc, "model")
    if not isinstance(model, str) or not IDENT.match(model):
        raise InputError(f"{model!r} is not a valid model identifier", file=file, line=doc.line, field="model",
                         allowed="a C identifier, e.g. ThermalActuator")
    description = doc.get("description") or ""
    if not isinstance(description, str):
        raise InputError("must be a string", file=file, line=doc.line, field="description")
    cores = need(doc, "cores")
    if (not isinstance(cores, list) or not cores
            or not all(isinstance(c, str) and IDENT.match(c) for c in cores) or len(set(cores)) != len(cores)):
        raise InputError(f"{cores!r} must be a non-empty list of distinct model folder names", file=file,
                         line=doc.line, field="cores")
    if cores[0] != folder:
        raise InputError(f"the first core must be the model's own folder {folder!r}, not {cores[0]!r}", file=file,
                         line=doc.line, field="cores")
    for core in cores:
        if not (root / core / "core.c").is_file():
            raise InputError(f"no {core}/core.c under {root}", file=file, line=doc.line, field="cores",
                             allowed=", ".join(p.name for p in sorted(root.glob("*/core.c"))))
    if not (path.parent / "model.c").is_file():
        raise InputError(f"the model folder has no model.c (the lf_model adapter)", file=file, field="model")

    de = need(doc, "default_experiment")
    if not isinstance(de, dict):
        raise InputError("must be a mapping {start, stop, step}", file=file, line=doc.line, field="default_experiment")
    times = []
    for key in ("start", "stop", "step"):
        x = _num(need(de, key, "default_experiment."))
        if x is None or not math.isfinite(x):
            raise InputError(f"{de[key]!r} is not a finite number", file=file, line=de.line,
                             field=f"default_experiment.{key}")
        times.append(x)
    if not (times[1] > times[0] and times[2] > 0):
        raise InputError(f"need stop > start and step > 0, got {times}", file=file, line=de.line,
                         field="default_experiment")

    raw_vars = need(doc, "variables")
    if not isinstance(raw_vars, list) or not raw_vars:
        raise InputError("must be a non-empty list of variables", file=file, line=doc.line, field="variables")
    variables: list[Variable] = []
    seen: set[str] = set()
    var_keys = {"name", "type", "causality", "variability", "start", "unit", "description", "dependencies"}
    for i, raw in enumerate(raw_vars):
        where = f"variables[{i}]"
        if not isinstance(raw, dict):
            raise InputError("each variable must be a mapping", file=file, field=where)
        line = raw.line
        for key in raw:
            if key not in var_keys:
                hint = ""
                if not (isinstance(key, str) and IDENT.match(key)):
                    hint = (" (it looks like a piece of text: inside {...} a value holding ', ' or ': ' must be "
                            "quoted, e.g. description: \"...\")")
                where_key = f"variables[{i}] ({raw.get('name', '?')})"
                raise InputError(f"unknown key {str(key)!r}{hint}", file=file, line=line, field=where_key,
                                 allowed=", ".join(sorted(var_keys)))
        name = need(raw, "name", where + ".")
        where = f"variables[{i}] ({name})"
        if not isinstance(name, str) or not IDENT.match(name) or name in C_KEYWORDS or name == "time":
            raise InputError(f"{name!r} is not a usable variable name", file=file, line=line, field=f"{where}.name",
                             allowed="a C identifier that is not a C keyword and not 'time'")
        if name in seen:
            raise InputError(f"duplicate variable name {name!r}", file=file, line=line, field=f"{where}.name")
        seen.add(name)
        type_ = need(raw, "type", where + ".")
        if type_ not in TYPES:
            raise InputError(f"unknown type {type_!r}", file=file, line=line, field=f"{where}.type",
                             allowed=", ".join(TYPES))
        causality = need(raw, "causality", where + ".")
        if causality not in CAUSALITIES:
            raise InputError(f"unknown causality {causality!r}", file=file, line=line, field=f"{where}.causality",
                             allowed=", ".join(CAUSALITIES))
        variability = need(raw, "variability", where + ".")
        if variability not in ALLOWED_VARIABILITY[causality]:
            raise InputError(f"variability {variability!r} is not allowed for a {causality}", file=file, line=line,
                             field=f"{where}.variability", allowed=", ".join(ALLOWED_VARIABILITY[causality]))
        if variability == "continuous" and type_ != "Real":
            raise InputError(f"an {type_} cannot be continuous", file=file, line=line, field=f"{where}.variability",
                             allowed="discrete (or fixed/tunable for parameters)")
        needs_start = causality in ("parameter", "input") or variability == "constant"
        start = raw.get("start")
        if needs_start and start is None:
            raise InputError(f"a {causality} needs a start value", file=file, line=line, field=f"{where}.start")
        if causality in ("output", "calculatedParameter") and start is not None and variability != "constant":
            raise InputError(f"a {causality} is calculated by the model; remove its start value", file=file,
                             line=line, field=f"{where}.start")
        if start is not None:
            start = _check_value(type_, start, file, f"{where}.start", line)
        unit = raw.get("unit")
        if unit is not None:
            if type_ != "Real" or not isinstance(unit, str):
                raise InputError("only Real variables have a unit (a string)", file=file, line=line,
                                 field=f"{where}.unit")
            try:
                parse_unit(unit)
            except ValueError as exc:
                raise InputError(f"unit {unit!r}: {exc}", file=file, line=line, field=f"{where}.unit",
                                 allowed="SI symbols " + ", ".join(k for k in _UNIT_ATOMS if k != "1")
                                 + " combined with *, ., / and ^n (or m2 style)") from None
        desc = raw.get("description")
        if desc is not None and not isinstance(desc, str):
            desc = str(desc)
        deps = raw.get("dependencies")
        if deps is not None:
            if causality != "output" or not isinstance(deps, list) or not all(isinstance(d, str) for d in deps):
                raise InputError("dependencies is a list of input names, for outputs only", file=file, line=line,
                                 field=f"{where}.dependencies")
            deps = tuple(deps)
        variables.append(Variable(name=name, type=type_, causality=causality, variability=variability, vr=i + 1,
                                  start=start, unit=unit, description=desc, dependencies=deps, line=line))
    inputs = {v.name for v in variables if v.causality == "input"}
    for v in variables:
        for d in v.dependencies or ():
            if d not in inputs:
                raise InputError(f"{d!r} is not an input", file=file, line=v.line, field=f"{v.name}.dependencies",
                                 allowed=", ".join(sorted(inputs)) or "(no inputs)")
    if not any(v.causality == "output" for v in variables):
        raise InputError("a Co-Simulation FMU needs at least one output", file=file, field="variables")
    return ModelSpec(folder=folder, path=path, model=model, description=description.strip(), cores=tuple(cores),
                     default_experiment=tuple(times), variables=tuple(variables), models_root=root)


# ---- the instantiation token ---------------------------------------------------------------

def instantiation_token(spec: ModelSpec, source_digest: str) -> str:
    """A GUID-shaped token from the variable table (with its start values) and the sources' digest."""
    h = hashlib.sha256()
    h.update(spec.canonical().encode())
    h.update(b"\0")
    h.update(source_digest.encode())
    d = h.hexdigest()
    return "{%s-%s-%s-%s-%s}" % (d[0:8], d[8:12], d[12:16], d[16:20], d[20:32])


# ---- C ----------------------------------------------------------------------------------------

_HEADER_NOTE = "/* Generated by fmus/codegen.py from {rel}: do not edit. */\n"

_C_ENUM = {
    "type": {"Real": "LF_TYPE_REAL", "Integer": "LF_TYPE_INTEGER", "Boolean": "LF_TYPE_BOOLEAN"},
    "causality": {c: "LF_CAUSALITY_" + re.sub(r"(?<!^)([A-Z])", r"_\1", c).upper() for c in CAUSALITIES},
    "variability": {v: "LF_VARIABILITY_" + v.upper() for v in VARIABILITIES},
}


def _c_comment(text: str | None) -> str:
    return (text or "").replace("*/", "* /").replace("\n", " ")


def _rel(spec: ModelSpec) -> str:
    return f"{spec.folder}/variables.yaml"


def model_vars_h(spec: ModelSpec) -> str:
    """struct lf_vars, the VR_ defines and LF_MODEL_IDENTIFIER (independent of the start values)."""
    out = [_HEADER_NOTE.format(rel=_rel(spec)),
           "#ifndef LF_MODEL_VARS_H\n#define LF_MODEL_VARS_H\n\n",
           f'#define LF_MODEL_IDENTIFIER "{spec.model}"\n',
           f"#define LF_NUMBER_OF_VARIABLES {len(spec.variables)}\n\n",
           "/* One field per variable of the table, in table order (Real -> double, Integer/Boolean -> int). */\n",
           "struct lf_vars {\n"]
    for v in spec.variables:
        unit = f" [{v.unit}]" if v.unit else ""
        out.append(f"    {C_TYPES[v.type]} {v.name}; /* {v.causality}{unit}: {_c_comment(v.description)} */\n")
    out.append("};\n\n/* Value references (vr 0 is the independent variable time). */\n")
    for v in spec.variables:
        out.append(f"#define VR_{v.name} {v.vr}\n")
    out.append("\n/* GUID (FMI 2.0) / instantiationToken (FMI 3.0) of this build, defined in model_vars.c. */\n"
               "extern const char lf_instantiation_token[];\n\n#endif /* LF_MODEL_VARS_H */\n")
    return "".join(out)


def _c_start(v: Variable) -> str:
    if v.start is None:
        return "0.0"
    if v.type == "Real":
        return repr(float(v.start))
    return f"{int(v.start)}.0"


def model_vars_c(spec: ModelSpec, token: str) -> str:
    """The variable table with this build's start values and token."""
    out = [_HEADER_NOTE.format(rel=_rel(spec)),
           "#include <stddef.h>\n\n#include \"lf_vars_table.h\"\n#include \"model_vars.h\"\n\n",
           "const lf_var_info lf_var_table[] = {\n"]
    for v in spec.variables:
        out.append(f'    {{{v.vr}u, "{v.name}", {_C_ENUM["type"][v.type]}, {_C_ENUM["causality"][v.causality]}, '
                   f'{_C_ENUM["variability"][v.variability]}, offsetof(struct lf_vars, {v.name}), '
                   f'{1 if v.has_start else 0}, {_c_start(v)}}},\n')
    out.append("};\n\n"
               "const size_t lf_var_count = sizeof lf_var_table / sizeof lf_var_table[0];\n"
               "const size_t lf_vars_size = sizeof(struct lf_vars);\n"
               "const char lf_model_identifier[] = LF_MODEL_IDENTIFIER;\n"
               f'const char lf_instantiation_token[] = "{token}";\n')
    return "".join(out)


# ---- XML --------------------------------------------------------------------------------------

def _attrs(pairs) -> str:
    return "".join(f" {k}={quoteattr(str(v))}" for k, v in pairs if v is not None)


def _fmt_float(x: float) -> str:
    return repr(float(x))


def _units(spec: ModelSpec) -> list[str]:
    units = sorted({v.unit for v in spec.variables if v.unit})
    if not units:
        return []
    lines = ["  <UnitDefinitions>"]
    for u in units:
        exps = parse_unit(u)
        base = _attrs((k, exps[k]) for k in BASE_ORDER if k in exps)
        lines.append(f"    <Unit name={quoteattr(u)}>")
        lines.append(f"      <BaseUnit{base}/>")
        lines.append("    </Unit>")
    lines.append("  </UnitDefinitions>")
    return lines


def _initial(v: Variable) -> str | None:
    if v.causality == "local" and v.start is not None and v.variability != "constant":
        return "exact"
    return None


def _log_categories() -> list[str]:
    lines = ["  <LogCategories>"]
    for name, desc in LOG_CATEGORIES:
        lines.append(f"    <Category{_attrs([('name', name), ('description', desc)])}/>")
    lines.append("  </LogCategories>")
    return lines


def _default_experiment(spec: ModelSpec) -> str:
    start, stop, step = spec.default_experiment
    return ("  <DefaultExperiment" + _attrs([("startTime", _fmt_float(start)), ("stopTime", _fmt_float(stop)),
                                             ("stepSize", _fmt_float(step))]) + "/>")


def initial_unknowns(spec: ModelSpec) -> list[Variable]:
    return [v for v in spec.variables
            if (v.causality == "output" and v.variability != "constant") or v.causality == "calculatedParameter"]


def model_description(spec: ModelSpec, fmi_version: int, token: str, source_files: list[str],
                      generation_tool: str = "ligafab") -> str:
    """modelDescription.xml (FMI 2.0 or 3.0 Co-Simulation) for `spec` with its current start values."""
    if fmi_version not in (2, 3):
        raise ValueError(f"fmi_version must be 2 or 3, not {fmi_version!r}")
    outputs = [v for v in spec.variables if v.causality == "output"]
    lines = ['<?xml version="1.0" encoding="UTF-8"?>']
    head = [("fmiVersion", "2.0" if fmi_version == 2 else "3.0"), ("modelName", spec.model)]
    head += [("guid", token)] if fmi_version == 2 else [("instantiationToken", token)]
    head += [("description", spec.description or None), ("generationTool", generation_tool),
             ("variableNamingConvention", "flat")]
    if fmi_version == 2:
        head.append(("numberOfEventIndicators", "0"))
    lines.append("<fmiModelDescription" + _attrs(head) + ">")
    cs = [("modelIdentifier", spec.model), ("canHandleVariableCommunicationStepSize", "true")]
    if fmi_version == 2:
        cs += [("canInterpolateInputs", "false"), ("maxOutputDerivativeOrder", "0"),
               ("canRunAsynchronuously", "false"), ("canBeInstantiatedOnlyOncePerProcess", "false"),
               ("canNotUseMemoryManagementFunctions", "true"), ("canGetAndSetFMUstate", "false"),
               ("canSerializeFMUstate", "false"), ("providesDirectionalDerivative", "false")]
        lines.append("  <CoSimulation" + _attrs(cs) + ">")
        lines.append("    <SourceFiles>")
        for f in source_files:
            lines.append(f"      <File name={quoteattr(f)}/>")
        lines.append("    </SourceFiles>")
        lines.append("  </CoSimulation>")
    else:
        cs += [("canBeInstantiatedOnlyOncePerProcess", "false"), ("canGetAndSetFMUState", "false"),
               ("canSerializeFMUState", "false"), ("providesDirectionalDerivatives", "false"),
               ("providesAdjointDerivatives", "false"), ("providesPerElementDependencies", "false"),
               ("maxOutputDerivativeOrder", "0"), ("providesIntermediateUpdate", "false"),
               ("mightReturnEarlyFromDoStep", "false"), ("canReturnEarlyAfterIntermediateUpdate", "false"),
               ("hasEventMode", "false"), ("providesEvaluateDiscreteStates", "false")]
        lines.append("  <CoSimulation" + _attrs(cs) + "/>")
    lines += _units(spec)
    lines += _log_categories()
    lines.append(_default_experiment(spec))
    lines.append("  <ModelVariables>")
    # index (FMI 2.0 ModelStructure) = position in ModelVariables, 1-based; `time` is first
    index = {v.name: i + 2 for i, v in enumerate(spec.variables)}
    if fmi_version == 2:
        lines.append('    <ScalarVariable name="time" valueReference="0" causality="independent" '
                     'variability="continuous" description="Simulation time">')
        lines.append('      <Real unit="s"/>' if "s" in {v.unit for v in spec.variables} else "      <Real/>")
        lines.append("    </ScalarVariable>")
        for v in spec.variables:
            attrs = _attrs([("name", v.name), ("valueReference", v.vr), ("description", v.description),
                            ("causality", v.causality), ("variability", v.variability), ("initial", _initial(v))])
            lines.append(f"    <ScalarVariable{attrs}>")
            tattrs = _attrs([("start", _start_text(v)), ("unit", v.unit)])
            lines.append(f"      <{v.type}{tattrs}/>")
            lines.append("    </ScalarVariable>")
    else:
        lines.append('    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" '
                     'description="Simulation time"' + (' unit="s"' if "s" in {v.unit for v in spec.variables}
                                                        else "") + "/>")
        for v in spec.variables:
            attrs = _attrs([("name", v.name), ("valueReference", v.vr), ("description", v.description),
                            ("causality", v.causality), ("variability", v.variability), ("initial", _initial(v)),
                            ("start", _start_text(v)), ("unit", v.unit)])
            lines.append(f"    <{FMI3_TYPES[v.type]}{attrs}/>")
    lines.append("  </ModelVariables>")
    lines.append("  <ModelStructure>")
    if fmi_version == 2:
        lines.append("    <Outputs>")
        for v in outputs:
            deps = None
            if v.dependencies is not None:
                deps = " ".join(str(index[d]) for d in sorted(v.dependencies, key=lambda n: index[n]))
            lines.append(f"      <Unknown{_attrs([('index', index[v.name]), ('dependencies', deps)])}/>")
        lines.append("    </Outputs>")
        lines.append("    <InitialUnknowns>")
        for v in initial_unknowns(spec):
            lines.append(f"      <Unknown index=\"{index[v.name]}\"/>")
        lines.append("    </InitialUnknowns>")
    else:
        vr = {v.name: v.vr for v in spec.variables}
        for v in outputs:
            deps = None
            if v.dependencies is not None:
                deps = " ".join(str(vr[d]) for d in sorted(v.dependencies, key=lambda n: vr[n]))
            lines.append(f"    <Output{_attrs([('valueReference', v.vr), ('dependencies', deps)])}/>")
        for v in initial_unknowns(spec):
            lines.append(f"    <InitialUnknown valueReference=\"{v.vr}\"/>")
    lines.append("  </ModelStructure>")
    lines.append("</fmiModelDescription>")
    return "\n".join(lines) + "\n"


def build_description(spec: ModelSpec, source_files: list[str], include_dirs: list[str] = (".",)) -> str:
    """sources/buildDescription.xml (FMI 3.0): one build configuration, C99, the given sources."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', '<fmiBuildDescription fmiVersion="3.0">',
             f"  <BuildConfiguration modelIdentifier={quoteattr(spec.model)}>",
             '    <SourceFileSet language="C99">']
    for f in source_files:
        lines.append(f"      <SourceFile name={quoteattr(f)}/>")
    for d in include_dirs:
        lines.append(f"      <IncludeDirectory name={quoteattr(d)}/>")
    lines.append("    </SourceFileSet>")
    lines.append('    <Library name="m" external="true" description="the C math library (libm)"/>')
    lines.append("  </BuildConfiguration>")
    lines.append("</fmiBuildDescription>")
    return "\n".join(lines) + "\n"


def xml_text(s: str) -> str:
    return escape(s)
