"""Robots from URDF files (issue #5): a URDF kinematic tree as pyamplify robot data.

Reads: one URDF file (parsed with yourdfpy; meshes and scene graphs are never loaded) and
an optional floating-base chain. Provides:
    robot_from_urdf(path, floating_base=None) -> UrdfRobot
    UrdfRobot.joint_names, .link_names (q order), .effort, .link_bodies, .rows
    UrdfRobot.to_data()  nq, robot table (tree.ROBOT_COLS), spat_ag: the data dict of
                         pyamplify.dynamics and the core model
    UrdfRobot.to_dat(path), .to_json(path), .statements()  the same data as Pyomo files

Frames and units (SI: m, rad, kg, kg m^2; efforts N m or N):
* Body i is one revolute, continuous or prismatic joint with its child link; the body frame
  is the child link's frame. F_* is the joint frame in the parent body's frame: the joint's
  <origin>, after the fixed joints that weld its parent link to that body, stored in the
  twist encoding of spatial.twist_pose (its SE(3) logarithm). S is the unit <axis>: S_R*
  for revolute and continuous joints, S_P* for prismatic ones. So the child frame is
  parent o exp(xi_F theta_F) o exp(S q), the URDF convention origin o joint motion.
* Fixed joints weld their child link to the parent body: the masses add, the COM is the
  mass-weighted mean, and the inertia about it sums the links' tensors rotated to the body
  axes, each moved by the parallel-axis theorem. M_* is that COM with the body's axes (no
  rotation) and IXX..IYZ the combined tensor. Links welded to the world (fixed base) carry
  no dynamics: they are dropped and not checked.
* Bodies are numbered in depth-first preorder of the link tree (children in file order):
  parent < child and each subtree a contiguous range, as Pinocchio numbers its joints.
* Q_LB/Q_UB = <limit lower upper> (continuous joints: -inf/inf); effort = <limit effort>
  (inf for a continuous joint without a limit).
* Gravity: URDF z is up, so spat_ag = (0, 0, 0, 0, 0, 9.81), an upward base acceleration.
* floating_base='planar': prismatic x, prismatic z, then revolute about y (a sagittal x-z
  plane robot; the paper's planar data use x, y and rotation about z with gravity along -y,
  the same chain turned to a y-up world). '6dof': prismatic x, y, z, then revolute about x,
  y, z in series (intrinsic x-y-z angles, the paper's Spot). The chain's bodies are massless,
  the root link rides on its last body, its joints are named floating_base_x, ... and are
  unactuated (effort 0).
Bad input raises DataError naming the file, the link or joint, and the fix (mimic joints,
closed loops, several roots, unsupported joint types, incomplete or non-physical
inertials, bad limits or axes). A leaf link without mass gives a warning (M(q) singular).
"""
from __future__ import annotations

import logging
import math
import warnings
from dataclasses import dataclass
from pathlib import Path

import networkx as nx
import numpy as np

from pyamplify.amplify_dat import DAT_INF, AmplData, Statement, write_pyomo_data
from pyamplify.errors import DataError
from pyamplify.spatial import twist_pose
from pyamplify.tree import ROBOT_COLS

GRAVITY = (0.0, 0.0, 0.0, 0.0, 0.0, 9.81)
FLOATING_BASES = {
    "planar": (("x", "S_PX"), ("z", "S_PZ"), ("ry", "S_RY")),
    "6dof": (("x", "S_PX"), ("y", "S_PY"), ("z", "S_PZ"),
             ("rx", "S_RX"), ("ry", "S_RY"), ("rz", "S_RZ")),
}
FLOATING_PREFIX = "floating_base_"
MOVING = {"revolute": "S_R", "continuous": "S_R", "prismatic": "S_P"}
INERTIA_RTOL = 1e-5   # of the trace: URDF inertias are printed to a few digits
INERTIA_ATOL = 1e-12  # kg m^2: values at this level are zero written as noise
NOISE = 1e-15         # twist and axis components below this are rounding noise
INERTIA_ATTRS = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")


# ------------------------------------------------------------------------- SE(3) log

