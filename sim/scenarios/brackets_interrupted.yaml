# Thesis 9.7.1, a momentary interruption: while the robot and Greg assemble the brackets with the
# multi-agent MDP (docs/mamdp.md), Greg stops for a drink of water at the counter (DrinkWater, an
# expected 20 s, shorter than the domain's short_intention 60 s) and comes back well within the
# allowed interruption (90 s). Intention recognition has the plan's model instances as plan
# intentions of his graph, beside DrinkWater (docs/intentions.md): away from the task his most
# likely intention is DrinkWater, his node shows momentarily_interrupted; nothing is replanned; back
# at the table he does his part again, his node shows working_on_it, and the goal is achieved.
name: brackets_interrupted
description: Greg stops for a short drink of water during the MAMDP plan and comes back; interrupted, then working, no replan (9.7.1).
domain: brackets
world: brackets
seed: 1
duration: 200   # both agents, about 75 s, and a drink of 20 s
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
  - {agent: greg, do: follow_plan, delay: 0.5, nodes: 1, timeout: 60}
  - {do: label, label: greg_leaves}
  - {agent: greg, do: walk_to, target: counter}
  - {agent: greg, do: take, object: bottle}
  - {agent: greg, do: reach, target: glass, action: fill, parameters: {container: glass, source: bottle, location: counter}}
  - {agent: greg, do: retract}
  - {agent: greg, do: reach, target: glass, action: drink, parameters: {container: glass, location: counter}}
  - {agent: greg, do: retract}
  - {do: label, label: greg_drank}
  - {agent: greg, do: walk_to, target: table}
  - {do: label, label: greg_back}
  - {agent: greg, do: follow_plan, delay: 0.5, timeout: 120}
  - {do: wait_until, until: {goal: {goal_id: brackets, state: achieved}}, timeout: 170}
  - {do: label, label: achieved}
expect:
  - name: "the plan is the multi-agent MDP's, for both agents (9.4)"
    within: 10.0
    plan: {state: executing, planner: mamdp, agents: [robot, greg]}
  - name: "away for a drink, Greg's node shows momentarily_interrupted (9.7.1)"
    within: 60.0   # the domain's short_intention: the walk to the counter and a 20 s drink fit in it
    after: greg_leaves
    plan: {nodes: [{agents: [greg], engagement: momentarily_interrupted}]}
  - name: "DrinkWater is his most likely intention at the counter"
    within: 60.0
    after: greg_leaves
    intention: {human: greg, most_likely: drink_water}
  - name: "back at his part, his node shows working_on_it"
    within: 60.0
    after: greg_back
    plan: {nodes: [{agents: [greg], engagement: working_on_it}]}
  - name: "the goal is achieved: all three brackets assembled (9.6)"
    at: end
    goal: {goal_id: brackets, state: achieved}
  - name: "a short interruption is tolerated: nothing was replanned (re-issues of the policy only)"
    throughout: achieved
    plan: {state: replanning, not: true}
