"""Import the original Amplify data files (AMPL ``.dat`` syntax) as Pyomo data files.

Reads one Amplify ``.dat`` file: ``param``/``set`` statements and ``var NAME := ...``
seeds, written with the slice templates Amplify emits (``[*]``, ``[*,:]``, ``[:,*]``,
``[*,:,*]``, ``[*,*,:]``, fixed-index templates such as ``[RK,*,:]``), one table row or
list entry per line. Anything else raises :class:`~pyamplify.errors.DataError` naming
the file, the line, the statement and the fix.

Writes the same data twice, with the AMPL names and index order kept:

* ``<name>.dat`` -- Pyomo ``.dat`` for people to read: the section comments, 2-index
  params as Pyomo tables (``(tr)`` when the source table had ``[:,*]``, so the layout
  matches the source), params with 1 or 3+ indices one entry per line (indices, then
  the value; Pyomo takes their dimension from the model);
* ``<name>.json`` -- Pyomo JSON (``DataPortal(filename=...json)``).

Conventions shared by both outputs, so that both instantiate identical data:

* seeds ``var NAME`` become params ``NAME_seed`` (``ODE_hK`` -> ``h_seed``, ``I`` -> ``iota_seed``:
  the model names these variables by their paper symbols h and iota); a declared-but-empty ``param NAME;`` is
  omitted;
* integral numbers become ints (``19.`` -> 19), other numbers stay floats (so grid
  labels such as ``0.2`` keep their exact float value);
* infinities: Pyomo's ``.dat`` reader returns ``Infinity``/``inf`` as *strings*, but it
  keeps any number token containing a ``.`` as a float, so ``1.0e999`` and
  ``-1.0e999`` overflow to float ``inf``/``-inf``; these are what the ``.dat`` holds.
  The JSON holds ``Infinity``/``-Infinity`` (Python's ``json`` reads them as floats);
* JSON set members: Pyomo's JSON reader calls ``int()`` on members of sets that are not
  indexed (``int(1.1) == 1``), so non-integral and infinite members are written as
  strings (``"1.1"``), which it converts with ``float()``. Members of indexed sets are
  not converted by the reader; tuple members are written flat (``[0, 19]``) and Pyomo
  groups them by the set's declared ``dimen``;
* symbols (e.g. the constraint ``TYPE`` ``p``) stay strings.
"""
from __future__ import annotations

import json
import math
import os
import re
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import NamedTuple, Union

from pyamplify.errors import DataError

Label = Union[int, float, str]
Key = tuple  # tuple[Label, ...]; () for a scalar param or a set that is not indexed

DAT_INF = "1.0e999"
DEFAULT_NAMES = {
    "acrobot": "acrobot",
    "cart-pendulum-utot": "cart_pole_force",
    "cart-pendulum-time": "cart_pole_time",
    "moving-block": "moving_block",
    "five-link-mc-kelly": "five_link",
    "five-link-phc-kelly": "five_link_phc",
    "five-link-tropic": "biped_hzd",
    "kinematic-car-filter": "kinematic_car",
    "grasp-gurobi": "grasp",
    "spot-col3": "spot_jump_col3",
    "spot-rk1": "spot_jump_rk1",
    "spot-rk4": "spot_jump_rk4",
}
_KEYWORDS = {"param": "param", "set": "set", "var": "seed"}
_TOKEN_RE = re.compile(r"""
    (?P<ws>\s+)
  | (?P<num>[+-]?(?:Infinity|(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?))(?![A-Za-z0-9_.])
  | (?P<word>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<punct>:=|[:;,()\[\]*])
""", re.VERBOSE)
_BANNER_RE = re.compile(r"^#[*#]+\s+(.*)$")
_DAT_WORD_RE = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
_DAT_RESERVED = {"data", "set", "param", "end", "store", "load", "table", "include",
                 "namespace", "True", "true", "TRUE", "False", "false", "FALSE"}


class Token(NamedTuple):
    """One lexical token: ``kind`` is ``num``, ``word`` or ``punct``."""

    kind: str
    text: str
    line: int
    value: Label



SEED_NAMES = {"ODE_hK": "h", "I": "iota"}  # Amplify variable -> pyamplify variable

