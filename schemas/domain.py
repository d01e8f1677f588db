"""Domain files: attributes and their observability, actions, contexts, intentions, HTN methods.

One representation serves belief updates, intention MDPs, the task planner and the task
executor (thesis 6.6.1): an action is ``(name, preconditions, target, postconditions)`` (3.2.1).

Fact patterns are ``[subject, predicate, value]`` lists whose items may be variables ``$name``.
A precondition list is a conjunction of patterns, ``{not: [s, p, v]}`` (no such fact holds) and
``{neq: [$a, $b]}`` (two bindings differ). Postconditions are patterns whose variables are all
bound by the parameters or the preconditions.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from .enums import DistanceClass, Observability
from .facts import Value
from .planning import SocialRule, TaskSpec
from .teaching import TeacherSettings

Term = str | float | bool
Pattern = Annotated[list[Term], Field(min_length=3, max_length=3)]


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Not(Strict):
    not_: Pattern = Field(alias="not")
    model_config = ConfigDict(extra="forbid", populate_by_name=True)


class Neq(Strict):
    neq: Annotated[list[Term], Field(min_length=2, max_length=2)]


Condition = Pattern | Not | Neq


def _pattern_vars(pattern) -> set[str]:
    """Variables of a pattern, also one inside a pairwise predicate (``isReachableBy:$agent``)."""
    out = set()
    for t in pattern:
        if isinstance(t, str) and t.startswith("$"):
            out.add(t)
        elif isinstance(t, str) and ":$" in t:
            out.add(t.split(":", 1)[1])
    return out


class ObservabilityRule(Strict):
    """When a partially observable attribute is perceived (3.2.1)."""

    kind: Literal["container_open", "touch", "never", "visible"] = Field(
        description=(
            "'container_open': seen only when the container holding it is open and not opaque; "
            "'touch': perceived only when the agent's hand touches the entity; "
            "'never': not perceivable; 'visible': like a fully observable one."
        )
    )


class Attribute(Strict):
    """A predicate of the domain and how agents perceive it."""

    observability: Observability = Observability.FULLY
    rule: ObservabilityRule | None = None
    values: list[Value] | None = Field(default=None, description="Closed set of values, if any.")
    geometric: bool = Field(default=False, description="Computed by situation assessment from geometry.")
    phrases: dict[str, str] = Field(
        default_factory=dict,
        description=(
            "How the robot says a value of this attribute (4.3.1 warnings), keyed by the value ('*' for any): "
            "e.g. {'0': 'the {subject} is empty'}; placeholders {subject}, {value}, {believed}, and {is} ('are' after a plural subject)."
        ),
    )

    @model_validator(mode="after")
    def _rule_matches(self) -> "Attribute":
        if self.observability is Observability.PARTIALLY and self.rule is None:
            raise ValueError("a partially observable attribute needs a rule")
        return self


class CommandSpec(Strict):
    """One robot command of an action's execution (7.3), declared per action in the domain file.

    ``kind`` is a robot command (``move_to``, ``look_at``, ``reach``, ``grasp``, ``release``,
    ``handover``, ``retract``) or ``joint``: the joint part of the action, run by the collaborative
    planner the registry gives for the action and its direction (7.4). ``target`` is a variable of
    the action (``$object``) or an entity id. ``on_failure`` are facts the robot learns when this
    command fails (7.3: "the object will be considered as not reachable"); a variable may follow a
    colon in a predicate (``unreachableBy:$agent``). ``until_moved`` names the variables whose
    entities, when they move, make those facts stale."""

    kind: Literal["move_to", "look_at", "reach", "grasp", "release", "handover", "retract", "joint"]
    target: str | None = None
    on_failure: list[Pattern] = Field(default_factory=list)
    until_moved: list[str] = Field(default_factory=list)


class Action(Strict):
    """``(name, preconditions, target, postconditions)`` with typed parameters."""

    parameters: dict[str, str] = Field(description="Variable name -> entity type (or 'agent', 'human', 'location').")
    target: str = Field(description="Variable whose entity the action acts on, e.g. '$object'.")
    preconditions: list[Condition] = Field(default_factory=list)
    postconditions: list[Pattern] = Field(default_factory=list)
    cost: float = Field(default=1.0, gt=0.0)
    agents: list[str] = Field(default_factory=lambda: ["human", "robot"], description="Who may perform it.")
    observation: Literal["body", "hand", "approach_leave"] = Field(
        default="hand",
        description="Geometric signature used for detection (4.2.3-4.2.4): body distance, hand distance, or hand approach-and-leave.",
    )
    sigma: float | None = Field(
        default=None, gt=0,
        description="Hand-to-target distance (m) under which this action's geometry agrees, instead of the domain's "
                    "recognition.sigma: a hand taking a cookie goes into the box, one closing it stops at the lid.",
    )
    joint: bool = Field(
        default=False, description="A joint action (6.4, 7.4): performed by the agents of `actors` at once, one plan "
                                   "node in the stream of each (give / receive is one node).")
    actors: list[str] | None = Field(
        default=None, description="Parameters naming the agents who perform it (planner, 6.4). Default: the first "
                                  "parameter of an agent type. A joint action names two or more.")
    duration: float | None = Field(
        default=None, gt=0, description="Expected duration in seconds for the plan's schedule and makespan "
                                        "(default: the cost).")
    resources: list[str] = Field(
        default_factory=list, description="Variables naming shared resources the action uses (6.2.1): two actions "
                                          "of different agents on one resource get a causal link (the duster).")
    phrase: str = Field(
        default="", description="How the robot says it (6.3.1), a verb phrase with {parameter} placeholders, each said with its article: "
                                "'place {object} on {surface}' (the table). Agents render as 'me', 'you' or a name.")
    commands: list[CommandSpec] = Field(
        default_factory=list,
        description="The robot commands that execute this action (7.3), in order; empty: the robot cannot execute it.")
    common_knowledge: bool = Field(
        default=False, description="Known by everyone (10.2.1, 'all the basic actions of this domain ... as common "
                                   "knowledge'): never explained, never changes level.")

    @field_validator("target")
    @classmethod
    def _target_is_var(cls, v: str) -> str:
        if not v.startswith("$"):
            raise ValueError(f"target must be a variable like '$object', got '{v}'")
        return v

    @model_validator(mode="after")
    def _vars_bound(self) -> "Action":
        bound = {f"${p}" for p in self.parameters}
        for cond in self.preconditions:
            if isinstance(cond, list):
                bound |= _pattern_vars(cond)
        if self.target not in bound:
            raise ValueError(f"target {self.target} is not a parameter")
        for post in self.postconditions:
            free = sorted(v for v in _pattern_vars(post) if v not in bound)
            if free:
                raise ValueError(f"postcondition {post} uses unbound variable(s) {free}")
        for name in self.actors or ():
            if name not in self.parameters:
                raise ValueError(f"actor '{name}' is not a parameter")
        if self.joint and self.actors is not None and len(self.actors) < 2:
            raise ValueError("a joint action names at least two actors")
        for r in self.resources:
            if r not in bound:
                raise ValueError(f"resource {r} is not a bound variable")
        return self


class Context(Strict):
    """A context variable that motivates intentions (4.2.1)."""

    values: list[Value] = Field(default_factory=lambda: [True, False], min_length=2)
    prior: list[float] | None = Field(default=None, description="Prior over values when not observed.")


class LikertCounts(Strict):
    """Answers of a questionnaire used to learn a context-to-intention table (formula 5.1)."""

    counts: list[int] = Field(min_length=2, description="Number of answers for each Likert level, lowest first.")


class Intention(Strict):
    """A known intention: its goal and the contexts that influence it (4.2.1, 4.2.2)."""

    goal: list[Condition] = Field(min_length=1, description="Facts that hold once the intention is achieved.")
    final_action: str | None = Field(default=None, description="Action whose execution achieves the goal, if any.")
    contexts: list[str] = Field(default_factory=list)
    table: dict[str, float] | None = Field(
        default=None,
        description="P(intention=true | contexts), keyed by 'ctx1=v1,ctx2=v2' ('' for no context).",
    )
    likert: dict[str, LikertCounts] | None = Field(default=None, description="Same keys as table, learnt with 5.1.")
    relevant: list[str] = Field(
        default_factory=list, description="Predicates of the intention's MDP state space (empty: derived from the goal)."
    )
    help_goal: str | None = Field(
        default=None, description="Goal of the domain goal management requests to help with this intention (4.3.2)."
    )
    help_parameters: dict[str, str] = Field(
        default_factory=dict, description="Parameters of the help goal; '$human' is the human whose intention it is."
    )
    description: str = ""
    expected_length: float | None = Field(
        default=None, gt=0, description="Expected time (s) to achieve the intention's goal, precomputed (9.7.1); "
                                        "compared with plan_management.short_intention to tell an interruption from "
                                        "an abandonment.")


class RecognitionSettings(Strict):
    """Knobs of intention and action inference (4.2.2-4.2.4, 4.3.1); defaults are the thesis's tables."""

    delta1: float = Field(default=0.5, ge=0, le=1, description="Threshold delta_1: a selected node has P > delta_1.")
    delta2: float = Field(default=0.1, ge=0, le=1, description="Threshold delta_2: margin over every brother node.")
    action_delta1: float | None = Field(default=None, ge=0, le=1, description="delta_1 for the action layer (default delta1).")
    action_delta2: float | None = Field(default=None, ge=0, le=1, description="delta_2 for the action layer (default delta2).")
    sigma: float = Field(default=0.2, gt=0, description="Hand-to-target distance (m) under which a hand action is performed.")
    sigma_body: float = Field(default=0.9, gt=0, description="Body-to-target distance (m) under which a move is performed.")
    leave_margin: float = Field(default=0.1, ge=0, description="Approach-and-leave: the hand has left once beyond sigma + this.")
    settle_window: float = Field(
        default=0.2, gt=0, description="Seconds a hand must stay within toward_epsilon of its distance to a target to have "
                                       "stopped there (detection of an action the intentions do not favour).")
    reach_extension: float = Field(
        default=0.1, ge=0, description="Metres beyond its rest extension a hand must be from the body to be reaching out.")
    surface_reach: bool = Field(
        default=False, description="A hand action on a furniture top (or a place standing for one) is performed only while "
                                   "the arm reaches out (reach_extension): where people stand close to a work surface the "
                                   "hand at rest hovers over its edge (the brackets domain, 9.6).")
    discount: float = Field(default=0.8, gt=0, lt=1, description="Discount factor of the human MDPs (4.2.2).")
    reward: float = Field(default=1000.0, gt=0, description="Reward of reaching an intention's goal (4.4.3).")
    horizon: int = Field(default=6, ge=0, description="Policy steps simulated to find a future divergent fact (4.3.1).")
    toward_window: float = Field(default=0.5, gt=0, description="Seconds over which a distance variation is measured.")
    toward_epsilon: float = Field(default=0.03, ge=0, description="Metres the distance must shrink over the window to count as 'toward'.")
    toward_table: list[list[float]] = Field(
        default_factory=lambda: [[0.8, 0.2], [0.2, 0.8]],
        description="P(toward | action): rows action=0/1, columns toward=false/true (table 4.3).",
    )
    distance_table: list[list[float]] = Field(
        default_factory=lambda: [[0.16, 0.2, 0.25, 0.39], [0.39, 0.25, 0.2, 0.16]],
        description="P(distance class | action): rows action=0/1, columns close/medium/far/out_of_range (table 4.4).",
    )
    help_after: int = Field(default=5, ge=1, description="Estimates an intention must stay selected before a help goal.")
    max_states: int = Field(default=50000, ge=10, description="Bound on the states of one human MDP.")
    abstraction_width: int = Field(
        default=2, ge=1, description="Objects (beyond those the goal names) kept per instance of a human MDP's abstraction "
                                     "once its exact space passes max_states (9.3.1, 9.3.4).")

    @model_validator(mode="after")
    def _tables(self) -> "RecognitionSettings":
        for name, table, width in (("toward_table", self.toward_table, 2), ("distance_table", self.distance_table, 4)):
            if len(table) != 2 or any(len(row) != width for row in table):
                raise ValueError(f"{name} needs 2 rows (action false/true) of {width} probabilities")
            for row in table:
                if any(p < 0 for p in row) or abs(sum(row) - 1.0) > 1e-6:
                    raise ValueError(f"{name}: each row must be probabilities summing to 1, got {row}")
        return self


