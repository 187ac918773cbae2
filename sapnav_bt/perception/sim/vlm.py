"""Simulated VLM queries: room classification, region matching, sufficiency, verification.

Each answers from the ground-truth evidence of the views it is shown (``evidence.py``) with a
seeded noise model whose accuracy follows that evidence (``docs/perception-sim.md``):

* :class:`SimRoomClassifier` — a posterior over room types from the room-indicative objects in
  view (weighted by ``room_evidence.yaml`` and by their visible fraction) and from how much of
  each functional area's floor is seen.  A narrow corner view therefore gives a flat posterior
  (weak, often wrong answers) and a panorama a sharp one — no flag or view count involved.
* :class:`SimRegionMatcher` — yes when a matching object is visible (recall falling with its
  evidence), false yes growing with poor views of partially matching / confusable objects.
* :class:`SimSufficiencyScorer` — visibility and perspective 1–5 from the candidate's
  visible fraction, pixel size, viewing angle and distance, then ±1 noise.
* :class:`SimTargetVerifier` — right answers with ``p_min + (p_max - p_min) · q`` for the
  view's true (noise-free) quality ``q``; confusable categories accepted more at poor views;
  attributes by difficulty; relations are judged from the true geometry
  (``sim.relations.relation_holds``) towards anchors in view, a guess without one.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache, lru_cache

import numpy as np
import numpy.typing as npt

from ...core.errors import InputError, PerceptionError, UnknownCategoryError
from ...core.types import RELATION_KINDS, Anchor, AttributeSpec, Observation, Relation
from ...core.vocabulary import load_vocabulary
from ...sim.house import HouseObject
from ...sim.relations import is_object_relation, relation_holds
from ..answers import (
    AttributeVerdict,
    Detection,
    RegionMatch,
    RoomClassification,
    RoomTypeScore,
    Sufficiency,
    Verification,
)
from ..protocols import relation_attribute
from .config import SimPerceptionConfig, SufficiencyParams, falloff, lerp, rise
from .evidence import EvidenceCache, ViewEvidence, answer_rng, require_privileged
from .prompts import goal_hints, normalise_prompt, prompt_matcher

F64 = npt.NDArray[np.float64]


# -- phrases --------------------------------------------------------------------------------


def text_words(text: str) -> list[str]:
    cleaned = "".join(ch if ch.isalnum() else " " for ch in text.lower())
    return cleaned.split()


@cache
def _category_phrases() -> dict[tuple[str, ...], str]:
    voc = load_vocabulary()
    table: dict[tuple[str, ...], str] = {}
    for cat, syns in voc.category_synonyms.items():
        for name in (cat, *syns):
            table[tuple(text_words(name))] = cat
    return table


@cache
def _room_phrases() -> dict[tuple[str, ...], str]:
    voc = load_vocabulary()
    table: dict[tuple[str, ...], str] = {}
    for room, syns in voc.room_synonyms.items():
        for name in (room, *syns):
            table[tuple(text_words(name))] = room
    return table


def _longest_match(
    words: list[str], table: dict[tuple[str, ...], str]
) -> tuple[str, int, int] | None:
    """The longest phrase of ``table`` in ``words`` (plural last words allowed)."""
    for n in range(min(4, len(words)), 0, -1):
        for i in range(len(words) - n + 1):
            gram = words[i : i + n]
            cands = [tuple(gram)]
            last = gram[-1]
            for cut in ("es", "s"):
                if last.endswith(cut) and len(last) > len(cut) + 1:
                    cands.append((*gram[:-1], last[: -len(cut)]))
            for c in cands:
                if c in table:
                    return (table[c], i, i + n)
    return None


@lru_cache(maxsize=4096)
def find_category(text: str) -> tuple[str, int, int] | None:
    """The category named in ``text`` (longest match, synonyms allowed) and its word span.

    Memoised: the same few texts are scored every step, and the answer (an immutable tuple)
    depends only on the text and the package vocabulary.
    """
    return _longest_match(text_words(text), _category_phrases())


@lru_cache(maxsize=4096)
def find_room_type(text: str) -> str | None:
    """The room type named in ``text``, if any (memoised like :func:`find_category`)."""
    words = text_words(text)
    cat = find_category(text)
    if cat is not None:  # "kitchen island" names a category, not the kitchen
        words = [*words[: cat[1]], "_", *words[cat[2] :]]
    hit = _longest_match(words, _room_phrases())
    return hit[0] if hit else None


def parse_description(text: str) -> tuple[str, dict[str, str]]:
    """A region description ("a red armchair") → category and attributes by kind.

    Raises ``UnknownCategoryError`` when no vocabulary category is named.
    """
    voc = load_vocabulary()
    hit = find_category(text)
    if hit is None:
        raise UnknownCategoryError(
            f"region description {text!r} names no known category", field="description"
        )
    cat, i0, i1 = hit
    words = text_words(text)
    attrs: dict[str, str] = {}
    for w in words[:i0] + words[i1:]:
        if w in voc.colours:
            attrs["colour"] = w
        elif w in voc.materials:
            attrs["material"] = w
        elif w in voc.sizes:
            attrs["size"] = w
        elif w in voc.shapes:
            attrs["shape"] = w
    return cat, attrs


def _softmax(z: F64) -> F64:
    e = np.exp(z - z.max())
    return np.asarray(e / e.sum(), dtype=np.float64)


def _views_key(views: Sequence[Observation]) -> str:
    parts = []
    for v in views:
        p = require_privileged(v).true_pose
        parts.append(f"{v.step}:{p.x:.3f},{p.y:.3f},{p.yaw:.3f}")
    return ";".join(parts)


# -- room classification --------------------------------------------------------------------


class SimRoomClassifier:
    """Room type(s) from views: a posterior built from objects and floor in sight."""

    def __init__(
        self, config: SimPerceptionConfig | None = None, cache: EvidenceCache | None = None
    ) -> None:
        self.config = config or SimPerceptionConfig()
        self.cache = cache or EvidenceCache(self.config.evidence)

    def logits(self, views: Sequence[Observation]) -> F64:
        """Noise-free logits over the vocabulary's room types for these views.

        A VLM judges the space the camera is in: every piece of evidence (an object, the
        fraction of an area's floor seen) counts with the weight of its room in the views —
        that room's pixels (its objects and floor) over the dominant room's — so a bed
        glimpsed through a hallway's doorway weighs little.
        """
        p = self.config.room_classifier
        evs = [self.cache.get(v) for v in views]
        world = evs[0].world
        pix = np.sum([ev.room_pixels() for ev in evs], axis=0)
        top = float(pix.max()) if pix.size else 0.0
        context = pix / top if top > 0.0 else np.ones_like(pix)
        best: dict[int, float] = {}
        for ev in evs:
            ok = ev.pixels >= p.min_pixel_fraction * ev.image_pixels
            for iid, vis in zip(
                ev.iids[ok].tolist(), ev.visible_fraction[ok].tolist(), strict=True
            ):
                best[iid] = max(best.get(iid, 0.0), vis)
        obj_term = np.zeros(world.n_types, dtype=np.float64)
        if best:
            ids = np.fromiter(best.keys(), dtype=np.int64)
            vis = np.fromiter(best.values(), dtype=np.float64)
            rooms = world.room_of[ids]
            vis = vis * np.where(rooms >= 0, context[np.clip(rooms, 0, None)], 1.0)
            obj_term = vis @ world.indicative[ids]
        cells = np.unique(np.concatenate([ev.floor_cells for ev in evs]))
        floor_term = world.type_fractions(cells, context)
        return np.asarray(p.beta * obj_term + p.gamma * floor_term, dtype=np.float64)

    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        """Every room type the views show enough evidence of (multi-label), best first.

        The question is the paper's "which room types does this view show?". Each type's
        evidence ``z_T`` gets its own model noise; the type named first is the one with the
        highest noisy logit (weak views give weak, often wrong first answers), and every
        other type whose noisy logit reaches ``label_logit`` is named too, so an
        open-plan view of a kitchen and a living area answers both. Each named type states its
        own belief ``sigmoid((s_T − label_logit) / label_scale)``, not a share of one
        distribution, so two types can both be confident.
        """
        if not views:
            raise PerceptionError("classify_room needs at least one view")
        p = self.config.room_classifier
        rng = answer_rng(views[0], "classify_room|" + _views_key(views))
        types = load_vocabulary().room_types
        noisy = self.logits(views) + p.logit_sigma * rng.normal(size=len(types))
        first = int(np.argmax(noisy))
        if rng.random() < p.lapse_rate:
            slip = int(rng.integers(noisy.size))  # a slip, stated with typical confidence
            conf = float(_softmax(noisy).max())
            return RoomClassification(
                room_types=(RoomTypeScore(room_type=types[slip], confidence=conf),)
            )
        belief = 1.0 / (1.0 + np.exp(-(noisy - p.label_logit) / p.label_scale))
        strong = (noisy >= p.label_logit) & (noisy >= noisy.max() - p.label_margin)
        named = {first} | {int(i) for i in np.flatnonzero(strong)}
        answers = [
            RoomTypeScore(room_type=types[i], confidence=float(belief[i])) for i in sorted(named)
        ]
        return RoomClassification(room_types=tuple(answers))


# -- region matching ------------------------------------------------------------------------


class SimRegionMatcher:
    """Does a room's snapshot show the region description ("a red armchair")?"""

    def __init__(
        self, config: SimPerceptionConfig | None = None, cache: EvidenceCache | None = None
    ) -> None:
        self.config = config or SimPerceptionConfig()
        self.cache = cache or EvidenceCache(self.config.evidence)

    def p_yes(self, views: Sequence[Observation], description: str) -> float:
        """Probability of answering yes for these views (before the draw)."""
        p = self.config.region_matcher
        voc = load_vocabulary()
        cat, attrs = parse_description(description)
        conf = voc.confusable(cat)
        best: dict[int, float] = {}
        for v in views:
            ev = self.cache.get(v)
            for i in range(ev.iids.size):
                if ev.pixels[i] < p.min_pixel_fraction * ev.image_pixels:
                    continue
                e = falloff(float(ev.distance[i]), p.dist_mid, p.dist_scale) * rise(
                    float(ev.visible_fraction[i]), p.vis_mid, p.vis_scale
                )
                iid = int(ev.iids[i])
                best[iid] = max(best.get(iid, 0.0), e)
        world = self.cache.get(views[0]).world
        miss = 1.0 - p.fp_base
        for iid, e in best.items():
            ocat = world.categories[int(world.cat_index[iid])]
            obj = world.objects[iid]
            match = all(_has_attribute(obj, k, val) for k, val in attrs.items())
            if ocat == cat and match:
                q = p.r_max * e
            elif ocat == cat:
                q = lerp(p.partial_good, p.partial_poor, 1.0 - e)
            elif ocat in conf:
                q = lerp(p.confusable_good, p.confusable_poor, 1.0 - e)
            else:
                continue
            miss *= 1.0 - q
        return 1.0 - miss

    def match_region(self, views: Sequence[Observation], description: str) -> RegionMatch:
        """Yes / no with the model's probability as confidence."""
        if not views:
            raise PerceptionError("match_region needs at least one view")
        py = self.p_yes(views, description)
        rng = answer_rng(views[0], f"match_region|{description}|{_views_key(views)}")
        yes = bool(rng.random() < py)
        return RegionMatch(match=yes, confidence=float(py if yes else 1.0 - py))


# -- candidates -----------------------------------------------------------------------------


def candidate_position(ev: ViewEvidence, candidate: Detection) -> int | None:
    """Index in ``ev`` of the ground-truth instance under a detection.

    The majority detectable instance under the mask (the box when there is no mask), if it
    covers at least a quarter of it; ``None`` when the detection lies on nothing detectable.
    """
    if candidate.mask is not None and candidate.mask.shape == ev.shape:
        ids = ev.instance[candidate.mask]
    else:
        x0, y0, x1, y1 = candidate.box
        ids = ev.instance[max(y0, 0) : y1, max(x0, 0) : x1].ravel()
    if ids.size == 0:
        return None
    counts = np.bincount(ids, minlength=ev.world.n_ids)
    det = np.zeros(counts.size, dtype=bool)
    det[: ev.world.n_ids] = ev.world.detectable
    counts = np.where(det, counts, 0)
    iid = int(np.argmax(counts))
    if counts[iid] == 0 or counts[iid] < 0.25 * ids.size:
        return None
    return ev.position(iid)


def view_quality(ev: ViewEvidence, pos: int, params: SufficiencyParams) -> tuple[float, float]:
    """Noise-free ``(q_visibility, q_perspective)`` in [0, 1] of a visible instance."""
    px_min = params.px_min_fraction * ev.image_pixels
    px_good = params.px_good_fraction * ev.image_pixels
    px = float(ev.pixels[pos])
    size = 0.0 if px <= px_min else min(1.0, math.log(px / px_min) / math.log(px_good / px_min))
    q_vis = float(ev.visible_fraction[pos]) * size
    iid = int(ev.iids[pos])
    if ev.world.symmetric[iid]:
        f_angle = 1.0
    else:
        f_angle = (0.5 + 0.5 * math.cos(float(ev.angle[pos]))) ** params.angle_power
    q_persp = f_angle * falloff(float(ev.distance[pos]), params.dist_mid, params.dist_scale)
    return q_vis, q_persp


def _to_score(q: float) -> int:
    return int(min(5, max(1, 1 + round(4.0 * q))))


class SimSufficiencyScorer:
    """Visibility and perspective (1–5 each) of a candidate in a view."""

    def __init__(
        self, config: SimPerceptionConfig | None = None, cache: EvidenceCache | None = None
    ) -> None:
        self.config = config or SimPerceptionConfig()
        self.cache = cache or EvidenceCache(self.config.evidence)

    def true_scores(self, observation: Observation, candidate: Detection) -> tuple[int, int]:
        """The noise-free visibility and perspective scores."""
        ev = self.cache.get(observation)
        pos = candidate_position(ev, candidate)
        if pos is None:
            return 1, 1
        qv, qp = view_quality(ev, pos, self.config.sufficiency)
        return _to_score(qv), _to_score(qp)

    def score_view(self, observation: Observation, candidate: Detection) -> Sufficiency:
        """The scores with ``±1`` errors drawn with probability ``noise_prob`` each."""
        vis, persp = self.true_scores(observation, candidate)
        rng = answer_rng(observation, f"sufficiency|{candidate.label}|{candidate.box}")
        noisy = []
        for s in (vis, persp):
            u, sign = rng.random(2)
            if u < self.config.sufficiency.noise_prob:
                s += 1 if sign < 0.5 else -1
            noisy.append(min(5, max(1, s)))
        return Sufficiency(visibility=noisy[0], perspective=noisy[1])


# -- verification ---------------------------------------------------------------------------


class SimTargetVerifier:
    """Category and attribute verification whose accuracy follows the view's true quality."""

    def __init__(
        self, config: SimPerceptionConfig | None = None, cache: EvidenceCache | None = None
    ) -> None:
        self.config = config or SimPerceptionConfig()
        self.cache = cache or EvidenceCache(self.config.evidence)

    def true_quality(self, observation: Observation, candidate: Detection) -> float:
        """``q = (q_vis + q_persp) / 2`` of the candidate (0 when it lies on nothing)."""
        ev = self.cache.get(observation)
        pos = candidate_position(ev, candidate)
        if pos is None:
            return 0.0
        qv, qp = view_quality(ev, pos, self.config.sufficiency)
        return 0.5 * (qv + qp)

    def _p_right(self, kind: str, q: float) -> float:
        p = self.config.verifier
        curves = {
            "colour": p.colour,
            "size": p.size,
            "shape": p.shape,
            "material": p.material,
            "relation": p.relation,
        }
        if kind not in curves:
            # instructions may name kinds the simulated world does not model ("striped")
            raise InputError(
                f"the simulated verifier models {', '.join(curves)} attributes, not {kind!r}",
                field="attributes",
            )
        curve = curves[kind]
        return lerp(curve.p_max, curve.p_min, 1.0 - q)

    def verify(
        self,
        observation: Observation,
        candidate: Detection,
        category: str,
        attributes: Sequence[AttributeSpec] = (),
        relations: Sequence[Relation] = (),
    ) -> Verification:
        """The category verdict and one verdict per attribute, then per relation (seeded).

        ``category`` is a text prompt (a vocabulary name or any phrase, see :mod:`.prompts`).
        With structured ``relations`` the flat ``relation`` attributes among ``attributes``
        are their mirror (``RuleBasedParser.mirror``) and are not judged twice: each relation
        gets one verdict (an ``AttributeVerdict`` whose attribute is the relation's flat form,
        its ``text`` the relation's phrase), after the other attributes' verdicts. A flat
        relation attribute without structured relations is judged as the relation it names.
        """
        pm = prompt_matcher(self.config.detector.phrase_similarity)
        priv = require_privileged(observation)
        asked_p = pm.resolve(
            category, goal_hints(priv.episode.goal).get(normalise_prompt(category))
        )
        asked = asked_p.label
        p = self.config.verifier
        ev = self.cache.get(observation)
        pos = candidate_position(ev, candidate)
        attr_key = ";".join(a.model_dump_json() for a in attributes)
        if relations:
            attr_key += "|rel:" + ";".join(r.model_dump_json() for r in relations)
        rng = answer_rng(
            observation, f"verify|{asked}|{candidate.label}|{candidate.box}|{attr_key}"
        )
        u = rng.random(2 + 2 * len(attributes))
        jitter = rng.normal(0.0, p.confidence_sigma, size=1 + len(attributes))
        # drawn after the attribute draws, which are therefore as before relations existed
        u_rel = rng.random(len(relations))
        jitter_rel = rng.normal(0.0, p.confidence_sigma, size=len(relations))
        judged = [
            (k, a) for k, a in enumerate(attributes) if not (relations and a.kind == "relation")
        ]
        if pos is None:
            cat_ok = bool(u[0] < p.no_object_accept)
            unseen = [(a, float(u[2 + 2 * k])) for k, a in judged] + [
                (relation_attribute(r), float(u_rel[j])) for j, r in enumerate(relations)
            ]
            verdicts = tuple(
                AttributeVerdict(attribute=a, holds=bool(x < p.relation_unseen_yes), confidence=0.5)
                for a, x in unseen
            )
            return Verification(category_match=cat_ok, confidence=0.5, attributes=verdicts)
        qv, qp = view_quality(ev, pos, self.config.sufficiency)
        q = 0.5 * (qv + qp)
        iid = int(ev.iids[pos])
        true_cat = ev.category(pos)
        if pm.covers(asked_p, true_cat):  # a side table is a table
            p_right = lerp(p.p_max, p.p_min, 1.0 - q)
            cat_ok = bool(u[0] < p_right)
        else:
            related = bool(
                pm.similarity(asked_p, true_cat) > 0.0 or true_cat in pm.confusable(asked_p)
            )
            if related:  # a look-alike: a sibling kind, a narrower kind, a confusable
                p_accept = lerp(p.confusable_accept_good, p.confusable_accept_poor, 1.0 - q)
            else:
                p_accept = p.unrelated_accept
            p_right = 1.0 - p_accept
            cat_ok = bool(u[0] < p_accept)
        conf = float(np.clip(p_right + jitter[0], 0.0, 1.0))
        verdicts_l: list[AttributeVerdict] = []
        for k, a in judged:
            if a.kind == "relation":
                rel = flat_relation(a)
                if rel is None:
                    raise InputError(
                        f"unknown relation {a.relation!r} in attribute {a.phrase()!r}",
                        field="attributes",
                    )
                holds, conf_a = self._relation(ev, iid, rel, q, float(u[2 + 2 * k]))
            else:
                holds, conf_a = self._attribute(ev, iid, a, q, float(u[2 + 2 * k]))
            conf_a = float(np.clip(conf_a + jitter[1 + k], 0.0, 1.0))
            verdicts_l.append(AttributeVerdict(attribute=a, holds=holds, confidence=conf_a))
        for j, r in enumerate(relations):
            holds, conf_r = self._relation(ev, iid, r, q, float(u_rel[j]))
            conf_r = float(np.clip(conf_r + jitter_rel[j], 0.0, 1.0))
            verdicts_l.append(
                AttributeVerdict(attribute=relation_attribute(r), holds=holds, confidence=conf_r)
            )
        return Verification(category_match=cat_ok, confidence=conf, attributes=tuple(verdicts_l))

    def attribute_truth(self, ev: ViewEvidence, iid: int, attribute: AttributeSpec) -> bool:
        """Whether a (non-relation) attribute truly holds for an instance (ground truth)."""
        obj = ev.world.objects[iid]
        return _has_attribute(obj, attribute.kind, attribute.value)

    def _attribute(
        self, ev: ViewEvidence, iid: int, attribute: AttributeSpec, q: float, u: float
    ) -> tuple[bool, float]:
        truth = self.attribute_truth(ev, iid, attribute)
        p_right = self._p_right(attribute.kind, q)
        right = bool(u < p_right)
        return (truth if right else not truth), p_right

    # -- relations ------------------------------------------------------------------------
    def anchors_in_view(self, ev: ViewEvidence, iid: int, anchor: Anchor) -> list[int]:
        """Positions in ``ev`` of the objects in view (pixels ≥ the detector's minimum) that
        could be ``anchor``: in the instance's room, a category the anchor's text covers, its
        attributes holding."""
        pm = prompt_matcher(self.config.detector.phrase_similarity)
        prompt = pm.resolve(anchor.category, anchor.vocabulary_matches or None)
        min_px = self.config.detector.min_pixel_fraction * ev.image_pixels
        attrs = [a for a in anchor.attributes if a.kind != "relation"]
        target = ev.world.objects.get(iid)
        room = target.room if isinstance(target, HouseObject) else None
        out: list[int] = []
        for i in range(ev.iids.size):
            other = int(ev.iids[i])
            if other == iid or ev.pixels[i] < min_px:
                continue
            obj = ev.world.objects.get(other)
            if not isinstance(obj, HouseObject):
                continue  # doors are not object anchors
            if room is not None and obj.room != room:
                # a wall stands between them: an annotator (and the episode ground truth,
                # sim/episodes.GroundTruth) does not relate objects of two rooms
                continue
            if not pm.covers(prompt, ev.category(i)):
                continue
            if all(self.attribute_truth(ev, other, a) for a in attrs):
                out.append(i)
        return out

    def relation_truth(
        self, ev: ViewEvidence, iid: int, relation: Relation
    ) -> tuple[bool, float] | None:
        """Whether ``relation`` holds of the instance towards anchors *in view* (by
        :func:`~sapnav_bt.sim.relations.relation_holds`) and the best anchor view quality;
        ``None`` when some anchor has no candidate in view (or the relation is not between
        objects, which the simulated world does not model)."""
        target = ev.world.objects.get(iid)
        if not isinstance(target, HouseObject) or not is_object_relation(relation.relation):
            return None
        slots = [self.anchors_in_view(ev, iid, a) for a in relation.anchors]
        if any(not s for s in slots):
            return None
        objs = ev.world.objects
        combos: list[tuple[int, ...]]
        if len(slots) == 1:
            combos = [(i,) for i in slots[0]]
        else:
            combos = [(i, j) for i in slots[0] for j in slots[1] if i != j]
            if not combos:
                return None
        memo = ev.world.relation_memo
        truth = False
        for c in combos:
            key = (relation.relation, iid, tuple(int(ev.iids[i]) for i in c))
            hit = memo.get(key)
            if hit is None:
                hit = relation_holds(relation.relation, target, [objs[k] for k in key[2]])
                memo[key] = hit
            if hit:
                truth = True
                break
        params = self.config.sufficiency
        q_anchor = max(min(0.5 * sum(view_quality(ev, i, params)) for i in c) for c in combos)
        return truth, q_anchor

    def _relation(
        self, ev: ViewEvidence, iid: int, relation: Relation, q: float, u: float
    ) -> tuple[bool, float]:
        got = self.relation_truth(ev, iid, relation)
        if got is None:  # the anchor is not in view: a guess, biased to "no"
            py = self.config.verifier.relation_unseen_yes
            yes = bool(u < py)
            return yes, py if yes else 1.0 - py
        truth, q_anchor = got
        p_right = self._p_right("relation", 0.5 * (q + q_anchor))
        right = bool(u < p_right)
        return (truth if right else not truth), p_right


def flat_relation(attribute: AttributeSpec) -> Relation | None:
    """The structured relation a flat ``relation`` attribute names ("near" when it names
    none), or ``None`` for an unknown relation word."""
    kind = (attribute.relation or "near").strip().lower().replace(" ", "_")
    if kind not in RELATION_KINDS or kind == "between":
        return None
    return Relation(relation=kind, anchors=(Anchor(category=attribute.value),))


def _has_attribute(obj: object, kind: str, value: str) -> bool:
    """Whether a world object holds an attribute value (``HouseObject.has_attribute``: each of
    several colours counts); doors and other non-objects hold none."""
    return isinstance(obj, HouseObject) and obj.has_attribute(kind, value)
