"""Perceive: update every map from the new observation. It never acts.

Each tick it (1) updates the geometric maps (obstacles, explored area, heights, frontiers),
(2) scores the image against the goal text and paints it into the value map, and (3) detects
the goal category and merges the detections into the object map.
"""

from __future__ import annotations

from py_trees.common import Status

from ..blackboard.ports import QSSRPort
from ..core.types import Goal, Granularity
from .base import SapNavBehaviour


def goal_text(goal: Goal) -> str:
    """The granularity's goal text for the value-map prompt (VLFM adapted as in the paper)."""
    if goal.granularity == Granularity.SCENE:
        return goal.category
    if goal.granularity == Granularity.ROOM:
        return f"{goal.category} in the {goal.room_type}"
    if goal.granularity == Granularity.REGION:
        return f"{goal.category} in the {goal.room_type} that has {goal.region_description}"
    words = [a.value for a in goal.attributes if a.kind != "relation"]
    rel = [a.phrase() for a in goal.attributes if a.kind == "relation"]
    return " ".join([*words, goal.category, *rel])


class Perceive(SapNavBehaviour):
    """Update maps, value map and object map; always SUCCESS (fails only on bad input)."""

    PORTS = ("world", "perception")
    OPTIONAL_PORTS = ("qssr",)
    READS = ("observation", "goal", "config")
    WRITES = ("events",)

    def __init__(self, name: str | None = None, detect_queries: tuple[str, ...] = ()) -> None:
        super().__init__(name)
        self.detect_queries = detect_queries

    def update(self) -> Status:
        """One map update."""
        obs = self.observation
        goal = self.goal
        world = self.world
        perception = self.perception
        config = self.config
        world.update(obs)
        prompt = config.mapping.values.prompt.format(target=goal_text(goal))
        world.update_value(perception.score_image_text(obs, prompt), obs)
        qssr: QSSRPort | None = self.bb.get("qssr")
        extra = qssr.detection_queries() if qssr is not None else ()
        queries = tuple(dict.fromkeys((goal.category, *self.detect_queries, *extra)))
        detections = perception.detect(obs, queries)
        keep = [d for d in detections if d.label != "door" or goal.category == "door"]
        touched = world.add_detections(keep, obs)
        if qssr is not None:
            qssr.update(obs, detections, perception)
        self.feedback_message = (
            f"{len(detections)} detections, {len(world.objects.candidates())} candidates"
            + (f", touched {touched}" if touched else "")
        )
        return Status.SUCCESS
