"""Shipped process recipes and designs (data only)."""
from importlib.resources import files


def recipes_root():
    """Folder that holds the shipped `process/` and `designs/` documents."""
    return files(__name__)
