"""pyamplify.constraint_kinematics (paper Alg. 3) against Pinocchio frame kinematics.

Random branching trees (tests/oracle.py) carry random constraint frames, body-fixed
(F_O = BODY) or world-aligned (F_O = 0). Each frame gets six rows with unit R vectors,
so J, phi and y hold every component. References:
    J    getFrameJacobian, LOCAL for {k} and LOCAL_WORLD_ALIGNED for {k-bar}
    phi  getFrameAcceleration (LOCAL, spatial) and getFrameClassicalAcceleration
         (LOCAL_WORLD_ALIGNED) at a = 0, i.e. J-dot v; also frameJacobianTimeVariation
    y    the frame placement: origin in the world, Euler angles of its rotation
Pinocchio orders spatial vectors (linear, angular); pyamplify (angular, linear).
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

import oracle
from test_dynamics_pinocchio import to_pyomo_data

import pyamplify

RTOL = 1e-9
SEEDS = range(6)
N_BODIES = 7
N_FRAMES = 4
UNIT_ROWS = ("R_RX", "R_RY", "R_RZ", "R_PX", "R_PY", "R_PZ")


def random_frames(rng: np.random.Generator, n_bodies: int) -> list[dict]:
    """Random frames: the first on the world, the others on random bodies; pose, flag."""
    frames = []
    for n in range(N_FRAMES):
        body = 0 if n == 0 else int(rng.integers(1, n_bodies + 1))
        rot, p = oracle.random_rotation(rng), rng.normal(size=3)
        frames.append({"body": body, "R": rot, "p": p, "local": bool(n % 2) and body != 0})
    return frames


def constraint_table(frames: list[dict]) -> dict:
    """Six unit rows per frame in phase 1 (rows numbered frame by frame)."""
    table, e = {}, 0
    for n, fr in enumerate(frames):
        xi, theta = oracle.pose_to_twist(fr["R"], fr["p"])
        for c, col in enumerate(UNIT_ROWS):
            e += 1
            row = {name: 0.0 for name in ("R_RX", "R_RY", "R_RZ", "R_PX", "R_PY", "R_PZ")}
            row[col] = 1.0
            row |= {"PHASE": 1, "TYPE": "p", "ROW": 6 * n + c + 1, "BODY": fr["body"],
                    "F_O": fr["body"] if fr["local"] else 0, "F_TH": theta}
            row |= dict(zip(("F_RX", "F_RY", "F_RZ", "F_PX", "F_PY", "F_PZ"), xi))
            table.update({(e, k): v for k, v in row.items()})
    return {"nr": e, "constraint": table}


def pin_frames(model: pin.Model, frames: list[dict]) -> list[int]:
    ids = []
    for n, fr in enumerate(frames):
        joint = 0 if fr["body"] == 0 else model.getJointId(oracle.joint_name(fr["body"]))
        ids.append(model.addFrame(pin.Frame(f"f{n}", joint, 0, pin.SE3(fr["R"], fr["p"]),
                                            pin.FrameType.OP_FRAME)))
    return ids


def _ang_lin(x: np.ndarray) -> np.ndarray:
    return np.concatenate([x[3:], x[:3]])


def euler(rot: np.ndarray) -> np.ndarray:
    """Catalog A.3 angles of E = rot^T (world -> frame)."""
    E = rot.T
    return np.array([np.arctan2(-E[2, 1], E[2, 2]), np.arcsin(E[2, 0]),
                     np.arctan2(-E[1, 0], E[0, 0])])


def pin_reference(model, fids, frames, q, v) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stacked J (6 rows per frame), phi and y in pyamplify's ordering."""
    perm = np.array(oracle.table_bodies(model)) - 1
    qp, vp = q[perm], v[perm]
    data = model.createData()
    pin.forwardKinematics(model, data, qp, vp, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, qp)
    pin.computeJointJacobiansTimeVariation(model, data, qp, vp)
    pin.updateFramePlacements(model, data)
    J, phi, dJv, y = [], [], [], []
    for fid, fr in zip(fids, frames):
        ref = pin.LOCAL if fr["local"] else pin.LOCAL_WORLD_ALIGNED
        Jp = np.zeros((6, model.nv))
        Jp[:, perm] = pin.getFrameJacobian(model, data, fid, ref)
        dJ = np.zeros((6, model.nv))
        dJ[:, perm] = pin.getFrameJacobianTimeVariation(model, data, fid, ref)
        acc = (pin.getFrameAcceleration(model, data, fid, ref) if fr["local"]
               else pin.getFrameClassicalAcceleration(model, data, fid, ref))
        J.append(_ang_lin(Jp))
        phi.append(_ang_lin(acc.vector))
        dJv.append(_ang_lin(dJ @ v))
        placement = data.oMf[fid]
        y.append(np.concatenate([euler(placement.rotation), placement.translation]))
    return np.vstack(J), np.concatenate(phi), np.concatenate(dJv), np.concatenate(y)


def _case(seed: int):
    rng = np.random.default_rng(500 + seed)
    robot = oracle.random_robot(rng, N_BODIES)
    frames = random_frames(rng, N_BODIES)
    spat_ag = (0.0, 0.0, 0.0, 1.5, 9.81, -0.5)
    data = to_pyomo_data(robot, spat_ag) | constraint_table(frames)
    model = oracle.pinocchio_model(robot, spat_ag)
    fids = pin_frames(model, frames)
    q, v = rng.uniform(-np.pi, np.pi, N_BODIES), rng.normal(size=N_BODIES)
    return data, model, fids, frames, q, v


def _close(actual, expected, what: str) -> None:
    atol = RTOL * max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=RTOL, atol=atol, err_msg=what)


@pytest.mark.parametrize("seed", SEEDS)
def test_constraint_kinematics_match_pinocchio(seed: int) -> None:
    data, model, fids, frames, q, v = _case(seed)
    kin = pyamplify.constraint_kinematics(data, q, v)[1]
    J, phi, dJv, y = pin_reference(model, fids, frames, q, v)
    assert kin.rows == list(range(1, 6 * N_FRAMES + 1)) == kin.motion_rows
    _close(kin.J, J, "J")
    _close(kin.phi, phi, "phi vs frame acceleration")
    _close(kin.phi, dJv, "phi vs frameJacobianTimeVariation v")
    _close(kin.y, y, "y (Euler angles, origin)")


def test_world_frame_rows_are_constant() -> None:
    """A frame on the world (BODY 0) has no Jacobian entries and a constant output."""
    data, _, _, frames, q, v = _case(0)
    kin = pyamplify.constraint_kinematics(data, q, v)[1]
    assert not kin.J[:6].any() and not kin.phi[:6].any()
    _close(kin.y[3:6], frames[0]["p"], "world frame origin")


def test_jacobian_matches_finite_differences() -> None:
    """d y / dt = J v for world-aligned position rows (central differences, h = 1e-6)."""
    data, _, _, frames, q, v = _case(1)
    h = 1e-6
    plus = pyamplify.constraint_kinematics(data, q + h * v, v)[1].y
    minus = pyamplify.constraint_kinematics(data, q - h * v, v)[1].y
    kin = pyamplify.constraint_kinematics(data, q, v)[1]
    rows = [6 * n + c for n, fr in enumerate(frames) if not fr["local"] for c in (3, 4, 5)]
    np.testing.assert_allclose((plus - minus)[rows] / (2 * h), (kin.J @ v)[rows], atol=1e-7)
