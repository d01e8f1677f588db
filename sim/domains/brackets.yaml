# The brackets domain of thesis 9.6: the robot and a human assemble three brackets on three work
# surfaces; to assemble one, an agent cleans the surface, applies glue (the one glue bottle in
# its hand) and fixes the bracket (in its hand) on it. Objects are taken where the agent stands
# and handed over (7.5). The thesis gives no probabilities or durations: the multi-agent MDP
# models (reasoning/mamdp/models/brackets.yaml, `primitives`) declare them, with a failed action
# leaving the state unchanged:
#   move 1.0 / 3 s, take 0.9 / 1 s, clean 0.9 / 4 s, glue 0.9 / 2 s, fix 0.8 / 3 s,
#   give (handover) 0.95 / 2 s.
# The costs and durations below are the same (a test checks it), and so are the effects: the
# flat model of that file is these actions (tests/mamdp/test_brackets_domain.py). The robot's
# commands (docs/executor.md): move_to the location; a step to the object, reach, grasp, retract to
# take; a reach of the
# surface's top and a retract to clean or glue; a reach, a release and a retract to fix (the
# bracket stays on the surface); give is the handover (joint).
# Conventions as in household.yaml: isAt is a location or the holding agent. A work surface is
# named by its location id (surface1 .. surface3), which carries its status.
name: brackets

types:
  entity: null
  agent: entity
  human: agent
  robot: agent
  location: entity
  room: entity
  furniture: entity
  surface: furniture
  table: surface
  counter: surface
  work_surface: surface
  object: entity
  item: object
  bracket: item
  glue: item
  vessel: item
  glass: vessel
  bottle: vessel
  shelf: surface
  manual: item

attributes:
  isAt:
    observability: fully_observable
    geometric: true
  isOn:
    observability: fully_observable
    geometric: true
  status:
    observability: fully_observable
    values: [none, cleaned, glued, completed]
    phrases: {"*": "the {subject} is {value}"}
  isMoving:
    observability: fully_observable
    geometric: true
    values: [true, false]
  pose:
    observability: fully_observable
    geometric: true
  # Greg's drink (9.7.1) and his long unrelated intention, as in household.yaml.
  capacity:
    observability: partially_observable
    rule: {kind: container_open}
    values: [0, 1]
    phrases: {"0": "the {subject} {is} empty", "1": "the {subject} {is} full"}
  hasDrunk:
    observability: fully_observable
    values: [true, false]
  isReading:
    observability: fully_observable

