"""Tests for pyamplify.amplify_dat: Amplify (AMPL) .dat -> Pyomo .dat and JSON."""
from __future__ import annotations

import math
import subprocess
import sys

import pytest
from pyomo.environ import AbstractModel, Any, Param, Set

from pyamplify.amplify_dat import AmplData, import_amplify, parse_amplify_dat
from pyamplify.errors import DataError

from paths import REFERENCE, require_reference  # noqa: E402

require_reference(module_level=True)
SOURCES = sorted(REFERENCE.glob("*.dat"))


def _model(data: AmplData) -> AbstractModel:
    """An AbstractModel with a Set/Param for every name in the parsed data."""
    model = AbstractModel()
    for stmt in data.statements:
        if stmt.kind == "set":
            args = (Any,) if stmt.indexed_set else ()
            model.add_component(stmt.pyomo_name, Set(*args, dimen=stmt.dimen, within=Any))
        elif stmt.dimen == 0:
            model.add_component(stmt.pyomo_name, Param(within=Any))
        else:
            index = Set(dimen=stmt.dimen, initialize=list(stmt.entries))
            model.add_component(stmt.pyomo_name + "_index", index)
            model.add_component(stmt.pyomo_name, Param(index, within=Any))
    return model


def _typed(value):
    """A value with its type, so 19 and 19.0 differ."""
    return type(value).__name__, value


def _contents(instance, data: AmplData) -> dict:
    """Every set and param of an instance, values tagged with their type."""
    out = {}
    for stmt in data.statements:
        comp = getattr(instance, stmt.pyomo_name)
        if stmt.kind == "set" and stmt.indexed_set:
            out[stmt.pyomo_name] = {k: [_typed(m) for m in s] for k, s in comp.items()}
        elif stmt.kind == "set":
            out[stmt.pyomo_name] = [_typed(m) for m in comp]
        elif stmt.dimen == 0:
            out[stmt.pyomo_name] = _typed(comp.value)
        else:
            out[stmt.pyomo_name] = {k: _typed(v) for k, v in comp.items()}
    return out


def _expected(data: AmplData) -> dict:
    """The parsed AMPL values in the shape of :func:`_contents`."""
    out = {}
    for stmt in data.statements:
        if stmt.kind == "set":
            unwrap = [[_typed(m[0] if len(m) == 1 else m) for m in ms]
                      for ms in stmt.members.values()]
            out[stmt.pyomo_name] = (dict(zip((k[0] if len(k) == 1 else k for k in stmt.members),
                                             unwrap))
                                    if stmt.indexed_set else unwrap[0])
        elif stmt.dimen == 0:
            out[stmt.pyomo_name] = _typed(stmt.entries[()])
        else:
            out[stmt.pyomo_name] = {k[0] if len(k) == 1 else k: _typed(v)
                                    for k, v in stmt.entries.items()}
    return out


@pytest.fixture(scope="module")
def converted(tmp_path_factory) -> dict:
    """All reference files converted once: stem -> (parsed, dat contents, json contents)."""
    out_dir = tmp_path_factory.mktemp("data")
    result = {}
    for src in SOURCES:
        data = parse_amplify_dat(src)
        dat, js = import_amplify(src, out_dir)
        model = _model(data)
        result[src.stem] = (data, _contents(model.create_instance(str(dat)), data),
                            _contents(model.create_instance(str(js)), data))
    return result


def test_all_reference_files_present():
    assert len(SOURCES) == 12


@pytest.mark.parametrize("src", SOURCES, ids=lambda p: p.stem)
def test_dat_and_json_give_the_parsed_data(src, converted):
    data, from_dat, from_json = converted[src.stem]
    assert from_dat == from_json
    assert from_dat == _expected(data)


def test_acrobot_values(converted):
    _, dat, js = converted["acrobot"]
    for d in (dat, js):
        assert d["robot"][2, "F_PY"] == ("int", -1)
        assert d["robot"][1, "Q_LB"] == ("float", -math.inf)
        assert d["robot"][1, "Q_UB"] == ("float", math.inf)
        assert d["q_seed"][1, 19] == ("float", math.pi)
        assert d["PIM"] == []
        assert d["SUBPHASES"] == [("float", 1.1)]
        assert d["ODE_SUBGRID"] == {"RK": [("tuple", (0, 19))]}
        assert d["GRID_MAX"] == ("int", 19)
        assert "constraint" not in d


