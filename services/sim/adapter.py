"""Bus adapter of `sim`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class SimService(SkeletonService):
    name = "sim"


SERVICE = SimService
