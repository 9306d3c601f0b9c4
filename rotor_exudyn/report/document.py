"""What a report holds, independent of how it is drawn: sections with figures, tables, checks,
provenance banners and status flags (``html.render`` turns them into the page)."""
from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Table:
    """A numbers table: column headers carry their units, cells are already formatted."""

    caption: str
    columns: tuple[str, ...]
    rows: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class FigureRef:
    """A figure file beside the page (path relative to the report folder)."""

    path: str
    caption: str


@dataclass(frozen=True)
class Banner:
    """Where a prediction's inputs come from: measured or SYNTHETIC, with the provenance text."""

    synthetic: bool
    provenance: str


@dataclass(frozen=True)
class Section:
    """One part of the report.

    key : HTML id (letters, digits, hyphens)
    passed : True / False against ``criterion``, None for a prediction (no pass/fail)
    flag : red warning shown where the figures are (an unconverged or partial run), or None
    details : sub-sections folded away by default (e.g. the other formulations' figures)
    """

    key: str
    title: str
    intro: str = ""
    figures: tuple[FigureRef, ...] = ()
    tables: tuple[Table, ...] = ()
    passed: bool | None = None
    criterion: str = ""
    banner: Banner | None = None
    flag: str | None = None
    wall_s: float | None = None
    subsections: tuple["Section", ...] = ()
    details: tuple["Section", ...] = ()


@dataclass(frozen=True)
class Report:
    title: str
    metadata: tuple[tuple[str, str], ...]
    parts: tuple[Section, ...] = field(default_factory=tuple)

    @property
    def all_passed(self) -> bool:
        """No section (at any depth) failed its check."""
        def ok(section: Section) -> bool:
            return section.passed is not False and all(ok(s) for s in section.subsections + section.details)
        return all(ok(part) for part in self.parts)

    @property
    def flags(self) -> list[str]:
        """The red flags of the top-level parts (each part's flag sums up those inside it)."""
        return [f"{part.title}: {part.flag}" for part in self.parts if part.flag]
