"""The simulator core without a bus: determinism, human motion, held objects, robot commands."""

from __future__ import annotations

import hashlib
import json
import math
import subprocess
import sys
from pathlib import Path

import pytest

from schemas.base import Pose, Quat, Vec3
from schemas.enums import CommandState, RobotCommandKind
from schemas.robot import RobotCommand
from sim.core import Simulator
from sim.loader import load_scenario

ROOT = Path(__file__).resolve().parents[2]
K = RobotCommandKind


def digest(outputs) -> str:
    h = hashlib.sha256()
    for o in outputs:
        h.update(json.dumps(o.frame.body(), sort_keys=True).encode())
        for m in o.events + o.actions + o.robot_states:
            h.update(json.dumps(m.body(), sort_keys=True).encode())
    return h.hexdigest()


def run(name="sally_anne", **kw):
    with Simulator(load_scenario(name), **kw) as sim:
        return sim.run()


@pytest.fixture(scope="module")
def sally():
    return run()


@pytest.mark.slow  # whole scenario simulated several times: 15-40 s
def test_same_seed_same_stream_in_this_process_and_another():
    a = run(pose_noise=0.01)
    b = run(pose_noise=0.01)
    assert digest(a) == digest(b)
    code = ("import sys; sys.path.insert(0, 'tests/sim'); from test_sim_core import run, digest; "
            "print(digest(run(pose_noise=0.01)))")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip().splitlines()[-1] == digest(a)


@pytest.mark.slow  # whole scenario simulated several times: 15-40 s
def test_another_seed_changes_a_noisy_stream():
    assert digest(run(pose_noise=0.01, seed=1)) != digest(run(pose_noise=0.01, seed=2))
    assert digest(run(seed=1)) == digest(run(seed=2))  # no noise: the seed has nothing to change


def test_every_entity_and_body_part_is_in_every_frame(sally):
    ids = {e.id for e in sally[0].frame.entities}
    for agent in ("sally", "anne"):
        assert {agent, f"{agent}.body", f"{agent}.head", f"{agent}.right_hand"} <= ids
    assert {"robot", "robot.head", "robot.hand", "ball", "basket", "box", "small_table"} <= ids
    parts = [e for e in sally[0].frame.entities if e.kind.value == "body_part"]
    assert all(e.parent and e.part for e in parts)
    assert {e.part for e in parts if e.parent == "sally"} == {"body", "head", "right_hand"}
    assert all(len(o.frame.entities) == len(ids) for o in sally)
    assert [o.tick for o in sally] == list(range(len(sally))) and sally[-1].finished
    assert sum(o.finished for o in sally) == 1


def positions(outs, eid):
    return [(o.time, next(e for e in o.frame.entities if e.id == eid).pose.position) for o in outs]


def test_humans_move_smoothly_at_human_speed(sally):
    dt = sally[1].time - sally[0].time
    for part, vmax in (("sally", 1.6), ("anne", 1.6), ("sally.right_hand", 2.5), ("sally.head", 2.0)):
        track = positions(sally, part)
        speeds = [math.dist((a.x, a.y, a.z), (b.x, b.y, b.z)) / dt for (_, a), (_, b) in zip(track, track[1:])]
        assert max(speeds) <= vmax, part
        assert max(speeds) > 0.3, f"{part} never moved"
    walk = positions(sally, "sally")
    moved = sum(math.dist((a.x, a.y), (b.x, b.y)) for (_, a), (_, b) in zip(walk, walk[1:]))
    assert moved > 5.0


def test_a_taken_object_follows_the_hand_and_lands_in_the_containers(sally):
    held = 0
    for o in sally:
        ents = {e.id: e for e in o.frame.entities}
        ball = ents["ball"]
        if ball.held_by:
            hand = ents[f"{ball.held_by}.right_hand"].pose.position
            p = ball.pose.position
            assert math.dist((p.x, p.y, p.z), (hand.x, hand.y, hand.z)) < 0.05
            held += 1
    assert held > 40
    mid = next(o for o in sally if any(e.label == "sally_away" for e in o.events))
    ents = {e.id: e for e in mid.frame.entities}
    b, basket = ents["ball"].pose.position, ents["basket"].pose.position
    assert math.dist((b.x, b.y), (basket.x, basket.y)) < 0.1 and b.z < 0.3
    end = {e.id: e for e in sally[-1].frame.entities}
    b, box = end["ball"].pose.position, end["box"].pose.position
    assert math.dist((b.x, b.y), (box.x, box.y)) < 0.1 and end["box"].attributes["isOpen"] is False


