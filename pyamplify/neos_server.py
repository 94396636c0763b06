"""``pyamplify neos-serve``: an XML-RPC server speaking the NEOS kestrel protocol.

Pyomo's NEOS client (``SolverManagerFactory('neos')``, ``pyomo solve --solver-manager=neos``)
talks to it unchanged once pointed at it (:mod:`pyamplify.neos_client`).  Methods: ``ping``,
``listSolversInCategory``, ``submitJob``, ``getJobStatus``, ``getJobInfo``,
``getIntermediateResults`` (and ``...NonBlocking``), ``getFinalResults``, ``killJob``,
``printQueue``.

Input: jobs as kestrel XML (read as data only by :mod:`pyamplify.neos_job`).  Each job runs
``python -m pyamplify.solvers NAME job.nl -AMPL option_file_name= key=value ...`` in an
empty temporary folder, in its own process group, without the server's ``*_options``
variables.  Output: the solver log, streamed as intermediate results, and the ``.sol`` file
as the final result (``xmlrpc.client.Binary``); a job that cannot run gets a final result
whose lines start with ``Error:``.

Limits (:class:`Limits`): request size (HTTP 413 beyond it), decompressed ``.nl`` size,
run time per job (the solver's process group is killed at the limit), jobs running at
once (the others wait in a queue) and jobs waiting (submissions beyond are refused).
The server binds 127.0.0.1 unless told otherwise; any other address needs a token, which
clients send as the password of HTTP basic authentication.
"""
from __future__ import annotations

import base64
import hmac
import ipaddress
import os
import queue
import secrets
import signal
import socket
import socketserver
import string
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from xmlrpc.client import Binary
from xmlrpc.server import SimpleXMLRPCRequestHandler, SimpleXMLRPCServer

from pyamplify.errors import AmplifyError
from pyamplify.neos_job import JobError, JobSpec, parse_job

WAITING, RUNNING, DONE = "Waiting", "Running", "Done"
UNKNOWN_JOB, BAD_PASSWORD = "Unknown Job", "Bad Password"
TOKEN_VAR = "PYAMPLIFY_NEOS_TOKEN"


@dataclass(frozen=True)
class Limits:
    """Resource limits of the server (bytes, seconds, job counts)."""

    max_request_bytes: int = 64 << 20
    max_nl_bytes: int = 256 << 20
    max_seconds: float = 600.0
    max_running: int = 2
    max_waiting: int = 100
    max_log_bytes: int = 16 << 20
    poll_seconds: float = 1.0
    keep_seconds: float = 3600.0


@dataclass
class Job:
    """One submitted job and everything the protocol reports about it."""

    number: int
    password: str
    spec: JobSpec | None
    state: str = WAITING
    log: bytearray = field(default_factory=bytearray)
    result: bytes = b""
    finished_at: float | None = None
    process: subprocess.Popen | None = None
    killed: bool = False
    changed: threading.Condition = field(default_factory=threading.Condition)

    @property
    def solver(self) -> str:
        return self.spec.solver if self.spec else "none"

    def append_log(self, chunk: bytes, limit: int) -> None:
        """Add solver output (up to ``limit`` bytes in all) and wake the waiters."""
        with self.changed:
            room = limit - len(self.log)
            if room > 0:
                self.log += chunk[:room]
                if len(chunk) > room:
                    self.log += b"\n[log truncated at the server's limit]\n"
            self.changed.notify_all()

    def finish(self, result: bytes) -> None:
        """Record the final result and mark the job done."""
        with self.changed:
            self.result, self.state, self.finished_at = result, DONE, time.monotonic()
            self.changed.notify_all()


def _error(*lines: str) -> bytes:
    """A final result for a job that produced no ``.sol`` file."""
    return "".join(f"Error: {line}\n" for line in lines).encode()


def _solver_environment() -> dict[str, str]:
    """The server's environment without ``*_options`` variables and NEOS client settings."""
    return {k: v for k, v in os.environ.items()
            if not k.lower().endswith("_options") and not k.startswith("PYAMPLIFY_NEOS")}


def _kill(process: subprocess.Popen) -> None:
    """Kill the job's process group (the solver started in its own session)."""
    try:
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


