"""Benchmark: full-pose IK of a 4,000-waypoint KR210 path, closed form beside damped least squares.

Goals: the closed form (:func:`cpnet_lab.arm.kr210_ik`, all eight branches,
nearest-previous branch) solves 4,000 full-pose waypoints (4 s of a 1 kHz
replay) in <= 10 ms (median of repeats) with a position error <= 1e-9 m
checked by forward kinematics; damped least squares
(:func:`cpnet_lab.arm.solve_ik`) in <= 0.2 s with an error <= 1e-6 m.  Both
run in the same process, on the same poses, so their ratio is measured, not
quoted.  Also compared: the plain-NumPy damped-least-squares implementation
(:func:`cpnet_lab.arm.solve_ik_numpy`) and, when it is importable,
roboticstoolbox-python's ``ikine_LM`` (an optional, benchmark-only dependency;
skipped with a printed reason otherwise).

The path: the gripper moves along a minimum-jerk planar arc of 0.8 m chord and
0.15 m sagitta in front of the robot, orientation held constant (pointing
down-forward), starting from a known configuration.

roboticstoolbox comparison: the KR210 is built as an ``rtb.DHRobot`` of
``RevoluteMDH`` links from :data:`cpnet_lab.arm.KR210` (modified D–H,
joint offsets, limits, tool 0.303 m along z), its FK is checked against ours
at a few configurations, and ``ikine_LM`` (C++ back end, warm-started at the
previous waypoint's solution, as solve_ik is) is timed on the first
``RTB_WAYPOINTS`` poses; per-waypoint medians are reported next to solve_ik's
per-waypoint time.  roboticstoolbox is not in the project environment; to run
the comparison, make a throwaway venv that also sees the project venv::

    /work/main/.venv/bin/python -m venv /tmp/rtbvenv --system-site-packages
    /tmp/rtbvenv/bin/pip install roboticstoolbox-python
    echo "import site; site.addsitedir('/work/main/.venv/lib/python3.11/site-packages')" \
        > /tmp/rtbvenv/lib/python3.11/site-packages/zz_project_venv.pth
    cd benchmarks && /tmp/rtbvenv/bin/python bench_ik.py

In the project venv the comparison is skipped and the import error printed.
"""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from common import append_results, summary, time_calls  # benchmarks/common.py, beside this script
from cpnet_lab.arm import KR210, build_model, forward_kinematics, kr210_ik, solve_ik, solve_ik_numpy

N_WAYPOINTS = 4000
GOAL_SECONDS = 0.2
GOAL_ERROR = 1e-6
GOAL_CLOSED_FORM_SECONDS = 0.010
GOAL_CLOSED_FORM_ERROR = 1e-9
#: Repeats of the closed form (it is fast; more repeats steady the median on a shared machine).
CLOSED_FORM_REPEATS = 31
#: Poses of the path ikine_LM is timed on (the first ones; its per-waypoint Python call is slow).
RTB_WAYPOINTS = 400
FK_CHECK_TOLERANCE = 1e-9


def rtb_kr210(rtb, dh_table=KR210):
    """The D–H table as an ``rtb.DHRobot`` of ``RevoluteMDH`` links (modified D–H, offsets, tool)."""
    from spatialmath import SE3

    links = [rtb.RevoluteMDH(alpha=j.alpha_prev, a=j.a_prev, d=j.d, offset=j.theta_offset,
                             qlim=[j.lower, j.upper]) for j in dh_table.joints]
    return rtb.DHRobot(links, name=dh_table.name, tool=SE3(dh_table.tool, check=False))