class Method(Strict):
    """An HTN method (6.4): decomposes a task into subtasks under preconditions."""

    task: str
    parameters: dict[str, str] = Field(
        default_factory=dict,
        description="Typed variables. The task's arguments bind the names of its `tasks` entry, or else the first "
                    "parameters in order; the others are bound by the preconditions or by search over entities.")
    preconditions: list[Condition] = Field(default_factory=list)
    subtasks: list[list[Term]] = Field(
        description="Each subtask: [name, arg1, arg2, ...] with variables; an action's trailing parameters may be "
                    "left out (bound by its preconditions). An empty list is a method that does nothing (the base "
                    "case of a recursive task).")
    name: str = Field(default="", description="Method name in plans and errors (default: task#index).")


class GoalSpec(Strict):
    """A goal the tablet may give (6.3.2): a task with typed parameters."""

    task: str
    parameters: dict[str, str] = Field(default_factory=dict)
    description: str = ""
    facts: list[Condition] = Field(
        default_factory=list,
        description="What holds once the goal is achieved (plan management checks them, see "
                    "reasoning.htn.goal_holds); variables are the "
                    "goal's parameters; a variable listed in `variables` ranges over its type (in a `not`: no "
                    "entity of that type makes it hold), any other is existential.")
    variables: dict[str, str] = Field(default_factory=dict, description="Types of the goal facts' other variables.")