def _quaternion(rot: np.ndarray) -> np.ndarray:
    """Unit quaternion (x, y, z, w), w >= 0, of a rotation matrix (Bar-Itzhack's eigenvector)."""
    r = rot
    k = np.array([
        [r[0, 0] - r[1, 1] - r[2, 2], r[1, 0] + r[0, 1], r[2, 0] + r[0, 2], r[2, 1] - r[1, 2]],
        [r[1, 0] + r[0, 1], r[1, 1] - r[0, 0] - r[2, 2], r[2, 1] + r[1, 2], r[0, 2] - r[2, 0]],
        [r[2, 0] + r[0, 2], r[2, 1] + r[1, 2], r[2, 2] - r[0, 0] - r[1, 1], r[1, 0] - r[0, 1]],
        [r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1], r[0, 0] + r[1, 1] + r[2, 2]],
    ]) / 3.0
    quat = np.linalg.eigh(k)[1][:, -1]
    return -quat if quat[3] < 0 else quat


def _denoise(a: np.ndarray) -> np.ndarray:
    """A float copy of ``a`` with rounding noise (|x| < NOISE) set to 0."""
    a = np.array(a, dtype=float)
    a[np.abs(a) < NOISE] = 0.0
    return a


def pose_twist(rot: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, float]:
    """(xi, theta) with spatial.twist_pose(xi, theta) == (rot, p): the SE(3) logarithm.

    xi = (omega, nu) with |omega| = 1 and theta in (0, pi] rad for a rotation; for a pure
    translation omega = 0, nu = p/|p| and theta = |p| (m); zeros for the identity.
    """
    quat = _quaternion(np.asarray(rot, dtype=float))
    half_sin = np.linalg.norm(quat[:3])
    p = np.asarray(p, dtype=float)
    if half_sin < NOISE:
        dist = float(np.linalg.norm(p))
        return _denoise(np.concatenate([np.zeros(3), p / dist if dist else p])), dist
    theta = 2.0 * math.atan2(half_sin, quat[3])
    omega = _denoise(quat[:3] / half_sin)
    omega /= np.linalg.norm(omega)
    # p = G(theta) nu is linear in nu: G's columns from twist_pose itself, so that decoding
    # repeats the very same floating-point G (small angles: nu ~ p / theta stays exact)
    g = np.column_stack([twist_pose(np.concatenate([omega, e]), theta)[1] for e in np.eye(3)])
    return np.concatenate([omega, _denoise(np.linalg.solve(g, p))]), theta


def _twist_columns(prefix: str, transform: np.ndarray) -> dict[str, float]:
    """The seven columns <prefix>_RX..<prefix>_TH of a 4x4 homogeneous transform."""
    xi, theta = pose_twist(transform[:3, :3], transform[:3, 3])
    names = [f"{prefix}_{c}" for c in ("RX", "RY", "RZ", "PX", "PY", "PZ", "TH")]
    return dict(zip(names, [*map(float, xi), float(theta)]))


# ------------------------------------------------------------------------ reading

def _load(path: Path):
    """(yourdfpy Robot, lxml root) of ``path``; unreadable files raise DataError."""
    import yourdfpy
    from lxml import etree

    if not path.is_file():
        raise DataError("no such URDF file", file=str(path), fix="give the path of a .urdf file")
    quiet = logging.getLogger("yourdfpy")
    level = quiet.level
    quiet.setLevel(logging.CRITICAL)
    try:
        root = etree.parse(str(path)).getroot()
        urdf = yourdfpy.URDF.load(str(path), build_scene_graph=False, load_meshes=False,
                                  build_collision_scene_graph=False, load_collision_meshes=False)
    except Exception as err:  # lxml, yourdfpy and missing-attribute errors alike
        raise DataError(f"cannot read the URDF ({type(err).__name__}: {err})", file=str(path),
                        fix="check that it is a well-formed URDF <robot> with named links "
                            "and joints") from None
    finally:
        quiet.setLevel(level)
    if not urdf.robot.links:
        raise DataError("the URDF defines no links", file=str(path), fix="add <link> elements")
    return urdf.robot, root


