"""The report as one self-contained HTML page: inline style, figures as files beside it, no
scripts and no network access."""
from __future__ import annotations

from html import escape

from rotor_exudyn.report.document import Banner, Report, Section, Table

STYLE = """
body { font-family: system-ui, sans-serif; max-width: 1180px; margin: 1.5em auto; padding: 0 1em; color: #222; }
h1 { font-size: 1.6em; } h2 { border-bottom: 2px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
h3 { margin-top: 1.6em; } h4 { margin-top: 1.2em; }
table { border-collapse: collapse; margin: .6em 0 1em; font-size: .85em; }
th, td { border: 1px solid #ccc; padding: .2em .5em; text-align: right; }
th { background: #f2f2f2; } td:first-child, th:first-child { text-align: left; }
caption { caption-side: top; text-align: left; font-weight: 600; padding-bottom: .3em; }
figure { margin: .8em 0 1.4em; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: .85em; color: #555; }
.badge { display: inline-block; padding: .05em .5em; border-radius: .3em; font-size: .8em; font-weight: 700;
         color: #fff; vertical-align: middle; margin-left: .4em; }
.pass { background: #2e7d32; } .fail { background: #c62828; }
.banner { padding: .5em .8em; margin: .6em 0; border-radius: .3em; font-size: .9em; }
.synthetic { background: #fff3e0; border: 2px solid #e65100; }
.measured { background: #e8f5e9; border: 2px solid #2e7d32; }
.flag { background: #ffebee; border: 2px solid #c62828; color: #b71c1c; font-weight: 700; padding: .5em .8em;
        margin: .6em 0; border-radius: .3em; }
.criterion { font-size: .85em; color: #444; } .wall { font-size: .8em; color: #777; }
nav ul { columns: 2; font-size: .9em; } details { margin: 1em 0; } summary { cursor: pointer; font-weight: 600; }
"""


def render(report: Report) -> str:
    """The whole page."""
    parts = [
        "<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
        f"<title>{escape(report.title)}</title>", f"<style>{STYLE}</style>", "</head>", "<body>",
        f"<h1>{escape(report.title)}</h1>",
    ]
    flags = report.flags
    if flags:
        parts.append('<div class="flag">Not every result is a converged solution: '
                     + "; ".join(escape(f) for f in flags) + "</div>")
    for part in report.parts:
        if part.banner is not None:
            kind = "SYNTHETIC inputs: not flight data" if part.banner.synthetic else "measured inputs"
            parts.append(f'<div class="banner {"synthetic" if part.banner.synthetic else "measured"}"><strong>'
                         f'<a href="#{part.key}">{escape(part.title)}</a>: {kind}.</strong></div>')
    parts.append(_contents(report))
    parts.append('<section id="metadata"><h2>Run metadata</h2>'
                 + _table(Table("", ("item", "value"), report.metadata)) + "</section>")
    for part in report.parts:
        parts.append(_section(part, 2))
    parts += ["</body>", "</html>"]
    return "\n".join(parts) + "\n"


def _contents(report: Report) -> str:
    items = ['<li><a href="#metadata">Run metadata</a></li>']
    for part in report.parts:
        items.append(f'<li><a href="#{part.key}">{escape(part.title)}</a>{_badge(part.passed)}</li>')
        items += [f'<li>&nbsp;&nbsp;<a href="#{s.key}">{escape(s.title)}</a>{_badge(s.passed)}</li>' for s in part.subsections]
    return "<nav><ul>" + "".join(items) + "</ul></nav>"


def _badge(passed: bool | None) -> str:
    if passed is None:
        return ""
    return '<span class="badge pass">PASS</span>' if passed else '<span class="badge fail">FAIL</span>'


def _banner(banner: Banner) -> str:
    if banner.synthetic:
        return ('<div class="banner synthetic"><strong>SYNTHETIC inputs: not flight data.</strong> '
                f"{escape(banner.provenance)}</div>")
    return f'<div class="banner measured"><strong>Measured inputs.</strong> {escape(banner.provenance)}</div>'


def _section(section: Section, level: int) -> str:
    out = [f'<section id="{section.key}">', f"<h{level}>{escape(section.title)}{_badge(section.passed)}</h{level}>"]
    if section.banner is not None:
        out.append(_banner(section.banner))
    if section.flag:
        out.append(f'<div class="flag">{escape(section.flag)}</div>')
    if section.intro:
        out.append(f"<p>{escape(section.intro)}</p>")
    if section.criterion:
        out.append(f'<p class="criterion">Pass criterion: {escape(section.criterion)}</p>')
    out += [_table(table) for table in section.tables]
    for figure in section.figures:
        out.append(f'<figure><img src="{escape(figure.path)}" alt="{escape(figure.caption)}">'
                   f"<figcaption>{escape(figure.caption)}</figcaption></figure>")
    if section.wall_s is not None:
        out.append(f'<p class="wall">computed in {section.wall_s:.1f} s</p>')
    out += [_section(sub, min(level + 1, 6)) for sub in section.subsections]
    for detail in section.details:
        out.append(f"<details><summary>{escape(detail.title)}</summary>{_section(detail, min(level + 1, 6))}</details>")
    out.append("</section>")
    return "\n".join(out)


def _table(table: Table) -> str:
    caption = f"<caption>{escape(table.caption)}</caption>" if table.caption else ""
    head = "".join(f"<th>{escape(c)}</th>" for c in table.columns)
    body = "".join("<tr>" + "".join(f"<td>{escape(str(cell))}</td>" for cell in row) + "</tr>" for row in table.rows)
    return f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"
