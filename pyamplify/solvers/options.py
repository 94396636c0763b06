"""Solver option gathering for the AMPL-protocol drivers (``ipopt``/``bonmin``).

Options come from four places.  The precedence (lowest to highest) follows the
AMPL build of Ipopt: the solver's own defaults, then the ``<solver>_options``
environment variable, then ``key=value`` words on the command line (the ASL reads
the environment variable first, the command line second), then the options file
(``ipopt.opt`` / ``bonmin.opt`` in the working directory, or the file named by
``option_file_name``).  Ipopt reads its options file last without clobbering
protection on the earlier values, so the file wins; its documentation says "the
ipopt.opt file is given preference when setting options".
"""
from __future__ import annotations

import os
import shlex
from dataclasses import dataclass, field
from pathlib import Path

OptionValue = int | float | str

#: AMPL keyword aliases accepted by the AMPL build of Ipopt (and Bonmin).
AMPL_ALIASES = {"maxit": "max_iter", "outlev": "print_level"}

#: AMPL-level keywords consumed by the driver itself and never passed to the solver.
DRIVER_KEYWORDS = frozenset({"wantsol", "halt_on_ampl_error", "option_file_name"})


class OptionError(ValueError):
    """An option word or options-file line that cannot be parsed."""


@dataclass
class SolverOptions:
    """The merged options: ``solver`` goes to the solver, ``driver`` is AMPL-level."""

    solver: dict[str, OptionValue] = field(default_factory=dict)
    driver: dict[str, OptionValue] = field(default_factory=dict)
    source: dict[str, str] = field(default_factory=dict)
    option_file: Path | None = None

    def set(self, name: str, value: OptionValue, origin: str) -> None:
        """Record ``name = value`` coming from ``origin``, overriding earlier sources."""
        name = AMPL_ALIASES.get(name, name)
        target = self.driver if name in DRIVER_KEYWORDS else self.solver
        target[name] = value
        self.source[name] = origin


def typed_value(text: str) -> OptionValue:
    """Convert an option value to int, float or str, after removing surrounding quotes.

    Quoted numbers are still numbers (Pyomo's contrib interface quotes every string value,
    and Ipopt itself converts by the option's type).
    """
    text = text.strip()
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "\"'":
        text = text[1:-1]
    for convert in (int, float):
        try:
            return convert(text)
        except ValueError:
            pass
    return text


def parse_assignment(word: str, origin: str) -> tuple[str, OptionValue]:
    """Split one ``key=value`` word; raise :class:`OptionError` naming ``origin``."""
    name, sep, value = word.partition("=")
    if not sep or not name.strip():
        raise OptionError(f"{origin}: expected key=value, got {word!r}")
    return name.strip(), typed_value(value)  # names are case-sensitive (Bonmin: heuristic_RINS)


def parse_env_options(text: str, origin: str) -> list[tuple[str, OptionValue]]:
    """Parse the ``<solver>_options`` environment variable (shell-like words)."""
    try:
        words = shlex.split(text)
    except ValueError as err:
        raise OptionError(f"{origin}: {err}") from None
    return [parse_assignment(word, origin) for word in words]


def read_option_file(path: Path) -> list[tuple[str, OptionValue]]:
    """Read an Ipopt-style options file: one ``name value`` per line, ``#`` comments."""
    entries = []
    for lineno, line in enumerate(path.read_text().splitlines(), start=1):
        words = line.split("#", 1)[0].split(None, 1)
        if not words:
            continue
        if len(words) != 2:
            raise OptionError(f"{path}:{lineno}: expected 'name value', got {line.strip()!r}")
        entries.append((words[0], typed_value(words[1])))
    return entries


def _option_file_path(options: SolverOptions, solver: str, cwd: Path) -> Path | None:
    """The options file to read: ``option_file_name`` if given, else ``<solver>.opt``."""
    name = options.driver.get("option_file_name", f"{solver}.opt")
    if name == "":
        return None
    path = cwd / str(name)
    if "option_file_name" in options.driver and not path.is_file():
        raise OptionError(f"option_file_name: cannot read options file {path}")
    return path if path.is_file() else None


def gather_options(solver: str, words: list[str], environ: dict[str, str] | None = None,
                   cwd: Path | None = None) -> SolverOptions:
    """Merge env var, command-line words and options file for ``solver`` (see module doc)."""
    environ = os.environ if environ is None else environ
    cwd = Path.cwd() if cwd is None else cwd
    options = SolverOptions()
    env_name = f"{solver}_options"
    for name, value in parse_env_options(environ.get(env_name, ""), env_name):
        options.set(name, value, f"environment variable {env_name}")
    for word in words:
        name, value = parse_assignment(word, "command line")
        options.set(name, value, "command line")
    options.option_file = _option_file_path(options, solver, cwd)
    if options.option_file is not None:
        for name, value in read_option_file(options.option_file):
            options.set(name, value, f"options file {options.option_file}")
    return options
