"""The OpenAI-compatible VLM backend against a real local HTTP server (tests/perception/conftest).

Checks request shapes (the fake server asserts them), answers for every query type, token
accounting, the transport and answer fault paths, and that the API key never leaks.
"""

from __future__ import annotations

import base64
import logging
import secrets
import socket
import sys
from typing import Any

import cv2
import numpy as np
import pytest

from sapnav_bt.core.errors import InputError, ModelServerError, UnknownCategoryError
from sapnav_bt.core.types import Anchor, AttributeSpec, Granularity, Observation, Pose, Relation
from sapnav_bt.perception.answers import CallStats, Detection
from sapnav_bt.perception.openai import (
    ChatClient,
    OpenAIConfig,
    OpenAIVLM,
    crop_candidate,
    encode_image,
    highlight_candidate,
    load_prompt,
    stitch_views,
)
from sapnav_bt.perception.suite import PerceptionSuite

fake = sys.modules["fake_openai_server"]  # loaded by conftest.py
Reply = fake.Reply
KEY_ENV = "SAPNAV_TEST_VLM_KEY"

H, W = 48, 64


def _config(server: Any, **kw: Any) -> OpenAIConfig:
    base: dict[str, Any] = {
        "base_url": server.base_url,
        "model": server.model,
        "api_key_env": KEY_ENV,
        "timeout_s": 0.5,
        "max_retries": 2,
        "backoff_initial_s": 0.001,
        "backoff_max_s": 0.01,
        "max_schema_retries": 2,
        "max_response_bytes": 4096,
    }
    base.update(kw)
    return OpenAIConfig(**base)


def _obs(seed: int = 0) -> Observation:
    rng = np.random.default_rng(seed)
    rgb = rng.integers(0, 255, size=(H, W, 3), dtype=np.uint8)
    return Observation(rgb=rgb, depth=np.ones((H, W), np.float32), pose=Pose(x=0.0, y=0.0))


def _det() -> Detection:
    mask = np.zeros((H, W), bool)
    mask[12:30, 20:40] = True
    return Detection(label="chair", score=0.8, box=(18, 10, 42, 32), mask=mask)


@pytest.fixture
def vlm(fake_server: Any, monkeypatch: pytest.MonkeyPatch) -> OpenAIVLM:
    monkeypatch.delenv(KEY_ENV, raising=False)
    return OpenAIVLM(_config(fake_server))


def _user_text(request: dict[str, Any]) -> str:
    user = next(m for m in request["messages"] if m["role"] == "user")
    return "".join(p["text"] for p in user["content"] if p["type"] == "text")


# -- normal answers -------------------------------------------------------------------------
def test_classify_room_sends_one_panorama_and_the_vocabulary(
    fake_server: Any, vlm: OpenAIVLM
) -> None:
    stats = CallStats()
    vlm.bind_stats(stats)
    fake_server.answer(
        {
            "room_types": [
                {"room_type": "kitchen", "confidence": 0.3},
                {"room_type": "dining room", "confidence": 0.6},
            ]
        },
        expect_schema="classify_room",
        expect_images=1,
    )
    out = vlm.classify_room([_obs(0), _obs(1), _obs(2)])
    assert out.best == "dining room"
    assert [r.room_type for r in out.room_types] == ["dining room", "kitchen"]
    req = fake_server.requests[0]
    schema = req["response_format"]["json_schema"]["schema"]
    enum = schema["properties"]["room_types"]["items"]["properties"]["room_type"]["enum"]
    assert "bedroom" in enum and "garage" in enum
    assert "laundry room" in _user_text(req) and "3 consecutive views" in _user_text(req)
    url = next(p for p in req["messages"][1]["content"] if p["type"] == "image_url")
    raw = base64.b64decode(url["image_url"]["url"].split(",", 1)[1])
    pano = cv2.imdecode(np.frombuffer(raw, np.uint8), cv2.IMREAD_COLOR)
    assert pano is not None
    assert pano.shape[:2] == (H, 3 * W)  # three frames side by side
    assert stats.get("classify_room").prompt_tokens == 100
    assert stats.get("classify_room").completion_tokens == 10


