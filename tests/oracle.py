"""Test oracle: Pinocchio models built from Amplify's robot table, plus random kinematic trees.

Amplify's robot table has one row per body ``i = 1..nq``; each body carries exactly one
1-DOF joint to its parent (``PARENT < i``, 0 = fixed world).  All quantities are SI
(m, rad, kg, kg m^2).  Poses are stored in a *twist encoding*: a unit twist
``xi = (omega, nu)`` (angular part first) and a magnitude ``theta``; the pose is the
SE(3) exponential ``exp(xi^ theta)`` (see :func:`twist_pose`).

Body ``i``'s frame is ``parent frame * exp(xi_F theta_F) * exp(S_i q_i)`` where ``S_i`` is
the joint screw axis (``S_R*``, ``S_P*``) in the joint frame.  The centre-of-mass frame is
``body frame * exp(xi_M theta_M)`` and ``I*`` is the rotational inertia about the COM in
the COM frame.

Gravity enters as the spatial acceleration ``spat_ag = (angular xyz, linear xyz)``
imposed on the fixed base (gravity as an upward base acceleration), so Pinocchio's
``model.gravity`` is ``-spat_ag`` (``(0,0,0,0,9.81,0)`` means gravity along -y).

A robot here is ``dict[int, dict[str, float]]``: body index -> column -> value
(``PARENT`` is stored as an ``int``).
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin

Robot = dict[int, dict[str, float]]

S_COLS = ("S_RX", "S_RY", "S_RZ", "S_PX", "S_PY", "S_PZ")
F_COLS = ("F_RX", "F_RY", "F_RZ", "F_PX", "F_PY", "F_PZ", "F_TH")
M_COLS = ("M_RX", "M_RY", "M_RZ", "M_PX", "M_PY", "M_PZ", "M_TH")
I_COLS = ("IXX", "IYY", "IZZ", "IXY", "IXZ", "IYZ")
ROBOT_COLS = ("PARENT", *S_COLS, "Q_LB", "Q_UB", *F_COLS, "MASS", *M_COLS, *I_COLS)

UNIT_TOL = 1e-9  # tolerance on |omega| = 1 (or |nu| = 1) for unit twists
AXIS_TOL = 1e-12  # a direction is axis-aligned if its other components are below this


def skew(w: np.ndarray) -> np.ndarray:
    """Return the 3x3 cross-product matrix [w] with [w] x = w x x."""
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _translation_map(omega: np.ndarray, theta: float) -> np.ndarray:
    """Return V = I theta + (1 - cos theta)[w] + (theta - sin theta)[w]^2 for unit omega."""
    w = skew(omega)
    return np.eye(3) * theta + (1.0 - np.cos(theta)) * w + (theta - np.sin(theta)) * w @ w


def twist_pose(xi6: Sequence[float], theta: float) -> tuple[np.ndarray, np.ndarray]:
    """Return the pose (R, p) encoded by the unit twist xi6 = (omega, nu) and magnitude theta.

    This is the SE(3) exponential of the twist xi6 * theta (angular part first):
    R = exp([omega] theta) = I + sin(theta)[omega] + (1 - cos(theta))[omega]^2 (Rodrigues) and
    p = (I theta + (1 - cos theta)[omega] + (theta - sin theta)[omega]^2) nu.
    With omega = 0 it is the pure translation p = theta * nu.  theta is in rad when omega
    is a unit vector and in m when omega = 0 and nu is a unit vector.  The result maps
    coordinates in the child frame to the parent frame: x_parent = R x_child + p.
    """
    xi = np.asarray(xi6, dtype=float)
    omega, nu = xi[:3], xi[3:]
    if not np.any(omega):
        return np.eye(3), theta * nu
    if abs(np.linalg.norm(omega) - 1.0) > UNIT_TOL:
        raise ValueError(f"angular part of a twist must be zero or unit, got {omega}")
    w = skew(omega)
    rot = np.eye(3) + np.sin(theta) * w + (1.0 - np.cos(theta)) * w @ w
    return rot, _translation_map(omega, theta) @ nu


def _rotation_log(rot: np.ndarray) -> tuple[np.ndarray, float]:
    """Return (unit axis, angle in [0, pi]) of a rotation matrix; axis is 0 for the identity.

    The angle uses atan2 of the skew and symmetric parts (accurate at 0 and pi).  Near pi
    the axis comes from the symmetric part (1 - cos) w w^T, signed by the skew part.
    """
    vee = 0.5 * np.array([rot[2, 1] - rot[1, 2], rot[0, 2] - rot[2, 0], rot[1, 0] - rot[0, 1]])
    sin_t = np.linalg.norm(vee)
    cos_t = 0.5 * (np.trace(rot) - 1.0)
    theta = float(np.arctan2(sin_t, cos_t))
    if cos_t >= 0.0:
        return (vee / sin_t, theta) if sin_t > 0.0 else (np.zeros(3), 0.0)
    outer = (0.5 * (rot + rot.T) - cos_t * np.eye(3)) / (1.0 - cos_t)
    k = int(np.argmax(np.diag(outer)))
    axis = outer[:, k] / np.sqrt(outer[k, k])
    return (-axis if axis @ vee < 0.0 else axis), theta


def pose_to_twist(rot: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, float]:
    """Return (xi6, theta), the SE(3) logarithm of the pose (R, p), so twist_pose inverts it.

    omega is a unit vector and theta in [0, pi] (rad) when R != I, with nu = V(theta)^-1 p;
    for R = I it is the pure translation omega = 0, nu = p/|p|, theta = |p| (m); the
    identity pose gives all zeros.
    """
    omega, theta = _rotation_log(np.asarray(rot, dtype=float))
    p = np.asarray(p, dtype=float)
    if theta > 0.0:
        nu = np.linalg.solve(_translation_map(omega, theta), p)
        return np.concatenate([omega, nu]), theta
    dist = float(np.linalg.norm(p))
    nu = p / dist if dist > 0.0 else np.zeros(3)
    return np.concatenate([np.zeros(3), nu]), dist


def table_pose(row: Mapping[str, float], cols: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """Return (R, p) of a twist-encoded pose stored in row under cols (6 twist cols + TH)."""
    return twist_pose([row[c] for c in cols[:6]], row[cols[6]])


def joint_pose(row: Mapping[str, float], q: float) -> tuple[np.ndarray, np.ndarray]:
    """Return (R, p) = exp(S q): body i's frame in its joint frame at joint position q (rad or m)."""
    return twist_pose([row[c] for c in S_COLS], q)


