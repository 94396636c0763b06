"""pyamplify.robot_from_urdf (issue #5) against Pinocchio's own URDF reader.

M(q) and b(q, v) of example-robot-data URDFs (fixed base, and floating bases against a
Pinocchio composite root joint), the fixed-joint merge against a hand-merged URDF, joint
limits as bounds on q, the CLI round trip, the arm_reach demo and every error path.
Tolerance as tests/test_dynamics_pinocchio.py: rtol 1e-9, atol 1e-9 * max(1, |M|, |b|).
Continuous joints are Pinocchio's unbounded revolutes, q_pin = (cos q, sin q).
"""
from __future__ import annotations

import json
import math
import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

import pyamplify
from pyamplify.core import amplify_model
from pyamplify.datafile import instantiate
from pyamplify.errors import DataError
from pyamplify.spatial import twist_pose
from pyamplify.urdf import example_robot, pose_twist, robot_from_urdf
from paths import pyomo_cli_objective  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
RTOL = 1e-9
N_STATES = 3
ROBOTS = {  # id: (URDF in example-robot-data, joints)
    "ur5": ("ur_description/urdf/ur5_robot.urdf", 6),
    "kinova": ("kinova_description/robots/kinova.urdf", 6),  # 3 continuous joints
    "solo12": ("solo_description/robots/solo12.urdf", 12),
    "anymal": ("anymal_b_simple_description/robots/anymal.urdf", 12),
    "simple_humanoid": ("simple_humanoid_description/urdf/simple_humanoid.urdf", 29),
    "icub": ("icub_description/robots/icub.urdf", 32),
}
COMPOSITE = {"planar": ("PX", "PZ", "RY"), "6dof": ("PX", "PY", "PZ", "RX", "RY", "RZ")}


# ---------------------------------------------------------------- Pinocchio oracle

def pin_model(path: Path, floating_base: str | None = None) -> pin.Model:
    """Pinocchio's model of the URDF; a floating base is a composite root joint."""
    if floating_base is None:
        return pin.buildModelFromUrdf(str(path))
    root = pin.JointModelComposite()
    for kind in COMPOSITE[floating_base]:
        root.addJoint(getattr(pin, f"JointModel{kind}")())
    return pin.buildModelFromUrdf(str(path), root)


def _our_indices(model: pin.Model, name: str, robot) -> list[int]:
    """Our q indices of Pinocchio joint ``name`` (the composite root: the chain in front)."""
    if name == "root_joint":
        return list(range(len(COMPOSITE[robot.floating_base])))
    return [robot.joint_names.index(name)]


def pin_dynamics(model: pin.Model, robot, q, v) -> tuple[np.ndarray, np.ndarray]:
    """Pinocchio's M and b = rnea(q, v, 0) in our joint order (matched by joint name)."""
    q_pin, v_pin, order = np.zeros(model.nq), np.zeros(model.nv), []
    for name in list(model.names)[1:]:
        joint = model.joints[model.getJointId(name)]
        ours = _our_indices(model, name, robot)
        if joint.nq == 2 * joint.nv:  # unbounded revolute: (cos, sin)
            q_pin[joint.idx_q:joint.idx_q + 2] = [math.cos(q[ours[0]]), math.sin(q[ours[0]])]
        else:
            q_pin[joint.idx_q:joint.idx_q + joint.nq] = q[ours]
        v_pin[joint.idx_v:joint.idx_v + joint.nv] = v[ours]
        order += ours
    data = model.createData()
    upper = np.triu(pin.crba(model, data, q_pin))
    bias = pin.rnea(model, data, q_pin, v_pin, np.zeros(model.nv))
    perm = np.array(order)
    mass, b = np.empty((model.nv, model.nv)), np.empty(model.nv)
    mass[np.ix_(perm, perm)] = upper + np.triu(upper, 1).T
    b[perm] = bias
    return mass, b