def _inertial_gaps(root) -> dict[str, list[str]]:
    """Per link, the <mass value>/<inertia i..> attributes its <inertial> lacks.

    yourdfpy fills missing inertia attributes with 1 (and a missing mass with 0), so the
    XML itself is read for what the file actually says.
    """
    gaps = {}
    for link in root.iterfind("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass, inertia = inertial.find("mass"), inertial.find("inertia")
        missing = ["mass value"] if mass is None or mass.get("value") is None else []
        missing += [f"inertia {a}" for a in INERTIA_ATTRS
                    if inertia is None or inertia.get(a) is None]
        if missing:
            gaps[link.get("name")] = missing
    return gaps


def _check_joint(joint, file: str) -> None:
    """Supported types, no mimic, a usable axis and limit for moving joints."""
    where = f"joint {joint.name}"
    if joint.mimic is not None:
        raise DataError(f"mimics joint {joint.mimic.joint}; mimic joints are not supported",
                        file=file, field=where,
                        fix="remove the <mimic> element (an independent joint) or make the "
                            "joint fixed, and couple the joints by a constraint if needed")
    if joint.type == "fixed":
        return
    if joint.type not in MOVING:
        raise DataError(f"joint type {joint.type!r} is not supported", file=file, field=where,
                        fix="use revolute, continuous, prismatic or fixed joints; for a "
                            "floating root remove the joint and use floating_base='6dof' "
                            "(or 'planar')")
    if joint.axis is None or not np.linalg.norm(joint.axis) > 0:
        raise DataError("the joint <axis> is zero", file=file, field=where,
                        fix="give a nonzero <axis xyz=...>")
    if joint.type == "continuous":
        return
    lim = joint.limit
    if lim is None or lim.lower is None or lim.upper is None or lim.effort is None:
        raise DataError(f"a {joint.type} joint needs <limit lower upper effort>", file=file,
                        field=where, fix="add the <limit> attributes, or use a continuous joint")
    if not lim.lower <= lim.upper:
        raise DataError(f"limit lower {lim.lower} > upper {lim.upper}", file=file, field=where,
                        fix="swap or correct the <limit> bounds")
    if lim.effort < 0:
        raise DataError(f"negative effort limit {lim.effort}", file=file, field=where,
                        fix="give <limit effort> >= 0 (N m or N)")


def _link_tree(robot, file: str) -> tuple[nx.DiGraph, str]:
    """Directed link tree parent -> child (edge attribute ``joint``) and its root link."""
    links = [link.name for link in robot.links]
    g = nx.DiGraph()
    g.add_nodes_from(links)
    for what, names in (("link", links), ("joint", [j.name for j in robot.joints])):
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise DataError(f"{what} names {dup} are used twice", file=file,
                            field=f"{what} {dup[0]}", fix=f"give each {what} its own name")
    for joint in robot.joints:
        _check_joint(joint, file)
        for end in (joint.parent, joint.child):
            if end not in g:
                raise DataError(f"refers to link {end!r}, which the file does not define",
                                file=file, field=f"joint {joint.name}",
                                fix="add the <link> or correct the joint's parent/child")
        if g.in_degree(joint.child):
            other = next(iter(g.in_edges(joint.child, data="joint")))[2].name
            raise DataError(f"link {joint.child} is the child of joints {other} and "
                            f"{joint.name}: a closed kinematic loop", file=file,
                            field=f"joint {joint.name}",
                            fix="URDF trees only: remove one joint of the loop and close "
                                "it with a constraint in the problem")
        g.add_edge(joint.parent, joint.child, joint=joint)
    return g, _root(g, file)


def _root(g: nx.DiGraph, file: str) -> str:
    """The one link without a parent; several roots or a cycle raise DataError."""
    roots = [n for n in g if g.in_degree(n) == 0]
    if len(roots) > 1:
        raise DataError(f"{len(roots)} root links {roots}: the links form several trees",
                        file=file, field=f"link {roots[1]}",
                        fix=f"connect every tree to one root, e.g. by a fixed joint to "
                            f"{roots[0]}")
    if not roots or not nx.is_arborescence(g):
        loop = [e[0] for e in nx.find_cycle(g)]
        raise DataError(f"links {loop} form a closed loop", file=file, field=f"link {loop[0]}",
                        fix="URDF trees only: remove one joint of the loop")
    return roots[0]


# ------------------------------------------------------------------------ inertia

@dataclass(frozen=True)
class MassPart:
    """One link's mass properties in its body's frame: kg, COM (m), inertia about it (kg m^2)."""

    mass: float
    com: np.ndarray
    inertia: np.ndarray


def _check_inertia(name: str, mass: float, inertia: np.ndarray, file: str) -> None:
    """Negative mass, a non-PSD tensor or a broken triangle inequality raise DataError."""
    field = f"link {name}"
    if mass < 0:
        raise DataError(f"negative mass {mass} kg", file=file, field=field,
                        fix="give the link's <mass value> >= 0")
    moments = np.linalg.eigvalsh(inertia)
    tol = INERTIA_RTOL * abs(moments.sum()) + INERTIA_ATOL
    if moments[0] < -tol:
        raise DataError(f"the inertia tensor is not positive semi-definite (principal moments "
                        f"{moments.tolist()} kg m^2)", file=file, field=field,
                        fix="correct <inertia>: its principal moments must be >= 0")
    if moments[0] + moments[1] < moments[2] - tol:
        raise DataError(f"principal moments {moments.tolist()} kg m^2 break the triangle "
                        "inequality (I1 + I2 >= I3), which every mass distribution satisfies",
                        file=file, field=field, fix="correct <inertia> (e.g. recompute it "
                                                    "from the link's geometry and mass)")


def _mass_part(link, to_body: np.ndarray, gaps: dict, file: str) -> MassPart | None:
    """The link's <inertial> in the body frame (``to_body``: link -> body pose), or None."""
    inertial = link.inertial
    if inertial is None:
        return None
    if link.name in gaps:
        raise DataError(f"<inertial> lacks {', '.join(gaps[link.name])}", file=file,
                        field=f"link {link.name}",
                        fix="give <mass value=...> and all six <inertia ixx..iyz> attributes, "
                            "or remove the <inertial> of a massless link")
    _check_inertia(link.name, inertial.mass, inertial.inertia, file)
    com_pose = to_body @ (np.eye(4) if inertial.origin is None else inertial.origin)
    rot = com_pose[:3, :3]
    return MassPart(float(inertial.mass), com_pose[:3, 3], rot @ inertial.inertia @ rot.T)


def combine(parts: list[MassPart]) -> MassPart:
    """Total mass, joint COM and the inertia about it (parallel-axis theorem), one frame."""
    mass = sum(p.mass for p in parts)
    com = sum(p.mass * p.com for p in parts) / mass if mass > 0 else np.zeros(3)
    inertia = np.zeros((3, 3))
    for p in parts:
        d = p.com - com
        inertia += p.inertia + p.mass * (d @ d * np.eye(3) - np.outer(d, d))
    return MassPart(mass, com, inertia)


def _mass_columns(parts: list[MassPart]) -> dict[str, float]:
    """MASS, M_* (COM, body axes) and IXX..IYZ of a body made of ``parts``."""
    body = combine(parts)
    pose = np.eye(4)
    pose[:3, 3] = body.com
    i = body.inertia
    return ({"MASS": body.mass} | _twist_columns("M", pose)
            | dict(zip(("IXX", "IYY", "IZZ", "IXY", "IXZ", "IYZ"),
                       map(float, (i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2])))))


