"""Goal management rules (2.3, 4.3): warnings become one utterance, intentions become help goals."""

from __future__ import annotations

from schemas.enums import GoalState, UiCommandKind
from schemas.goals import GoalRequest, GoalStatus
from schemas.intentions import DivergentBeliefWarning, IntentionEstimate
from schemas.ui import UiCommand
from services.goal_management.rules import GoalManager

from _greg import domain


def estimate(intention, selected=True, human="greg"):
    return IntentionEstimate(human=human, belief_source=human, intentions={intention: 0.9},
                             most_likely_intention=intention, intention_selected=selected)


def test_a_warning_is_said_once():
    gm = GoalManager(domain())
    w = DivergentBeliefWarning(human="greg", intention="drink_water", found_by="target", text="the bottle is empty")
    (u,) = gm.on_warning(w)
    assert u.kind == "warning" and u.addressee == "greg" and "the bottle is empty" in u.text
    assert gm.on_warning(w) == []
    assert gm.on_warning(w.model_copy(update={"human": "max"}))  # another human is told too


def test_a_warning_without_facts_is_a_possible_problem():
    gm = GoalManager(domain())
    (u,) = gm.on_warning(DivergentBeliefWarning(human="greg", found_by="unknown"))
    assert "problem" in u.text


def test_help_goal_after_a_stable_selection():
    d = domain()
    gm = GoalManager(d)
    outs = []
    for _ in range(d.recognition.help_after - 1):
        outs += gm.on_estimate(estimate("drink_water"))
    assert outs == []
    (g,) = gm.on_estimate(estimate("drink_water"))
    assert isinstance(g, GoalRequest)
    assert g.requester == "goal_management" and g.beneficiary == "greg" and g.name == "drink_water"
    assert gm.on_estimate(estimate("drink_water")) == []  # requested once


def test_a_plan_intention_is_no_help_goal():
    """During a MAMDP plan a plan intention (a model instance, 9.7.1) is the shared plan itself: no help
    goal is made of it (it is not a domain intention); a drink after it still is one."""
    d = domain()
    gm = GoalManager(d)
    plan = "robot.assemble.bracket1.surface1-greg.assemble.bracket2.surface2"
    assert all(gm.on_estimate(estimate(plan)) == [] for _ in range(3 * d.recognition.help_after))
    outs = []
    for _ in range(d.recognition.help_after):
        outs += gm.on_estimate(estimate("drink_water"))
    assert [o.name for o in outs] == ["drink_water"]


def test_unselected_estimates_do_not_make_goals():
    gm = GoalManager(domain())
    assert all(gm.on_estimate(estimate("drink_water", selected=False)) == [] for _ in range(20))


def test_changing_intention_cancels_the_previous_help_goal():
    d = domain()
    gm = GoalManager(d)
    for _ in range(d.recognition.help_after):
        outs = gm.on_estimate(estimate("reorder_table"))
    first = outs[-1]
    (cancel,) = gm.on_estimate(estimate("drink_water"))
    assert isinstance(cancel, GoalStatus) and cancel.goal_id == first.goal_id and cancel.state is GoalState.CANCELLED
    for _ in range(d.recognition.help_after - 1):
        outs = gm.on_estimate(estimate("drink_water"))
    assert isinstance(outs[-1], GoalRequest) and outs[-1].name == "drink_water"


def test_cancel_from_the_tablet():
    d = domain()
    gm = GoalManager(d)
    for _ in range(d.recognition.help_after):
        outs = gm.on_estimate(estimate("drink_water"))
    gid = outs[-1].goal_id
    (st,) = gm.on_ui(UiCommand(command_id="c1", kind=UiCommandKind.CANCEL_GOAL, goal_id=gid, user="greg"))
    assert st.state is GoalState.CANCELLED and st.goal_id == gid
    assert all(gm.on_estimate(estimate("drink_water")) == [] for _ in range(10))  # not asked again
    assert gm.on_ui(UiCommand(command_id="c2", kind=UiCommandKind.CANCEL_GOAL, goal_id="other")) == []