def states(nq: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    return [(rng.uniform(-np.pi, np.pi, nq), rng.normal(size=nq)) for _ in range(N_STATES)]


def assert_matches_pinocchio(robot, model: pin.Model, seed: int = 0) -> float:
    """Compare at random states; return the largest error relative to max(1, |M|, |b|)."""
    worst = 0.0
    for q, v in states(robot.nq, seed):
        mass_pin, bias_pin = pin_dynamics(model, robot, q, v)
        mass, bias = pyamplify.dynamics(robot, q, v)
        scale = max(1.0, np.linalg.norm(mass_pin), np.linalg.norm(bias_pin))
        np.testing.assert_allclose(mass, mass_pin, rtol=RTOL, atol=RTOL * scale)
        np.testing.assert_allclose(bias, bias_pin, rtol=RTOL, atol=RTOL * scale)
        worst = max(worst, np.abs(mass - mass_pin).max() / scale,
                    np.abs(bias - bias_pin).max() / scale)
    return worst


# ------------------------------------------------------------- example-robot-data

@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_dynamics_match_pinocchio(name):
    path, nq = ROBOTS[name]
    robot = robot_from_urdf(example_robot(path))
    model = pin_model(example_robot(path))
    assert robot.nq == nq == model.nv
    assert sorted(robot.joint_names) == sorted(list(model.names)[1:])
    assert assert_matches_pinocchio(robot, model) < RTOL


@pytest.mark.parametrize("floating_base", ["planar", "6dof"])
def test_floating_base_matches_composite_root_joint(floating_base):
    path = example_robot(ROBOTS["solo12"][0])
    robot = robot_from_urdf(path, floating_base=floating_base)
    k = len(COMPOSITE[floating_base])
    assert robot.nq == 12 + k
    assert robot.joint_names[:k] == [f"floating_base_{a.lower().replace('p', '')}"
                                     for a in COMPOSITE[floating_base]]
    assert [row["MASS"] for row in robot.rows[:k - 1]] == [0.0] * (k - 1)
    assert robot.link_names[k - 1] == "base_link" and robot.rows[k - 1]["MASS"] > 0
    assert robot.effort[:k] == [0.0] * k
    assert assert_matches_pinocchio(robot, pin_model(path, floating_base), seed=1) < RTOL


def test_names_order_and_welded_links():
    robot = robot_from_urdf(example_robot(ROBOTS["ur5"][0]))
    assert robot.joint_names == ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                 "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
    assert robot.link_names[-1] == "wrist_3_link"
    assert [row["PARENT"] for row in robot.rows] == [0, 1, 2, 3, 4, 5]
    assert robot.link_bodies["world"] == robot.link_bodies["base_link"] == 0
    assert robot.link_bodies["tool0"] == robot.link_bodies["ee_link"] == 6
    assert robot.effort == [150.0, 150.0, 150.0, 28.0, 28.0, 28.0]


def test_tree_is_numbered_depth_first():
    robot = robot_from_urdf(example_robot(ROBOTS["icub"][0]))
    parents = [row["PARENT"] for row in robot.rows]
    assert all(p < i for i, p in enumerate(parents, start=1))
    for i in range(1, robot.nq + 1):  # every subtree is a contiguous range i..j
        subtree = {i}
        for j, p in enumerate(parents, start=1):
            if p in subtree:
                subtree.add(j)
        assert sorted(subtree) == list(range(i, i + len(subtree)))


# ------------------------------------------------------------------- small URDFs

INERTIA = 'ixx="{0}" iyy="{1}" izz="{2}" ixy="{3}" ixz="{4}" iyz="{5}"'


def link(name: str, mass: float = 1.0, inertia=(0.01, 0.02, 0.03, 0, 0, 0),
         origin: str = 'xyz="0 0 0"') -> str:
    return (f'<link name="{name}"><inertial><origin {origin}/><mass value="{mass}"/>'
            f'<inertia {INERTIA.format(*inertia)}/></inertial></link>')


def joint(name: str, parent: str, child: str, kind: str = "revolute",
          origin: str = 'xyz="0 0 0"', axis: str = "0 0 1", extra: str = "",
          limit: str = 'lower="-1" upper="2" effort="10" velocity="1"') -> str:
    lim = f"<limit {limit}/>" if limit else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin {origin}/><axis xyz="{axis}"/>{lim}{extra}</joint>')


def write(tmp_path: Path, *elements: str, name: str = "robot.urdf") -> Path:
    path = tmp_path / name
    path.write_text(f'<robot name="r">{"".join(elements)}</robot>')
    return path


ARM = ('<link name="world"/>', link("a"), link("b"),
       joint("j1", "world", "a"), joint("j2", "a", "b", origin='xyz="0.3 0 0"'))


def test_fixed_child_equals_hand_merged_link(tmp_path):
    """Link a + fixed child c (offset, rotated, own COM) + revolute grandchild b, against
    a URDF with a and c merged by hand and b's joint origin composed by hand."""
    a_mass, a_com, a_inertia = 2.0, np.array([0.1, 0.0, 0.0]), np.diag([0.01, 0.02, 0.03])
    c_mass = 1.0  # inertia diag(0.004, 0.005, 0.006) in its own frame
    c_pos = np.array([0.0, 0.2, 0.0])  # c's frame: +0.2 y in a, rotated pi/2 about z
    c_inertia = np.array([[0.005, 0, 0], [0, 0.004, 0], [0, 0, 0.006]])  # rotated by hand
    com = (a_mass * a_com + c_mass * c_pos) / (a_mass + c_mass)
    merged = np.zeros((3, 3))
    for m, p, i in ((a_mass, a_com, a_inertia), (c_mass, c_pos, c_inertia)):
        d = p - com
        merged += i + m * (d @ d * np.eye(3) - np.outer(d, d))
    parts = write(tmp_path, '<link name="world"/>',
                  link("a", a_mass, (0.01, 0.02, 0.03, 0, 0, 0), 'xyz="0.1 0 0"'),
                  link("c", c_mass, (0.004, 0.005, 0.006, 0, 0, 0)), link("b"),
                  joint("j1", "world", "a", axis="0 1 0"),
                  joint("weld", "a", "c", "fixed", origin=f'xyz="0 0.2 0" rpy="0 0 {math.pi / 2}"'),
                  joint("j2", "c", "b", origin='xyz="0.3 0 0"', axis="1 0 0"), name="parts.urdf")
    hand = write(tmp_path, '<link name="world"/>',
                 link("a", a_mass + c_mass, merged[[0, 1, 2, 0, 0, 1], [0, 1, 2, 1, 2, 2]],
                      'xyz="{} {} 0"'.format(*com[:2])), link("b"),
                 joint("j1", "world", "a", axis="0 1 0"),
                 joint("j2", "a", "b", origin=f'xyz="0 0.5 0" rpy="0 0 {math.pi / 2}"',
                       axis="1 0 0"), name="hand.urdf")
    robot = robot_from_urdf(parts)
    assert robot.nq == 2 and robot.link_bodies["c"] == 1
    assert robot.rows[0]["MASS"] == a_mass + c_mass
    assert assert_matches_pinocchio(robot, pin_model(hand)) < RTOL
    assert assert_matches_pinocchio(robot, pin_model(parts)) < RTOL


def test_prismatic_and_continuous_joints_match_pinocchio(tmp_path):
    path = write(tmp_path, '<link name="world"/>', link("a"), link("b"), link("c"),
                 joint("slide", "world", "a", "prismatic", axis="0.6 0 0.8",
                       limit='lower="0" upper="0.5" effort="100" velocity="1"'),
                 joint("spin", "a", "b", "continuous", origin='xyz="0 0.1 0" rpy="0.3 -0.2 1"',
                       axis="1 1 0", limit=""),
                 joint("hinge", "a", "c", origin='xyz="0.2 0 0" rpy="3.1 0 0"', axis="0 -1 0"))
    robot = robot_from_urdf(path)
    assert robot.joint_names == ["slide", "spin", "hinge"]
    assert (robot.rows[0]["S_PX"], robot.rows[0]["S_PZ"]) == pytest.approx((0.6, 0.8), rel=1e-15)
    assert robot.effort == [100.0, math.inf, 10.0]
    assert assert_matches_pinocchio(robot, pin_model(path)) < RTOL


def test_joint_limits_are_bounds_on_q(tmp_path):
    path = write(tmp_path, '<link name="world"/>', link("a"), link("b"), link("c"),
                 joint("slide", "world", "a", "prismatic",
                       limit='lower="0" upper="0.5" effort="100" velocity="1"'),
                 joint("spin", "a", "b", "continuous", limit=""), joint("hinge", "b", "c"))
    grid = {"GRID_MAX": 1, "SUBPHASES": [1.1], "DAT_MODULES": ["D"], "DAT_GRID": {"D": [0, 1]},
            "subphases": {(1.1, "PHASE"): 1, (1.1, "BEG"): 0, (1.1, "END"): 1}}
    inst = instantiate(amplify_model(), robot_from_urdf(path).to_data() | grid)
    for k in (0, 1):
        assert [inst.q[j, k].bounds for j in (1, 2, 3)] == [(0, 0.5), (None, None), (-1, 2)]


@pytest.mark.parametrize("rotation", [(0, 0, 0), (1e-9, 0, 0), (0.3, -1.2, 2.0),
                                      (np.pi, 0, 0), (0, np.pi - 1e-9, 0), (2.0, 2.0, 2.0)])
def test_pose_twist_inverts_twist_pose(rotation):
    rpy = pin.rpy.rpyToMatrix(*rotation)
    p = np.array([0.3, -0.2, 0.7])
    xi, theta = pose_twist(rpy, p)
    rot, pos = twist_pose(xi, theta)
    np.testing.assert_allclose(rot, rpy, atol=1e-14)
    np.testing.assert_allclose(pos, p, atol=1e-13)
    assert 0 <= theta <= np.pi + 1e-15 or not np.any(xi[:3])


# -------------------------------------------------------------------------- CLI

def cli(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "pyamplify.cli", *args],
                          capture_output=True, text=True)