@dataclass
class Statement:
    """One param, set or seed, with every index resolved."""

    kind: str  # "param", "set" or "seed"
    name: str
    line: int
    comments: list[str] = field(default_factory=list)
    entries: dict[Key, Label] = field(default_factory=dict)  # params and seeds
    members: dict[Key, list[Key]] = field(default_factory=dict)  # sets, by set index
    transposed: bool = False  # a 2-index table given as [:,*] in the source

    @property
    def pyomo_name(self) -> str:
        """Name in the Pyomo data: seeds get the suffix ``_seed`` (paper symbols, SEED_NAMES)."""
        if self.kind != "seed":
            return self.name
        return f"{SEED_NAMES.get(self.name, self.name)}_seed"

    @property
    def dimen(self) -> int | None:
        """Number of indices of a param, or width of a set's members (None if empty)."""
        if self.kind != "set":
            return len(next(iter(self.entries)))
        widths = {len(m) for ms in self.members.values() for m in ms}
        return widths.pop() if widths else None

    @property
    def indexed_set(self) -> bool:
        """True for a set declared with an index, e.g. ``ODE_SUBGRID[RK]``."""
        return self.kind == "set" and () not in self.members


@dataclass
class AmplData:
    """The statements of one Amplify ``.dat`` file, in file order."""

    source: Path
    statements: list[Statement]
    trailing_comments: list[str] = field(default_factory=list)


# ----------------------------------------------------------------------------- lexing

def _number(text: str) -> int | float:
    """AMPL number text -> int when integral, else float (``Infinity`` -> inf)."""
    num = float(text.replace("Infinity", "inf"))
    return int(num) if num.is_integer() else num


def _tokenize(text: str, path: Path) -> tuple[list[Token], dict[int, str]]:
    """Tokens of the file, and the comment lines (line number -> text)."""
    tokens: list[Token] = []
    comments: dict[int, str] = {}
    for lineno, raw in enumerate(text.splitlines(), start=1):
        code, hash_, comment = raw.partition("#")
        if hash_ and not code.strip():
            comments[lineno] = (hash_ + comment).rstrip()
        tokens.extend(_line_tokens(code, lineno, path))
    return tokens, comments


def _line_tokens(code: str, lineno: int, path: Path) -> list[Token]:
    """Tokens of one line (comment already removed)."""
    tokens, pos = [], 0
    while pos < len(code):
        match = _TOKEN_RE.match(code, pos)
        if match is None:
            raise DataError(f"unexpected text {code[pos:].split()[0]!r}",
                            file=f"{path}:{lineno}",
                            fix="use numbers, names, ':=', ':', ';', ',', '(', ')', '[', ']', '*'")
        kind, text = match.lastgroup, match.group()
        if kind != "ws":
            value = _number(text) if kind == "num" else text
            tokens.append(Token(kind, text, lineno, value))
        pos = match.end()
    return tokens


# ---------------------------------------------------------------------------- parsing

