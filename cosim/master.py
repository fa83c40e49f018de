"""ligafab's fixed-step co-simulation master on FMPy (FMI 2.0 co-simulation FMUs from an SSP).

Coupling: **Gauss-Seidel** by default. The components step in the order of the SSP's
ssd:Elements; before a component steps from t to t+h, its inputs take the newest outputs there
are: those of components earlier in the order are already at t+h, those of later ones still at t
(the feedback path has a one-step delay). `algorithm="jacobi"` sets every input from the outputs
at t before any component steps (every connection delayed by one step, as Ecos does).

Speed: every value reference, array and pointer is resolved once. All Real outputs of all
components live in one contiguous C array (the "bus"); fmi2GetReal writes each component's
outputs straight into its slice of the bus, and an input run whose sources are consecutive on
the bus is set straight from there (no copy). Other inputs are gathered with one numpy `take`
into a staging array (LinearTransformation applied in place) and set with one fmi2SetReal. The
FMI functions are called through ctypes function pointers with ctypes arguments prepared once
(no conversion, no allocation per step); recording copies the bus into a preallocated row.

An FMU returning fmi2Discard/fmi2Error/fmi2Fatal stops the run with SimulationError naming the
instance, the time and the FMU's message.
"""
from __future__ import annotations

import ctypes
import io
import shutil
import tempfile
import time as _time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import numpy as np

from ligafab.errors import LigafabError

from . import fmucheck
from .ssp import System, read_ssp

c_double_p = ctypes.POINTER(ctypes.c_double)
_STATUS = {0: "OK", 1: "Warning", 2: "Discard", 3: "Error", 4: "Fatal", 5: "Pending"}


class SimulationError(LigafabError):
    """An FMU failed during the co-simulation."""

    def __init__(self, instance: str, time: float, message: str, function: str = "fmi2DoStep",
                 status: int = 3):
        self.instance, self.time, self.message, self.function, self.status = (
            instance, time, message, function, status)
        self.partial = None   # Result up to the failure, when the master has one
        super().__init__(f"{instance} at t = {time:.6g} s: {function} returned "
                         f"{_STATUS.get(status, status)}: {message or '(no message)'}")


@dataclass
class Result:
    """Recorded traces: `time` (n,), `values` (n, m) with column names `names` ("comp.var")."""
    time: np.ndarray
    names: list[str]
    values: np.ndarray
    warnings: list[str] = field(default_factory=list)
    wall_time: float = 0.0
    steps: int = 0
    algorithm: str = "gauss-seidel"
    step_size: float = 0.0

    def __post_init__(self):
        self._index = {n: i for i, n in enumerate(self.names)}

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.values[:, self._index[name]]
        except KeyError:
            raise KeyError(f"no recorded signal {name!r}") from None

    def __contains__(self, name: str) -> bool:
        return name in self._index


_SINKS: "weakref.WeakSet[_Logger]" = None  # the open masters' loggers (set up on first use)
_CALLBACKS = None                           # one fmi2CallbackFunctions for the whole process


def _dispatch(env, instance, status, category, message):
    """The process-wide logger: FMPy's native logger proxy keeps ONE Python callback for the
    whole process (the one registered last), also for FMUs that FMPy itself runs with its default
    callbacks. A callback owned by a master would dangle once that master is gone (a crash at the
    next message from any FMU); this one lives as long as the process and hands each message to
    every open master's logger."""
    for sink in list(_SINKS or ()):
        sink._log(env, instance, status, category, message)


def _process_callbacks():
    global _SINKS, _CALLBACKS
    if _CALLBACKS is None:
        import weakref

        from fmpy import calloc, free
        from fmpy.fmi2 import (fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE,
                               fmi2CallbackFunctions, fmi2CallbackLoggerTYPE)
        _SINKS = weakref.WeakSet()
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(_dispatch)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        _CALLBACKS = cb
    try:
        from fmpy.logging import addLoggerProxy
        addLoggerProxy(ctypes.byref(_CALLBACKS))   # (again: FMPy may have registered its own since)
    except Exception:  # pragma: no cover - FMPy without its logger proxy
        pass
    return _CALLBACKS


