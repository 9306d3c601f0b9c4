"""Command-line interface: ``rotor-exudyn <command> ...``.

One module per command group; each registers its parsers with ``add_cli(commands)`` and holds its
handlers. The CLI parses, loads, runs and writes; the physics lives in the package and in the
literate scripts of ``validation/`` (installed as ``rotor_exudyn.validation``).
"""
from __future__ import annotations

import argparse
import sys
from importlib.metadata import version

from rotor_exudyn.cli import airloads, compare, fem, report, run, swashplate, sweep, validate
from rotor_exudyn.cli.common import EXIT_INPUT, EXIT_INTERRUPTED, UsageError
from rotor_exudyn.inputs import CaseError

COMMAND_GROUPS = (validate, run, compare, report, sweep, swashplate, airloads, fem)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="rotor-exudyn", description="Rotor structural loads from measured airloads (Exudyn multibody).")
    parser.add_argument("--version", action="version", version=f"%(prog)s {version('rotor_exudyn')}")
    commands = parser.add_subparsers(dest="command", required=True)
    for group in COMMAND_GROUPS:
        group.add_cli(commands)
    return parser


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except CaseError as error:
        print(f"rotor-exudyn: input error: {error}", file=sys.stderr)
        return EXIT_INPUT
    except UsageError as error:
        print(f"rotor-exudyn: error: {error}", file=sys.stderr)
        return EXIT_INPUT
    except KeyboardInterrupt:
        print("rotor-exudyn: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    raise SystemExit(main())


def synopsis_lines(parser: argparse.ArgumentParser | None = None) -> list[str]:
    """One synopsis line per command, as the README lists them (optional arguments in brackets)."""
    parser = parser or build_parser()
    lines = []
    for name, sub in _subcommands(parser):
        nested = _subcommands(sub)
        for full, leaf in ([(f"{name} {n}", p) for n, p in nested] or [(name, sub)]):
            lines.append(" ".join(["rotor-exudyn", full] + [_usage(action) for action in _arguments(leaf)]))
    return lines


def _subcommands(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return list(action.choices.items())
    return []


def _arguments(parser):
    return [a for a in parser._actions if not isinstance(a, (argparse._HelpAction, argparse._SubParsersAction, argparse._VersionAction))]


def _usage(action) -> str:
    if not action.option_strings:
        text = action.metavar or action.dest.upper()
        if action.choices:
            text = "{" + ",".join(map(str, action.choices)) + "}"
        if action.nargs == "*":
            return f"[{text} ...]"
        return f"[{text}]" if action.nargs == "?" else text
    flag = action.option_strings[-1]
    if action.nargs == 0:
        text = flag
    elif action.choices:
        text = f"{flag} {{{','.join(map(str, action.choices))}}}"
    else:
        text = f"{flag} {action.metavar or action.dest.upper()}"
    return text if action.required else f"[{text}]"
