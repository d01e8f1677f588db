"""Bus adapter of `belief_management`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class BeliefManagementService(SkeletonService):
    name = "belief_management"


SERVICE = BeliefManagementService