def test_match_region(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer(
        {"match": True, "confidence": 0.9}, expect_schema="match_region", expect_images=1
    )
    out = vlm.match_region([_obs()], "has a crib beside the window")
    assert out.match and out.confidence == pytest.approx(0.9)
    assert "has a crib beside the window" in _user_text(fake_server.requests[0])


def test_sufficiency_sends_highlight_and_crop(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer(
        {"visibility": 4, "perspective": 3}, expect_schema="sufficiency", expect_images=2
    )
    out = vlm.score_view(_obs(), _det())
    assert (out.visibility, out.perspective, out.score) == (4, 3, 7)
    assert '"chair"' in _user_text(fake_server.requests[0])


def test_verify_checks_each_attribute_after_the_category(fake_server: Any, vlm: OpenAIVLM) -> None:
    stats = CallStats()
    vlm.bind_stats(stats)
    attrs = (
        AttributeSpec(kind="colour", value="red"),
        AttributeSpec(kind="relation", value="bed", relation="near"),
    )
    fake_server.answer(
        {"match": True, "confidence": 0.8}, expect_schema="verify_category", expect_images=2
    )
    fake_server.answer({"holds": True, "confidence": 0.7}, expect_schema="verify_attribute")
    fake_server.answer({"holds": False, "confidence": 0.6}, expect_schema="verify_attribute")
    out = vlm.verify(_obs(), _det(), "chair", attrs)
    assert out.category_match and not out.accepted
    assert [a.holds for a in out.attributes] == [True, False]
    assert out.attributes[1].attribute == attrs[1]
    assert "near the bed" in _user_text(fake_server.requests[2])
    assert stats.get("verify").prompt_tokens == 300


def test_verify_asks_the_relations_in_one_question(fake_server: Any, vlm: OpenAIVLM) -> None:
    on_ns = Relation(relation="on", anchors=(Anchor(category="nightstand"),))
    left_bed = Relation(
        relation="left_of",
        anchors=(
            Anchor(category="bed", attributes=(AttributeSpec(kind="colour", value="white"),)),
        ),
    )
    attrs = (
        AttributeSpec(kind="colour", value="red"),
        AttributeSpec(kind="relation", value="nightstand", relation="on"),  # the mirror
        AttributeSpec(kind="relation", value="bed", relation="left_of"),
    )
    fake_server.answer({"match": True, "confidence": 0.8}, expect_schema="verify_category")
    fake_server.answer({"holds": True, "confidence": 0.7}, expect_schema="verify_attribute")
    fake_server.answer(
        {"verdicts": [{"holds": True, "confidence": 0.9}, {"holds": False, "confidence": 0.6}]},
        expect_schema="verify_relations",
        expect_images=2,
    )
    out = vlm.verify(_obs(), _det(), "lamp", attrs, relations=(on_ns, left_bed))
    assert len(fake_server.requests) == 3  # the flat mirrors are not asked again
    text = _user_text(fake_server.requests[2])
    assert "Is this the lamp, on the nightstand, to the left of the white bed?" in text
    assert "1. on the nightstand" in text and "2. to the left of the white bed" in text
    assert [a.holds for a in out.attributes] == [True, True, False]
    assert out.attributes[2].attribute.relation == "left_of"
    assert out.attributes[2].attribute.text == "to the left of the white bed"
    assert out.category_match and not out.accepted


def test_verify_relations_reasks_on_a_wrong_verdict_count(fake_server: Any, vlm: OpenAIVLM) -> None:
    near = Relation(relation="near", anchors=(Anchor(category="bed"),))
    fake_server.answer({"match": True, "confidence": 0.8})
    fake_server.answer({"verdicts": []})  # off-schema: no verdict
    fake_server.answer({"verdicts": [{"holds": True, "confidence": 0.9}]})
    out = vlm.verify(_obs(), _det(), "chair", (), relations=(near,))
    assert out.accepted and len(fake_server.requests) == 3


def test_verify_skips_attributes_when_category_rejected(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer({"match": False, "confidence": 0.9}, expect_schema="verify_category")
    out = vlm.verify(_obs(), _det(), "sofa", (AttributeSpec(kind="colour", value="red"),))
    assert not out.category_match and out.attributes == () and not out.accepted
    assert len(fake_server.requests) == 1


def test_verify_accepts_when_all_hold(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer({"match": True, "confidence": 0.8})
    fake_server.answer({"holds": True, "confidence": 0.7})
    out = vlm.verify(_obs(), _det(), "chair", (AttributeSpec(kind="material", value="wood"),))
    assert out.accepted


def test_parse_canonicalises_through_the_vocabulary(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer(
        {
            "granularity": "instance",
            "category": "Couches",
            "room_type": "Lounge",
            "region_description": None,
            "attributes": [
                {"kind": "colour", "value": "Red", "relation": None},
                {"kind": "relation", "value": "tv", "relation": "near"},
            ],
        },
        expect_schema="parse_instruction",
        expect_images=0,
    )
    goal = vlm.parse("Find the red couch near the TV in the lounge")
    assert goal.granularity is Granularity.INSTANCE
    assert goal.category == "sofa" and goal.room_type == "living room"
    assert goal.attributes[0] == AttributeSpec(kind="colour", value="red")
    assert goal.attributes[1].relation == "near" and goal.attributes[1].value == "tv"
    assert "Find the red couch near the TV" in _user_text(fake_server.requests[0])


def test_parse_keeps_an_unknown_category_and_rejects_an_unknown_room(
    fake_server: Any, vlm: OpenAIVLM
) -> None:
    reply = {
        "granularity": "scene",
        "category": "Pool Tables",
        "room_type": None,
        "other_room_types": [],
        "region_description": None,
        "attributes": [],
        "relations": [],
    }
    fake_server.answer(reply)
    goal = vlm.parse("Find the pool table")
    assert goal.category == "pool table" and goal.vocabulary_matches == ("table",)
    fake_server.answer({**reply, "category": "sofaa"})
    assert vlm.parse("Find the sofaa").category == "sofa"  # one typo from a vocabulary word
    fake_server.answer({**reply, "granularity": "room", "room_type": "dungeon"})
    with pytest.raises(UnknownCategoryError, match=r"dungeon.*nearest") as info:
        vlm.parse("Find the sofa in the dungeon")
    assert isinstance(info.value, InputError)
    with pytest.raises(InputError, match="empty"):
        vlm.parse("   ")


def test_parse_inconsistent_level_is_reasked(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer(
        {
            "granularity": "room",
            "category": "lamp",
            "room_type": None,
            "region_description": None,
            "attributes": [],
        }
    )
    fake_server.answer(
        {
            "granularity": "room",
            "category": "lamp",
            "room_type": "bedroom",
            "region_description": None,
            "attributes": [],
        }
    )
    goal = vlm.parse("Find the lamp in the bedroom")
    assert goal.room_type == "bedroom" and len(fake_server.requests) == 2


def test_json_object_mode_puts_the_schema_in_the_prompt(fake_server: Any) -> None:
    v = OpenAIVLM(_config(fake_server, use_json_schema=False))
    fake_server.answer({"visibility": 2, "perspective": 5})
    assert v.score_view(_obs(), _det()).score == 7
    req = fake_server.requests[0]
    assert req["response_format"] == {"type": "json_object"}
    assert '"visibility"' in _user_text(req)


def test_suite_binds_stats_and_counts_tokens(fake_server: Any, vlm: OpenAIVLM) -> None:
    suite = PerceptionSuite(vlm, vlm, vlm, vlm, vlm, vlm, vlm, vlm)  # type: ignore[arg-type]
    fake_server.answer({"visibility": 5, "perspective": 5})
    suite.score_sufficiency(_obs(), _det())
    suite.score_sufficiency(_obs(), _det())  # cached: no second request
    q = suite.stats.get("sufficiency")
    assert (q.calls, q.cache_hits, q.prompt_tokens) == (1, 1, 100)
    assert len(fake_server.requests) == 1


def test_key_header_only_when_env_set(fake_server: Any, monkeypatch: pytest.MonkeyPatch) -> None:
    v = OpenAIVLM(_config(fake_server))
    monkeypatch.delenv(KEY_ENV, raising=False)
    fake_server.answer({"match": True, "confidence": 1.0})
    v.match_region([_obs()], "x")
    assert "authorization" not in fake_server.headers[-1]
    monkeypatch.setenv(KEY_ENV, "sk-test-123")
    fake_server.expected_key = "sk-test-123"  # the server checks the header value
    fake_server.answer({"match": True, "confidence": 1.0})
    v.match_region([_obs(1)], "x")
    assert fake_server.headers[-1]["authorization"] == "Bearer sk-test-123"


# -- transport faults ------------------------------------------------------------------------
def test_slow_reply_times_out_then_succeeds(fake_server: Any) -> None:
    v = OpenAIVLM(_config(fake_server, timeout_s=0.2))
    fake_server.push(Reply(content={"match": True, "confidence": 0.5}, delay_s=0.6))
    fake_server.answer({"match": True, "confidence": 0.5})
    assert v.match_region([_obs()], "x").match
    assert len(fake_server.requests) == 2


def test_slow_forever_is_a_model_server_error(fake_server: Any) -> None:
    v = OpenAIVLM(_config(fake_server, timeout_s=0.15, max_retries=1))
    for _ in range(2):
        fake_server.push(Reply(content={"match": True, "confidence": 0.5}, delay_s=0.5))
    with pytest.raises(ModelServerError, match="timed out") as info:
        v.match_region([_obs()], "x")
    assert fake_server.base_url in str(info.value) and "match_region" in str(info.value)


def test_429_with_retry_after_is_honoured(fake_server: Any) -> None:
    slept: list[float] = []
    client = ChatClient(_config(fake_server, backoff_max_s=5.0), sleep=slept.append)
    fake_server.push(Reply(status=429, headers={"Retry-After": "2"}))
    fake_server.push(Reply(status=429, headers={"Retry-After": "100"}))  # capped
    fake_server.answer({"ok": True})
    data, usage = client.complete_json("q", [{"role": "user", "content": "hi"}], {}, "s")
    assert data == {"ok": True} and usage.prompt_tokens == 100
    assert slept == [2.0, 5.0]


def test_500_then_success_uses_backoff(fake_server: Any) -> None:
    slept: list[float] = []
    cfg = _config(fake_server, backoff_initial_s=0.1, backoff_max_s=1.0, max_retries=3)
    client = ChatClient(cfg, sleep=slept.append)
    fake_server.push(Reply(status=500), Reply(status=503), Reply(status=502))
    fake_server.answer({"ok": 1})
    assert client.complete_json("q", [{"role": "user", "content": "x"}], {}, "s")[0] == {"ok": 1}
    assert len(slept) == 3
    for i, s in enumerate(slept):  # exponential with jitter in [0.5, 1] × base
        assert 0.05 * 2**i <= s <= 0.1 * 2**i


def test_500_forever_names_url_and_query(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.push(*[Reply(status=500) for _ in range(3)])
    with pytest.raises(ModelServerError) as info:
        vlm.score_view(_obs(), _det())
    msg = str(info.value)
    assert fake_server.base_url + "/chat/completions" in msg
    assert "'sufficiency'" in msg and "HTTP 500" in msg and "scripted 500" in msg
    assert len(fake_server.requests) == 3  # 1 + max_retries


def _dead_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_connection_refused_names_url() -> None:
    cfg = OpenAIConfig(
        base_url=f"http://127.0.0.1:{_dead_port()}/v1",
        model="m",
        max_retries=1,
        backoff_initial_s=0.001,
        backoff_max_s=0.001,
    )
    with pytest.raises(ModelServerError, match="connection failed") as info:
        OpenAIVLM(cfg).match_region([_obs()], "x")
    assert cfg.chat_url in str(info.value)


@pytest.mark.parametrize("status", [400, 401, 403, 404])
def test_client_errors_are_not_retried(fake_server: Any, vlm: OpenAIVLM, status: int) -> None:
    fake_server.push(Reply(status=status))
    with pytest.raises(ModelServerError, match=f"HTTP {status}.*scripted {status}"):
        vlm.match_region([_obs()], "x")
    assert len(fake_server.requests) == 1


def test_oversized_reply_is_refused(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer({"match": True, "confidence": 0.5, "pad": "x" * 10_000})
    with pytest.raises(ModelServerError, match="max_response_bytes"):
        vlm.match_region([_obs()], "x")


# -- answer faults ---------------------------------------------------------------------------
def test_malformed_json_is_reasked_with_a_correction(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer('{"visibility": 4, "perspective":')
    fake_server.answer({"visibility": 4, "perspective": 2})
    assert vlm.score_view(_obs(), _det()).score == 6
    second = fake_server.requests[1]["messages"]
    assert second[-2]["role"] == "assistant" and second[-2]["content"].startswith('{"vis')
    assert second[-1]["role"] == "user" and "not valid JSON" in second[-1]["content"]


def test_fenced_json_is_accepted(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer('```json\n{"match": false, "confidence": 0.25}\n```')
    assert vlm.match_region([_obs()], "x").confidence == 0.25
    assert len(fake_server.requests) == 1


def test_off_schema_score_is_reasked(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer({"visibility": 9, "perspective": 3})
    fake_server.answer({"visibility": 5, "perspective": 3})
    assert vlm.score_view(_obs(), _det()).visibility == 5
    assert "visibility" in fake_server.requests[1]["messages"][-1]["content"]


def test_unknown_room_type_is_reasked(fake_server: Any, vlm: OpenAIVLM) -> None:
    fake_server.answer({"room_types": [{"room_type": "spaceship", "confidence": 0.9}]})
    fake_server.answer({"room_types": [{"room_type": "bed room", "confidence": 0.9}]})
    assert vlm.classify_room([_obs()]).best == "bedroom"
    assert "spaceship" in fake_server.requests[1]["messages"][-1]["content"]


def test_off_schema_forever_is_an_error(fake_server: Any, vlm: OpenAIVLM) -> None:
    for _ in range(3):
        fake_server.answer({"match": "maybe"})
    with pytest.raises(ModelServerError, match="no valid answer after 3") as info:
        vlm.match_region([_obs()], "x")
    assert "'match_region'" in str(info.value)
    assert len(fake_server.requests) == 3


def test_inputs_are_checked_before_any_request(fake_server: Any, vlm: OpenAIVLM) -> None:
    with pytest.raises(InputError):
        vlm.classify_room([])
    with pytest.raises(InputError):
        vlm.match_region([_obs()], " ")
    with pytest.raises(InputError, match="outside"):
        vlm.score_view(_obs(), Detection(label="x", score=1.0, box=(100, 100, 120, 120)))
    assert fake_server.requests == []


# -- the API key never leaks ------------------------------------------------------------------
def _chain(exc: BaseException | None) -> str:
    out = []
    while exc is not None:
        out += [str(exc), repr(exc)]
        exc = exc.__cause__ or exc.__context__
    return "\n".join(out)


def test_canary_key_never_appears(
    fake_server: Any, monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    canary = "sk-canary-" + secrets.token_hex(16)
    monkeypatch.setenv(KEY_ENV, canary)
    fake_server.expected_key = canary
    caplog.set_level(logging.DEBUG)
    cfg = _config(fake_server, timeout_s=0.15, max_retries=1, max_schema_retries=1)
    v = OpenAIVLM(cfg)
    scripts: list[list[Any]] = [
        [Reply(status=401, echo_auth=True)],
        [Reply(status=403, echo_auth=True)],
        [Reply(status=400, echo_auth=True)],
        [Reply(status=500, echo_auth=True), Reply(status=500, echo_auth=True)],
        [Reply(status=429, echo_auth=True, headers={"Retry-After": "0"})] * 2,
        [Reply(content={"match": True, "confidence": 0.5}, delay_s=0.4)] * 2,
        [Reply(content=f"not json {canary}")] * 2,
        [Reply(content={"match": canary, "confidence": 0.5})] * 2,
        [Reply(content={"match": True, "confidence": 0.5, "pad": canary * 200})],
    ]
    errors: list[BaseException] = []
    for script in scripts:
        fake_server.push(*script)
        with pytest.raises(ModelServerError) as info:
            v.match_region([_obs()], "x")
        errors.append(info.value)
    refused = OpenAIVLM(cfg.model_copy(update={"base_url": f"http://127.0.0.1:{_dead_port()}"}))
    with pytest.raises(ModelServerError) as info:
        refused.match_region([_obs()], "x")
    errors.append(info.value)
    assert len(fake_server.headers) >= 13  # the key was really sent (the server checked it)
    for e in errors:
        assert canary not in _chain(e)
    assert canary not in caplog.text
    for obj in (cfg, v, v.client):
        assert canary not in repr(obj) and canary not in str(obj)
    assert "***" in str(errors[0])  # the echoed key was scrubbed, the rest of the text kept


# -- images ---------------------------------------------------------------------------------
def _decode(url: str) -> np.ndarray:
    raw = base64.b64decode(url.split(",", 1)[1])
    img = cv2.imdecode(np.frombuffer(raw, np.uint8), cv2.IMREAD_COLOR)
    assert img is not None
    return np.asarray(img)


def test_encode_image_downscales() -> None:
    big = np.zeros((480, 640, 3), np.uint8)
    url = encode_image(big, max_side=100, quality=80)
    assert url.startswith("data:image/jpeg;base64,")
    assert _decode(url).shape[:2] == (75, 100)
    assert _decode(encode_image(big[:48, :64], 100, 80)).shape[:2] == (48, 64)  # never enlarged


def test_highlight_darkens_outside_and_draws_the_outline() -> None:
    rgb = np.full((H, W, 3), 200, np.uint8)
    det = _det()
    out = highlight_candidate(rgb, det)
    assert out.shape == rgb.shape and out.dtype == np.uint8
    assert (out[0, 0] == 120).all()  # outside: darkened by 0.6
    assert (out[20, 30] == 200).all()  # inside the mask: untouched
    assert (out[10, 30] == (255, 0, 255)).all()  # the box's top edge
    assert (out[12, 30] == (255, 0, 255)).all()  # the mask's outline
    assert (rgb == 200).all()  # the input is not modified


def test_crop_pads_and_clips() -> None:
    rgb = np.zeros((H, W, 3), np.uint8)
    crop = crop_candidate(rgb, Detection(label="x", score=1.0, box=(20, 10, 40, 30)), pad=0.25)
    assert crop.shape == (30, 30, 3)
    edge = crop_candidate(rgb, Detection(label="x", score=1.0, box=(0, 0, 64, 48)))
    assert edge.shape == (H, W, 3)


def test_stitch_keeps_the_panorama_within_twice_max_side() -> None:
    frames = [np.full((48, 64, 3), i * 40, np.uint8) for i in range(4)]
    assert stitch_views(frames, max_side=200).shape == (48, 256, 3)
    small = stitch_views(frames, max_side=64)
    assert small.shape[1] == 128 and small.shape[0] == 24
    mixed = stitch_views([np.zeros((48, 64, 3), np.uint8), np.zeros((96, 64, 3), np.uint8)])
    assert mixed.shape == (48, 64 + 32, 3)


def test_every_prompt_formats() -> None:
    for name in (
        "classify_room",
        "match_region",
        "sufficiency",
        "verify_category",
        "verify_attribute",
        "parse_instruction",
    ):
        assert load_prompt(name).strip()


def test_config_rejects_unknown_fields_and_bad_urls() -> None:
    with pytest.raises(ValueError, match="api_key"):
        OpenAIConfig(model="m", api_key="sk-x")  # type: ignore[call-arg]
    with pytest.raises(ValueError, match="http"):
        OpenAIConfig(model="m", base_url="localhost:8000/v1")
    assert (
        OpenAIConfig(model="m", base_url="http://h:1/v1/").chat_url
        == "http://h:1/v1/chat/completions"
    )