def compare_rtb(poses, q_start, per_waypoint_ours):
    """Time roboticstoolbox ikine_LM on the first RTB_WAYPOINTS poses; (row or None, note)."""
    try:
        import roboticstoolbox as rtb
        robot = rtb_kr210(rtb)
    except Exception as exc:  # ImportError, or an rtb/numpy incompatibility: report it as it is
        return None, f"roboticstoolbox-python ikine_LM skipped: {type(exc).__name__}: {exc}."
    rng = np.random.default_rng(0)
    configurations = rng.uniform(KR210.lower, KR210.upper, size=(5, KR210.nq))
    fk_gap = max(float(np.abs(np.asarray(robot.fkine(q).A) - forward_kinematics(KR210, q).end_effector).max())
                 for q in configurations)
    if fk_gap > FK_CHECK_TOLERANCE:
        return None, f"roboticstoolbox KR210 FK differs from ours by {fk_gap:.2e}; ikine_LM not timed."
    subset = poses[:RTB_WAYPOINTS]

    def run():
        q = q_start.copy()
        out = np.empty((len(subset), KR210.nq))
        ok = np.empty(len(subset), dtype=bool)
        for i, pose in enumerate(subset):
            sol = robot.ikine_LM(pose, q0=q, ilimit=100, slimit=1, tol=1e-12, joint_limits=True)
            ok[i] = bool(sol.success)
            q = np.asarray(sol.q, dtype=float)
            out[i] = q
        return out, ok

    q_rtb, ok = run()
    samples = time_calls(run, repeat=3)
    stats = summary(samples)
    error = float(np.linalg.norm(forward_kinematics(KR210, q_rtb).position - subset[:, :3, 3], axis=1).max())
    per_waypoint = stats["median"] / len(subset)
    row = [f"roboticstoolbox {rtb.__version__} ikine_LM ({len(subset)} poses)", stats["median"], stats["worst"],
           float("nan"), int(ok.sum()), error, error, float("nan")]
    note = (f"roboticstoolbox KR210 (RevoluteMDH, FK within {fk_gap:.1e} of ours at 5 random configurations): "
            f"ikine_LM on the first {len(subset)} poses, warm-started, {1e6 * per_waypoint:.0f} us per waypoint "
            f"median vs {1e6 * per_waypoint_ours:.1f} us for solve_ik ({per_waypoint / per_waypoint_ours:.0f}x).")
    return row, note


def kr210_arc_path(n: int = N_WAYPOINTS):
    """(q_start, poses (n, 4, 4)): a constant-orientation min-jerk arc reachable by the KR210."""
    q_start = np.array([-0.35, 0.25, -0.35, 0.2, 0.9, -0.1])
    start = forward_kinematics(KR210, q_start).end_effector
    s = np.linspace(0.0, 1.0, n)
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    chord = np.array([0.1, 0.8, -0.1])
    bulge = np.array([0.15, 0.0, 0.0])
    poses = np.repeat(start[None], n, axis=0)
    poses[:, :3, 3] = start[:3, 3] + shape[:, None] * chord + (4 * shape * (1 - shape))[:, None] * bulge
    return q_start, poses


def cpu_median(function, repeat: int) -> float:
    """Median CPU seconds of this process per call: on a shared machine, time spent waiting for a core is left out."""
    samples = []
    for _ in range(repeat):
        start = time.process_time()
        function()
        samples.append(time.process_time() - start)
    return statistics.median(samples)


def closed_form_rows(poses, q_start):
    """Rows of the closed form with and without its forward-kinematics residual check; (rows, stats, result)."""
    positions, rotations = poses[:, :3, 3].copy(), poses[:, :3, :3].copy()
    rows, stats = [], {}
    for label, check in (("kr210_ik (closed form, FK residual check)", True), ("kr210_ik (closed form, no check)", False)):
        result = kr210_ik(positions, rotations, q_prev=q_start, check=check)
        call = lambda: kr210_ik(positions, rotations, q_prev=q_start, check=check)  # noqa: E731
        stats[check] = summary(time_calls(call, repeat=CLOSED_FORM_REPEATS))
        stats[check]["cpu"] = cpu_median(call, CLOSED_FORM_REPEATS)
        error = float(np.linalg.norm(forward_kinematics(KR210, result.q).position - poses[:, :3, 3], axis=1).max())
        rows.append([label, stats[check]["median"], stats[check]["worst"], stats[check]["cpu"],
                     int(result.reachable.sum()), float(np.nanmax(result.position_error)) if check else float("nan"),
                     error, 0.0])
        if check:
            checked = result
    return rows, stats, checked


def random_pose_row(n: int = N_WAYPOINTS):
    """The closed form on n unrelated random poses: the branch changes often, so the 8 x 8 prefix scan runs."""
    q = np.random.default_rng(1).uniform(KR210.lower, KR210.upper, size=(n, KR210.nq))
    pose = forward_kinematics(KR210, q).end_effector
    positions, rotations = pose[:, :3, 3].copy(), pose[:, :3, :3].copy()
    result = kr210_ik(positions, rotations)
    call = lambda: kr210_ik(positions, rotations)  # noqa: E731
    stats = summary(time_calls(call, repeat=CLOSED_FORM_REPEATS))
    error = float(np.linalg.norm(forward_kinematics(KR210, result.q).position - positions, axis=1).max())
    row = [f"kr210_ik, {n} random poses ({result.branch_switches.size} branch switches)", stats["median"],
           stats["worst"], cpu_median(call, CLOSED_FORM_REPEATS), int(result.reachable.sum()),
           float(np.nanmax(result.position_error)), error, 0.0]
    return row


