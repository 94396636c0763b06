"""Pyomo's real NEOS client against a real ``pyamplify neos-serve`` (threaded XML-RPC server).

Every solve runs the real solver programs; results are compared with local solves.
"""
from __future__ import annotations

import base64
import gzip
import sys
import threading
import time
import xmlrpc.client
from pathlib import Path

import pyomo.environ as pyo
import pytest
from pyomo.neos.kestrel import NEOS
from pyomo.opt import SolverManagerFactory

import pyamplify
from pyamplify.api import demo_files, load_problem
from pyamplify.datafile import instantiate
from pyamplify.errors import AmplifyError
from pyamplify.neos_server import Limits, create_server

FIXTURES = Path(__file__).parent / "fixtures"
sys.path.insert(0, str(FIXTURES))
HS071_OBJ = 17.014017145179164
TOKEN = "s3cret-Token_42"


def hs071() -> pyo.ConcreteModel:
    from hs071 import model

    return model.create_instance(str(FIXTURES / "hs071.dat"))


def car() -> pyo.ConcreteModel:
    """The kinematic car instance (Fatrop runs about a minute on it: a slow job)."""
    problem, data = demo_files("kinematic_car")
    return instantiate(load_problem(problem), data)


def nl_text(model: pyo.ConcreteModel, tmp_path: Path) -> bytes:
    path = tmp_path / "job.nl"
    model.write(str(path), format="nl")
    return path.read_bytes()


def job_xml(nl: bytes | None = None, solver: str = "ipopt", options: str = "",
            category: str = "kestrel", packed: str | None = None) -> str:
    """A job document laid out as Pyomo's kestrel client writes it."""
    if packed is None:
        packed = base64.encodebytes(gzip.compress(nl)).decode()
    line = f"{solver}_options:{options}\n" if options else ""
    return (f"<document><category>{category}</category><email>a@b.org</email>"
            f"<solver>{solver}</solver><inputType>AMPL</inputType>"
            f"<solver_options>kestrel_options:solver={solver}\n{line}</solver_options>"
            f"<nlfile><base64>{packed}</base64></nlfile></document>")


class Served:
    """A server running in a thread, with an XML-RPC proxy to it."""

    def __init__(self, limits: Limits, token: str | None = None) -> None:
        self.server = create_server("127.0.0.1", 0, token=token, limits=limits)
        self.port = self.server.server_address[1]
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)
        self.thread.start()

    def proxy(self, token: str | None = None) -> xmlrpc.client.ServerProxy:
        auth = f"neos:{token}@" if token else ""
        return xmlrpc.client.ServerProxy(f"http://{auth}127.0.0.1:{self.port}")

    def final(self, xml: str, token: str | None = None) -> bytes:
        number, password = self.proxy(token).submitJob(xml, "a@b.org", "kestrel")
        assert number > 0, password
        return self.proxy(token).getFinalResults(number, password).data

    def stop(self) -> None:
        self.server.kestrel.kill_all()
        self.server.shutdown()
        self.server.server_close()


@pytest.fixture
def serve(monkeypatch: pytest.MonkeyPatch):
    """Start servers on free ports; point Pyomo's client at the last one; stop them after."""
    monkeypatch.setenv("NEOS_EMAIL", "tester@example.org")
    for name in ("ipopt_options", "uno_options", "kestrel_options"):
        monkeypatch.delenv(name, raising=False)
    started = []

    def start(token: str | None = None, client_token: str | None = None, **limits) -> Served:
        served = Served(Limits(**{"poll_seconds": 0.2, **limits}), token)
        started.append(served)
        monkeypatch.setattr(NEOS, "scheme", "http")
        monkeypatch.setattr(NEOS, "host", f"neos:{client_token}@127.0.0.1" if client_token
                            else "127.0.0.1")
        monkeypatch.setattr(NEOS, "port", str(served.port))
        return served

    yield start
    for served in started:
        served.stop()


def test_hs071_through_pyomo_neos_client_matches_local(serve) -> None:
    serve()
    local = hs071()
    pyo.SolverFactory("ipopt").solve(local)
    remote = hs071()
    results = SolverManagerFactory("neos").solve(remote, opt="ipopt")
    assert results.solver.termination_condition == pyo.TerminationCondition.optimal
    assert pyo.value(remote.obj) == pytest.approx(pyo.value(local.obj), rel=1e-12)
    assert pyo.value(remote.obj) == pytest.approx(HS071_OBJ, abs=1e-7)