class _Parser:
    """Recursive-descent parser over the token list of one file."""

    def __init__(self, tokens: list[Token], path: Path) -> None:
        self.tokens, self.path, self.pos = tokens, path, 0
        self.stmt_line, self.stmt_field = 0, None

    # -- token access
    def peek(self) -> Token | None:
        """The next token, or None at end of file."""
        return self.tokens[self.pos] if self.pos < len(self.tokens) else None

    def next(self) -> Token:
        """Consume the next token; end of file inside a statement is an error."""
        tok = self.peek()
        if tok is None:
            raise DataError(f"statement starting on line {self.stmt_line} is not terminated",
                            file=f"{self.path}:{self.stmt_line}", field=self.stmt_field,
                            fix="end the statement with ';'")
        self.pos += 1
        return tok

    def expect(self, text: str, fix: str) -> Token:
        """Consume a token that must be ``text``."""
        tok = self.next()
        if tok.kind == "word" and tok.text in _KEYWORDS:
            raise self.keyword_error(tok)
        if tok.text != text:
            raise self.error(f"expected {text!r}, found {tok.text!r}", tok, fix)
        return tok

    def at(self, text: str) -> bool:
        """True if the next token is ``text``."""
        tok = self.peek()
        return tok is not None and tok.kind != "num" and tok.text == text

    def error(self, message: str, tok: Token | None, fix: str) -> DataError:
        """A DataError naming file, line, statement and fix."""
        line = tok.line if tok else (self.tokens[-1].line if self.tokens else 1)
        return DataError(message, file=f"{self.path}:{line}", field=self.stmt_field, fix=fix)

    def keyword_error(self, tok: Token) -> DataError:
        """A statement keyword found inside a statement: the ';' before it is missing."""
        return self.error(f"{tok.text!r} inside the statement starting on line "
                          f"{self.stmt_line}", tok, fix="end that statement with ';'")

    def value(self) -> Label:
        """A number or a symbol."""
        tok = self.next()
        if tok.kind == "word" and tok.text in _KEYWORDS:
            raise self.keyword_error(tok)
        if tok.kind == "punct":
            raise self.error(f"expected a number or a name, found {tok.text!r}", tok,
                             fix="check the statement's syntax")
        return tok.value

    # -- statements
    def statements(self) -> list[Statement]:
        """All statements; indexed sets given piecewise are merged."""
        result: dict[str, Statement] = {}
        while self.peek() is not None:
            stmt = self.statement()
            if stmt is not None:
                self.add(result, stmt)
        return list(result.values())

    def add(self, result: dict[str, Statement], stmt: Statement) -> None:
        """Add a statement, merging ``set S[i]`` pieces into one indexed set."""
        old = result.get(stmt.pyomo_name)
        if old is None:
            result[stmt.pyomo_name] = stmt
            return
        if not (old.indexed_set and stmt.indexed_set) or stmt.members.keys() & old.members.keys():
            raise DataError(f"defined again (first on line {old.line})",
                            file=f"{self.path}:{stmt.line}", field=self.stmt_field,
                            fix="give each param, set, seed and set index one statement")
        old.members.update(stmt.members)
        old.comments.extend(stmt.comments)

    def statement(self) -> Statement | None:
        """One statement; None for a declared-but-empty ``param NAME;``."""
        kw = self.next()
        self.stmt_line, self.stmt_field = kw.line, kw.text
        if kw.kind != "word" or kw.text not in _KEYWORDS:
            raise self.error(f"unknown statement {kw.text!r}", kw,
                             fix="statements start with 'param', 'set' or 'var'")
        name = self.next()
        if name.kind != "word":
            raise self.error(f"expected a name after {kw.text!r}, found {name.text!r}", name,
                             fix=f"write '{kw.text} NAME := ...;'")
        self.stmt_field = f"{kw.text} {name.text}"
        stmt = Statement(_KEYWORDS[kw.text], name.text, kw.line)
        if stmt.kind == "set":
            self.set_body(stmt)
            return stmt
        if self.at(";") and stmt.kind == "param":
            self.next()
            return None
        self.expect(":=", fix=f"write '{kw.text} {name.text} := ...;'")
        self.param_body(stmt)
        return stmt

    def set_body(self, stmt: Statement) -> None:
        """``set S := m1 m2;``, ``set S m1;``, ``set S[i] := (a, b);``."""
        index: Key = ()
        if self.at("["):
            self.next()
            index = self.tuple_items("]")
        if self.at(":="):
            self.next()
        members: list[Key] = []
        while not self.at(";"):
            if self.at("("):
                self.next()
                members.append(self.tuple_items(")"))
            else:
                members.append((self.value(),))
        self.next()
        if len({len(m) for m in members}) > 1:
            raise self.error("members of different widths", None,
                             fix="write all members as single values or all as (a, b) tuples")
        stmt.members[index] = members

    def tuple_items(self, close: str) -> Key:
        """Comma-separated values up to ``close`` (the opener already consumed)."""
        items = [self.value()]
        while not self.at(close):
            self.expect(",", fix=f"separate the items with ',' and close with {close!r}")
            items.append(self.value())
        self.next()
        return tuple(items)

    def param_body(self, stmt: Statement) -> None:
        """A scalar value, or templated lists/tables, up to ';'."""
        if not self.at("["):
            stmt.entries[()] = self.value()
            self.expect(";", fix="a scalar is 'param NAME := value;'; "
                             "indexed data needs a template such as [*] or [*,:]")
            return
        while not self.at(";"):
            self.block(stmt)
        end = self.next()
        if not stmt.entries:
            raise self.error("template without data", end,
                             fix="give the rows after the template, or write 'param NAME;'")

    def block(self, stmt: Statement) -> None:
        """One template and the list or table that follows it."""
        start = self.expect("[", fix="start indexed data with a template such as [*] or [*,:]")
        template = self.tuple_items_template()
        stars, colons = template.count("*"), template.count(":")
        if stars == 0 or colons > 1:
            raise self.error(f"unknown template [{','.join(map(str, template))}]", start,
                             fix="use '*' for indices given on each row and at most one ':' "
                                 "for the header columns, e.g. [*], [*,:], [RK,*,:]")
        if colons:
            stmt.transposed = template == [":", "*"]
            self.table(stmt, template, stars)
        else:
            for row in self.rows(stars + 1):
                self.put(stmt, _fill(template, row[:-1], None), row[-1], start)

    def tuple_items_template(self) -> list:
        """Template items up to ']': '*', ':' or fixed values."""
        items = []
        while True:
            if self.at("*") or self.at(":"):
                items.append(self.next().text)
            else:
                items.append(self.value())
            if self.at("]"):
                self.next()
                return items
            self.expect(",", fix="separate template items with ',' and close with ']'")

    def table(self, stmt: Statement, template: list, stars: int) -> None:
        """``: c1 c2 :=`` then rows of ``stars`` labels and one value per column."""
        head = self.expect(":", fix="a ':' template is followed by a header ': C1 C2 ... :='")
        columns = []
        while not self.at(":="):
            columns.append(self.value())
        self.next()
        if not columns:
            raise self.error("table header has no columns", head, fix="list the columns before ':='")
        for row in self.rows(stars + len(columns)):
            for col, val in zip(columns, row[stars:]):
                self.put(stmt, _fill(template, row[:stars], col), val, head)

    def rows(self, width: int) -> list[list[Label]]:
        """Rows up to the next template or ';', one per line, each ``width`` values."""
        rows: list[list[Label]] = []
        line = None
        while not (self.at("[") or self.at(";")):
            tok = self.peek()
            if tok is not None and tok.line != line:
                if rows:
                    self.check_row(rows[-1], width, line)
                line = tok.line
                rows.append([])
            rows[-1].append(self.value())
        if rows:
            self.check_row(rows[-1], width, line)
        return rows

    def check_row(self, row: list[Label], width: int, line: int | None) -> None:
        """A row (one line) must hold exactly ``width`` values."""
        if len(row) != width:
            raise DataError(f"row has {len(row)} values, expected {width}",
                            file=f"{self.path}:{line}", field=self.stmt_field,
                            fix="give each row its labels and one value per header column, "
                                "one row per line")

    def put(self, stmt: Statement, key: Key, value: Label, where: Token) -> None:
        """Store one entry; duplicate keys and mixed index counts are errors."""
        if stmt.entries and len(key) != len(next(iter(stmt.entries))):
            raise self.error(f"template gives {len(key)} indices, earlier data gave "
                             f"{len(next(iter(stmt.entries)))}", where,
                             fix="use the same number of indices in every template")
        if key in stmt.entries:
            raise self.error(f"entry {key} given twice", where, fix="remove the duplicate")
        stmt.entries[key] = value


