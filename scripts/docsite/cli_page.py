"""The command-line reference page, generated at build time from the argparse parsers.

``glshade``'s own parser (:func:`glshade.cli.main.build_parser`) gives every command and
option; the commands that hand their arguments on (``glshade bench speed``, ``glshade
stress``, ``glshade brdf ...``) build their parsers inside their ``main(argv)``, so their
parsers are caught there: ``main(["--help"])`` runs with ``parse_args`` replaced by a function
that hands the parser back instead of parsing.  Nothing is copied by hand, so the page cannot
drift from the code.
"""
from __future__ import annotations

import argparse
import importlib
import os
from collections.abc import Iterator
from unittest import mock

WIDTH = "100"   # argparse wraps usage lines to $COLUMNS


class _Caught(BaseException):   # not an Exception: no main() catches it by accident
    def __init__(self, parser: argparse.ArgumentParser):
        super().__init__(parser.prog)
        self.parser = parser


def caught_parser(module: str) -> argparse.ArgumentParser:
    """The parser ``module.main(argv)`` builds, caught when it parses."""
    def catch(self, *args, **kwargs):
        raise _Caught(self)

    main = importlib.import_module(module).main
    with mock.patch.object(argparse.ArgumentParser, "parse_args", catch), \
            mock.patch.object(argparse.ArgumentParser, "parse_known_args", catch):
        try:
            main(["--help"])
        except _Caught as caught:
            return caught.parser
    raise RuntimeError(f"{module}.main did not parse its arguments with argparse")


def _subparsers(parser: argparse.ArgumentParser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action
    return None


def commands() -> Iterator[tuple[str, argparse.ArgumentParser, str]]:
    """(command line, its parser, its one-line help) for ``glshade``, each subcommand, each
    subcommand's own subcommands, and the tools whose options are passed on."""
    from glshade.cli import main as cli

    with mock.patch.dict(os.environ, {"COLUMNS": WIDTH}):
        root = cli.build_parser()
        yield "glshade", root, root.description or ""
        yield from _walk(root, "glshade", {})
        delegated = {f"glshade bench {name}": module for name, module in cli.BENCHES.items()}
        delegated.update({f"glshade {name}": module for name, (module, _) in cli.TOOLS.items()})
        for line, module in delegated.items():
            parser = caught_parser(module)
            parser.prog = line
            yield line, parser, _first_sentence(parser.description or "")
            yield from _walk(parser, line, {})


def _first_sentence(text: str) -> str:
    text = " ".join(text.replace("``", "`").split())
    return text.split(". ", 1)[0].rstrip(".") + "."


def _walk(parser, line: str, seen) -> Iterator[tuple[str, argparse.ArgumentParser, str]]:
    sub = _subparsers(parser)
    if sub is None:
        return
    helps = {a.dest: a.help or "" for a in sub._choices_actions}
    for name, child in sub.choices.items():
        if id(child) in seen:       # an alias
            continue
        seen[id(child)] = name
        child.prog = f"{line} {name}"
        yield child.prog, child, helps.get(name, "")
        yield from _walk(child, child.prog, seen)


def subcommand_names() -> list[str]:
    """Every ``glshade`` subcommand (``glshade NAME``), from the parser."""
    from glshade.cli import main as cli

    sub = _subparsers(cli.build_parser())
    assert sub is not None
    return list(sub.choices)


def _cell(text) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ").strip()


def _default(action: argparse.Action) -> str:
    d = action.default
    if d in (None, False, argparse.SUPPRESS) or isinstance(action, argparse._HelpAction):
        return ""
    if action.nargs == 0 or d == []:      # flags: their help says what they do
        return ""
    return f"`{d}`"


def _name(action: argparse.Action) -> str:
    if action.option_strings:
        names = ", ".join(f"`{o}`" for o in action.option_strings)
        if action.nargs != 0:
            metavar = action.metavar or (action.dest.upper() if not action.choices else None)
            if isinstance(metavar, tuple):
                metavar = " ".join(metavar)
            if metavar:
                names += f" `{metavar}`"
        return names
    return f"`{action.metavar or action.dest}`"


def options_table(parser: argparse.ArgumentParser) -> list[str]:
    rows = []
    for action in parser._actions:
        if isinstance(action, (argparse._SubParsersAction, argparse._HelpAction)):
            continue
        if action.help == argparse.SUPPRESS:
            continue
        text = action.help or ""
        if action.choices and not isinstance(action, argparse._SubParsersAction):
            text += ("; " if text else "") + "one of " + ", ".join(f"`{c}`" for c in
                                                                   action.choices)
        rows.append(f"| {_name(action)} | {_cell(text)} | {_default(action)} |")
    if not rows:
        return []
    return ["| argument | meaning | default |", "|---|---|---|", *rows, ""]


def anchor(line: str) -> str:
    return line.replace(" ", "-")


def page() -> str:
    """The Markdown of the CLI reference (``reference/cli.md``)."""
    found: dict[str, tuple[argparse.ArgumentParser, str]] = {}
    for line, parser, text in commands():
        # a tool's own parser replaces the stub that hands it the arguments; the stub's help
        # line, written for the list of commands, stays
        found[line] = (parser, found[line][1] if line in found else text)
    out = ["# Command-line reference", "",
           "Every `glshade` command with every option, generated from the argparse parsers "
           "when the site is built (`scripts/docsite/cli_page.py`), so it is what "
           "`glshade COMMAND --help` prints. `python -m glshade` is the same command. Exit "
           "codes: 0 done, 1 a comparison over its tolerance (or a warning under `--strict`), "
           "2 bad input, 3 an internal error (`--debug` shows the traceback); "
           "`glshade batch` also exits 130 when interrupted.", "",
           "| command | what it does |", "|---|---|"]
    out += [f"| [`{line}`](#{anchor(line)}) | {_cell(text)} |"
            for line, (_, text) in found.items() if line != "glshade"]
    out.append("")
    with mock.patch.dict(os.environ, {"COLUMNS": WIDTH}):
        for line, (parser, text) in found.items():
            level = "##" if line.count(" ") <= 1 else "###"
            out += [f"{level} `{line}` {{#{anchor(line)}}}", ""]
            if text:
                out += [_cell(text), ""]
            out += ["```text", parser.format_usage().strip(), "```", ""]
            out += options_table(parser)
    return "\n".join(out) + "\n"