def test_portfolio_solver_and_options_through_neos(serve) -> None:
    served = serve()
    m = hs071()
    SolverManagerFactory("neos").solve(m, opt="uno")
    assert pyo.value(m.obj) == pytest.approx(HS071_OBJ, rel=1e-6)
    limited = hs071()
    results = SolverManagerFactory("neos").solve(limited, opt="ipopt", options={"max_iter": 2})
    assert results.solver.termination_condition == pyo.TerminationCondition.maxIterations
    assert served.server.kestrel.listSolversInCategory("kestrel")[0] == "ipopt:AMPL"


def test_acrobot_api_neos_route_matches_local(serve) -> None:
    serve()
    local = pyamplify.solve("acrobot")
    remote = pyamplify.solve("acrobot", manager="neos")
    assert remote.status == "optimal" and remote.iterations is None
    assert remote.objective == pytest.approx(local.objective, rel=1e-10)
    assert (remote.n_vars, remote.n_eq, remote.n_ineq) == (local.n_vars, local.n_eq, local.n_ineq)
    assert remote.versions["ipopt"] == local.versions["ipopt"]


def test_twenty_concurrent_jobs(serve) -> None:
    served = serve(max_running=2)
    manager = SolverManagerFactory("neos")
    models = [hs071() for _ in range(20)]
    for i, m in enumerate(models):  # distinct problems: the bound on x1 moves the optimum
        m.x[1].setub(5.0 - 0.05 * i)
    t0 = time.perf_counter()
    handles = [manager.queue(m, opt="ipopt") for m in models]
    manager.wait_all(handles)
    elapsed = time.perf_counter() - t0
    for m, handle in zip(models, handles):
        assert str(manager.get_results(handle).solver.termination_condition) == "optimal"
        alone = hs071()
        alone.x[1].setub(m.x[1].ub)
        pyo.SolverFactory("ipopt").solve(alone)
        assert pyo.value(m.obj) == pytest.approx(pyo.value(alone.obj), rel=1e-9)
    assert served.server.kestrel.runner.peak_running == 2
    print(f"20 jobs in {elapsed:.1f} s")


def test_run_time_limit_kills_the_solver(serve, tmp_path: Path) -> None:
    served = serve(max_seconds=1.5)
    proxy = served.proxy()
    number, password = proxy.submitJob(job_xml(nl_text(car(), tmp_path), solver="fatrop"))
    result = proxy.getFinalResults(number, password).data
    assert b"exceeded the run-time limit of 1.5 s" in result
    job = served.server.kestrel.jobs[number]
    assert job.process.returncode == -9
    assert proxy.getJobStatus(number, password) == "Done"


def wait_until_running(proxy: xmlrpc.client.ServerProxy, job: list) -> None:
    for _ in range(100):
        if proxy.getJobStatus(*job) == "Running":
            return
        time.sleep(0.05)
    raise AssertionError(f"job {job[0]} did not start")


def test_queue_limit_refuses_and_kill_job(serve, tmp_path: Path) -> None:
    served = serve(max_running=1, max_waiting=1)
    slow = job_xml(nl_text(car(), tmp_path), solver="fatrop")
    proxy = served.proxy()
    running = proxy.submitJob(slow)
    wait_until_running(proxy, running)
    waiting = proxy.submitJob(slow)
    assert proxy.submitJob(slow) == [0, "Error: the queue is full (1 jobs waiting); "
                                         "submit again later"]
    assert "2 job(s) running or waiting" in proxy.printQueue()
    assert proxy.getJobInfo(*waiting) == ["kestrel", "fatrop", "AMPL", "Waiting"]
    assert "killed" in proxy.killJob(*waiting)
    assert b"killed before it started" in proxy.getFinalResults(*waiting).data
    proxy.killJob(*running)
    assert b"killed by killJob" in proxy.getFinalResults(*running).data


