# Thesis 9.6 (figure 9.1) run through the whole system with the multi-agent MDP of 9.4 (planner
# mamdp, docs/mamdp.md): the robot and Greg assemble three brackets on three work surfaces. To
# assemble one an agent cleans the surface, applies glue (the one glue bottle, in its hand) and
# fixes the bracket (in its hand). There is one glue for two agents: the coordination problem of
# 9.1 (Max and Bob and the one tool). The policy passes the glue when the other agent needs it;
# nobody keeps it and leaves (no deadlock), and the three brackets end fixed.
#
# Greg follows the shared plan (follow_plan): he does each node of his stream when the plan
# manager monitors it; intention recognition infers his actions from his motion
# (ground_truth_actions: false); the policy is asked again between steps (9.7).
name: brackets_together
description: The robot and Greg assemble the three brackets with the MAMDP policy; the glue is handed over when needed (9.1, 9.6).
domain: brackets
world: brackets
seed: 1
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
  - {agent: greg, do: follow_plan, delay: 0.5, timeout: 120}
  - {do: wait_until, until: {goal: {goal_id: brackets, state: achieved}}, timeout: 230}
  - {do: label, label: achieved}
expect:
  - name: "the plan is the multi-agent MDP's, for both agents (9.4)"
    within: 10.0
    plan: {state: executing, planner: mamdp, agents: [robot, greg]}
  - name: "the goal is achieved: all three brackets assembled (9.6)"
    at: end
    goal: {goal_id: brackets, state: achieved}
  - name: "surface1 completed (situation assessment, the location standing for work_surface1)"
    at: end
    fact: {fact: [surface1, status, completed]}
  - name: "surface2 completed"
    at: end
    fact: {fact: [surface2, status, completed]}
  - name: "surface3 completed"
    at: end
    fact: {fact: [surface3, status, completed]}
  - name: "the glue is handed over between the agents (no deadlock over the shared tool, 9.1)"
    at: end
    task: {name: give, state: succeeded, parameters: {object: glue}}
  - name: "the robot fixes a bracket itself"
    at: end
    task: {name: fix, state: succeeded}
  - name: "Greg's fix is inferred by intention recognition"
    at: end
    action_detected: {agent: greg, action: fix}
  - name: "Greg's glue is inferred"
    at: end
    action_detected: {agent: greg, action: glue}
  - name: "no replan: the plan is followed until the goal is achieved (re-issues of the policy only)"
    throughout: achieved
    plan: {state: replanning, not: true}