class DistanceThresholds(Strict):
    """Upper bounds in metres of close / medium / far; beyond far is out_of_range."""

    close: float = Field(gt=0)
    medium: float = Field(gt=0)
    far: float = Field(gt=0)

    @model_validator(mode="after")
    def _ordered(self) -> "DistanceThresholds":
        if not self.close < self.medium < self.far:
            raise ValueError("thresholds must satisfy close < medium < far")
        return self

    def classify(self, distance: float) -> DistanceClass:
        """The distance class of ``distance`` metres (3.4, 4.2.3)."""
        if distance <= self.close:
            return DistanceClass.CLOSE
        if distance <= self.medium:
            return DistanceClass.MEDIUM
        if distance <= self.far:
            return DistanceClass.FAR
        return DistanceClass.OUT_OF_RANGE


class ExecutionSettings(Strict):
    """Knobs of the task executor (7.3) and of the handover behaviours (7.5)."""

    safety_distance: float = Field(
        default=0.3, gt=0,
        description="Metres between a human's body part and the robot's arm (the shoulder-hand segment) under "
                    "which the running motion pauses (7.3 safety rules).")
    handover_timer: float = Field(
        default=5.0, gt=0, description="Seconds of the timer the executor starts on 'wait' (7.5); 'expired' after.")
    max_questions: int = Field(
        default=2, ge=1, description="Unanswered 'engage' questions after which the handover is abandoned.")
    follow_distance: float = Field(
        default=0.15, gt=0, description="Metres the human's shoulder moves before the extended arm is re-aimed (7.1).")
    human_distance: dict[DistanceClass, Literal["close", "far", "out_of_range"]] = Field(
        default_factory=lambda: {DistanceClass.CLOSE: "close", DistanceClass.MEDIUM: "far",
                                 DistanceClass.FAR: "far", DistanceClass.OUT_OF_RANGE: "out_of_range"},
        description="The three human_distance classes of 7.5 from the four body-distance classes (3.4) of the "
                    "human to the robot; a human the robot does not see is out_of_range.")