def main() -> int:
    q_start, poses = kr210_arc_path()
    model = build_model(KR210)
    rows, closed_stats, closed = closed_form_rows(poses, q_start)
    rows.append(random_pose_row())
    ours = solve_ik(model, poses, q0=q_start)
    samples = time_calls(lambda: solve_ik(model, poses, q0=q_start), repeat=7)
    stats = summary(samples)
    stats["cpu"] = cpu_median(lambda: solve_ik(model, poses, q0=q_start), 3)
    reached = forward_kinematics(KR210, ours.q).position
    check = float(np.linalg.norm(reached - poses[:, :3, 3], axis=1).max())
    rows.append(["solve_ik (Pinocchio DLS)", stats["median"], stats["worst"], stats["cpu"], int(ours.converged.sum()),
                 float(ours.position_error.max()), check, float(ours.iterations.mean())])

    baseline = solve_ik_numpy(KR210, poses, q0=q_start)
    base_samples = time_calls(lambda: solve_ik_numpy(KR210, poses, q0=q_start), repeat=3)
    base_stats = summary(base_samples)
    rows.append(["solve_ik_numpy (plain NumPy DLS)", base_stats["median"], base_stats["worst"], float("nan"),
                 int(baseline.converged.sum()), float(baseline.position_error.max()),
                 float(np.linalg.norm(forward_kinematics(KR210, baseline.q).position - poses[:, :3, 3], axis=1).max()),
                 float(baseline.iterations.mean())])

    rtb_row, rtb_note = compare_rtb(poses, q_start, stats["median"] / N_WAYPOINTS)
    if rtb_row is not None:
        rows.append(rtb_row)
    print(rtb_note)

    agreement = float(np.abs(closed.q - ours.q).max())
    closed_fk = rows[0][6]
    load = os.getloadavg()[0]
    met_dls = stats["median"] <= GOAL_SECONDS and check <= GOAL_ERROR and ours.all_converged
    closed_median = closed_stats[True]["median"]
    met_closed = (closed_median <= GOAL_CLOSED_FORM_SECONDS and closed_fk <= GOAL_CLOSED_FORM_ERROR
                  and closed.all_reachable)
    verdict = "MET" if met_closed else (f"MISSED by {closed_median / GOAL_CLOSED_FORM_SECONDS:.2f}x"
                                        if closed.all_reachable and closed_fk <= GOAL_CLOSED_FORM_ERROR else "MISSED")
    notes = (f"{N_WAYPOINTS} full-pose waypoints (constant orientation, min-jerk arc), all solvers in one run. "
             f"Closed form goal: median <= {1e3 * GOAL_CLOSED_FORM_SECONDS:g} ms with the FK residual check, "
             f"max position error <= {GOAL_CLOSED_FORM_ERROR:g} m: {verdict} (median "
             f"{1e3 * closed_median:.2f} ms with check, {1e3 * closed_stats[False]['median']:.2f} ms without, best "
             f"{1e3 * closed_stats[True]['best']:.2f} ms, CPU median {1e3 * closed_stats[True]['cpu']:.2f} ms, over "
             f"{CLOSED_FORM_REPEATS} repeats); {stats['median'] / closed_median:.0f}x faster than solve_ik in wall "
             f"time and {stats['cpu'] / closed_stats[True]['cpu']:.0f}x in CPU time, whose solution it matches to "
             f"{agreement:.1e} rad; {closed.branch_switches.size} branch switches. "
             f"DLS goal: <= {GOAL_SECONDS} s total, max position error <= {GOAL_ERROR:g} m: "
             f"{'MET' if met_dls else 'MISSED'} (median {stats['median']:.3f} s; "
             f"{base_stats['median'] / stats['median']:.1f}x faster than plain NumPy). "
             f"'FK check' recomputes the error with cpnet_lab's own D-H FK; 'CPU (s)' is this process's CPU time "
             f"per call (median). 1-minute load average at the end of the run: {load:.1f} on "
             f"{os.cpu_count()} cores. {rtb_note}")
    append_results("Inverse kinematics: 4,000 KR210 waypoints, closed form and DLS",
                   ["solver", "median (s)", "worst (s)", "CPU (s)", "converged", "max pos. error (m)",
                    "FK check (m)", "mean iterations"], rows, notes)
    return 0 if (met_dls and met_closed) else 1


if __name__ == "__main__":
    raise SystemExit(main())