actions:
  move:
    parameters: {agent: agent, location: location}
    target: $location
    observation: body
    cost: 3.0
    duration: 3.0
    preconditions:
      - {not: [$agent, isAt, $location]}
    postconditions:
      - [$agent, isAt, $location]
    phrase: go to {location}
    commands:
      - {kind: move_to, target: $location}
  take:
    parameters: {agent: agent, object: item}
    target: $object
    observation: hand
    cost: 1.0
    duration: 1.0
    preconditions:
      - [$agent, isAt, $place]
      - [$object, isAt, $place]
    postconditions:
      - [$object, isAt, $agent]
    phrase: take {object}
    commands:
      - {kind: move_to, target: $object}   # a step up to it, inside the location (the table is 1.2 m long)
      - kind: reach
        target: $object
        on_failure: [[$object, "unreachableBy:$agent", true]]
        until_moved: [$agent, $object]
      - kind: grasp
        target: $object
        on_failure: [[$object, isAt, unknown]]
      - {kind: retract}
  clean:
    parameters: {agent: agent, surface: location}
    target: $surface
    observation: hand
    cost: 4.0
    duration: 4.0
    preconditions:
      - [$agent, isAt, $surface]
      - [$surface, status, none]
    postconditions:
      - [$surface, status, cleaned]
    phrase: clean {surface}
    commands:   # the hand wipes the top of the surface's furniture (the location stands for it)
      - kind: reach
        target: $surface
        on_failure: [[$surface, "unreachableBy:$agent", true]]
        until_moved: [$agent]
      - {kind: retract}
  glue:
    parameters: {agent: agent, surface: location}
    target: $surface
    observation: hand
    cost: 2.0
    duration: 2.0
    preconditions:
      - [$agent, isAt, $surface]
      - [$surface, status, cleaned]
      - [glue, isAt, $agent]
    postconditions:
      - [$surface, status, glued]
    phrase: apply glue to {surface}
    commands:   # the hand holding the glue over the surface
      - kind: reach
        target: $surface
        on_failure: [[$surface, "unreachableBy:$agent", true]]
        until_moved: [$agent]
      - {kind: retract}
  fix:
    parameters: {agent: agent, bracket: bracket}
    target: $surface   # where the hand goes (the bracket is in it): what intention recognition observes
    observation: hand
    cost: 3.0
    duration: 3.0
    preconditions:
      - [$agent, isAt, $surface]
      - [$surface, status, glued]
      - [$bracket, isAt, $agent]
    postconditions:
      - [$surface, status, completed]
      - [$bracket, isAt, $surface]
    phrase: fix {bracket}
    commands:   # $surface: where the robot stands, bound by the preconditions when the task starts
      - kind: reach
        target: $surface
        on_failure: [[$surface, "unreachableBy:$agent", true]]
        until_moved: [$agent]
      - {kind: release, target: $bracket}   # the bracket (not the glue it may also hold) stays on the top
      - {kind: retract}
  give:
    parameters: {agent: agent, object: item, receiver: agent}
    target: $receiver
    observation: hand
    joint: true
    actors: [agent, receiver]
    cost: 2.0
    duration: 2.0
    preconditions:
      - [$agent, isAt, $place]
      - [$receiver, isAt, $place]
      - [$object, isAt, $agent]
      - {neq: [$agent, $receiver]}
    postconditions:
      - [$object, isAt, $receiver]
    phrase: give {object} to {receiver}
    commands:
      - {kind: joint}   # a handover, robot -> human or human -> robot (7.5)

  # Greg's drink of 9.7.1 (as in household.yaml: a bottle fills the glass, one drinks from it) and
  # his long unrelated intention (reading the manual on the shelf). None of them is in the MAMDP
  # models: the plan's intentions give them no weight (docs/mamdp.md, 9.7.1).
  fill:
    parameters: {agent: human, container: glass, source: bottle}
    target: $container
    observation: approach_leave
    cost: 2.0
    duration: 2.0
    preconditions:
      - [$source, isAt, $agent]
      - [$source, capacity, 1]
      - [$agent, isAt, $place]
      - [$container, isAt, $place]
    postconditions:
      - [$container, capacity, 1]
      - [$source, capacity, 0]      # a bottle holds one glass of water (4.4.1)
    phrase: fill {container}
  drink:
    parameters: {agent: human, container: glass}
    target: $container
    observation: hand
    cost: 2.0
    duration: 2.0
    preconditions:
      - [$agent, isAt, $place]
      - [$container, isAt, $place]
      - [$container, capacity, 1]
    postconditions:
      - [$container, capacity, 0]
      - [$agent, hasDrunk, true]
    phrase: drink from {container}
  read:
    parameters: {agent: human, book: manual}
    target: $book
    observation: hand
    cost: 1.0
    duration: 1.0
    preconditions:
      - [$book, isAt, $agent]
    postconditions:
      - [$agent, isReading, $book]
    phrase: read {book}

contexts: {}

# The domain's own intentions, with their expected lengths (9.7.1, seconds; the thesis gives no
# figures). drink_water is Greg's short drink of 9.7.1 (walk to the counter, take the bottle, fill
# the glass, drink: about 20 s); read_manual is a long unrelated intention (15 minutes).
intentions:
  drink_water:
    goal:
      - [$human, hasDrunk, true]
    final_action: drink
    expected_length: 20.0
    relevant: [isAt, capacity]
    description: Greg stops for a drink of water (9.7.1), shorter than the allowed interruption.
  read_manual:
    goal:
      - [$human, isReading, manual]
    final_action: read
    expected_length: 900.0
    relevant: [isAt, isReading]
    description: Greg goes to read the manual on the shelf, a long intention unrelated to the task (9.7.1).

goals:
  assemble_brackets:
    task: assemble_all_brackets
    description: Assemble the three brackets on the three work surfaces (9.6), planned by the multi-agent MDP.
    facts:
      - [surface1, status, completed]
      - [surface2, status, completed]
      - [surface3, status, completed]

# Intention inference (4.2.2-4.2.4), as household.yaml; max_states keeps the domain intentions'
# MDPs small (they see the brackets and the glue, which Greg can also take).
recognition:
  discount: 0.4
  delta1: 0.5
  delta2: 0.25
  max_states: 4000
  # standing at a work surface, a hand at rest hovers over its edge (7 cm from its top, measured in
  # the simulator): clean, glue and fix are the hand reaching out onto it
  surface_reach: true

# Task monitoring (9.7.1; the thesis gives no figures): an intention expected to take at most
# 60 s (a drink of water) is a momentary interruption, tolerated for 90 s; a longer one is an
# abandonment. The plan manager runs the multi-agent MDP (docs/mamdp.md).
plan_management:
  planner: mamdp
  short_intention: 60.0
  allowed_interruption: 90.0
  max_seconds: 4.5          # the first query solves the whole hierarchy (about 1 s of CPU, docs/mamdp.md)

nouns:
  surface1: the first surface
  surface2: the second surface
  surface3: the third surface
  glue: the glue