class PlanManagementSettings(Strict):
    """Knobs of the plan manager (6.5, 6.6.1); a scenario's ``plan_management:`` overrides them one by one.

    The thesis gives no figures: a human node fails when its action is not detected within
    ``inactivity_timeout`` seconds of the moment its causal links held (8.5, "the human stops doing
    his part"), and a goal fails as "human inactive" once ``max_inactive_replans`` replans in a row
    found the same plan with no progress in between."""

    planner: str = Field(default="htn", description="Planner queried on planner/{name} (6.2.2): htn, mamdp, ...")
    inactivity_timeout: float = Field(
        default=20.0, gt=0, description="Seconds a monitored human node may wait for its action before it fails.")
    max_inactive_replans: int = Field(
        default=2, ge=0, description="K: same-plan replans with no progress after which the goal fails (human inactive).")
    max_same_replans: int = Field(
        default=4, ge=1, description="Replans in a row that found the same plan with no node done in between, whatever "
                                     "their cause, after which the goal fails (no progress).")
    max_replans: int = Field(default=12, ge=0, description="Replans of one goal after which it fails, whatever the cause.")
    achieve_grace: float = Field(
        default=3.0, ge=0, description="Seconds after the last node for the goal's facts to hold in the robot's model "
                                       "(belief updates lag the task status); then the plan manager replans.")
    observe_timeout: float | None = Field(
        default=None, gt=0, description="Equal partners: seconds to wait for the human's first action before planning "
                                        "anyway (None: wait for it, 6.3.3).")
    max_nodes: int = Field(default=20000, ge=1, description="Planner budget per query (deterministic).")
    max_seconds: float = Field(default=2.0, gt=0, lt=5.0, description="Planner time budget per query (a safety net).")
    short_intention: float = Field(
        default=60.0, gt=0, description="Task monitoring (9.7.1): an intention whose expected length is at most this "
                                        "many seconds is short (a momentary interruption), longer is long (abandonment).")
    allowed_interruption: float = Field(
        default=90.0, gt=0, description="Task monitoring (9.7.1): seconds a human may be momentarily interrupted before "
                                        "the monitor reports an error.")