@pytest.mark.parametrize(("name", "floating"), [("ur5", None), ("solo12", "planar")])
def test_cli_round_trip_dat_and_json(tmp_path, name, floating):
    path = example_robot(ROBOTS[name][0])
    extra = ["--floating-base", floating] if floating else []
    for suffix in (".dat", ".json"):
        proc = cli("urdf", str(path), "-o", str(tmp_path / f"robot{suffix}"), *extra)
        assert proc.returncode == 0, proc.stderr
    robot = robot_from_urdf(path, floating_base=floating)
    for q, v in states(robot.nq, seed=2):
        m_dat, b_dat = pyamplify.dynamics(tmp_path / "robot.dat", q, v)
        m_json, b_json = pyamplify.dynamics(tmp_path / "robot.json", q, v)
        m_obj, b_obj = pyamplify.dynamics(robot, q, v)
        np.testing.assert_array_equal(m_dat, m_json)
        np.testing.assert_array_equal(b_dat, b_json)
        np.testing.assert_array_equal(m_dat, m_obj)
        np.testing.assert_array_equal(b_dat, b_obj)
    table = (tmp_path / "robot.dat").read_text().split("param robot")[1].split(";")[0]
    assert ("1.0e999" in table) == (floating is not None)  # only floating joints are unbounded
    assert json.loads((tmp_path / "robot.json").read_text(), parse_constant=float)["nq"] == robot.nq