def _fill(template: list, labels: list[Label], column: Label | None) -> Key:
    """Index tuple from a template: '*' <- row labels in order, ':' <- the column."""
    labels_it = iter(labels)
    return tuple(next(labels_it) if t == "*" else column if t == ":" else t for t in template)


def _attach_comments(statements: list[Statement], comments: dict[int, str]) -> list[str]:
    """Give each statement the comment lines before it; return the trailing ones."""
    pending = sorted(comments.items())
    for stmt in sorted(statements, key=lambda s: s.line):
        stmt.comments = [text for line, text in pending if line < stmt.line] + stmt.comments
        pending = [(line, text) for line, text in pending if line > stmt.line]
    return [text for _, text in pending]


def parse_amplify_dat(path: str | Path) -> AmplData:
    """Parse an Amplify (AMPL syntax) ``.dat`` file; errors raise DataError."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise DataError(f"cannot read the file ({err.__class__.__name__}: {err})",
                        file=str(path), fix="give the path of a readable Amplify .dat file") from None
    tokens, comments = _tokenize(text, path)
    statements = _Parser(tokens, path).statements()
    trailing = _attach_comments(statements, comments)
    return AmplData(path, statements, trailing)


# ------------------------------------------------------------------------ Pyomo .dat

def _dat_token(value: Label) -> str:
    """One value or label as Pyomo ``.dat`` text."""
    if isinstance(value, str):
        bare = _DAT_WORD_RE.match(value) and value not in _DAT_RESERVED
        return value if bare else '"' + value.replace('"', '""') + '"'
    if isinstance(value, float) and math.isinf(value):
        return DAT_INF if value > 0 else "-" + DAT_INF
    return repr(value)


def _aligned(rows: list[list[str]], indent: str = "    ") -> list[str]:
    """Rows of cells as text lines with left-aligned columns."""
    widths = [max(len(r[i]) for r in rows if i < len(r)) for i in range(max(map(len, rows)))]
    return [(indent + "  ".join(c.ljust(w) for c, w in zip(r, widths))).rstrip() for r in rows]


def _dat_comments(comments: list[str]) -> list[str]:
    """Source comments; Amplify banners become ``# section`` and their end markers go."""
    lines = []
    for text in comments:
        banner = _BANNER_RE.match(text)
        if banner is None:
            lines.append(text)
        elif not banner.group(1).endswith("!"):
            lines.extend(["", f"# {banner.group(1)}"])
    return lines