class Runner:
    """Runs jobs from a queue on ``max_running`` worker threads."""

    def __init__(self, limits: Limits) -> None:
        self.limits = limits
        self.queue: queue.Queue[Job] = queue.Queue()
        self.running = 0
        self.peak_running = 0
        self._lock = threading.Lock()
        for _ in range(limits.max_running):
            threading.Thread(target=self._work, daemon=True).start()

    def _work(self) -> None:
        while True:
            job = self.queue.get()
            if not job.killed:
                with self._lock:
                    self.running += 1
                    self.peak_running = max(self.peak_running, self.running)
                try:
                    job.finish(self._run(job))
                except Exception as err:  # a failure of this job must not stop the worker
                    job.finish(_error(f"job {job.number} could not be run: {err}"))
                finally:
                    with self._lock:
                        self.running -= 1

    def _start(self, job: Job, folder: Path) -> subprocess.Popen:
        """Start the solver on ``folder/job.nl``; its output goes to a pipe."""
        (folder / "job.nl").write_bytes(job.spec.nl)
        cmd = [sys.executable, "-m", "pyamplify.solvers", job.spec.solver, "job.nl", "-AMPL",
               "option_file_name=", *job.spec.words]
        return subprocess.Popen(cmd, cwd=folder, stdin=subprocess.DEVNULL,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                env=_solver_environment(), start_new_session=True)

    def _stream(self, job: Job, process: subprocess.Popen) -> threading.Thread:
        """A thread copying the solver's output into the job log."""
        def copy() -> None:
            for chunk in iter(lambda: process.stdout.read1(65536), b""):
                job.append_log(chunk, self.limits.max_log_bytes)

        thread = threading.Thread(target=copy, daemon=True)
        thread.start()
        return thread

    def _run(self, job: Job) -> bytes:
        """Run one job to its final result (``.sol`` contents or ``Error:`` lines)."""
        with tempfile.TemporaryDirectory(prefix=f"pyamplify-neos-{job.number}-") as tmp:
            with job.changed:
                if job.killed:
                    return _error(f"job {job.number} was killed before it started")
                job.process = self._start(job, Path(tmp))
                job.state = RUNNING
                job.changed.notify_all()
            reader = self._stream(job, job.process)
            try:
                code = job.process.wait(timeout=self.limits.max_seconds)
            except subprocess.TimeoutExpired:
                _kill(job.process)
                job.process.wait()
                reader.join()
                return _error(f"job {job.number} exceeded the run-time limit of "
                              f"{self.limits.max_seconds:g} s; the solver was stopped")
            reader.join()
            return self._outcome(job, code, Path(tmp) / "job.sol")

    @staticmethod
    def _outcome(job: Job, code: int, sol: Path) -> bytes:
        """The ``.sol`` file of a clean run, else the reason there is none."""
        if job.killed:
            return _error(f"job {job.number} was killed by killJob")
        if code == 0 and sol.is_file():
            return sol.read_bytes()
        lines = [ln for ln in job.log.decode(errors="replace").splitlines() if ln.strip()]
        reason = next((ln for ln in reversed(lines) if ": error:" in ln),
                      lines[-1] if lines else "no output")
        return _error(f"{job.spec.solver} exited with status {code} and wrote no solution",
                      reason)


