"""Bus adapter of `web`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class WebService(SkeletonService):
    name = "web"


SERVICE = WebService
