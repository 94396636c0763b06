"""Self-checks of the Pinocchio oracle (tests/oracle.py); they do not need pyamplify.

Pinocchio's Motion/twist vectors are ordered (linear, angular); Amplify's are
(angular, linear).  Every conversion below goes through named parts, never raw slices
of a Pinocchio vector.
"""
from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation

import oracle

G = 9.81  # m/s^2, gravity magnitude of the demo robots (along -y)
SEEDS = range(6)


def random_twist(rng: np.random.Generator, kind: str) -> tuple[np.ndarray, float]:
    """Return a random unit twist (angular first) and magnitude: 'rotation', 'translation' or 'general'."""
    nu = oracle.random_unit(rng) if kind == "translation" else rng.normal(size=3)
    omega = np.zeros(3) if kind == "translation" else oracle.random_unit(rng)
    return np.concatenate([omega, np.zeros(3) if kind == "rotation" else nu]), rng.uniform(-4.0, 4.0)


def exp6_pose(xi6: np.ndarray, theta: float) -> tuple[np.ndarray, np.ndarray]:
    """Return (R, p) = pin.exp6 of the twist xi6 * theta (xi6 angular first)."""
    placement = pin.exp6(pin.Motion(theta * xi6[3:], theta * xi6[:3]))
    return placement.rotation, placement.translation


# ---------------------------------------------------------------- twist encoding


@pytest.mark.parametrize("kind", ["rotation", "translation", "general"])
def test_twist_pose_matches_pinocchio_exp6_and_scipy(kind: str) -> None:
    rng = np.random.default_rng(1)
    for _ in range(50):
        xi, theta = random_twist(rng, kind)
        rot, p = oracle.twist_pose(xi, theta)
        rot_pin, p_pin = exp6_pose(xi, theta)
        np.testing.assert_allclose(rot, rot_pin, atol=1e-13)
        np.testing.assert_allclose(p, p_pin, atol=1e-12)
        np.testing.assert_allclose(rot, Rotation.from_rotvec(theta * xi[:3]).as_matrix(), atol=1e-13)


