"""Bus adapter of `goal_management`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class GoalManagementService(SkeletonService):
    name = "goal_management"


SERVICE = GoalManagementService
