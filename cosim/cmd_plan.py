"""`ligafab plan [DESIGN]`: traveler, plating schedule, stress readings and rule findings."""
from __future__ import annotations

import sys

from ligafab.errors import InputError

NAME = "plan"
HELP = "plan a UV-LIGA run: traveler, plating schedule per layer, bath and process rule checks"


def add_arguments(parser):
    parser.add_argument("design", nargs="?", help="design YAML (default: the shipped "
                        "micromanipulator design)")
    parser.add_argument("--process", metavar="RECIPE",
                        help="plan a process recipe on its own (open areas from --manifest or "
                             "--open-area)")
    parser.add_argument("--manifest", metavar="PATH",
                        help="mask manifest.json from `ligafab masks` (open areas and tones)")
    parser.add_argument("--open-area", metavar="LAYER=AREA", action="append", default=[],
                        help="open area of one layer, e.g. L1='0.6 cm^2' (repeatable)")
    parser.add_argument("--json", metavar="FILE", help="write the plan as JSON")
    parser.add_argument("--csv", metavar="FILE", help="write the per-layer schedule as CSV")
    parser.add_argument("--chart", metavar="FILE.png", help="write a schedule chart (PNG)")
    parser.add_argument("--traveler", action="store_true", help="print the run card too")
    parser.add_argument("--schema", metavar="DIR",
                        help="write the JSON Schemas of recipes and designs into DIR and stop")


def _parse_open_areas(items):
    from ligafab.process.units import UnitProblem, parse_quantity
    areas = {}
    for item in items:
        name, sep, text = item.partition("=")
        if not sep or not name.strip():
            raise InputError(f"{item!r}", file="command line", field="--open-area", allowed="LAYER=AREA, e.g. L1='0.6 cm^2'")
        try:
            value = parse_quantity(text, "area")
        except UnitProblem as exc:
            raise InputError(str(exc), file="command line", field=f"--open-area {name}", allowed=">= 0, e.g. '0.6 cm^2'") from None
        if value < 0:
            raise InputError(f"{text!r} is negative", file="command line", field=f"--open-area {name}", allowed=">= 0")
        areas[name.strip()] = value
    return areas


def run(args) -> int:
    from ligafab.process import planner, recipes
    from ligafab.process.manifest import load_manifest

    if args.schema:
        from ligafab.process.schema import write_schemas
        for path in write_schemas(args.schema):
            print(f"wrote {path}")
        return 0
    manifest = load_manifest(args.manifest) if args.manifest else None
    given = _parse_open_areas(args.open_area)
    if args.process:
        if args.design:
            raise InputError("give a DESIGN or --process, not both", file="command line",
                             field="--process")
        result = planner.plan_areas(recipes.load_process(args.process), None, manifest, given)
    else:
        design = recipes.load_design(args.design or recipes.default_design_path())
        result = planner.plan_design(design, manifest, given)
    planner.write_outputs(result, args.json, args.csv, args.chart)
    out = sys.stdout
    out.write(planner.plan_table(result))
    if args.traveler:
        out.write("traveler:\n" + planner.traveler_text(result))
    for label, path in (("json", args.json), ("csv", args.csv), ("chart", args.chart)):
        if path:
            out.write(f"wrote {label}: {path}\n")
    return 1 if result.verdict == "fail" else 0