def test_twist_pose_documented_examples() -> None:
    rot, p = oracle.twist_pose([0, 0, 0, 0, -1, 0], 0.5)
    np.testing.assert_array_equal(rot, np.eye(3))
    np.testing.assert_allclose(p, [0.0, -0.5, 0.0], atol=0)
    rot, p = oracle.twist_pose(np.zeros(6), 0.0)
    np.testing.assert_array_equal(rot, np.eye(3))
    np.testing.assert_array_equal(p, np.zeros(3))
    rot, p = oracle.twist_pose([0, 0, 1, 0, 0, 0], np.pi / 2)  # +90 deg about z: x -> y
    np.testing.assert_allclose(rot @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    with pytest.raises(ValueError):
        oracle.twist_pose([0, 0, 2, 0, 0, 0], 1.0)


def round_trip_angles() -> list[float]:
    """Angles (rad) for the log/exp round trip: tiny, generic, and approaching pi."""
    return [1e-9, 1e-4, 0.3, 1.5, 3.0, np.pi - 1e-4, np.pi - 1e-8, np.pi]


@pytest.mark.parametrize("angle", round_trip_angles())
def test_pose_to_twist_round_trip(angle: float) -> None:
    rng = np.random.default_rng(2)
    for _ in range(30):
        rot, _ = oracle.twist_pose(np.concatenate([oracle.random_unit(rng), np.zeros(3)]), angle)
        p = rng.normal(size=3)
        xi, theta = oracle.pose_to_twist(rot, p)
        assert 0.0 <= theta <= np.pi and abs(np.linalg.norm(xi[:3]) - 1.0) < 1e-12
        rot2, p2 = oracle.twist_pose(xi, theta)
        np.testing.assert_allclose(rot2, rot, atol=1e-12)
        np.testing.assert_allclose(p2, p, atol=1e-12)


def test_pose_to_twist_matches_pinocchio_log6() -> None:
    rng = np.random.default_rng(3)
    for _ in range(50):
        rot, p = oracle.random_rotation(rng), rng.normal(size=3)
        xi, theta = oracle.pose_to_twist(rot, p)
        log = pin.log6(pin.SE3(rot, p))
        np.testing.assert_allclose(theta * xi[:3], log.angular, atol=1e-12)
        np.testing.assert_allclose(theta * xi[3:], log.linear, atol=1e-12)


def test_pose_to_twist_pure_translation_and_identity() -> None:
    xi, theta = oracle.pose_to_twist(np.eye(3), np.array([0.0, 3.0, -4.0]))
    np.testing.assert_allclose(xi, [0, 0, 0, 0, 0.6, -0.8], atol=1e-15)
    assert theta == pytest.approx(5.0, abs=1e-15)
    xi, theta = oracle.pose_to_twist(np.eye(3), np.zeros(3))
    np.testing.assert_array_equal(xi, np.zeros(6))
    assert theta == 0.0


# ---------------------------------------------------------------- random robots


def depth(robot: oracle.Robot, i: int) -> int:
    """Return the number of joints between the world and body i."""
    return 0 if i == 0 else 1 + depth(robot, int(robot[i]["PARENT"]))


@pytest.mark.parametrize("seed", SEEDS)
def test_random_robot_is_a_valid_branching_tree(seed: int) -> None:
    robot = oracle.random_robot(np.random.default_rng(seed))
    assert sorted(robot) == list(range(1, 9))
    parents = [int(robot[i]["PARENT"]) for i in robot]
    assert all(0 <= par < i for i, par in zip(robot, parents))
    assert len(set(parents)) < len(parents), "some bodies must share a parent"
    assert max(depth(robot, i) for i in robot) >= 3, "there must be a chain"
    assert all(list(row) == list(oracle.ROBOT_COLS) for row in robot.values())
    assert all(row["Q_LB"] == -np.inf and row["Q_UB"] == np.inf for row in robot.values())


@pytest.mark.parametrize("seed", SEEDS)
def test_random_robot_joints_poses_and_inertias(seed: int) -> None:
    robot = oracle.random_robot(np.random.default_rng(seed))
    kinds = set()
    for row in robot.values():
        screw = np.array([row[c] for c in oracle.S_COLS])
        omega, nu = screw[:3], screw[3:]
        assert (not np.any(omega) and np.isclose(np.linalg.norm(nu), 1)) or (
            np.isclose(np.linalg.norm(omega), 1) and not np.any(nu)
        )
        kinds.add("prismatic" if not np.any(omega) else "revolute")
        for cols in (oracle.F_COLS, oracle.M_COLS):
            assert row[cols[6]] > 0.05 and np.isclose(np.linalg.norm([row[c] for c in cols[:3]]), 1)
        assert 0.5 <= row["MASS"] <= 3.0
        moments = np.linalg.eigvalsh(oracle.com_inertia(row))
        assert moments[0] > 0 and moments[0] + moments[1] > moments[2]
    assert kinds == {"revolute", "prismatic"}


def test_random_robots_include_axis_aligned_and_general_axes() -> None:
    axes = [
        np.array([row[c] for c in oracle.S_COLS])
        for seed in SEEDS
        for row in oracle.random_robot(np.random.default_rng(seed)).values()
    ]
    aligned = [np.sum(np.abs(axis) == 1.0) == 1 for axis in axes]
    assert any(aligned) and not all(aligned)


# ---------------------------------------------------------------- Pinocchio model


def test_pin_joint_kinds() -> None:
    assert isinstance(oracle.pin_joint([0, 0, 1, 0, 0, 0]), pin.JointModelRZ)
    assert isinstance(oracle.pin_joint([1, 0, 0, 0, 0, 0]), pin.JointModelRX)
    assert isinstance(oracle.pin_joint([0, 0, -1, 0, 0, 0]), pin.JointModelRevoluteUnaligned)
    assert isinstance(oracle.pin_joint([0, 0, 0, 1, 0, 0]), pin.JointModelPrismaticUnaligned)
    assert isinstance(oracle.pin_joint([0, 0, 1, 0, 0, 0.1]), pin.JointModelHelicalUnaligned)
    with pytest.raises(NotImplementedError):
        oracle.pin_joint([0, 0, 1, 0, 1, 0])  # revolute about an axis off the origin


def world_poses(robot: oracle.Robot, q: np.ndarray) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Return body frame poses (R, p) in the world, composed directly from the table."""
    poses = {0: (np.eye(3), np.zeros(3))}
    for i in sorted(robot):
        r_par, p_par = poses[int(robot[i]["PARENT"])]
        r_f, p_f = oracle.table_pose(robot[i], oracle.F_COLS)
        r_q, p_q = oracle.joint_pose(robot[i], q[i - 1])
        r_joint, p_joint = r_par @ r_f, r_par @ p_f + p_par
        poses[i] = (r_joint @ r_q, r_joint @ p_q + p_joint)
    return poses


def ancestors(robot: oracle.Robot, i: int) -> list[int]:
    """Return body i and its ancestors (excluding the world)."""
    return [] if i == 0 else [i, *ancestors(robot, int(robot[i]["PARENT"]))]


def com_jacobians(robot: oracle.Robot, q: np.ndarray) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """Return, per body, (J_p, J_w): world COM-velocity and angular-velocity Jacobians (3 x nq).

    Joint j's world twist is (R_j w_j, p_j x R_j w_j + R_j n_j), its screw S_j = (w_j, n_j)
    being the same in the joint and body frames; a point c moves at w x c + v.
    """
    poses = world_poses(robot, q)
    result = {}
    for i in robot:
        r_i, p_i = poses[i]
        com = r_i @ oracle.table_pose(robot[i], oracle.M_COLS)[1] + p_i
        j_p, j_w = np.zeros((3, len(robot))), np.zeros((3, len(robot)))
        for j in ancestors(robot, i):
            r_j, p_j = poses[j]
            screw = np.array([robot[j][c] for c in oracle.S_COLS])
            w, v = r_j @ screw[:3], np.cross(p_j, r_j @ screw[:3]) + r_j @ screw[3:]
            j_p[:, j - 1], j_w[:, j - 1] = np.cross(w, com) + v, w
        result[i] = (j_p, j_w)
    return result


def table_mass_matrix(robot: oracle.Robot, q: np.ndarray) -> np.ndarray:
    """Return M(q) = sum_i m_i J_p^T J_p + J_w^T (R_c I_c R_c^T) J_w from the table alone."""
    poses, jacobians = world_poses(robot, q), com_jacobians(robot, q)
    mass = np.zeros((len(robot), len(robot)))
    for i, (j_p, j_w) in jacobians.items():
        r_m, _ = oracle.table_pose(robot[i], oracle.M_COLS)
        r_c = poses[i][0] @ r_m
        mass += robot[i]["MASS"] * j_p.T @ j_p + j_w.T @ r_c @ oracle.com_inertia(robot[i]) @ r_c.T @ j_w
    return mass


def table_gravity(robot: oracle.Robot, q: np.ndarray, spat_ag: np.ndarray) -> np.ndarray:
    """Return g(q) = sum_i m_i J_p^T a_lin: the bias at v = 0 when the base accelerates by spat_ag."""
    return sum(robot[i]["MASS"] * j_p.T @ spat_ag[3:] for i, (j_p, _) in com_jacobians(robot, q).items())


def table_coriolis(robot: oracle.Robot, q: np.ndarray, v: np.ndarray, step: float = 1e-6) -> np.ndarray:
    """Return C(q, v) v from Christoffel symbols of table_mass_matrix (central differences)."""
    n = len(q)
    d_mass = np.array([(table_mass_matrix(robot, q + step * e) - table_mass_matrix(robot, q - step * e)) / (2 * step)
                       for e in np.eye(n)])  # d_mass[k] = dM/dq_k
    return np.einsum("kij,j,k->i", d_mass, v, v) - 0.5 * np.einsum("ijk,j,k->i", d_mass, v, v)


def random_cases(seed: int, kinds: tuple[str, ...]) -> tuple[oracle.Robot, np.ndarray, np.ndarray]:
    """Return a random 7-body robot and a random state (q, v)."""
    rng = np.random.default_rng(100 + seed)
    robot = oracle.random_robot(rng, 7, kinds)
    return robot, rng.uniform(-np.pi, np.pi, 7), rng.normal(size=7)


KINDS = [("revolute", "prismatic"), ("revolute", "prismatic", "helical")]


@pytest.mark.parametrize("kinds", KINDS)
@pytest.mark.parametrize("seed", range(3))
def test_pinocchio_kinematics_match_table(seed: int, kinds: tuple[str, ...]) -> None:
    robot, q, _ = random_cases(seed, kinds)
    model = oracle.pinocchio_model(robot, oracle.GRAVITY_MINUS_Y)
    data = model.createData()
    pin.forwardKinematics(model, data, q[np.array(oracle.table_bodies(model)) - 1])
    poses = world_poses(robot, q)
    for i in robot:
        rot, p = poses[i]
        placement = data.oMi[model.getJointId(oracle.joint_name(i))]
        np.testing.assert_allclose(placement.rotation, rot, atol=1e-12)
        np.testing.assert_allclose(placement.translation, p, atol=1e-12)


def test_preorder_makes_subtrees_contiguous() -> None:
    robot = {i: oracle.table_row(PARENT=par, S_RZ=1.0, MASS=1.0) for i, par in zip(range(1, 5), [0, 1, 0, 2])}
    assert oracle.preorder(robot) == [1, 2, 4, 3]
    model = oracle.pinocchio_model(robot, np.zeros(6))
    assert oracle.table_bodies(model) == [1, 2, 4, 3]
    assert [model.parents[model.getJointId(oracle.joint_name(i))] for i in (1, 2, 3, 4)] == [0, 1, 0, 2]


def test_random_robots_exercise_non_depth_first_tables() -> None:
    orders = [oracle.preorder(random_cases(seed, KINDS[0])[0]) for seed in range(3)]
    assert any(order != sorted(order) for order in orders)


@pytest.mark.parametrize("kinds", KINDS)
@pytest.mark.parametrize("seed", range(3))
def test_pinocchio_mass_and_gravity_match_table(seed: int, kinds: tuple[str, ...]) -> None:
    robot, q, _ = random_cases(seed, kinds)
    spat_ag = np.array([0.0, 0.0, 0.0, 1.0, -2.0, 9.81])
    mass, bias = oracle.pin_dynamics(oracle.pinocchio_model(robot, spat_ag), q, np.zeros(len(q)))
    np.testing.assert_array_equal(mass, mass.T)
    assert np.linalg.eigvalsh(mass)[0] > 0
    np.testing.assert_allclose(mass, table_mass_matrix(robot, q), rtol=0, atol=1e-12)
    np.testing.assert_allclose(bias, table_gravity(robot, q, spat_ag), rtol=0, atol=1e-11)


@pytest.mark.parametrize("seed", range(3))
def test_pinocchio_coriolis_matches_christoffel(seed: int) -> None:
    robot, q, v = random_cases(seed, ("revolute", "prismatic"))
    model = oracle.pinocchio_model(robot, np.zeros(6))
    _, bias = oracle.pin_dynamics(model, q, v)
    np.testing.assert_allclose(bias, table_coriolis(robot, q, v), rtol=0, atol=1e-7)


# ---------------------------------------------------------------- demo robots vs closed form


def acrobot_closed_form(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return (M, b) of the acrobot: point masses 1 kg at the ends of two 0.5 m links.

    Angles from the downward vertical (q = 0 hangs along -y), q2 relative to link 1;
    gravity 9.81 m/s^2 along -y.  Positions x1 = l1 (s1, -c1), x2 = l1 (s1, -c1) + lc2 (s12, -c12);
    M from the kinetic energy, C v from its Christoffel symbols, g = dV/dq with
    V = -g (m1 lc1 c1 + m2 (l1 c1 + lc2 c12)).
    """
    m1 = m2 = 1.0
    l1 = lc1 = lc2 = 0.5
    s1, s2, c2, s12 = np.sin(q[0]), np.sin(q[1]), np.cos(q[1]), np.sin(q[0] + q[1])
    m11 = m1 * lc1**2 + m2 * (l1**2 + lc2**2 + 2 * l1 * lc2 * c2)
    m12 = m2 * (lc2**2 + l1 * lc2 * c2)
    h = m2 * l1 * lc2 * s2
    coriolis = np.array([-h * (2 * v[0] * v[1] + v[1] ** 2), h * v[0] ** 2])
    gravity = G * np.array([m1 * lc1 * s1 + m2 * (l1 * s1 + lc2 * s12), m2 * lc2 * s12])
    return np.array([[m11, m12], [m12, m2 * lc2**2]]), coriolis + gravity


def cart_pole_closed_form(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return (M, b) of the cart-pole: 2 kg cart on x (m), 0.5 kg point mass 0.5 m down the pole (rad)."""
    m_cart, m_pole, lc = 2.0, 0.5, 0.5
    s, c = np.sin(q[1]), np.cos(q[1])
    mass = np.array([[m_cart + m_pole, m_pole * lc * c], [m_pole * lc * c, m_pole * lc**2]])
    return mass, np.array([-m_pole * lc * s * v[1] ** 2, m_pole * G * lc * s])


def moving_block_closed_form(q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Return (M, b) of the 1 kg block sliding on x without gravity."""
    return np.eye(1), np.zeros(1)


CLOSED_FORMS = {
    "acrobot": acrobot_closed_form,
    "cart_pole": cart_pole_closed_form,
    "moving_block": moving_block_closed_form,
}


@pytest.mark.parametrize("name", sorted(oracle.DEMO_ROBOTS))
def test_demo_robot_matches_closed_form(name: str) -> None:
    robot, spat_ag = oracle.DEMO_ROBOTS[name]
    model = oracle.pinocchio_model(robot, spat_ag)
    rng = np.random.default_rng(4)
    states = [(np.zeros(len(robot)), np.zeros(len(robot)))]
    states += [(rng.uniform(-np.pi, np.pi, len(robot)), rng.normal(size=len(robot))) for _ in range(10)]
    for q, v in states:
        mass, bias = oracle.pin_dynamics(model, q, v)
        mass_ref, bias_ref = CLOSED_FORMS[name](q, v)
        np.testing.assert_allclose(mass, mass_ref, rtol=0, atol=1e-12)
        np.testing.assert_allclose(bias, bias_ref, rtol=0, atol=1e-12)


def test_acrobot_hangs_down_along_minus_y() -> None:
    robot, spat_ag = oracle.DEMO_ROBOTS["acrobot"]
    model = oracle.pinocchio_model(robot, spat_ag)
    np.testing.assert_allclose(model.gravity.linear, [0.0, -G, 0.0])
    data = model.createData()
    pin.forwardKinematics(model, data, np.zeros(2))
    np.testing.assert_allclose(data.oMi[2].translation, [0.0, -0.5, 0.0], atol=0)
    _, bias = oracle.pin_dynamics(model, np.array([0.1, 0.0]), np.zeros(2))
    assert bias[0] > 0, "gravity must pull a link rotated by +q back (restoring torque)"