# ------------------------------------------------------------------------- bodies

@dataclass
class _Body:
    """One robot-table row under construction."""

    joint: str
    link: str
    parent: int
    columns: dict[str, float]
    effort: float
    parts: list[MassPart]


def _floating_chain(kind: str | None, root: str, taken: set[str], file: str) -> list[_Body]:
    """The massless 1-DOF bodies in front of the root link (none for a fixed base)."""
    if kind is None:
        return []
    if kind not in FLOATING_BASES:
        raise DataError(f"unknown floating base {kind!r}", file=file, field="floating_base",
                        fix=f"use one of {sorted(FLOATING_BASES)} or None (fixed base)")
    chain = []
    for i, (axis, col) in enumerate(FLOATING_BASES[kind]):
        name = FLOATING_PREFIX + axis
        if name in taken:
            raise DataError(f"the floating-base joint name {name} is taken", file=file,
                            field=f"joint {name}", fix="rename that URDF joint")
        chain.append(_Body(name, name, i, {"PARENT": i, col: 1.0}, 0.0, []))
    chain[-1].link = root
    return chain


def _joint_columns(joint, parent: int, to_parent_body: np.ndarray) -> dict[str, float]:
    """PARENT, S_*, Q_LB/Q_UB and F_* of a moving joint."""
    axis = _denoise(np.asarray(joint.axis, dtype=float) / np.linalg.norm(joint.axis))
    prefix = MOVING[joint.type]
    cols = {"PARENT": parent} | {f"{prefix}{c}": float(a) for c, a in zip("XYZ", axis) if a}
    origin = np.eye(4) if joint.origin is None else joint.origin
    cols |= _twist_columns("F", to_parent_body @ origin)
    if joint.type != "continuous":
        cols |= {"Q_LB": float(joint.limit.lower), "Q_UB": float(joint.limit.upper)}
    return cols