def test_cli_errors_are_one_line(tmp_path):
    bad = write(tmp_path, '<link name="world"/>', link("a", mass=-1), joint("j1", "world", "a"))
    proc = cli("urdf", str(bad), "-o", str(tmp_path / "out.json"))
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
    assert "link a" in proc.stderr and "negative mass" in proc.stderr
    proc = cli("urdf", str(bad), "-o", str(tmp_path / "out.txt"))
    assert proc.returncode == 2 and "unknown output format '.txt'" in proc.stderr


def test_cli_prints_warnings(tmp_path):
    path = write(tmp_path, '<link name="world"/>', link("a"), '<link name="tip"/>',
                 joint("j1", "world", "a"), joint("j2", "a", "tip"))
    proc = cli("urdf", str(path), "-o", str(tmp_path / "out.dat"))
    assert proc.returncode == 0
    assert proc.stderr.startswith("pyamplify: warning: ") and "link tip" in proc.stderr


# ----------------------------------------------------------------------- errors

ERRORS = {  # id: (URDF elements, floating_base, words the message must contain)
    "mimic": ((*ARM[:4], joint("j2", "a", "b", extra='<mimic joint="j1"/>')), None,
              ["joint j2", "mimics joint j1"]),
    "closed loop": ((*ARM, joint("j3", "world", "b")), None,
                    ["joint j3", "link b is the child of joints j2 and j3", "closed"]),
    "cycle": (('<link name="a"/>', '<link name="b"/>', joint("j1", "a", "b"),
               joint("j2", "b", "a")), None, ["closed loop"]),
    "two roots": ((*ARM, link("stray")), None, ["2 root links", "stray"]),
    "unknown link": ((*ARM, joint("j3", "b", "ghost")), None, ["joint j3", "'ghost'"]),
    "duplicate": ((*ARM, link("a")), None, ["link names ['a'] are used twice"]),
    "floating joint": ((*ARM[:3], joint("j1", "world", "a", "floating", limit=""),
                        ARM[4]), None, ["joint j1", "'floating'", "floating_base='6dof'"]),
    "zero axis": ((*ARM[:4], joint("j2", "a", "b", axis="0 0 0")), None,
                  ["joint j2", "<axis> is zero"]),
    "no limit": ((*ARM[:4], joint("j2", "a", "b", limit="")), None,
                 ["joint j2", "<limit lower upper effort>"]),
    "bad limit": ((*ARM[:4], joint("j2", "a", "b", limit='lower="1" upper="0" effort="1"')),
                  None, ["joint j2", "lower 1.0 > upper 0.0"]),
    "negative mass": ((ARM[0], link("a", mass=-2), *ARM[2:]), None,
                      ["link a", "negative mass"]),
    "not PSD": ((ARM[0], link("a", inertia=(0.1, 0.1, 0.1, 0.2, 0, 0)), *ARM[2:]), None,
                ["link a", "not positive semi-definite"]),
    "triangle": ((ARM[0], link("a", inertia=(0.01, 0.01, 0.05, 0, 0, 0)), *ARM[2:]), None,
                 ["link a", "triangle inequality"]),
    "incomplete inertia": ((ARM[0], '<link name="a"><inertial><mass value="1"/>'
                            '<inertia ixx="0.1" iyy="0.1"/></inertial></link>', *ARM[2:]),
                           None, ["link a", "lacks inertia izz, inertia ixy"]),
    "no mass": ((ARM[0], '<link name="a"><inertial><inertia ixx="1" iyy="1" izz="1" '
                 'ixy="0" ixz="0" iyz="0"/></inertial></link>', *ARM[2:]), None,
                ["link a", "lacks mass value"]),
    "floating base kind": (ARM, "spherical", ["floating_base", "'spherical'"]),
    "floating name taken": ((*ARM[:4], joint("floating_base_x", "a", "b")), "planar",
                            ["joint floating_base_x", "is taken"]),
    "not xml": (("<oops",), None, ["cannot read the URDF"]),
}


