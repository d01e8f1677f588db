"""Bus adapter of `situation_assessment`. Skeleton until its issue lands: wired, validated, acking ticks."""

from services._skeleton import SkeletonService


class SituationAssessmentService(SkeletonService):
    name = "situation_assessment"


SERVICE = SituationAssessmentService
