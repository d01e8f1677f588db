"""Bus adapter of `guide`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class GuideService(SkeletonService):
    name = "guide"


SERVICE = GuideService
