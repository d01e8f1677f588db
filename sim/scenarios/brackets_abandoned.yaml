# Thesis 9.7.1, an abandonment: while the robot and Greg assemble the brackets with the multi-agent
# MDP (docs/mamdp.md), Greg goes to read the manual on the shelf, an intention unrelated to the task
# whose expected length (900 s) is long (more than the domain's short_intention, 60 s). The monitor
# returns an error: his node shows abandoned, and the robot replans with itself as the only agent
# (the single-agent top model) and assembles what is left alone. Greg leaves before taking anything
# (a bracket he carried away would leave the robot alone a dead end: the single-agent model has no
# handover, and the goal needs the three brackets).
name: brackets_abandoned
description: Greg leaves the MAMDP plan for a long unrelated intention (reading the manual); abandoned, the robot replans alone and achieves the goal (9.7.1).
domain: brackets
world: brackets
seed: 1
duration: 240   # the robot alone: three brackets of about 30 s each, and the walk to the manual
ground_truth_actions: false
agents:
  robot:
    id: robot
    start: {position: [3.6, 3.8], yaw: -1.5708}   # at the table, its north side
  humans:
    - id: greg
      reach: 1.0   # the arm with a bend of the torso, as in brackets_together
      start: {position: [4.4, 2.2], yaw: 1.5708}   # at the table, its south side
timeline:
  - {do: goal, id: brackets, name: assemble_brackets}
  - {agent: greg, do: wait, duration: 1.0}
  - {do: label, label: greg_leaves}
  - {agent: greg, do: walk_to, target: shelf}
  - {agent: greg, do: take, object: manual}
  - {do: label, label: greg_has_manual}
  - {agent: greg, do: wait, duration: 5.0}
  - {do: wait_until, until: {goal: {goal_id: brackets, state: achieved}}, timeout: 230}
  - {do: label, label: achieved}
expect:
  - name: "the plan is the multi-agent MDP's, for both agents (9.4)"
    within: 10.0
    plan: {state: executing, planner: mamdp, agents: [robot, greg]}
  - name: "reading the manual (900 s) is long: Greg's node shows abandoned (9.7.1)"
    within: 60.0   # the domain's short_intention: by then his walk and his take of the manual are seen
    after: greg_leaves
    plan: {nodes: [{agents: [greg], engagement: abandoned}]}
  - name: "the monitor's error is a replan, with the reason"
    within: 60.0
    after: greg_leaves
    plan: {state: replanning, reason: abandoned}
  - name: "the robot replans with itself as the only agent"
    within: 90.0
    after: greg_leaves
    plan: {state: executing, planner: mamdp, agents: [robot], streams: {greg: []}}
  - name: "the goal is achieved by the robot alone (9.6)"
    at: end
    goal: {goal_id: brackets, state: achieved}