class Kestrel:
    """The kestrel methods over a job table and a :class:`Runner`."""

    def __init__(self, solvers: list[str], limits: Limits) -> None:
        self.solvers = solvers
        self.limits = limits
        self.runner = Runner(limits)
        self.jobs: dict[int, Job] = {}
        self._lock = threading.Lock()
        self._next = 1

    # ----------------------------------------------------------------- helpers
    def _find(self, number, password) -> Job | str:
        """The job, or the protocol's answer for an unknown job or a wrong password."""
        job = self.jobs.get(number) if isinstance(number, int) else None
        if job is None:
            return UNKNOWN_JOB
        if not isinstance(password, str) or not hmac.compare_digest(password, job.password):
            return BAD_PASSWORD
        return job

    def _prune(self) -> None:
        """Forget finished jobs older than ``keep_seconds``."""
        now = time.monotonic()
        for number in [n for n, j in self.jobs.items() if j.finished_at is not None
                       and now - j.finished_at > self.limits.keep_seconds]:
            del self.jobs[number]

    def _waiting(self) -> int:
        return sum(1 for j in self.jobs.values() if j.state == WAITING)

    # ----------------------------------------------------------------- methods
    def ping(self) -> str:
        return "NeosServer is alive\n"

    def listSolversInCategory(self, category) -> list[str]:
        return [f"{s}:AMPL" for s in self.solvers] if str(category).lower() == "kestrel" else []

    def submitJob(self, xml, user="", interface="") -> tuple[int, str]:
        """Queue a job: (number, password), or (0, reason) when the queue is full."""
        text = xml.data.decode(errors="replace") if isinstance(xml, Binary) else str(xml)
        try:
            spec, error = parse_job(text, self.solvers, self.limits.max_nl_bytes), None
        except JobError as err:
            spec, error = None, str(err)
        with self._lock:
            self._prune()
            if spec is not None and self._waiting() >= self.limits.max_waiting:
                return 0, (f"Error: the queue is full ({self.limits.max_waiting} jobs "
                           "waiting); submit again later")
            job = Job(self._next, "".join(secrets.choice(string.ascii_letters)
                                          for _ in range(12)), spec)
            self._next += 1
            self.jobs[job.number] = job
        if error is None:
            self.runner.queue.put(job)
        else:
            job.finish(_error(error))
        _note(f"job {job.number}: {job.solver}" + (f" refused: {error}" if error else " queued"))
        return job.number, job.password

    def getJobStatus(self, number, password) -> str:
        job = self._find(number, password)
        return job if isinstance(job, str) else job.state

    def getJobInfo(self, number, password) -> tuple[str, str, str, str]:
        job = self._find(number, password)
        if isinstance(job, str):
            return ("", "", "", job)
        return ("kestrel", job.solver, "AMPL", job.state)

    def _intermediate(self, number, password, offset, wait: float) -> tuple[Binary, int]:
        job = self._find(number, password)
        if isinstance(job, str):
            return Binary(_error(job)), 0
        offset = offset if isinstance(offset, int) and offset >= 0 else 0
        with job.changed:
            state = job.state
            job.changed.wait_for(lambda: len(job.log) > offset or job.state != state, wait)
            return Binary(bytes(job.log[offset:])), len(job.log)

    def getIntermediateResults(self, number, password, offset=0) -> tuple[Binary, int]:
        """Log text after ``offset``, waiting up to ``poll_seconds`` for news."""
        return self._intermediate(number, password, offset, self.limits.poll_seconds)

    def getIntermediateResultsNonBlocking(self, number, password, offset=0):
        return self._intermediate(number, password, offset, 0.0)

    def getFinalResults(self, number, password) -> Binary:
        """The ``.sol`` file (waiting while the job runs, up to its run-time limit)."""
        job = self._find(number, password)
        if isinstance(job, str):
            return Binary(_error(job))
        with job.changed:
            job.changed.wait_for(lambda: job.state == DONE, self.limits.max_seconds + 5)
            if job.state != DONE:
                return Binary(_error(f"job {job.number} is still {job.state}; ask again later"))
            return Binary(job.result)

    def killJob(self, number, password, killmsg="") -> str:
        job = self._find(number, password)
        if isinstance(job, str):
            return job
        with job.changed:
            if job.state == DONE:
                return f"Job {job.number} has already finished"
            job.killed, waiting = True, job.state == WAITING
            if job.process is not None:
                _kill(job.process)
        if waiting:
            job.finish(_error(f"job {job.number} was killed before it started"))
        _note(f"job {job.number}: killed")
        return f"Job {job.number} is being killed"

    def printQueue(self) -> str:
        with self._lock:
            rows = [f"  job {j.number:6d}  {j.state:8s} {j.solver}" for j in self.jobs.values()
                    if j.state != DONE]
        return f"{len(rows)} job(s) running or waiting\n" + "".join(r + "\n" for r in rows)

    def kill_all(self) -> None:
        """Stop every running solver (server shutdown)."""
        for job in list(self.jobs.values()):
            if job.state != DONE:
                self.killJob(job.number, job.password)


