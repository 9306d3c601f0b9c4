"""What every command shares: exit codes, checked argument types, output paths, atomic writes.

Exit codes (README, "Exit codes"):

    0    success (a flight run: converged)
    2    input error: a bad file, key, value, option or output path (one-line message)
    3    solver failure: the last complete revolution is written, marked PARTIAL
    4    not converged within the revolution cap: results written, marked NOT CONVERGED
    130  interrupted (Ctrl-C): the last complete revolution is written, marked PARTIAL

Outputs are written atomically (``rotor_exudyn.atomic``).
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

EXIT_OK, EXIT_INPUT, EXIT_SOLVER, EXIT_NOT_CONVERGED, EXIT_INTERRUPTED = 0, 2, 3, 4, 130


class UsageError(Exception):
    """A bad command-line value or output path; ``main`` prints it on one line and exits 2."""


# --- argument types ------------------------------------------------------------------------------

def _number(text: str, kind):
    try:
        return kind(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not {'an integer' if kind is int else 'a number'}: {text!r}") from None


def positive_int(text: str) -> int:
    value = _number(text, int)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1 (got {value})")
    return value


def positive_float(text: str) -> float:
    value = _number(text, float)
    if not (value > 0.0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0 (got {text})")
    return value


def non_negative_float(text: str) -> float:
    value = _number(text, float)
    if not (value >= 0.0 and value != float("inf")):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0 (got {text})")
    return value


def bounded_int(low: int, high: int):
    """An integer type restricted to [low, high]."""

    def parse(text: str) -> int:
        value = _number(text, int)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(f"must lie in [{low}, {high}] (got {value})")
        return value

    return parse


# --- output paths --------------------------------------------------------------------------------

def check_output_dir(path: Path, option: str = "--out") -> None:
    """An output folder must be a folder (or not exist yet) in a writable place; checked before any work."""
    if path.exists() and not path.is_dir():
        raise UsageError(f"{option} {path}: exists and is not a folder")
    _check_writable_parent(path, option)


def check_output_file(path: Path, option: str) -> None:
    """An output file must not be a folder, and its folder must be creatable and writable."""
    if path.is_dir():
        raise UsageError(f"{option} {path}: is a folder, expected a file name")
    _check_writable_parent(path, option)


def _check_writable_parent(path: Path, option: str) -> None:
    parent = path.resolve().parent
    while not parent.exists():
        parent = parent.parent
    if not parent.is_dir():
        raise UsageError(f"{option} {path}: {parent} is a file, not a folder")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {path}: cannot write in {parent}")
