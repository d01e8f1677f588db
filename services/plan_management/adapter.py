"""Bus adapter of `plan_management`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class PlanManagementService(SkeletonService):
    name = "plan_management"


SERVICE = PlanManagementService