METHODS = ("ping", "listSolversInCategory", "submitJob", "getJobStatus", "getJobInfo",
           "getIntermediateResults", "getIntermediateResultsNonBlocking", "getFinalResults",
           "killJob", "printQueue")


def _note(text: str) -> None:
    """One line of the server's activity log on stderr."""
    print(f"[{time.strftime('%H:%M:%S')}] {text}", file=sys.stderr, flush=True)


def _token_of(header: str | None) -> str | None:
    """The token in ``Authorization: Basic base64(user:token)`` or ``Bearer token``."""
    if not header:
        return None
    kind, _, value = header.partition(" ")
    if kind.lower() == "bearer":
        return value.strip()
    if kind.lower() != "basic":
        return None
    try:
        return base64.b64decode(value.strip(), validate=True).decode().partition(":")[2]
    except (ValueError, UnicodeDecodeError):
        return None


class _Handler(SimpleXMLRPCRequestHandler):
    """XML-RPC over HTTP POST with the token check and the request-size limit."""

    rpc_paths = ("/", "/RPC2")

    def do_POST(self) -> None:
        length = int(self.headers.get("content-length") or 0)
        if length > self.server.limits.max_request_bytes:
            self.close_connection = True
            self._reply(413, "request larger than the server's limit")
            return
        if not self.server.authorized(self.headers.get("Authorization")):
            self.rfile.read(length)
            self._reply(401, "a valid token is required", {"WWW-Authenticate": 'Basic realm="neos"'})
            return
        super().do_POST()

    def _reply(self, code: int, text: str, headers: dict | None = None) -> None:
        self.send_response(code, text)
        for key, value in (headers or {}).items():
            self.send_header(key, value)
        self.send_header("Content-Length", "0")
        self.end_headers()

    def log_message(self, format: str, *args) -> None:
        """Requests are not logged one by one (Pyomo's client polls often)."""


class KestrelServer(socketserver.ThreadingMixIn, SimpleXMLRPCServer):
    """A threaded XML-RPC server exposing :class:`Kestrel`'s methods."""

    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, address: tuple[str, int], kestrel: Kestrel, token: str | None) -> None:
        super().__init__(address, requestHandler=_Handler, logRequests=False, allow_none=True)
        self.kestrel, self.limits, self.token = kestrel, kestrel.limits, token
        for name in METHODS:
            self.register_function(getattr(kestrel, name), name)

    def authorized(self, header: str | None) -> bool:
        """Whether the request carries the token (always true without one)."""
        if self.token is None:
            return True
        given = _token_of(header)
        return given is not None and hmac.compare_digest(given.encode(), self.token.encode())


def is_loopback(host: str) -> bool:
    """Whether ``host`` resolves to a loopback address only."""
    try:
        return ipaddress.ip_address(socket.gethostbyname(host)).is_loopback
    except (OSError, ValueError):
        return False


def create_server(host: str = "127.0.0.1", port: int = 8765, token: str | None = None,
                  limits: Limits | None = None, solvers: list[str] | None = None) -> KestrelServer:
    """A ready (not yet serving) server; a non-loopback address without a token is refused."""
    from pyamplify.solvers.portfolio import SOLVERS

    if not token and not is_loopback(host):
        raise AmplifyError(f"neos-serve: binding {host!r} (not loopback) needs a token "
                           f"(fix: --token SECRET or export {TOKEN_VAR}=SECRET)")
    kestrel = Kestrel(solvers or list(SOLVERS), limits or Limits())
    try:
        return KestrelServer((host, port), kestrel, token or None)
    except OSError as err:
        raise AmplifyError(f"neos-serve: cannot listen on {host}:{port}: {err.strerror} "
                           "(fix: choose another --port)") from None


def serve(server: KestrelServer) -> None:
    """Serve until interrupted; running solvers are killed on the way out."""
    host, port = server.server_address[:2]
    _note(f"pyamplify neos-serve on http://{host}:{port} "
          f"(solvers: {', '.join(server.kestrel.solvers)}; token "
          f"{'required' if server.token else 'not required'})")
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.kestrel.kill_all()
        server.server_close()
