"""Instantiate a pyamplify model from data: Pyomo .dat, Pyomo JSON, an original Amplify .dat,
or an in-memory data dict (``{"nq": 2, "robot": {(1, "PARENT"): 0, ...}, ...}``).
"""
from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Any, Mapping

from pyomo.environ import AbstractModel, DataPortal

from pyamplify.errors import AmplifyError, DataError

DataSource = str | Path | Mapping[str, Any]


def is_amplify_dat(path: Path) -> bool:
    """True for original Amplify (AMPL) data files: seeds ``var x :=`` or slice templates."""
    text = path.read_text()
    return any(line.lstrip().startswith("var ") for line in text.splitlines()) or ":= [" in text


def normalise(data: Mapping[str, Any]) -> dict:
    """Pyomo's data-dict form ``{None: {name: {index: value}}}`` from a plain mapping."""
    if None in data:
        data = data[None]
    out = {}
    for name, value in data.items():
        if isinstance(value, Mapping):
            out[name] = dict(value)
        elif isinstance(value, (list, tuple, set, frozenset)):
            out[name] = {None: list(value)}
        else:
            out[name] = {None: value}
    return {None: out}


def _amplify_json(path: Path) -> Path:
    from pyamplify.amplify_dat import parse_amplify_dat, to_pyomo_json

    tmp = tempfile.NamedTemporaryFile("w", suffix=".json", delete=False)
    with tmp:
        json.dump(to_pyomo_json(parse_amplify_dat(path)), tmp)
    return Path(tmp.name)


def data_portal(model: AbstractModel | None, source: str | Path) -> DataPortal:
    """Load a data file for ``model`` (None: every entry) into a DataPortal, naming the file
    on errors."""
    path = Path(source)
    if not path.is_file():
        raise DataError("no such data file", file=str(path),
                        fix="give the path of a .dat or .json data file")
    if path.suffix not in (".dat", ".json"):
        raise DataError(f"unknown data format {path.suffix!r}", file=str(source),
                        fix="use a Pyomo .dat or .json file")
    converted = _amplify_json(path) if path.suffix == ".dat" and is_amplify_dat(path) else None
    try:
        if model is None:
            portal = DataPortal()
            portal.load(filename=str(converted or path))
            return portal
        return DataPortal(model=model, filename=str(converted or path))
    except AmplifyError:
        raise
    except Exception as err:  # Pyomo parse errors carry no file name
        raise DataError(f"cannot read data: {err}", file=str(source)) from None
    finally:
        if converted is not None:
            converted.unlink()


def instantiate(model: AbstractModel, source: DataSource):
    """Concrete instance of ``model`` from a data file path or a data dict."""
    try:
        if isinstance(source, Mapping):
            return model.create_instance(data=normalise(source))
        return model.create_instance(data_portal(model, source))
    except AmplifyError as err:
        if isinstance(err, DataError) and err.file is None and not isinstance(source, Mapping):
            raise DataError(str(err), file=str(source)) from None
        raise
    except (ValueError, KeyError, TypeError) as err:
        where = "data dict" if isinstance(source, Mapping) else str(source)
        raise DataError(f"data does not fit model {model.name!r}: {err}", file=where) from None
