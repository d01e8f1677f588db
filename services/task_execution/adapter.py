"""Bus adapter of `task_execution`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class TaskExecutionService(SkeletonService):
    name = "task_execution"


SERVICE = TaskExecutionService