class Domain(Strict):
    """A domain file."""

    name: str
    types: dict[str, str | None] = Field(default_factory=dict, description="Entity type -> parent type.")
    attributes: dict[str, Attribute] = Field(default_factory=dict)
    actions: dict[str, Action] = Field(default_factory=dict)
    contexts: dict[str, Context] = Field(default_factory=dict)
    intentions: dict[str, Intention] = Field(default_factory=dict)
    methods: list[Method] = Field(default_factory=list)
    goals: dict[str, GoalSpec] = Field(default_factory=dict)
    tasks: dict[str, TaskSpec] = Field(default_factory=dict, description="Compound tasks of the methods (6.4).")
    social_rules: list[SocialRule] = Field(default_factory=list, description="Weighted social rules (6.4, 10.5.2).")
    nouns: dict[str, str] = Field(
        default_factory=dict,
        description="How the robot names an entity or a type in speech (6.3.1): {work_table: 'the table'}; "
                    "default 'the ' + id with '_' as spaces.")
    body_distance: DistanceThresholds = Field(default_factory=lambda: DistanceThresholds(close=1.0, medium=2.5, far=5.0))
    hand_distance: DistanceThresholds = Field(default_factory=lambda: DistanceThresholds(close=0.15, medium=0.5, far=1.2))
    recognition: RecognitionSettings = Field(default_factory=RecognitionSettings)
    execution: ExecutionSettings = Field(default_factory=ExecutionSettings)
    plan_management: PlanManagementSettings = Field(default_factory=PlanManagementSettings)
    teacher: TeacherSettings = Field(default_factory=TeacherSettings, description="The robot teacher (ch. 10).")

    @model_validator(mode="after")
    def _references(self) -> "Domain":
        for name, intention in self.intentions.items():
            for c in intention.contexts:
                if c not in self.contexts:
                    raise ValueError(f"intention '{name}' uses unknown context '{c}'")
            if intention.final_action and intention.final_action not in self.actions:
                raise ValueError(f"intention '{name}' names unknown final_action '{intention.final_action}'")
        return self

    @model_validator(mode="after")
    def _knowledge_links(self) -> "Domain":
        """Knowledge parameters (10.2.1) name arguments of their task, linked to 'instance' or a known type."""
        for name, spec in self.tasks.items():
            for arg, link in (spec.knowledge or {}).items():
                if arg not in spec.parameters:
                    raise ValueError(f"task '{name}': knowledge parameter '{arg}' is not one of its arguments "
                                     f"({', '.join(spec.parameters) or 'none'})")
                if link != "instance" and self.types and link not in self.types:
                    raise ValueError(f"task '{name}': knowledge parameter '{arg}' links to class '{link}', which is "
                                     "not a type of the domain (use 'instance' for an instance link)")
        return self