def _dat_set(stmt: Statement) -> list[str]:
    """``set S := ...;`` lines, one per index of an indexed set."""
    lines = []
    for index, members in stmt.members.items():
        name = stmt.name + (f"[{','.join(map(_dat_token, index))}]" if index else "")
        cells = [_dat_token(m[0]) if len(m) == 1 else f"({', '.join(map(_dat_token, m))})"
                 for m in members]
        lines.append(f"set {name} := {' '.join(cells)};")
    return lines


def _dat_table(stmt: Statement) -> list[str]:
    """A 2-index param as a Pyomo table (``(tr)``: header columns are the first index)."""
    first, second = (1, 0) if stmt.transposed else (0, 1)
    rows = list(dict.fromkeys(k[first] for k in stmt.entries))
    cols = list(dict.fromkeys(k[second] for k in stmt.entries))
    grid = [[""] + [_dat_token(c) for c in cols] + [":="]]
    for r in rows:
        keys = [(r, c) if first == 0 else (c, r) for c in cols]
        grid.append([_dat_token(r)] + [_dat_token(stmt.entries[k]) if k in stmt.entries else "."
                                       for k in keys])
    lines = _aligned(grid)
    tr = " (tr)" if stmt.transposed else ""
    return [f"param {stmt.pyomo_name}{tr} :"] + lines[:-1] + [lines[-1] + " ;"]


def _dat_param(stmt: Statement) -> list[str]:
    """A scalar, a 2-index table, or one entry per line."""
    if stmt.dimen == 0:
        return [f"param {stmt.pyomo_name} := {_dat_token(stmt.entries[()])};"]
    if stmt.dimen == 2:
        return _dat_table(stmt)
    lines = _aligned([[_dat_token(x) for x in (*k, v)] for k, v in stmt.entries.items()])
    return [f"param {stmt.pyomo_name} :="] + lines[:-1] + [lines[-1] + " ;"]


def to_pyomo_dat(data: AmplData, header: list[str] | None = None) -> str:
    """The data as a Pyomo ``.dat`` file (text); ``header`` replaces the import's comments."""
    lines = list(header) if header else [
        f"# Generated by `pyamplify import-amplify` from {data.source.name}; "
        "re-run the import rather than editing.",
        "# Seeds `var X := ...` of the source are the params X_seed. "
        f"Infinities are written {DAT_INF} / -{DAT_INF}",
        "# (Pyomo reads them as float inf). Params with 1 or 3+ indices list one entry per "
        "line: indices, then value."]
    for stmt in data.statements:
        lines.extend(_dat_comments(stmt.comments))
        lines.extend(_dat_set(stmt) if stmt.kind == "set" else _dat_param(stmt))
    lines.extend(_dat_comments(data.trailing_comments))
    return "\n".join(lines) + "\n"


# ----------------------------------------------------------------------- Pyomo JSON