def test_ground_truth_actions_carry_grounded_postconditions(sally):
    acts = [a for o in sally for a in o.actions]
    assert all(a.ground_truth for a in acts)
    put = next(a for a in acts if a.agent == "anne" and a.action == "put_in")
    assert put.target == "box"
    assert ("ball", "isIn", "box") in {(p.subject, p.predicate, p.value) for p in put.postconditions}
    assert "sally" not in put.observers and "anne" in put.observers
    take = next(a for a in acts if a.agent == "sally" and a.action == "take")
    assert take.parameters["object"] == "ball" and take.started < take.ended
    kinds = [e.kind.value for o in sally for e in o.events]
    assert "label" in kinds and "touch" in kinds


def test_leave_takes_a_human_out_and_come_back_returns(sally):
    present = [next(e for e in o.frame.entities if e.id == "sally").attributes["present"] for o in sally]
    assert present[0] and present[-1] and not all(present)
    first_absent = present.index(False)
    assert all(present[:first_absent])


def test_a_failing_step_is_reported_not_raised(tmp_path):
    text = (ROOT / "sim/scenarios/sally_anne.yaml").read_text().replace(
        "{agent: anne, do: open, target: box}", "{agent: anne, do: open, target: basket}")
    p = tmp_path / "s.yaml"
    p.write_text(text)
    outs = run(str(p))
    problems = [x for o in outs for x in o.problems]
    assert any("basket cannot be opened" in x for x in problems)


# -- robot -------------------------------------------------------------------------------------
class Driver:
    def __init__(self, name="sally_anne"):
        self.sim = Simulator(load_scenario(name))
        self.sim.timeline.runs = []  # humans stay still
        self.sim.timeline.by_agent = {}
        self.n = 0
        self.sim.step()

    def send(self, kind, **kw):
        self.n += 1
        cid = f"c{self.n}"
        self.sim.command(RobotCommand(command_id=cid, kind=kind, **kw))
        return cid

    def until(self, cid, seconds=30.0):
        """Step until command ``cid`` ends; return (final state, seconds it took, states seen)."""
        seen = []
        t0 = self.sim.time
        while self.sim.time - t0 < seconds:
            out = self.sim.step()
            mine = [s for s in out.robot_states if s.command_id == cid]
            seen += mine
            ends = [s for s in mine if s.command_state in (CommandState.SUCCEEDED, CommandState.FAILED,
                                                           CommandState.CANCELLED)]
            if ends:
                return ends[0], self.sim.time - t0, seen
        return seen[-1] if seen else None, self.sim.time - t0, seen


@pytest.fixture
def robot():
    d = Driver()
    yield d
    d.sim.close()


