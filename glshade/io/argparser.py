"""The argument parser of ``glshade`` and its tools (``glshade brdf``): argparse, plus a
"did you mean" for a mistyped command, choice or option, and a one-line error (exit 2)."""
from __future__ import annotations

import argparse
import re

from glshade.model.validate import did_you_mean

#: how every glshade error line starts, whichever command or subcommand printed it (and
#: ``python -m glshade.brdf`` too); warnings start "glshade: warning:"
ERROR_PREFIX = "glshade: error:"


class Parser(argparse.ArgumentParser):
    """argparse, plus a "did you mean" for a mistyped command, choice or option (difflib).
    Set ``parser.argv`` to the command line for options of the named subcommand."""

    argv: list[str]

    def error(self, message: str):
        m = re.search(r"invalid choice: '([^']*)' \(choose from (.*)\)", message)
        if m:
            message += did_you_mean(m.group(1), re.findall(r"'([^']*)'", m.group(2)))
        helper = self.prog
        m = re.match(r"unrecognized arguments: (\S+)", message)
        if m:
            message += did_you_mean(m.group(1).split("=")[0], self.options())
            sub = self.subcommand()   # argparse reports a subcommand's extras at the top
            helper = sub.prog if sub is not None else helper
        # one line with the one prefix, as for every other bad input (exit 2); --help has
        # the usage
        self.exit(2, f"{ERROR_PREFIX} {message} (see {helper} --help)\n")

    def subcommand(self) -> argparse.ArgumentParser | None:
        """The parser of the subcommand named in ``self.argv`` (its first command word)."""
        argv = getattr(self, "argv", [])
        for action in self._actions:
            if isinstance(action, argparse._SubParsersAction):
                words = [w for w in argv if not w.startswith("-")]
                return action.choices.get(words[0]) if words else None
        return None

    def options(self) -> list[str]:
        """Option strings of this parser and of the subcommand named in ``self.argv``."""
        out = [o for a in self._actions for o in a.option_strings]
        sub = self.subcommand()
        if sub is not None:
            out += [o for a in sub._actions for o in a.option_strings]
        return out