class _Logger:
    """fmi2CallbackLogger sink: messages per instance (formatted by FMPy's C logger proxy)."""

    def __init__(self):
        self.messages: list[tuple[str, int, str]] = []
        self.callbacks = _process_callbacks()
        _SINKS.add(self)

    def close(self):
        _SINKS.discard(self)

    def _log(self, env, instance, status, category, message):
        text = message.decode("utf-8", "replace") if isinstance(message, bytes) else str(message)
        name = instance.decode("utf-8", "replace") if isinstance(instance, bytes) else str(instance)
        self.messages.append((name, int(status), text))

    def last(self, instance: str, min_status: int = 1, keep: int = 4) -> str:
        """The instance's latest messages (warnings and worse; the newest `keep`), oldest first."""
        picked = [text for name, status, text in self.messages
                  if name == instance and status >= min_status][-keep:]
        if not picked:
            picked = [text for name, status, text in self.messages if name == instance][-1:]
        return " | ".join(picked)

    def warnings(self) -> list[str]:
        return [f"{n}: {t}" for n, s, t in self.messages if s == 1]


class _Instance:
    """One component: the FMPy slave, its variables and its prepared calls."""

    def __init__(self, name: str, slave, md, variables: dict):
        self.name, self.slave, self.md, self.vars = name, slave, md, variables
        self.real_outputs = [v for v in md.modelVariables
                             if v.causality == "output" and v.type == "Real"]
        self.other_outputs = [v for v in md.modelVariables
                              if v.causality == "output" and v.type in ("Integer", "Boolean")]


def _fn(dll, name: str):
    f = dll[name]          # a fresh function pointer (FMPy's own keep their argtypes)
    f.restype = ctypes.c_int
    f.argtypes = None      # every argument is passed as a prepared ctypes object
    return f


