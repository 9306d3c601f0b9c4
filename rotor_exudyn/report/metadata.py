"""Run metadata for the report: versions, the git commit, the date."""
from __future__ import annotations

import datetime
import importlib.metadata
import platform
import subprocess
from pathlib import Path

PACKAGES = ("rotor_exudyn", "exudyn", "numpy", "scipy", "matplotlib")


def package_versions() -> list[tuple[str, str]]:
    versions = []
    for name in PACKAGES:
        try:
            versions.append((name, importlib.metadata.version(name)))
        except importlib.metadata.PackageNotFoundError:
            versions.append((name, "not installed"))
    return versions


def git_commit(folder: Path) -> str:
    """The commit of the checkout the package runs from, "+ local changes" when the tree is
    dirty, or "not a git checkout"."""
    def git(*args: str) -> str:
        return subprocess.run(["git", *args], cwd=folder, capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    try:
        commit = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return "not a git checkout"
    return commit + (" + local changes" if dirty else "")


def run_metadata() -> list[tuple[str, str]]:
    source = Path(__file__).resolve().parent.parent.parent
    return [
        ("date (UTC)", datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M:%S")),
        ("git commit", git_commit(source)),
        ("python", platform.python_version()),
        *package_versions(),
        ("machine", f"{platform.machine()}, {platform.system()}"),
    ]