def _effort(joint) -> float:
    """<limit effort> (N m or N), inf without one (continuous joints)."""
    lim = joint.limit
    return math.inf if lim is None or lim.effort is None else float(lim.effort)


def _bodies(robot, g: nx.DiGraph, root: str, floating_base: str | None,
            file: str) -> tuple[list[_Body], dict[str, tuple[int, np.ndarray]]]:
    """Bodies 1..nq in depth-first order, and per link its body (0 = world) and pose in it."""
    bodies = _floating_chain(floating_base, root, {j.name for j in robot.joints}, file)
    place = {root: (len(bodies), np.eye(4))}
    for parent, child in nx.dfs_edges(g, root):
        joint = g.edges[parent, child]["joint"]
        body, pose = place[parent]
        if joint.type == "fixed":
            place[child] = (body, pose @ (np.eye(4) if joint.origin is None else joint.origin))
            continue
        bodies.append(_Body(joint.name, child, body, _joint_columns(joint, body, pose),
                            _effort(joint), []))
        place[child] = (len(bodies), np.eye(4))
    return bodies, place


def _attach_masses(robot, bodies: list[_Body], place: dict, gaps: dict, file: str) -> None:
    """Each link's mass properties onto its body; links welded to the world are dropped."""
    for link in robot.links:
        body, pose = place[link.name]
        part = _mass_part(link, pose, gaps, file) if body else None
        if part is not None:
            bodies[body - 1].parts.append(part)


def _warn_massless_leaves(bodies: list[_Body], file: str) -> None:
    """Warn for every leaf body without mass (its joint moves nothing with mass)."""
    parents = {b.parent for b in bodies}
    for i, b in enumerate(bodies, start=1):
        if i not in parents and sum(p.mass for p in b.parts) == 0:
            warnings.warn(f"{file}: link {b.link} (joint {b.joint}) is a leaf without mass: "
                          "M(q) is singular unless its rotational inertia carries the joint "
                          f"(fix: give the link an <inertial> or make joint {b.joint} fixed)",
                          stacklevel=3)


# -------------------------------------------------------------------------- result

def dat_header(command: str) -> list[str]:
    """The comment lines opening a .dat file generated by ``command``."""
    return [f"# Generated by `{command}`; re-run it rather than editing.",
            f"# Infinities are written {DAT_INF} / -{DAT_INF} (Pyomo reads them as float inf)."]


def _label(x: float) -> int | float:
    """Integral values as ints, so the data files stay readable."""
    return int(x) if math.isfinite(x) and float(x).is_integer() else float(x)