def _json_index(key: Key) -> Label | list[Label]:
    """A param or set index: the label itself for one index, else a list."""
    return key[0] if len(key) == 1 else list(key)


def _json_member(value: Label, stmt: Statement, source: Path) -> Label:
    """A member of a set that is not indexed, safe from the reader's int()/float()."""
    if isinstance(value, float):
        return "inf" if value == math.inf else "-inf" if value == -math.inf else repr(value)
    if isinstance(value, str):
        try:
            float(value)
        except ValueError:
            return value
        raise DataError(f"symbol {value!r} would be read back from JSON as a number",
                        file=f"{source}:{stmt.line}", field=f"set {stmt.name}",
                        fix="rename the symbol in the source file")
    return value


def _json_set(stmt: Statement, source: Path) -> list:
    """A set as a list of members, or an indexed set as index/value items."""
    if not stmt.indexed_set:
        return [_json_member(m[0], stmt, source) if len(m) == 1
                else [_json_member(x, stmt, source) for x in m]
                for m in stmt.members[()]]
    return [{"index": _json_index(index), "value": [x for m in members for x in m]}
            for index, members in stmt.members.items()]


def _json_param(stmt: Statement) -> Label | list:
    """A scalar value, or the list form ``[{"index": ..., "value": ...}, ...]``."""
    if stmt.dimen == 0:
        return stmt.entries[()]
    return [{"index": _json_index(k), "value": v} for k, v in stmt.entries.items()]


def to_pyomo_json(data: AmplData) -> dict:
    """The data as a Pyomo JSON document (a dict for ``json.dump``)."""
    return {s.pyomo_name: _json_set(s, data.source) if s.kind == "set" else _json_param(s)
            for s in data.statements}


def _json_text(doc: dict) -> str:
    """JSON text with one top-level name, or one list item, per line."""
    parts = []
    for name, value in doc.items():
        if isinstance(value, list) and value:
            items = ",\n".join("  " + json.dumps(item) for item in value)
            parts.append(f" {json.dumps(name)}: [\n{items}\n ]")
        else:
            parts.append(f" {json.dumps(name)}: {json.dumps(value)}")
    return "{\n" + ",\n".join(parts) + "\n}\n"


def write_pyomo_data(data: AmplData, path: str | Path, fmt: str,
                     header: list[str] | None = None) -> Path:
    """Write ``data`` to ``path`` as Pyomo ``fmt`` 'dat' or 'json' (atomically); return the path.

    ``header``: the comment lines opening a .dat file (see :func:`to_pyomo_dat`).
    """
    path = Path(path)
    text = to_pyomo_dat(data, header) if fmt == "dat" else _json_text(to_pyomo_json(data))
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        _write_atomic(path, text)
    except OSError as err:
        raise DataError(f"cannot write the data file ({err})", file=str(path),
                        fix="choose a writable output path") from None
    return path


# --------------------------------------------------------------------------- import

def default_name(src: str | Path) -> str:
    """Demo name for a source file: the known Amplify names, else the stem with '_'."""
    stem = Path(src).stem
    return DEFAULT_NAMES.get(stem, stem.replace("-", "_"))


def _write_atomic(path: Path, text: str) -> None:
    """Write via a temporary file in the same folder, then rename over ``path``."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def import_amplify(src: str | Path, out_dir: str | Path = "data",
                   name: str | None = None) -> tuple[Path, Path]:
    """Convert ``src`` to ``<out_dir>/<name>.dat`` and ``.json``; return both paths."""
    data = parse_amplify_dat(src)
    name = name or default_name(src)
    if not re.fullmatch(r"[A-Za-z0-9_][A-Za-z0-9_.-]*", name):
        raise DataError(f"invalid output name {name!r}", field="--name",
                        fix="use letters, digits, '_', '-' and '.'")
    dat_text, json_text = to_pyomo_dat(data), _json_text(to_pyomo_json(data))
    out = Path(out_dir)
    dat_path, json_path = out / f"{name}.dat", out / f"{name}.json"
    try:
        out.mkdir(parents=True, exist_ok=True)
        _write_atomic(dat_path, dat_text)
        _write_atomic(json_path, json_text)
    except OSError as err:
        raise DataError(f"cannot write the outputs ({err})", file=str(out),
                        fix="choose a writable output folder with -o") from None
    return dat_path, json_path