def com_inertia(row: Mapping[str, float]) -> np.ndarray:
    """Return the symmetric 3x3 rotational inertia about the COM in the COM frame (kg m^2)."""
    ixx, iyy, izz, ixy, ixz, iyz = (row[c] for c in I_COLS)
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])


def _aligned_index(axis: np.ndarray) -> int | None:
    """Return k if axis is +e_k (k = 0, 1, 2), else None."""
    k = int(np.argmax(np.abs(axis)))
    others = np.delete(axis, k)
    return k if axis[k] > 0.0 and np.all(np.abs(others) < AXIS_TOL) else None


def pin_joint(screw: Sequence[float]) -> pin.JointModel:
    """Return the Pinocchio 1-DOF joint whose motion is exp(S q) for the unit screw S.

    S = (omega, nu), angular first.  Revolute: nu = 0; prismatic: omega = 0; helical:
    nu = h omega (pitch h in m/rad, axis through the joint-frame origin).  A screw whose
    axis does not pass through the joint-frame origin raises NotImplementedError.
    """
    s = np.asarray(screw, dtype=float)
    omega, nu = s[:3], s[3:]
    if not np.any(omega):
        if abs(np.linalg.norm(nu) - 1.0) > UNIT_TOL:
            raise ValueError(f"prismatic axis must be a unit vector, got {nu}")
        return pin.JointModelPrismaticUnaligned(nu)
    if abs(np.linalg.norm(omega) - 1.0) > UNIT_TOL:
        raise ValueError(f"revolute axis must be a unit vector, got {omega}")
    pitch = float(omega @ nu)
    if np.linalg.norm(nu - pitch * omega) > UNIT_TOL:
        raise NotImplementedError(f"screw axis off the joint-frame origin: {s}")
    if pitch != 0.0:
        return pin.JointModelHelicalUnaligned(omega, pitch)
    k = _aligned_index(omega)
    if k is None:
        return pin.JointModelRevoluteUnaligned(omega)
    return (pin.JointModelRX, pin.JointModelRY, pin.JointModelRZ)[k]()


def pin_inertia(row: Mapping[str, float]) -> pin.Inertia:
    """Return the body's spatial inertia in its body (joint) frame.

    Lever = COM position p_M (m) in the body frame; rotational inertia about the COM
    re-expressed in the body frame: R_M I_c R_M^T (kg m^2).
    """
    r_m, p_m = table_pose(row, M_COLS)
    return pin.Inertia(float(row["MASS"]), p_m, r_m @ com_inertia(row) @ r_m.T)


def pin_gravity(spat_ag: Sequence[float]) -> pin.Motion:
    """Return Pinocchio's gravity Motion (linear, angular) = -spat_ag (m/s^2, rad/s^2).

    spat_ag is (angular xyz, linear xyz), the spatial acceleration of the fixed base
    that emulates gravity, so gravity itself is its negative.
    """
    a = np.asarray(spat_ag, dtype=float)
    return pin.Motion(-a[3:6], -a[0:3])