@dataclass
class UrdfRobot:
    """Robot data read from a URDF: the robot table, names and limits in q order.

    rows[i - 1]: the ROBOT_COLS of body i; joint_names / link_names: the URDF joint and
    child link of body i (floating-base bodies: floating_base_x, ...; the last carries
    the root link); effort: |u| limit per joint (N m or N; 0 for the floating base);
    link_bodies: URDF link -> body it is welded to (0 = world).
    """

    source: Path
    joint_names: list[str]
    link_names: list[str]
    effort: list[float]
    rows: list[dict[str, float]]
    link_bodies: dict[str, int]
    floating_base: str | None = None

    @property
    def nq(self) -> int:
        """Number of joints (= bodies = generalized coordinates)."""
        return len(self.rows)

    def to_data(self) -> dict:
        """Data dict {nq, robot[(i, col)], spat_ag[1..6]} for pyamplify.dynamics / the model."""
        return {"nq": self.nq,
                "robot": {(i, c): row[c] for i, row in enumerate(self.rows, 1) for c in ROBOT_COLS},
                "spat_ag": dict(enumerate(GRAVITY, start=1))}

    def statements(self) -> list[Statement]:
        """nq, robot and spat_ag as amplify_dat statements (to combine with other data)."""
        names = ", ".join(f"{i} {n}" for i, n in enumerate(self.joint_names, start=1))
        base = f", floating base {self.floating_base}" if self.floating_base else ""
        return [
            Statement("param", "nq", 0, [f"# robot from {self.source.name}{base}; joints: "
                                          f"{names}"], {(): self.nq}),
            Statement("param", "robot", 0, [], {k: _label(v) for k, v in
                                                self.to_data()["robot"].items()}),
            Statement("param", "spat_ag", 0, ["# gravity as an upward base acceleration (z up)"],
                      {(k,): _label(v) for k, v in enumerate(GRAVITY, start=1)}),
        ]

    def _write(self, path: str | Path, fmt: str) -> Path:
        """Write the statements() to ``path`` in ``fmt`` ('dat' or 'json')."""
        data = AmplData(self.source, self.statements())
        return write_pyomo_data(data, path, fmt, dat_header(f"pyamplify urdf {self.source.name}"))

    def to_dat(self, path: str | Path) -> Path:
        """Write nq, robot and spat_ag as a Pyomo .dat file."""
        return self._write(path, "dat")

    def to_json(self, path: str | Path) -> Path:
        """Write nq, robot and spat_ag as a Pyomo JSON file."""
        return self._write(path, "json")


def example_robot(relative: str) -> Path:
    """Path of a URDF in the example-robot-data wheel (test extra).

    ``relative``: its path under the wheel's robots/ folder, e.g.
    'ur_description/urdf/ur5_robot.urdf'.
    """
    from importlib.metadata import PackageNotFoundError, distribution

    try:
        dist = distribution("example-robot-data")
    except PackageNotFoundError:
        raise DataError("the example-robot-data wheel is not installed", file=relative,
                        fix="pip install example-robot-data (or pyamplify[test])") from None
    return Path(dist.locate_file(f"cmeel.prefix/share/example-robot-data/robots/{relative}"))


def robot_from_urdf(path: str | Path, floating_base: str | None = None) -> UrdfRobot:
    """Read a URDF into robot data (see the module docstring for frames, units, errors).

    floating_base: None (the root link is welded to the world), 'planar' or '6dof'.
    """
    path = Path(path)
    file = str(path)
    robot, xml = _load(path)
    g, root = _link_tree(robot, file)
    bodies, place = _bodies(robot, g, root, floating_base, file)
    _attach_masses(robot, bodies, place, _inertial_gaps(xml), file)
    _warn_massless_leaves(bodies, file)
    rows = [{c: 0.0 for c in ROBOT_COLS} | {"Q_LB": -math.inf, "Q_UB": math.inf}
            | b.columns | _mass_columns(b.parts) for b in bodies]
    return UrdfRobot(path, [b.joint for b in bodies], [b.link for b in bodies],
                     [b.effort for b in bodies], rows,
                     {name: body for name, (body, _) in place.items()}, floating_base)
