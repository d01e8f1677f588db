"""Detecting hand actions on one object that differ by where the hand goes (4.2.4, 5.2.2.3).

Max stands at the table of the cookie scenario (world ``household_cookie``) in front of the open
cookie box, the water bottle next to it. Eating a cookie and closing the box have the same target:
the hand *in* the box (the action's own ``sigma``, 5 cm) eats; a hand that stops at the lid closes
it, even though closing helps none of Max's intentions and the IG prefers taking the bottle.
"""

from __future__ import annotations

from _greg import GregRun, domain

TOP = 0.72
BOX = (3.85, 2.3, TOP + 0.05)
LID = (3.85, 2.3, TOP + 0.12)
BOTTLE = (4.05, 2.45, TOP + 0.13)
MUG = (3.6, 2.7, TOP + 0.05)
COOKIES = (6.0, 0.3, 1.03)


def beliefs(capacity=1.0):
    b = {("max", "isAt"): "table", ("max", "hasObject"): "none", ("max", "isInRoom"): "living_room",
         ("cookie_box", "isAt"): "table", ("cookie_box", "isOpen"): True, ("cookie_box", "capacity"): capacity,
         ("water_bottle", "isAt"): "table", ("water_bottle", "capacity"): 1.0,
         ("mug", "isAt"): "table", ("mug", "capacity"): 0.0, ("cookies", "isAt"): "kitchen",
         ("robot", "isAt"): "sofa", ("robot", "hasObject"): "none"}
    return {"max": dict(b), "robot": dict(b)}


def run(capacity=1.0):
    r = GregRun(world_name="household_cookie", human="max", beliefs=beliefs(capacity),
                objects={"cookie_box": BOX, "water_bottle": BOTTLE, "mug": MUG, "cookies": COOKIES},
                body=(3.85, 1.75), intentions=("eat_cookie", "drink_water", "fill_cookie_box"))
    r.wait(1.0)  # at rest: the tracker learns how far the hand is from the body
    return r


def actions(r):
    return [(d.action, d.target) for d in r.detected]


def test_the_domain_gives_eating_a_tighter_sigma_than_closing():
    dom = domain()
    assert dom.actions["eat_cookie"].sigma == 0.05 and dom.actions["close"].sigma is None
    assert dom.recognition.sigma == 0.2
    # boxes are opened and filled, not carried: no take of the cookie box is ever grounded
    assert dom.actions["take"].parameters["object"] == "item" and dom.types["cookie_box"] == "box"


def test_a_hand_into_the_full_box_eats_and_passing_the_lid_closes_nothing():
    r = run()
    r.reach(LID, stop=0.0, speed=0.6)   # on the way in the hand crosses the lid's height...
    r.reach(BOX)                         # ...without stopping, down into the box
    r.wait(0.3)
    assert actions(r) == [("eat_cookie", "cookie_box")]
    assert r.beliefs["max"][("cookie_box", "capacity")] == 0


def test_a_hand_that_stops_at_the_lid_closes_the_box_the_ig_did_not_favour():
    r = run()
    r.reach(LID)
    last = r.last().estimate
    r.wait(0.5)
    assert actions(r) == [("close", "cookie_box")], actions(r)
    # the IG alone would not have said so: closing helps no intention
    assert last.actions[last.most_likely_action] > last.actions.get("close(max,cookie_box,table)", 0.0)


def test_a_hand_resting_by_the_box_does_nothing():
    r = run(capacity=0.0)
    r.hand = (BOX[0], BOX[1] - 0.15, BOX[2] + 0.1)  # held there without reaching out: arm at rest
    r.body = (BOX[0] - 0.2, BOX[1] - 0.1)
    r.wait(1.5)
    assert actions(r) == []
