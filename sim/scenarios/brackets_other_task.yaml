# Thesis 9.7.1 on the brackets example of 9.6 (planner mamdp, docs/mamdp.md): the plan gives the
# robot surface1 and Greg surface2, but Greg goes to surface1 and cleans it: he does a task of
# the shared goal that the plan gave the robot. Action monitoring sees an action that is not his
# next node (6.6.1): the robot replans from the new state (the models are asked once every agent
# stands at a location, 9.4.4), Greg then follows the new plan, and the three brackets end fixed.
name: brackets_other_task
description: Greg works on the robot's surface; the robot replans and the brackets are still assembled (9.6, 9.7.1).
domain: brackets
world: brackets
seed: 2
duration: 240
ground_truth_actions: false
agents:
  robot:
    id: robot
    start: {position: [3.6, 3.8], yaw: -1.5708}   # at the table, its north side
  humans:
    - id: greg
      reach: 1.0   # the arm with a bend of the torso, as in the coworker scenes (docs/plan_management.md)
      start: {position: [4.4, 2.2], yaw: 1.5708}   # at the table, its south side, his hand clear of the objects
timeline:
  - {do: goal, id: brackets, name: assemble_brackets}
  - {agent: greg, do: wait, duration: 1.0}
  - {do: label, label: deviating}
  - {agent: greg, do: walk_path, path: [[4.4, 1.9], [1.2, 1.9]]}   # away from the table, into surface1 (the robot's)
  - {agent: greg, do: act, action: clean, target: surface1}
  - {do: label, label: cleaned}
  - {agent: greg, do: follow_plan, delay: 0.5, timeout: 120}
expect:
  - name: "the first plan gives surface1 to the robot"
    at: 0.5
    plan: {revision: 0, planner: mamdp, nodes: [{task: clean, agents: [robot], parameters: {surface: surface1}}]}
  - name: "the first plan gives surface2 to Greg"
    at: 0.5
    plan: {revision: 0, nodes: [{task: clean, agents: [greg], parameters: {surface: surface2}}]}
  - name: "Greg's clean of the robot's surface is inferred"
    within: 30.0
    after: deviating
    action_detected: {agent: greg, action: clean, target: surface1}
  - name: "the robot replans: Greg did not do his next node (6.6.1)"
    within: 30.0
    after: deviating
    plan: {state: replanning, reason: "greg did"}
  - name: "a new plan is executed after the replan"
    within: 60.0
    after: deviating
    plan: {state: executing, planner: mamdp, reason: "greg did"}
  - name: "the goal is still achieved: all three brackets assembled"
    at: end
    goal: {goal_id: brackets, state: achieved}
  - name: "surface1 completed"
    at: end
    fact: {fact: [surface1, status, completed]}
  - name: "surface2 completed"
    at: end
    fact: {fact: [surface2, status, completed]}
  - name: "surface3 completed"
    at: end
    fact: {fact: [surface3, status, completed]}