@pytest.mark.parametrize("case", sorted(ERRORS))
def test_bad_urdf_raises_data_error(tmp_path, case):
    elements, floating, words = ERRORS[case]
    path = write(tmp_path, *elements, name="bad.urdf")
    with pytest.raises(DataError) as err:
        robot_from_urdf(path, floating_base=floating)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and "(fix: " in message
    for word in words:
        assert word in message


def test_real_mimic_joints_are_rejected():
    with pytest.raises(DataError, match=r"joint gripper_\w+: mimics joint gripper_\w+"):
        robot_from_urdf(example_robot("talos_data/robots/talos_reduced.urdf"))


def test_no_such_file(tmp_path):
    with pytest.raises(DataError, match="no such URDF file"):
        robot_from_urdf(tmp_path / "missing.urdf")


def test_world_welded_links_are_not_checked(tmp_path):
    """The root's (non-physical) inertia does not matter when it is welded to the world."""
    path = write(tmp_path, link("world", mass=-1), *ARM[1:])
    assert robot_from_urdf(path).nq == 2
    with pytest.raises(DataError, match="link world: negative mass"):
        robot_from_urdf(path, floating_base="planar")


def test_massless_leaf_warns(tmp_path):
    path = write(tmp_path, *ARM, '<link name="tip"/>', joint("j3", "b", "tip"))
    with pytest.warns(UserWarning, match=r"link tip \(joint j3\) is a leaf without mass"):
        robot_from_urdf(path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        robot_from_urdf(write(tmp_path, *ARM, '<link name="tip"/>',
                              joint("j3", "b", "tip", "fixed"), name="welded.urdf"))


# ---------------------------------------------------------------------- arm_reach

ARM_REACH_OBJECTIVE = 1074.4070398527615  # measured: Ipopt 3.14.19, default options, 33 it


def test_arm_reach_data_is_regenerated_identically(tmp_path):
    sys.path.insert(0, str(ROOT / "data"))
    try:
        import arm_reach_data
    finally:
        sys.path.pop(0)
    for path in arm_reach_data.main(tmp_path):
        assert path.read_text() == (ROOT / "data" / path.name).read_text()


def test_arm_reach_solves_within_limits():
    r = pyamplify.solve("arm_reach")
    assert r.status == "optimal"
    assert r.objective == pytest.approx(ARM_REACH_OBJECTIVE, rel=1e-6)
    assert (r.n_vars, r.n_eq, r.n_ineq) == (960, 726, 0)
    assert r.max_violation < 1e-8
    inst = r.instance
    q_final = [inst.q_final[j] for j in inst.Q]
    q, v = r.trajectory["q"], r.trajectory["v"]
    np.testing.assert_allclose(q[:, 0], 0, atol=1e-9)
    np.testing.assert_allclose(v[:, 0], 0, atol=1e-9)
    np.testing.assert_allclose(q[:, -1], q_final, atol=1e-8)
    np.testing.assert_allclose(v[:, -1], 0, atol=1e-8)
    urdf = robot_from_urdf(example_robot("ur_description/urdf/ur5_robot.urdf"))
    for j in inst.Q:
        lo, hi = urdf.rows[j - 1]["Q_LB"], urdf.rows[j - 1]["Q_UB"]
        u_max = urdf.effort[j - 1]
        assert inst.q[j, 0].bounds == (lo, hi) and inst.u_max[j] == u_max
        for k in inst.GRID0:  # Ipopt may relax a bound by 1e-8 (bound_relax_factor)
            assert lo - 1e-7 <= inst.q[j, k].value <= hi + 1e-7
            assert abs(inst.u[j, k].value) <= u_max + 1e-7
    assert max(inst.q[3, k].value for k in inst.GRID0) == pytest.approx(math.pi, abs=1e-6)


@pytest.mark.slow
def test_arm_reach_pyomo_cli_route(tmp_path):
    objective = pyomo_cli_objective(tmp_path, "arm_reach", "UTOT", "--solver=ipopt")
    assert objective == pytest.approx(ARM_REACH_OBJECTIVE, rel=1e-6)


# ------------------------------------------------------------- frame Jacobians (issue #4)

def _pin_state(model: pin.Model, robot, q, v):
    """Pinocchio's (q, v) and, per our joint index, its column in Pinocchio's velocity."""
    q_pin, v_pin, col = np.zeros(model.nq), np.zeros(model.nv), {}
    for name in list(model.names)[1:]:
        joint = model.joints[model.getJointId(name)]
        ours = _our_indices(model, name, robot)
        if joint.nq == 2 * joint.nv:
            q_pin[joint.idx_q:joint.idx_q + 2] = [math.cos(q[ours[0]]), math.sin(q[ours[0]])]
        else:
            q_pin[joint.idx_q:joint.idx_q + joint.nq] = q[ours]
        v_pin[joint.idx_v:joint.idx_v + joint.nv] = v[ours]
        col.update({j: joint.idx_v + n for n, j in enumerate(ours)})
    return q_pin, v_pin, np.array([col[j] for j in range(robot.nq)])


@pytest.mark.parametrize("name", ["ur5", "kinova", "solo12"])
def test_frame_kinematics_match_pinocchio(name):
    """J, J-dot q-dot and y of frames on URDF links equal Pinocchio's (1e-9 relative)."""
    from test_tja_pinocchio import _ang_lin, constraint_table, euler

    robot = robot_from_urdf(example_robot(ROBOTS[name][0]))
    model = pin_model(example_robot(ROBOTS[name][0]))
    rng = np.random.default_rng(11)
    bodies = [robot.nq, robot.nq // 2]
    frames = [{"body": b, "R": pin.rpy.rpyToMatrix(*rng.uniform(-1, 1, 3)), "p": rng.normal(size=3),
               "local": bool(n % 2)} for n, b in enumerate(bodies)]
    fids = [model.addFrame(pin.Frame(f"f{n}", model.getJointId(robot.joint_names[fr["body"] - 1]),
                                     0, pin.SE3(fr["R"], fr["p"]), pin.FrameType.OP_FRAME))
            for n, fr in enumerate(frames)]
    q, v = rng.uniform(-1, 1, robot.nq), rng.normal(size=robot.nq)
    kin = pyamplify.constraint_kinematics(robot.to_data() | constraint_table(frames), q, v)[1]
    q_pin, v_pin, cols = _pin_state(model, robot, q, v)
    data = model.createData()
    pin.forwardKinematics(model, data, q_pin, v_pin, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q_pin)
    pin.updateFramePlacements(model, data)
    for n, (fid, fr) in enumerate(zip(fids, frames)):
        ref = pin.LOCAL if fr["local"] else pin.LOCAL_WORLD_ALIGNED
        acc = (pin.getFrameAcceleration if fr["local"] else pin.getFrameClassicalAcceleration)(
            model, data, fid, ref)
        rows = slice(6 * n, 6 * n + 6)
        J = _ang_lin(pin.getFrameJacobian(model, data, fid, ref)[:, cols])
        placement = data.oMf[fid]
        y = np.concatenate([euler(placement.rotation), placement.translation])
        for ours, theirs in ((kin.J[rows], J), (kin.phi[rows], _ang_lin(acc.vector)),
                             (kin.y[rows], y)):
            np.testing.assert_allclose(ours, theirs, rtol=RTOL,
                                       atol=RTOL * max(1.0, np.abs(theirs).max()))
