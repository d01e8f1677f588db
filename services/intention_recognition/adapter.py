"""Bus adapter of `intention_recognition`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class IntentionRecognitionService(SkeletonService):
    name = "intention_recognition"


SERVICE = IntentionRecognitionService