def preorder(robot: Mapping[int, Mapping[str, float]]) -> list[int]:
    """Return the body indices in depth-first preorder (children visited in increasing index).

    Pinocchio's CRBA needs every subtree to occupy a contiguous range of joint indices;
    ``PARENT < i`` alone does not guarantee it (e.g. parents 0, 1, 0, 2: body 2's subtree
    {2, 4} is split by body 3), so the model is built in this order instead of table order.
    """
    children: dict[int, list[int]] = {i: [] for i in (0, *robot)}
    for i in sorted(robot):
        parent = int(robot[i]["PARENT"])
        if not 0 <= parent < i:
            raise ValueError(f"body {i}: PARENT {parent} must be in [0, {i})")
        children[parent].append(i)
    order: list[int] = []
    stack = children[0][::-1]
    while stack:
        i = stack.pop()
        order.append(i)
        stack.extend(children[i][::-1])
    return order


def joint_name(i: int) -> str:
    """Return the Pinocchio joint name of table body i."""
    return f"body{i}"


def table_bodies(model: pin.Model) -> list[int]:
    """Return the table body index of each Pinocchio joint 1..njoints-1 (read from its name)."""
    return [int(name.removeprefix("body")) for name in list(model.names)[1:]]


def pinocchio_model(robot: Mapping[int, Mapping[str, float]], spat_ag: Sequence[float]) -> pin.Model:
    """Return a Pinocchio model with one joint per table body, named ``body{i}``.

    Joints are added in :func:`preorder` (which equals table order when the table is
    already depth-first); use :func:`pin_dynamics` to get results in table order.
    Joint placement = exp(xi_F theta_F) relative to the parent body frame; body inertia
    from :func:`pin_inertia`; gravity from :func:`pin_gravity`.
    """
    model = pin.Model()
    pin_id = {0: 0}
    for i in preorder(robot):
        row = robot[i]
        r_f, p_f = table_pose(row, F_COLS)
        joint = pin_joint([row[c] for c in S_COLS])
        pin_id[i] = model.addJoint(pin_id[int(row["PARENT"])], joint, pin.SE3(r_f, p_f), joint_name(i))
        model.appendBodyToJoint(pin_id[i], pin_inertia(row), pin.SE3.Identity())
        assert model.joints[pin_id[i]].idx_q == model.joints[pin_id[i]].idx_v == pin_id[i] - 1
    model.gravity = pin_gravity(spat_ag)
    return model


