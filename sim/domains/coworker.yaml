# The coworker domain (thesis ch. 6-8, scenario 8.1): a robot and a human clean a table and a
# shelf by throwing every tape into the bin; tapes can be handed over.
# Conventions as in household.yaml: isAt is a location or the holding agent; "none" is the
# value of a relation that holds for no entity (hasObject none).
name: coworker

types:
  entity: null
  agent: entity
  human: agent
  robot: agent
  location: entity
  room: entity
  area: entity
  furniture: entity
  surface: furniture
  table: surface
  shelf: surface
  object: entity
  tape: object
  container: object
  bin: container

attributes:
  isAt:
    observability: fully_observable
    geometric: true
  isOn:
    observability: fully_observable
    geometric: true
  isIn:
    observability: partially_observable
    rule: {kind: container_open}
  isOpen:
    observability: fully_observable
    values: [true, false]
  hasObject:
    observability: fully_observable
  isVisibleBy:
    observability: fully_observable
    geometric: true
  isReachableBy:
    observability: fully_observable
    geometric: true
  isMoving:
    observability: fully_observable
    geometric: true
    values: [true, false]
  isMovingToward:
    observability: fully_observable
    geometric: true
  isOrientedToward:
    observability: fully_observable
    geometric: true
  pose:
    observability: fully_observable
    geometric: true

actions:
  move:
    parameters: {agent: agent, location: location}
    target: $location
    observation: body
    preconditions:
      - {not: [$agent, isAt, $location]}
    postconditions:
      - [$agent, isAt, $location]
  take:
    parameters: {agent: agent, object: tape, location: location}
    target: $object
    observation: hand
    preconditions:
      - [$agent, isAt, $location]
      - [$object, isAt, $location]
      - [$agent, hasObject, none]
    postconditions:
      - [$object, isAt, $agent]
      - [$object, isOn, none]
      - [$agent, hasObject, $object]
  place:
    parameters: {agent: agent, object: tape, location: location}
    target: $location
    observation: hand
    preconditions:
      - [$agent, hasObject, $object]
      - [$agent, isAt, $location]
    postconditions:
      - [$object, isAt, $location]
      - [$agent, hasObject, none]
  throw:
    parameters: {agent: agent, object: tape, bin: bin, location: location}
    target: $bin
    observation: hand
    cost: 1.0
    preconditions:
      - [$agent, hasObject, $object]
      - [$agent, isAt, $location]
      - [$bin, isAt, $location]
    postconditions:
      - [$object, isIn, $bin]
      - [$object, isAt, $location]
      - [$agent, hasObject, none]
  give:
    parameters: {agent: agent, object: tape, receiver: agent}
    target: $receiver
    observation: hand
    cost: 2.0
    preconditions:
      - [$agent, hasObject, $object]
      - [$receiver, hasObject, none]
      - {neq: [$agent, $receiver]}
    postconditions:
      - [$object, isAt, $receiver]
      - [$receiver, hasObject, $object]
      - [$agent, hasObject, none]

contexts: {}

intentions:
  clean_table:
    goal:
      - [tape1, isIn, bin]
      - [tape2, isIn, bin]
      - [tape3, isIn, bin]
    final_action: throw
    relevant: [isAt, isIn, hasObject]

methods:
  - task: clean
    parameters: {}
    subtasks:
      - [throw_tape, tape1]
      - [throw_tape, tape2]
      - [throw_tape, tape3]
  - task: throw_tape
    parameters: {agent: agent, object: tape, bin: bin}
    preconditions:
      - [$object, isAt, $from]
      - [$bin, isAt, $binloc]
    subtasks:
      - [move, $agent, $from]
      - [take, $agent, $object, $from]
      - [move, $agent, $binloc]
      - [throw, $agent, $object, $bin, $binloc]

goals:
  clean:
    task: clean
    description: Throw every tape into the bin (8.1).

body_distance: {close: 1.0, medium: 2.5, far: 5.0}
hand_distance: {close: 0.15, medium: 0.5, far: 1.2}