def test_move_to_takes_time_and_reports_progress(robot):
    cid = robot.send(K.MOVE_TO, target="box_corner")
    end, took, seen = robot.until(cid)
    assert end.command_state is CommandState.SUCCEEDED and end.progress == 1.0
    assert took > 2.0
    prog = [s.progress for s in seen if s.command_state is CommandState.RUNNING]
    assert prog == sorted(prog) and 0 < prog[len(prog) // 2] < 1
    assert math.dist((end.base.position.x, end.base.position.y), (4.8, 1.2)) < 1.0


def test_reach_out_of_reach_fails_and_in_reach_succeeds(robot):
    cid = robot.send(K.REACH, target="ball")
    end, took, _ = robot.until(cid)
    assert end.command_state is CommandState.FAILED and "out of reach" in end.reason
    cid = robot.send(K.MOVE_TO, target="ball")
    assert robot.until(cid)[0].command_state is CommandState.SUCCEEDED
    cid = robot.send(K.REACH, target="ball")
    end, took, _ = robot.until(cid)
    assert end.command_state is CommandState.SUCCEEDED and took > 0.3
    cid = robot.send(K.GRASP)
    end, _, _ = robot.until(cid)
    assert end.command_state is CommandState.SUCCEEDED and end.holding == "ball"
    cid = robot.send(K.RETRACT)
    robot.until(cid)
    ents = {e.id: e for e in robot.sim.step().frame.entities}
    assert ents["ball"].held_by == "robot"
    b, h = ents["ball"].pose.position, ents["robot.hand"].pose.position
    assert math.dist((b.x, b.y, b.z), (h.x, h.y, h.z)) < 0.05
    cid = robot.send(K.RELEASE)
    end, _, _ = robot.until(cid)
    assert end.command_state is CommandState.SUCCEEDED and end.holding is None
    ents = {e.id: e for e in robot.sim.step().frame.entities}
    assert ents["ball"].held_by is None and ents["ball"].pose.position.z < 0.1  # on the floor


def test_grasp_with_nothing_near_fails(robot):
    end, _, _ = robot.until(robot.send(K.GRASP))
    assert end.command_state is CommandState.FAILED and "nothing to grasp" in end.reason
    end, _, _ = robot.until(robot.send(K.RELEASE))
    assert end.command_state is CommandState.FAILED


def test_unknown_target_fails_with_its_name(robot):
    end, _, _ = robot.until(robot.send(K.MOVE_TO, target="narnia"))
    assert end.command_state is CommandState.FAILED and "narnia" in end.reason


def test_stop_takes_effect_at_once_and_blocks_until_resume(robot):
    cid = robot.send(K.MOVE_TO, target="box_corner")
    for _ in range(20):
        robot.sim.step()
    before = robot.sim.robot.xy
    stop = robot.send(K.STOP)
    later = robot.send(K.LOOK_AT, target="ball")
    out = robot.sim.step()
    states = {s.command_id: s.command_state for s in out.robot_states}
    assert states[cid] is CommandState.CANCELLED and states[stop] is CommandState.SUCCEEDED
    assert states[later] is CommandState.FAILED
    assert robot.sim.robot.xy == before  # not one more step of motion
    end, _, _ = robot.until(robot.send(K.MOVE_TO, target="table"), 1.0)
    assert end.command_state is CommandState.FAILED and "resume" in end.reason
    robot.until(robot.send(K.RESUME))
    end, _, _ = robot.until(robot.send(K.LOOK_AT, target="ball"))
    assert end.command_state is CommandState.SUCCEEDED and end.head_target == "ball"


def test_pause_resume_and_set_speed(robot):
    robot.until(robot.send(K.SET_SPEED, speed=0.5))
    cid = robot.send(K.MOVE_TO, pose=Pose(position=Vec3(x=3.0, y=2.0), orientation=Quat()))
    for _ in range(10):
        robot.sim.step()
    robot.send(K.PAUSE)
    robot.sim.step()
    here = robot.sim.robot.xy
    outs = [robot.sim.step() for _ in range(20)]
    assert robot.sim.robot.xy == here
    assert outs[-1].robot_states[-1].command_state is CommandState.PAUSED
    robot.send(K.RESUME)
    end, took_slow, _ = robot.until(cid)
    assert end.command_state is CommandState.SUCCEEDED and end.speed == 0.5
    fast = Driver()
    fast.until(fast.send(K.SET_SPEED, speed=2.0))
    _, took_fast, _ = fast.until(fast.send(K.MOVE_TO, pose=Pose(position=Vec3(x=3.0, y=2.0), orientation=Quat())))
    assert took_fast < took_slow
    fast.sim.close()


def test_handover_extends_the_arm_toward_a_human(robot):
    end, _, _ = robot.until(robot.send(K.HANDOVER, target="sally"))
    assert end.command_state is CommandState.SUCCEEDED
    r = robot.sim.robot
    assert math.dist(r.hand, r.hand_rest()) > 0.2
    end, _, _ = robot.until(robot.send(K.HANDOVER, target="ball"))
    assert end.command_state is CommandState.FAILED


def test_robot_gripper_touch_is_an_event(robot):
    robot.until(robot.send(K.MOVE_TO, target="ball"))
    robot.sim.command(RobotCommand(command_id="r", kind=K.REACH, target="ball"))
    events = []
    for _ in range(100):
        events += robot.sim.step().events
    touches = [e for e in events if e.kind.value == "touch" and e.agent == "robot"]
    assert [e.target for e in touches].count("ball") == 1


def test_a_human_takes_what_the_robot_hands_over_only_on_release(robot):
    """7.5: the object passes only when the robot releases it while the human's hand touches it."""
    sim = robot.sim
    robot.until(robot.send(K.MOVE_TO, target="ball"))
    robot.until(robot.send(K.REACH, target="ball"))
    robot.until(robot.send(K.GRASP))
    robot.until(robot.send(K.HANDOVER, target="sally"))
    from schemas.scenario import Step
    from sim.timeline import Timeline

    sim.timeline = Timeline(sim, [Step(agent="sally", do="take", object="ball", duration=30)])
    touching = []
    for _ in range(400):
        out = sim.step()
        touching = out.robot_states[-1].touching
        if "sally" in touching:
            break
    assert touching == ["sally"], "her hand never reached the object the robot holds out"
    for _ in range(20):  # she holds it, but the robot has not let go
        out = sim.step()
    ents = {e.id: e for e in out.frame.entities}
    assert ents["ball"].held_by == "robot" and sim.robot.holding == "ball"
    end, _, _ = robot.until(robot.send(K.RELEASE))
    assert end.command_state is CommandState.SUCCEEDED and end.holding is None
    for _ in range(40):
        out = sim.step()
    ents = {e.id: e for e in out.frame.entities}
    assert ents["ball"].held_by == "sally" and sim.robot.holding is None
    s, r = ents["sally"].pose.position, ents["robot"].pose.position
    assert math.dist((s.x, s.y), (r.x, r.y)) > 0.5  # she did not walk into the robot


def test_a_release_with_no_hand_on_the_object_drops_it(robot):
    sim = robot.sim
    robot.until(robot.send(K.MOVE_TO, target="ball"))
    robot.until(robot.send(K.REACH, target="ball"))
    robot.until(robot.send(K.GRASP))
    robot.until(robot.send(K.HANDOVER, target="sally"))
    end, _, _ = robot.until(robot.send(K.RELEASE))
    assert end.holding is None and sim.state.objects["ball"].relation in ("floor", "on")
    assert sim.humans["sally"].holding is None


def test_look_at_turns_the_head_while_the_base_moves(robot):
    move = robot.send(K.MOVE_TO, target="box_corner")
    look = robot.send(K.LOOK_AT, target="ball")
    states = []
    for _ in range(200):
        out = robot.sim.step()
        states += out.robot_states
        if any(s.command_id == move and s.command_state is CommandState.SUCCEEDED for s in out.robot_states):
            break
    mine = {s.command_state for s in states if s.command_id == look}
    assert CommandState.SUCCEEDED in mine and CommandState.CANCELLED not in mine
    assert any(s.command_id == move and s.command_state is CommandState.SUCCEEDED for s in states)
    assert states[-1].head_target == "ball" and states[-1].head_command_id == look


def test_constructed_is_model_construct():
    """The perception frame's fast constructor (issue 19) builds what ``model_construct`` builds."""
    from schemas.base import Pose, Quat, Vec3
    from schemas.enums import EntityKind
    from schemas.perception import EntityState
    from sim.core import constructed

    def make(build):
        pose = build(Pose, {"position": build(Vec3, {"x": 1.0, "y": 2.0, "z": 0.5}),
                            "orientation": build(Quat, {"x": 0.0, "y": 0.0, "z": 0.6, "w": 0.8})})
        return build(EntityState, {"header": None, "id": "cup", "kind": EntityKind.OBJECT, "pose": pose, "parent": None,
                                   "part": None, "velocity": build(Vec3, {"x": 0.1, "y": 0.0, "z": 0.0}),
                                   "attributes": {"isOpen": True}, "held_by": "greg"})

    fast, slow = make(constructed), make(lambda cls, d: cls.model_construct(**d))
    assert fast == slow and fast.model_fields_set == slow.model_fields_set
    assert fast.model_dump_json() == slow.model_dump_json()
    assert EntityState.model_validate_json(fast.model_dump_json()) == slow