class Master:
    """Load an SSP, instantiate its FMUs with FMPy and run them with a fixed communication step."""

    def __init__(self, ssp: str | Path, step_size: float | None = None,
                 algorithm: str = "gauss-seidel", record: Iterable[str] | None = None,
                 decimation: int = 1, parameters: dict[str, dict[str, Any]] | None = None,
                 expected: dict[str, dict[str, str]] | None = None, init_sweeps: int = 0,
                 discrete: Iterable[str] | None = None):
        if algorithm not in ("gauss-seidel", "jacobi"):
            raise LigafabError(f"unknown co-simulation algorithm {algorithm!r} (allowed: gauss-seidel, jacobi)")
        self.ssp_path = Path(ssp)
        self.system, archive = read_ssp(self.ssp_path)
        self.algorithm = algorithm
        self.step_size = float(step_size or self.system.step_size or 0.0)
        if not self.step_size > 0:
            raise LigafabError(f"{ssp}: no step size (give step_size or a ligafab DefaultExperiment annotation)")
        self.decimation = max(1, int(decimation))
        self.record = None if record is None else list(record)
        self.overrides = parameters or {}
        self.expected = expected or {}
        self.init_sweeps = max(0, int(init_sweeps))
        # Integer/Boolean outputs to put on the bus ("comp.var"); None: all of them
        self.discrete = None if discrete is None else set(discrete)
        self._tmp = Path(tempfile.mkdtemp(prefix="ligafab-master-"))
        self._logger = _Logger()
        self.instances: list[_Instance] = []
        try:
            self._load(archive)
        except BaseException:
            self.close()
            raise
        finally:
            archive.close()

    # ------------------------------------------------------------------------------ set-up
    def _load(self, archive: zipfile.ZipFile):
        from fmpy.fmi2 import FMU2Slave

        unpacked: dict[str, tuple[Path, Any]] = {}
        for comp in self.system.components:
            if comp.source not in unpacked:
                data = archive.read(comp.source)
                folder = self._tmp / f"fmu{len(unpacked)}"
                md = fmucheck.check_fmu_bytes(data, comp.source, folder,
                                              expected=self._expected_for(comp.source))
                unpacked[comp.source] = (folder, md)
        for comp in self.system.components:
            folder, md = unpacked[comp.source]
            if md.coSimulation is None:
                raise LigafabError(f"{comp.source}: not a co-simulation FMU")
            variables = {v.name: v for v in md.modelVariables}
            for con in comp.connectors:
                if con.name not in variables:
                    raise LigafabError(f"{self.ssp_path}: component {comp.name}: connector {con.name} "
                                       f"is not a variable of {comp.source}")
            slave = FMU2Slave(guid=md.guid, unzipDirectory=str(folder),
                              modelIdentifier=md.coSimulation.modelIdentifier, instanceName=comp.name)
            inst = _Instance(comp.name, slave, md, variables)
            self.instances.append(inst)
            try:
                slave.instantiate(callbacks=self._logger.callbacks)
            except Exception as exc:
                raise SimulationError(comp.name, self.system.start_time,
                                      self._logger.last(comp.name) or str(exc), "fmi2Instantiate") from None
            inst.instantiated = True

    def _expected_for(self, source: str) -> dict[str, str] | None:
        model = Path(source).stem
        return self.expected.get(model)

    def _apply_parameters(self, inst: _Instance, values: dict[str, Any]):
        for name, value in values.items():
            var = inst.vars.get(name)
            if var is None:
                raise LigafabError(f"{inst.name}: parameter {name!r} is not a variable of its FMU")
            if var.causality not in ("parameter", "input") and var.variability != "tunable":
                raise LigafabError(f"{inst.name}: {name!r} has causality {var.causality}; only "
                                   "parameters and inputs can be set")
            vr = [var.valueReference]
            try:
                if var.type == "Real":
                    inst.slave.setReal(vr, [float(value)])
                elif var.type == "Integer" or var.type == "Enumeration":
                    inst.slave.setInteger(vr, [int(value)])
                elif var.type == "Boolean":
                    inst.slave.setBoolean(vr, [bool(value)])
                else:
                    raise LigafabError(f"{inst.name}: cannot set {name!r} of type {var.type}")
            except LigafabError:
                raise
            except Exception:
                raise SimulationError(inst.name, self.system.start_time,
                                      self._logger.last(inst.name) or f"setting {name} = {value!r} failed",
                                      "fmi2Set") from None

    def _call(self, inst: _Instance, what: str, fn, t: float):
        try:
            fn()
        except Exception as exc:
            raise SimulationError(inst.name, t, self._logger.last(inst.name) or str(exc), what) from None

    # -------------------------------------------------------------------------------- run
    def run(self, stop_time: float | None = None, progress: bool = False,
            description: str = "co-simulation") -> Result:
        t0 = float(self.system.start_time)
        t_end = float(self.system.stop_time if stop_time is None else stop_time)
        h = self.step_size
        n_steps = int(round((t_end - t0) / h))
        if n_steps < 1:
            raise LigafabError(f"stop time {t_end} s gives no step of {h} s")
        wall0 = _time.perf_counter()

        comps = {c.name: c for c in self.system.components}
        for inst in self.instances:
            self._call(inst, "fmi2SetupExperiment",
                       lambda inst=inst: inst.slave.setupExperiment(startTime=t0), t0)
            params = dict(comps[inst.name].parameters)
            params.update(self.overrides.get(inst.name, {}))
            self._apply_parameters(inst, params)

        connected = {(c.start_element, c.start_connector) for c in self.system.connections}
        wanted = set(self.record or ())
        if self.discrete is not None:
            for inst in self.instances:
                inst.other_outputs = [v for v in inst.other_outputs
                                      if f"{inst.name}.{v.name}" in self.discrete
                                      or f"{inst.name}.{v.name}" in wanted
                                      or (inst.name, v.name) in connected]
        # ---- bus layout: every Real output of every component, in component order
        bus_index: dict[tuple[str, str], int] = {}
        names: list[str] = []
        for inst in self.instances:
            inst.out_offset = len(names)
            for v in inst.real_outputs:
                bus_index[(inst.name, v.name)] = len(names)
                names.append(f"{inst.name}.{v.name}")
            inst.other_offset = len(names)
            for v in inst.other_outputs:
                bus_index[(inst.name, v.name)] = len(names)
                names.append(f"{inst.name}.{v.name}")
        n_bus = len(names)
        bus = (ctypes.c_double * max(1, n_bus))()
        bus_np = np.ctypeslib.as_array(bus)
        keep = []  # ctypes objects referenced by the prepared calls

        def ptr(offset: int):
            p = ctypes.cast(ctypes.byref(bus, 8 * offset), c_double_p)
            keep.append(p)
            return p

        by_name = {inst.name: inst for inst in self.instances}
        incoming: dict[str, list] = {inst.name: [] for inst in self.instances}
        for c in self.system.connections:
            src = by_name[c.start_element].vars[c.start_connector]
            dst = by_name[c.end_element].vars[c.end_connector]
            if src.causality != "output":
                raise LigafabError(f"{self.ssp_path}: connection source {c.start_element}.{c.start_connector} "
                                   f"is not an output (causality {src.causality})")
            if dst.causality != "input":
                raise LigafabError(f"{self.ssp_path}: connection sink {c.end_element}.{c.end_connector} "
                                   f"is not an input (causality {dst.causality})")
            if src.type != dst.type and not (src.type in ("Integer", "Boolean") and dst.type == "Real"):
                raise LigafabError(f"{self.ssp_path}: connection {c.start_element}.{c.start_connector} -> "
                                   f"{c.end_element}.{c.end_connector} joins {src.type} to {dst.type}")
            incoming[c.end_element].append((bus_index[(c.start_element, c.start_connector)], dst, c))
        for name, lst in incoming.items():
            seen = {}
            for _, dst, c in lst:
                if dst.name in seen:
                    raise LigafabError(f"{self.ssp_path}: input {name}.{dst.name} has two connections")
                seen[dst.name] = c

        # ---- prepared calls per component: set (inputs), doStep, get (outputs)
        tcur = ctypes.c_double(t0)
        hh = ctypes.c_double(h)
        no_prior = ctypes.c_int(1)
        sets, steps, gets, post = {}, {}, {}, {}
        for inst in self.instances:
            dll = inst.slave.dll
            comp = ctypes.c_void_p(inst.slave.component)
            keep.append(comp)
            f_set, f_get = _fn(dll, "fmi2SetReal"), _fn(dll, "fmi2GetReal")
            f_set_i, f_get_i = _fn(dll, "fmi2SetInteger"), _fn(dll, "fmi2GetInteger")
            f_get_b = _fn(dll, "fmi2GetBoolean")
            f_step = _fn(dll, "fmi2DoStep")
            keep += [f_set, f_get, f_step, f_set_i, f_get_i, f_get_b]
            ops = []
            real_in = [(j, d, c) for j, d, c in incoming[inst.name] if d.type == "Real"]
            int_in = [(j, d, c) for j, d, c in incoming[inst.name] if d.type != "Real"]
            plain = sorted([(j, d) for j, d, c in real_in if not c.transformed], key=lambda x: x[0])
            moved = [(j, d, c) for j, d, c in real_in if c.transformed]
            runs = []
            for j, d in plain:
                if runs and runs[-1][-1][0] == j - 1:
                    runs[-1].append((j, d))
                else:
                    runs.append([(j, d)])
            if moved or len(runs) > 2:
                # gather everything into one staging array, transform in place, one set
                order = [j for j, _ in plain] + [j for j, _, _ in moved]
                vrs = [d.valueReference for _, d in plain] + [d.valueReference for _, d, _ in moved]
                stage = (ctypes.c_double * len(order))()
                stage_np = np.ctypeslib.as_array(stage)
                idx = np.array(order, dtype=np.intp)
                vr_arr = (ctypes.c_uint * len(vrs))(*vrs)
                keep += [stage, vr_arr]
                ops.append((bus_np.take, (idx, None, stage_np), False))
                if moved:
                    tail = stage_np[len(plain):]
                    fac = np.array([c.factor for _, _, c in moved])
                    off = np.array([c.offset for _, _, c in moved])
                    ops.append((np.multiply, (tail, fac, tail), False))
                    ops.append((np.add, (tail, off, tail), False))
                ops.append((f_set, (comp, vr_arr, ctypes.c_size_t(len(vrs)), stage), True))
            else:
                for run in runs:
                    vr_arr = (ctypes.c_uint * len(run))(*[d.valueReference for _, d in run])
                    keep.append(vr_arr)
                    ops.append((f_set, (comp, vr_arr, ctypes.c_size_t(len(run)), ptr(run[0][0])), True))
            for j, d, c in int_in:
                # Integer/Boolean inputs (rare): set one by one from the bus value
                box = (ctypes.c_int * 1)()
                vr_arr = (ctypes.c_uint * 1)(d.valueReference)
                keep += [box, vr_arr]
                fset = f_set_i if d.type == "Integer" else _fn(dll, "fmi2SetBoolean")
                keep.append(fset)

                def copy_int(box=box, j=j, fac=c.factor, off=c.offset):
                    box[0] = int(round(bus[j] * fac + off))
                ops.append((copy_int, (), False))
                ops.append((fset, (comp, vr_arr, ctypes.c_size_t(1), box), True))
            sets[inst.name] = ops
            steps[inst.name] = [(f_step, (comp, tcur, hh, no_prior), True)]
            g = []
            if inst.real_outputs:
                vr_arr = (ctypes.c_uint * len(inst.real_outputs))(*[v.valueReference for v in inst.real_outputs])
                keep.append(vr_arr)
                g.append((f_get, (comp, vr_arr, ctypes.c_size_t(len(inst.real_outputs)),
                                  ptr(inst.out_offset)), True))
            if inst.other_outputs:
                ints = [v for v in inst.other_outputs if v.type == "Integer"]
                bools = [v for v in inst.other_outputs if v.type == "Boolean"]
                for group, fget in ((ints, f_get_i), (bools, f_get_b)):
                    if not group:
                        continue
                    box = (ctypes.c_int * len(group))()
                    vr_arr = (ctypes.c_uint * len(group))(*[v.valueReference for v in group])
                    keep += [box, vr_arr]
                    g.append((fget, (comp, vr_arr, ctypes.c_size_t(len(group)), box), True))
                    pos = np.array([bus_index[(inst.name, v.name)] for v in group], dtype=np.intp)
                    g.append((bus_np.put, (pos, np.ctypeslib.as_array(box)), False))
            gets[inst.name] = g

        order = [inst.name for inst in self.instances]
        if self.algorithm == "gauss-seidel":
            plan = [op for n in order for op in sets[n] + steps[n] + gets[n]]
        else:
            plan = ([op for n in order for op in sets[n]] + [op for n in order for op in steps[n]]
                    + [op for n in order for op in gets[n]])
        owner = []  # the instance each op belongs to (for error messages)
        if self.algorithm == "gauss-seidel":
            for n in order:
                owner += [n] * (len(sets[n]) + len(steps[n]) + len(gets[n]))
        else:
            for part in (sets, steps, gets):
                for n in order:
                    owner += [n] * len(part[n])
        fnames = {}
        for ops_by, label in ((sets, "fmi2Set"), (steps, "fmi2DoStep"), (gets, "fmi2Get")):
            for n, ops in ops_by.items():
                for op in ops:
                    fnames[id(op)] = label

        # ---- initialization: parameters applied; enter; optional exchange; exit; outputs on the bus
        for inst in self.instances:
            self._call(inst, "fmi2EnterInitializationMode", inst.slave.enterInitializationMode, t0)
        # consistent start: in initialization mode, exchange outputs and inputs at t0 in component
        # order `init_sweeps` times (Gauss-Seidel sweeps), so that the initial states the FMUs fix
        # at exit (e.g. a ThermalActuator with start_steady at the steady state of its drive
        # current) and the first step see the connected values instead of the inputs' start values.
        # Ecos does the same with one Jacobi sweep per instance before it leaves initialization.
        # The sweeps are repeated after exit (for FMUs whose outputs only take their initial
        # values at exit; with ours they change nothing).
        def sweeps():
            for _ in range(self.init_sweeps):
                for n in order:
                    for f, a, check in sets[n] + gets[n]:
                        st = f(*a)
                        if check and st > 1:
                            raise SimulationError(n, t0, self._logger.last(n), "initial exchange", st)
        sweeps()
        for inst in self.instances:
            self._call(inst, "fmi2ExitInitializationMode", inst.slave.exitInitializationMode, t0)
        for n in order:
            for f, a, check in gets[n]:
                st = f(*a)
                if check and st > 1:
                    raise SimulationError(n, t0, self._logger.last(n), "fmi2Get", st)
        sweeps()

        # ---- recording
        if self.record is None:
            cols = np.arange(n_bus)
            rec_names = names
        else:
            missing = [r for r in self.record if r not in names]
            if missing:
                raise LigafabError(f"cannot record {', '.join(missing)}: not outputs of the system")
            cols = np.array([names.index(r) for r in self.record], dtype=np.intp)
            rec_names = list(self.record)
        n_rec = n_steps // self.decimation + 1
        trace = np.empty((n_rec, len(cols)))
        times = t0 + h * self.decimation * np.arange(n_rec)
        all_cols = self.record is None

        trace[0] = bus_np if all_cols else bus_np[cols]
        bar = None
        if progress:
            from tqdm import tqdm
            bar = tqdm(total=n_steps, desc=description, unit="step", leave=False, mininterval=0.2)
        chunk = max(1, n_steps // 50)
        dec = self.decimation
        row = 1
        step = 0
        try:
            for step in range(n_steps):
                tcur.value = t0 + step * h
                for f, a, check in plan:
                    st = f(*a)
                    if check and st > 1:
                        k = next(i for i, op in enumerate(plan) if op[0] is f and op[1] is a)
                        err = SimulationError(owner[k], tcur.value, self._logger.last(owner[k]),
                                              fnames.get(id(plan[k]), "fmi2DoStep"), st)
                        # the traces up to the last completed step, for the report
                        err.partial = Result(times[:row], rec_names, trace[:row].copy(),
                                             self._logger.warnings(), _time.perf_counter() - wall0,
                                             step, self.algorithm, h)
                        raise err
                if (step + 1) % dec == 0:
                    if all_cols:
                        trace[row] = bus_np
                    else:
                        trace[row] = bus_np[cols]
                    row += 1
                if bar is not None and (step + 1) % chunk == 0:
                    bar.update(chunk)
        finally:
            if bar is not None:
                bar.close()
        for inst in self.instances:
            try:
                inst.slave.terminate()
            except Exception:
                pass
        wall = _time.perf_counter() - wall0
        del keep
        return Result(times[:row], rec_names, trace[:row], self._logger.warnings(), wall,
                      n_steps, self.algorithm, h)

    def close(self):
        for inst in self.instances:
            try:
                if getattr(inst, "instantiated", False):
                    inst.slave.fmi2FreeInstance(inst.slave.component)
            except Exception:
                pass
            try:
                inst.slave.freeLibrary()
            except Exception:
                pass
        self.instances = []
        self._logger.close()
        shutil.rmtree(self._tmp, ignore_errors=True)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def simulate(ssp: str | Path, step_size: float | None = None, stop_time: float | None = None,
             algorithm: str = "gauss-seidel", record: Iterable[str] | None = None,
             decimation: int = 1, progress: bool = False, parameters=None, expected=None,
             init_sweeps: int = 0, discrete=None) -> Result:
    """Load, run and close: the one-call form of `Master`."""
    with Master(ssp, step_size=step_size, algorithm=algorithm, record=record,
                decimation=decimation, parameters=parameters, expected=expected,
                init_sweeps=init_sweeps, discrete=discrete) as m:
        return m.run(stop_time=stop_time, progress=progress)