def pin_dynamics(model: pin.Model, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return (M(q), b(q, v)) in table order, with M a + b = u and b = C v + g.

    q, v are in table order (entry i - 1 for body i).  Units per joint: revolute rad,
    rad/s, N m; prismatic m, m/s, N.  CRBA fills only the upper triangle; it is mirrored.
    """
    perm = np.array(table_bodies(model)) - 1  # perm[k]: table entry of Pinocchio index k
    q_pin, v_pin = np.asarray(q, dtype=float)[perm], np.asarray(v, dtype=float)[perm]
    data = model.createData()
    upper = np.triu(pin.crba(model, data, q_pin))
    bias_pin = pin.rnea(model, data, q_pin, v_pin, np.zeros(model.nv))
    mass, bias = np.empty((model.nv, model.nv)), np.empty(model.nv)
    mass[np.ix_(perm, perm)] = upper + np.triu(upper, 1).T
    bias[perm] = bias_pin
    return mass, bias


# ---------------------------------------------------------------- random robots


def random_unit(rng: np.random.Generator) -> np.ndarray:
    """Return a uniformly random unit 3-vector."""
    w = rng.normal(size=3)
    return w / np.linalg.norm(w)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """Return a rotation about a random unit axis by a random angle in [0.1, pi) rad."""
    rot, _ = twist_pose(np.concatenate([random_unit(rng), np.zeros(3)]), rng.uniform(0.1, np.pi))
    return rot


def random_axis(rng: np.random.Generator) -> np.ndarray:
    """Return a random unit joint axis; about 30 % are a signed coordinate axis."""
    if rng.uniform() < 0.3:
        axis = np.zeros(3)
        axis[rng.integers(3)] = rng.choice([-1.0, 1.0])
        return axis
    return random_unit(rng)


def random_screw(rng: np.random.Generator, kind: str) -> np.ndarray:
    """Return a unit screw (omega, nu) for kind 'revolute', 'prismatic' or 'helical'."""
    axis = random_axis(rng)
    if kind == "revolute":
        return np.concatenate([axis, np.zeros(3)])
    if kind == "prismatic":
        return np.concatenate([np.zeros(3), axis])
    if kind == "helical":
        return np.concatenate([axis, rng.uniform(-0.2, 0.2) * axis])
    raise ValueError(f"unknown joint kind {kind!r}")


def random_com_inertia(rng: np.random.Generator, mass: float) -> np.ndarray:
    """Return a random positive-definite COM inertia (kg m^2) satisfying the triangle inequality.

    Principal moments (b+c, a+c, a+b) come from positive second moments a, b, c of a
    mass distribution (m^2 * kg), then are rotated by a random rotation.
    """
    a, b, c = mass * rng.uniform(0.005, 0.05, size=3)
    rot = random_rotation(rng)
    return rot @ np.diag([b + c, a + c, a + b]) @ rot.T


def random_parents(rng: np.random.Generator, n_bodies: int) -> list[int]:
    """Return parents[i-1] < i for i = 1..n with a branch (shared parent) and a chain (depth >= 3 if n >= 4)."""
    if n_bodies < 3:
        raise ValueError("a branching tree needs at least 3 bodies")
    min_depth = 3 if n_bodies >= 4 else 2
    while True:
        parents = [int(rng.integers(i)) for i in range(1, n_bodies + 1)]
        depth = [0]
        for par in parents:
            depth.append(depth[par] + 1)
        branched = len(set(parents)) < n_bodies
        if branched and max(depth) >= min_depth:
            return parents


def _twist_cols(cols: Sequence[str], rot: np.ndarray, p: np.ndarray) -> dict[str, float]:
    """Return the 7 twist-encoding columns cols of the pose (R, p)."""
    xi, theta = pose_to_twist(rot, p)
    return dict(zip(cols, [*map(float, xi), float(theta)]))


def random_body(rng: np.random.Generator, parent: int, kind: str) -> dict[str, float]:
    """Return one random table row: general fixed pose F, rotated COM frame, full inertia."""
    mass = float(rng.uniform(0.5, 3.0))
    inertia = random_com_inertia(rng, mass)
    row: dict[str, float] = {"PARENT": parent, "Q_LB": -np.inf, "Q_UB": np.inf, "MASS": mass}
    row |= dict(zip(S_COLS, map(float, random_screw(rng, kind))))
    row |= _twist_cols(F_COLS, random_rotation(rng), rng.normal(scale=0.3, size=3))
    row |= _twist_cols(M_COLS, random_rotation(rng), rng.normal(scale=0.1, size=3))
    row |= dict(zip(I_COLS, map(float, inertia[[0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]])))
    return {c: row[c] for c in ROBOT_COLS}


def random_robot(
    rng: np.random.Generator, n_bodies: int = 8, kinds: Sequence[str] = ("revolute", "prismatic")
) -> Robot:
    """Return a random branching kinematic tree of n_bodies bodies (joint kinds drawn from kinds).

    The first len(kinds) bodies use each kind once (when n_bodies allows) so every kind
    appears; the rest are drawn uniformly.
    """
    parents = random_parents(rng, n_bodies)
    drawn = list(kinds)[:n_bodies] + list(rng.choice(kinds, size=max(0, n_bodies - len(kinds))))
    return {i: random_body(rng, parents[i - 1], str(drawn[i - 1])) for i in range(1, n_bodies + 1)}


# ---------------------------------------------------------------- demo robots


def table_row(**values: float) -> dict[str, float]:
    """Return a table row with the given columns set and every other column 0 (limits +-inf)."""
    row = {c: 0.0 for c in ROBOT_COLS} | {"PARENT": 0, "Q_LB": -np.inf, "Q_UB": np.inf}
    unknown = set(values) - set(ROBOT_COLS)
    if unknown:
        raise KeyError(f"unknown robot columns {sorted(unknown)}")
    return row | values


GRAVITY_MINUS_Y = (0.0, 0.0, 0.0, 0.0, 9.81, 0.0)

ACROBOT: Robot = {
    1: table_row(S_RZ=1.0, MASS=1.0, M_PY=-1.0, M_TH=0.5),
    2: table_row(PARENT=1, S_RZ=1.0, F_PY=-1.0, F_TH=0.5, MASS=1.0, M_PY=-1.0, M_TH=0.5),
}
CART_POLE: Robot = {
    1: table_row(S_PX=1.0, MASS=2.0),
    2: table_row(PARENT=1, S_RZ=1.0, MASS=0.5, M_PY=-1.0, M_TH=0.5),
}
MOVING_BLOCK: Robot = {1: table_row(S_PX=1.0, MASS=1.0)}

DEMO_ROBOTS: dict[str, tuple[Robot, tuple[float, ...]]] = {
    "acrobot": (ACROBOT, GRAVITY_MINUS_Y),
    "cart_pole": (CART_POLE, GRAVITY_MINUS_Y),
    "moving_block": (MOVING_BLOCK, (0.0,) * 6),
}
