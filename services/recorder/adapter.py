"""Bus adapter of `recorder`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class RecorderService(SkeletonService):
    name = "recorder"


SERVICE = RecorderService
