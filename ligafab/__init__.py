"""ligafab: UV-LIGA nickel MEMS process planner and FMI co-simulation suite."""
__version__ = "0.1.0"
