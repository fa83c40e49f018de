"""A design that states its masks' open areas by hand, for the planner tests.

The shipped default design states none (`ligafab plan` measures the masks drawn from it); these
tests need fixed, hand-checkable areas, so they plan a copy of the default design text with an
`open_areas` block added (written under the test's tmp_path, so it never drifts from the default).
"""
from pathlib import Path

from ligafab.process.recipes import default_design_path

AREAS = {"L1": 0.6e-4, "L2": 1.8e-4, "L3": 0.12e-4, "L4": 0.35e-4}   # m^2
OPEN_AREAS_BLOCK = ("open_areas:\n  L1: 0.60 cm^2\n  L2: 1.80 cm^2\n  L3: 0.12 cm^2\n"
                    "  L4: 0.35 cm^2\n")


def design_text_with_open_areas() -> str:
    text = default_design_path().read_text(encoding="utf-8")
    assert "\nopen_areas:" not in text, "the default design states open areas again"
    return text.rstrip("\n") + "\n\n" + OPEN_AREAS_BLOCK


def design_with_open_areas(folder) -> Path:
    """Write the fixture design into `folder` (its process resolves to the shipped recipe)."""
    path = Path(folder) / "micromanipulator-open-areas.yaml"
    path.write_text(design_text_with_open_areas(), encoding="utf-8")
    return path
