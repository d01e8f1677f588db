"""The simulator: pybullet world building, scripted humans, the robot, the timeline (thesis 3.3, 5.2.2.1).

Data folders: ``worlds/`` (scenes), ``domains/`` (actions, attributes, intentions, methods),
``scenarios/`` (a world, agents, a timeline and expectations). See ``docs/scenarios.md``.
"""
