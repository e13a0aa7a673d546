"""The paper's two tasks, planned by the core and driven by the PID tracker with default gains."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import pytest
from conftest import CHOICE_DFA, SEQUENTIAL_DFA

import ltlplan
from ltlplan.control import (
    TrackingOptions,
    TrackingReport,
    plot_cross_track_error,
    plot_tracking,
    stage_milestones,
    track_and_verify,
)

matplotlib.use("Agg")

TASKS = {"sequential": SEQUENTIAL_DFA, "choice": CHOICE_DFA}
CLEARANCE = 0.1  # the planner's default


@pytest.mark.parametrize("seed", range(1, 11))
@pytest.mark.parametrize("planner", ["rrt", "prm"])
@pytest.mark.parametrize("task", sorted(TASKS))
def test_paper_tasks_pass_verification_with_default_gains(paper_map, task, planner, seed):
    res = ltlplan.plan(paper_map, TASKS[task], planner=planner, seed=seed, verify=True)
    assert res.solved, res.message
    rep = res.tracking
    assert isinstance(rep, TrackingReport)
    assert rep.passed, rep.reason
    assert rep.reason == "ok" and rep.failures == []
    assert rep.collision is None and rep.accepted and rep.reached_goal and rep.completed
    assert -1 not in rep.cell_trace
    # the robot never strays as far as the planner's clearance (worst over 400 runs: 4 cm)
    assert rep.max_cross_track_error < 0.6 * CLEARANCE
    assert rep.rms_cross_track_error < 0.02
    # the trajectory
    traj = rep.trajectory
    assert traj.ndim == 2 and traj.shape[1] == 3 and len(traj) == rep.steps + 1
    assert np.allclose(traj[0, :2], paper_map.start)
    assert np.all((traj[:, 2] >= -np.pi) & (traj[:, 2] < np.pi))
    assert res.decomposition.first_collision(traj[:, :2]) is None
    assert res.dfa.accepts(rep.label_trace)
    assert rep.label_trace[0] == ["start"]
    assert rep.duration_s == pytest.approx(rep.times[-1]) and rep.duration_s > rep.path_length / 0.4
    assert rep.distance_travelled == pytest.approx(rep.path_length, rel=0.05)
    assert "tracking_s" in res.timings


def test_plan_passes_tracking_options_and_rejects_unknown_ones(paper_map):
    res = ltlplan.plan(paper_map, CHOICE_DFA, seed=1, verify=True, tracking={"kp": 3.0, "dt": 0.02})
    assert res.tracking.options.kp == 3.0 and res.tracking.options.dt == 0.02
    assert res.tracking.times[1] == pytest.approx(0.02)
    with pytest.raises(ValueError, match="'gain'"):
        ltlplan.plan(paper_map, CHOICE_DFA, seed=1, verify=True, tracking={"gain": 3.0})


def test_plan_without_verify_has_no_report(paper_map):
    assert ltlplan.plan(paper_map, CHOICE_DFA, seed=1).tracking is None


def test_result_json_includes_the_report(paper_map):
    res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, seed=2, verify=True)
    d = json.loads(res.to_json())
    t = d["tracking"]
    assert t["passed"] is True and t["reason"] == "ok"
    assert len(t["trajectory"]) == res.tracking.steps + 1 and len(t["trajectory"][0]) == 3
    assert t["label_trace"][0] == ["start"]
    assert t["collision"] is None
    assert set(t["options"]) == set(TrackingOptions.names())


def test_stage_ends_are_milestones(paper_map):
    res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, seed=3)
    ms = stage_milestones(res)
    assert len(ms) == len(res.stages)  # the last stage's end is the path's end
    assert max(ms) == len(res.path) - 1
    for i, rect in ms.items():
        x, y = res.path[i]
        assert rect[0] < x < rect[2] and rect[1] < y < rect[3]
    labels = [
        tuple(res.decomposition.label_names(res.decomposition.locate(tuple(res.path[i])))) for i in sorted(ms)
    ]
    assert labels == [("g1",), ("g2",), ("g3",), ("g4",)]


def test_paper_grid_and_goal_scheduling_paths_pass(paper_map):
    for kw in ({"merge": False}, {"high_level": "none"}, {"high_level": "bfs"}):
        res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, planner="prm", seed=4, verify=True, **kw)
        assert res.solved, res.message
        assert res.tracking.passed, (kw, res.tracking.reason)


def test_bad_tuning_is_caught_on_the_paper_map(paper_map):
    """Sparse waypoints and no turning in place make the robot cut the planner's corners; the
    verification must notice (a collision, a wrong label trace or a missed goal)."""
    failed = 0
    for seed in range(1, 6):
        res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, planner="rrt", seed=seed)
        rep = track_and_verify(res, waypoint_spacing=1.5, switch_radius=1.2, turn_in_place_angle=3.14, kp=1.0)
        assert rep.max_cross_track_error > CLEARANCE
        failed += not rep.passed
    assert failed >= 3


def test_track_and_verify_needs_a_path(paper_map):
    unsat = {
        "format": "ltlplan.dfa",
        "version": 1,
        "propositions": ["g1"],
        "letters": [[], ["g1"]],
        "num_states": 2,
        "initial": 0,
        "accepting": [1],
        "trap": 0,
        "transitions": [[0, 0], [1, 1]],
    }
    res = ltlplan.plan(paper_map, unsat, seed=1, verify=True)
    assert not res.solved and res.tracking is None
    with pytest.raises(ValueError, match="no path"):
        track_and_verify(res)


def test_plots_draw_on_an_axes(paper_map):
    import matplotlib.pyplot as plt

    from ltlplan.plotting import plot_plan

    res = ltlplan.plan(paper_map, SEQUENTIAL_DFA, seed=1, verify=True)
    fig, (a, b, c) = plt.subplots(1, 3)
    assert plot_tracking(a, res.tracking, map=res.map, waypoints=True, headings=10) is a
    gids = {line.get_gid() for line in a.get_lines()}
    assert {
        "planned-path",
        "driven-trajectory",
        "trajectory-start",
        "trajectory-end",
        "max-cross-track",
    } <= gids
    drawn = next(line for line in a.get_lines() if line.get_gid() == "driven-trajectory")
    assert np.allclose(drawn.get_xydata(), res.tracking.trajectory[:, :2])
    assert "passed" in a.get_title()
    assert plot_cross_track_error(b, res.tracking, limit=CLEARANCE) is b
    assert plot_plan(c, res) is c  # the lead's figure overlays the driven trajectory
    bad = track_and_verify(res, waypoint_spacing=1.5, switch_radius=1.2, turn_in_place_angle=3.14, kp=1.0)
    fig2, ax = plt.subplots()
    plot_tracking(ax, bad)
    assert bad.collision is not None  # these gains cut a corner into o1
    assert "collision" in {line.get_gid() for line in ax.get_lines()}
    assert "FAILED" in ax.get_title()
    plt.close(fig)
    plt.close(fig2)