def test_job_and_request_size_limits(serve, tmp_path: Path) -> None:
    nl = nl_text(hs071(), tmp_path)
    served = serve(max_nl_bytes=len(nl) - 1, max_request_bytes=50_000)
    assert b"job too large" in served.final(job_xml(nl))
    with pytest.raises((xmlrpc.client.ProtocolError, ConnectionError)):
        served.proxy().submitJob("x" * 60_000)
    assert served.proxy().ping() == "NeosServer is alive\n"


@pytest.mark.parametrize("xml, words", [
    ("<document><category>kestrel", "malformed"),
    ('<!DOCTYPE d [<!ENTITY e "x">]><document/>', "entity"),
    (job_xml(packed="!!!not base64!!!"), "not valid base64"),
    (job_xml(packed=base64.b64encode(b"plain text, no gzip").decode()), "not gzip"),
    (job_xml(packed=base64.b64encode(gzip.compress(b"g3 1 1 0\n" * 40)[:30]).decode()),
     "truncated gzip"),
    (job_xml(b"hello, I am not an nl file"), "not a text-format .nl"),
    (job_xml(b"g3 1 1 0\n 9 9 9\n" + b"garbage\n" * 20), "ipopt exited with status 1"),
    (job_xml(b"g", solver="../../bin/sh"), "is not offered here"),
    (job_xml(b"g", options="output_file=/etc/passwd"), "refused"),
    (job_xml(b"g", options="option_file_name=x"), "naming files"),
    (job_xml(b"g", options='max_iter=1;rm'), "refused"),
    (job_xml(b"g", category="milp"), "kestrel"),
])
def test_malformed_jobs_get_an_error_result_and_the_server_keeps_serving(
        serve, tmp_path: Path, xml: str, words: str) -> None:
    served = serve()
    result = served.final(xml)
    assert result.startswith(b"Error:") and words.encode() in result
    assert served.final(job_xml(nl_text(hs071(), tmp_path))).startswith(b"Ipopt 3.14")


def test_unknown_job_and_bad_password(serve) -> None:
    proxy = serve().proxy()
    assert proxy.getJobStatus(999, "x") == "Unknown Job"
    number, _ = proxy.submitJob("not xml")
    assert proxy.getJobStatus(number, "wrong") == "Bad Password"
    data, offset = proxy.getIntermediateResults(number, "wrong", 0)
    assert data.data.startswith(b"Error: Bad Password") and offset == 0


def test_token_is_required_and_accepted(serve) -> None:
    served = serve(token=TOKEN, client_token=TOKEN)
    m = hs071()
    SolverManagerFactory("neos").solve(m, opt="ipopt")
    assert pyo.value(m.obj) == pytest.approx(HS071_OBJ, abs=1e-7)
    for wrong in (None, "guess"):
        with pytest.raises(xmlrpc.client.ProtocolError, match="401"):
            served.proxy(wrong).ping()


def test_api_route_with_token_from_environment(serve, monkeypatch: pytest.MonkeyPatch) -> None:
    served = serve(token=TOKEN)
    monkeypatch.setenv("PYAMPLIFY_NEOS_URL", f"http://127.0.0.1:{served.port}")
    monkeypatch.setenv("PYAMPLIFY_NEOS_TOKEN", TOKEN)
    assert pyamplify.solve("moving_block", manager="neos").status == "optimal"
    monkeypatch.setenv("PYAMPLIFY_NEOS_TOKEN", "guess")
    with pytest.raises(AmplifyError, match="cannot be reached.*401"):
        pyamplify.solve("moving_block", manager="neos")


def test_non_loopback_bind_needs_a_token() -> None:
    with pytest.raises(AmplifyError, match="needs a token"):
        create_server("0.0.0.0", 0)


def test_neos_route_errors_are_clear(serve, monkeypatch: pytest.MonkeyPatch) -> None:
    serve()
    monkeypatch.delenv("NEOS_EMAIL")
    with pytest.raises(AmplifyError, match="NEOS_EMAIL"):
        pyamplify.solve("moving_block", manager="neos")
    monkeypatch.setenv("NEOS_EMAIL", "tester@example.org")
    with pytest.raises(AmplifyError, match="'knitro' is not recognized"):
        pyamplify.solve("moving_block", manager="neos", solver="knitro")
    with pytest.raises(AmplifyError, match="server: Error: job XML: option"):
        pyamplify.solve("moving_block", manager="neos", options={"output_file": "/tmp/x"})