def test_tropic_values(converted):
    _, dat, js = converted["five-link-tropic"]
    for d in (dat, js):
        assert d["ODE_AK"]["HERM_SIMP", 2, 3] == ("float", -0.04166666666666666)
        assert (1, 9, 0.2) in d["f_seed"]
        assert d["PIM"] == [("tuple", (0, 25))]
        assert d["constraint"][5, "TYPE"] == ("str", "v")
        assert d["BEZ_SUBGRID"] == {0: [("int", 1)], 1: [("int", 1)]}
        assert d["bez_ctls_seed"][1, 1, 0, 1] == ("float", 0.04000000000000001)
        assert d["bez_subgrid"][1, 1, "END"] == ("int", 25)
        grid = set(d["t_seed"]) | {k[1] for k in d["q_seed"]} | {k[2] for k in d["f_seed"]}
        assert len(grid) == 51 and all(g == round(g, 6) for g in grid)
        assert {0.2, 12.2, 25} <= grid


def test_other_forms(converted):
    _, spot, _ = converted["spot-col3"]
    assert spot["f_seed"][1, 3, 0] == ("int", 55)
    assert spot["h_seed"]["RK", 49] == ("float", 0.02)
    _, grasp, grasp_js = converted["grasp-gurobi"]
    assert grasp["DAT_MODULES"] == grasp_js["DAT_MODULES"] == [("str", "GRASP")]
    assert grasp["tol_det"] == ("float", 1e-5)
    _, car, _ = converted["kinematic-car-filter"]
    assert car["ulim"]["R"] == ("int", 1)


def test_default_names(tmp_path):
    dat, js = import_amplify(REFERENCE / "five-link-tropic.dat", tmp_path)
    assert (dat.name, js.name) == ("biped_hzd.dat", "biped_hzd.json")
    dat, _ = import_amplify(REFERENCE / "spot-rk4.dat", tmp_path, "custom")
    assert dat.name == "custom.dat"
    assert dat.read_text().startswith("# Generated by `pyamplify import-amplify` from spot-rk4.dat")


BAD = {
    "unterminated": ("param a := 1;\nparam robot := [*,:]\n :A B :=\n1 2 3\n", 2, "terminated"),
    "row_width": ("param a := 1;\nparam robot := [*,:]\n :A B :=\n1 2 3\n2 4;\n", 5,
                  "row has 2 values"),
    "template": ("\nparam p := [*,:,:]\n :A :=\n1 2 3;\n", 2, "unknown template"),
    "missing_semicolon": ("param a := 1\nparam b := 2;\n", 2, "'param' inside"),
    "statement": ("table t := 1;\n", 1, "unknown statement"),
    "text": ("param a := 1 @;\n", 1, "unexpected text"),
    "empty_template": ("param a := [*]\n;\n", 2, "template without data"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_malformed_input(tmp_path, case):
    text, line, words = BAD[case]
    path = tmp_path / "bad.dat"
    path.write_text(text)
    with pytest.raises(DataError) as err:
        parse_amplify_dat(path)
    message = str(err.value)
    assert f"bad.dat:{line}" in message and words in message and "fix:" in message


def test_json_refuses_numeric_symbol(tmp_path):
    path = tmp_path / "sym.dat"
    path.write_text("set S := a inf;\n")
    with pytest.raises(DataError, match="sym.dat:1"):
        import_amplify(path, tmp_path)


def test_no_outputs_for_bad_file(tmp_path):
    path = tmp_path / "bad.dat"
    path.write_text("param a := [*]\n1 2\n3;\n")
    with pytest.raises(DataError):
        import_amplify(path, tmp_path / "out")
    assert not (tmp_path / "out").exists()


def _cli(*args: str):
    return subprocess.run([sys.executable, "-m", "pyamplify.cli", "import-amplify", *args],
                          capture_output=True, text=True)


def test_cli(tmp_path):
    run = _cli(str(REFERENCE / "acrobot.dat"), "-o", str(tmp_path))
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "acrobot.dat").exists() and (tmp_path / "acrobot.json").exists()


def test_cli_bad_file(tmp_path):
    path = tmp_path / "bad.dat"
    path.write_text("param a := 1\n")
    run = _cli(str(path), "-o", str(tmp_path))
    assert run.returncode == 2
    assert "Traceback" not in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1 and "bad.dat:1" in run.stderr
