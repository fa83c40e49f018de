"""Mask manifest reader: open areas and tones per process layer from `manifest.json`.

The layout package writes {"masks": [{"name": "L1", "process_layer": "L1", "open_area_m2": ...,
"tone": "digitized data clear", ...}, ...]}. Reading JSON here keeps process free of layout imports.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from ligafab.errors import InputError


@dataclass(frozen=True)
class MaskManifest:
    path: str
    open_areas: dict   # process layer -> m^2 (summed over masks of that layer)
    tones: dict        # process layer -> tone text (when stated)


def load_manifest(path) -> MaskManifest:
    path = Path(path)
    file = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("mask manifest not found", file=file) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the mask manifest: {exc}", file=file) from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"not valid JSON: {exc.msg}", file=file, line=exc.lineno) from None
    masks = data.get("masks") if isinstance(data, dict) else None
    if not isinstance(masks, list):
        raise InputError("no 'masks' list", file=file, field="masks",
                         allowed='{"masks": [{"process_layer": ..., "open_area_m2": ...}, ...]}')
    areas: dict = {}
    tones: dict = {}
    for i, mask in enumerate(masks):
        if not isinstance(mask, dict):
            raise InputError("mask entry is not an object", file=file, field=f"masks[{i}]")
        layer = mask.get("process_layer", mask.get("name"))
        if not isinstance(layer, str) or not layer:
            raise InputError("mask has no process_layer", file=file,
                             field=f"masks[{i}].process_layer", allowed="a process layer name")
        area = mask.get("open_area_m2")
        if isinstance(area, bool) or not isinstance(area, (int, float)) or \
                not math.isfinite(area) or area < 0:
            raise InputError(f"open_area_m2 {area!r} is not a non-negative number", file=file,
                             field=f"masks[{i}].open_area_m2", allowed=">= 0 (m^2)")
        areas[layer] = areas.get(layer, 0.0) + float(area)
        tone = mask.get("tone")
        if tone is not None:
            if not isinstance(tone, str):
                raise InputError(f"tone {tone!r} is not text", file=file, field=f"masks[{i}].tone")
            tones[layer] = tone
    return MaskManifest(file, areas, tones)
