"""The transformers / torch backends, end to end on tiny random models of the real architectures.

Each model is built from a tiny config of the same architecture (GroundingDINO with a Swin
backbone and a BERT text encoder, SAM, CLIP, a torchvision-layout ResNet-18), saved the way
real weights arrive (``save_pretrained`` / the official Places365 checkpoint layout) and loaded
back through the backend classes, so the loading code, pre- and post-processing are exercised.
Outputs are checked for types, shapes, ranges and label sets; values are random.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

transformers = pytest.importorskip("transformers")

import torch  # noqa: E402

from sapnav_bt.core.errors import PerceptionError, SapNavError  # noqa: E402
from sapnav_bt.core.types import Observation, Pose  # noqa: E402
from sapnav_bt.core.vocabulary import load_vocabulary  # noqa: E402
from sapnav_bt.perception.answers import Detection, SceneLogits  # noqa: E402
from sapnav_bt.perception.hf import common  # noqa: E402
from sapnav_bt.perception.hf.clip import ClipImageTextScorer  # noqa: E402
from sapnav_bt.perception.hf.common import (  # noqa: E402
    ClipScorerConfig,
    GroundingDinoDetectorConfig,
    Places365EncoderConfig,
    SamMaskerConfig,
    check_model_path,
    require_transformers,
    resolve_device,
)
from sapnav_bt.perception.hf.grounding_dino import (  # noqa: E402
    GroundingDinoDetector,
    clean_queries,
    clip_box,
    prompt_text,
)
from sapnav_bt.perception.hf.places365 import (  # noqa: E402
    Places365Encoder,
    ResNet,
    load_categories,
    load_mapping,
)
from sapnav_bt.perception.hf.sam import SamMasker  # noqa: E402
from sapnav_bt.perception.protocols import (  # noqa: E402
    Detector,
    ImageTextScorer,
    SceneEncoder,
)

QUERIES = ["chair", "potted plant", "tv"]
H, W = 48, 64


def _obs(seed: int = 0, h: int = H, w: int = W) -> Observation:
    rng = np.random.default_rng(seed)
    rgb = rng.integers(0, 256, size=(h, w, 3), dtype=np.uint8)
    return Observation(rgb=rgb, depth=np.ones((h, w), np.float32), pose=Pose(x=0.0, y=0.0))


# -- tiny models on disk ------------------------------------------------------------------
@pytest.fixture(scope="module")
def gdino_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tf: Any = transformers
    d = tmp_path_factory.mktemp("gdino")
    words = ["[PAD]", "[UNK]", "[CLS]", "[SEP]", "[MASK]", ".", "chair", "potted", "plant", "tv"]
    (d / "vocab.txt").write_text("\n".join(words) + "\n")
    tok = tf.BertTokenizerFast(vocab={w: i for i, w in enumerate(words)})
    backbone = tf.SwinConfig(
        window_size=7,
        embed_dim=8,
        depths=[1, 1, 1, 1],
        num_heads=[1, 1, 1, 1],
        image_size=32,
        out_features=["stage2", "stage3", "stage4"],
        out_indices=[2, 3, 4],
    )
    text = tf.BertConfig(
        vocab_size=len(words),
        hidden_size=32,
        num_hidden_layers=1,
        num_attention_heads=2,
        intermediate_size=32,
        max_position_embeddings=64,
    )
    cfg = tf.GroundingDinoConfig(
        backbone_config=backbone,
        text_config=text,
        d_model=32,  # GroupNorm(32, d_model) needs a multiple of 32
        encoder_layers=1,
        decoder_layers=2,  # box-head weight tying needs at least two decoder layers
        encoder_ffn_dim=32,
        decoder_ffn_dim=32,
        encoder_attention_heads=2,
        decoder_attention_heads=2,
        num_queries=12,
        encoder_n_points=2,
        decoder_n_points=2,
        max_text_len=32,
    )
    torch.manual_seed(0)
    tf.GroundingDinoForObjectDetection(cfg).eval().save_pretrained(d)
    image_proc = tf.GroundingDinoImageProcessor(size={"shortest_edge": 64, "longest_edge": 96})
    tf.GroundingDinoProcessor(image_processor=image_proc, tokenizer=tok).save_pretrained(d)
    return d


@pytest.fixture(scope="module")
def sam_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tf: Any = transformers
    d = tmp_path_factory.mktemp("sam")
    cfg = tf.SamConfig(
        vision_config=tf.SamVisionConfig(
            hidden_size=16,
            output_channels=16,
            num_hidden_layers=2,
            num_attention_heads=2,
            image_size=64,
            patch_size=8,
            window_size=4,
            global_attn_indexes=[1],
            num_pos_feats=8,
            mlp_dim=32,
        ),
        prompt_encoder_config=tf.SamPromptEncoderConfig(
            hidden_size=16, image_size=64, patch_size=8, mask_input_channels=4
        ),
        mask_decoder_config=tf.SamMaskDecoderConfig(
            hidden_size=16,
            mlp_dim=32,
            num_hidden_layers=2,
            num_attention_heads=2,
            iou_head_hidden_dim=16,
        ),
    )
    torch.manual_seed(0)
    tf.SamModel(cfg).eval().save_pretrained(d)
    image_proc = tf.SamImageProcessor(
        size={"longest_edge": 64},
        pad_size={"height": 64, "width": 64},
        mask_size={"longest_edge": 16},
        mask_pad_size={"height": 16, "width": 16},
    )
    tf.SamProcessor(image_processor=image_proc).save_pretrained(d)
    return d


@pytest.fixture(scope="module")
def clip_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    tf: Any = transformers
    d = tmp_path_factory.mktemp("clip")
    vocab = {"<|startoftext|>": 0, "<|endoftext|>": 1}
    for c in "abcdefghijklmnopqrstuvwxyz.":
        vocab[c] = len(vocab)
        vocab[c + "</w>"] = len(vocab)
    (d / "vocab.json").write_text(json.dumps(vocab))
    (d / "merges.txt").write_text("#version: 0.2\n")
    tok = tf.CLIPTokenizer(vocab=str(d / "vocab.json"), merges=str(d / "merges.txt"))
    text = tf.CLIPTextConfig(
        vocab_size=len(vocab),
        hidden_size=16,
        intermediate_size=32,
        num_hidden_layers=1,
        num_attention_heads=2,
        max_position_embeddings=77,
        bos_token_id=0,
        eos_token_id=1,
        pad_token_id=1,
    )
    vision = tf.CLIPVisionConfig(
        hidden_size=16, intermediate_size=32, num_hidden_layers=1, num_attention_heads=2,
        image_size=32, patch_size=8,
    )  # fmt: skip
    cfg = tf.CLIPConfig(
        text_config=text.to_dict(), vision_config=vision.to_dict(), projection_dim=8
    )
    torch.manual_seed(0)
    tf.CLIPModel(cfg).eval().save_pretrained(d)
    image_proc = tf.CLIPImageProcessor(
        size={"shortest_edge": 32}, crop_size={"height": 32, "width": 32}
    )
    tf.CLIPProcessor(image_processor=image_proc, tokenizer=tok).save_pretrained(d)
    return d


PLACES_NAMES = [
    n for names in load_mapping().values() for n in names
]  # every mapped class is present in the synthetic categories file


def _write_categories(path: Path, names: list[str], n: int = 365) -> Path:
    full = names + [f"filler_{i}" for i in range(n - len(names))]
    path.write_text("".join(f"/{nm[0]}/{nm} {i}\n" for i, nm in enumerate(full)))
    return path


@pytest.fixture(scope="module")
def places_files(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    d = tmp_path_factory.mktemp("places")
    torch.manual_seed(0)
    model = ResNet("resnet18", num_classes=365)
    # Non-trivial BatchNorm statistics, so eval-mode normalisation is exercised.
    for m in model.modules():
        if isinstance(m, torch.nn.BatchNorm2d):
            assert m.running_mean is not None and m.running_var is not None
            m.running_mean.uniform_(-0.1, 0.1)
            m.running_var.uniform_(0.5, 1.5)
    ckpt = {
        "epoch": 90,
        "arch": "resnet18",
        "state_dict": {"module." + k: v for k, v in model.state_dict().items()},
    }
    weights = d / "resnet18_places365.pth.tar"
    torch.save(ckpt, weights)
    return weights, _write_categories(d / "categories_places365.txt", PLACES_NAMES)


# -- GroundingDINO + SAM ------------------------------------------------------------------
def _check_detections(dets: list[Detection], h: int, w: int) -> None:
    assert dets, "the seeded tiny model should fire at a low threshold"
    assert [d.score for d in dets] == sorted((d.score for d in dets), reverse=True)
    for d in dets:
        assert isinstance(d, Detection)
        assert d.label in QUERIES
        assert 0.0 <= d.score <= 1.0
        x0, y0, x1, y1 = d.box
        assert 0 <= x0 < x1 <= w and 0 <= y0 < y1 <= h
        assert d.mask is not None and d.mask.shape == (h, w) and d.mask.dtype == np.bool_
        assert d.mask.any()


def test_grounding_dino_end_to_end(gdino_dir: Path) -> None:
    cfg = GroundingDinoDetectorConfig(
        model_path=str(gdino_dir), device="cpu", box_threshold=0.05, text_threshold=0.05
    )
    det = GroundingDinoDetector(cfg)
    assert isinstance(det, Detector)
    dets = det.detect(_obs(), ["Chair", "potted plant", "TV", "chair"])
    _check_detections(dets, H, W)
    # Box-only: the mask is the filled box.
    d = dets[0]
    assert d.mask is not None and d.area == (d.box[2] - d.box[0]) * (d.box[3] - d.box[1])
    assert det.detect(_obs(), []) == []
    again = det.detect(_obs(), QUERIES)
    assert [(a.label, a.box) for a in again] == [(b.label, b.box) for b in dets]


def test_grounding_dino_thresholds_and_cap(gdino_dir: Path) -> None:
    strict = GroundingDinoDetector(
        GroundingDinoDetectorConfig(model_path=str(gdino_dir), device="cpu", box_threshold=1.0)
    )
    assert strict.detect(_obs(), QUERIES) == []
    capped = GroundingDinoDetector(
        GroundingDinoDetectorConfig(
            model_path=str(gdino_dir), device="cpu", box_threshold=0.0, max_detections=3
        )
    )
    assert len(capped.detect(_obs(), QUERIES)) == 3


def test_grounding_dino_with_sam_masks(gdino_dir: Path, sam_dir: Path) -> None:
    masker = SamMasker(SamMaskerConfig(model_path=str(sam_dir), device="cpu"))
    det = GroundingDinoDetector(
        GroundingDinoDetectorConfig(
            model_path=str(gdino_dir), device="cpu", box_threshold=0.05, max_detections=4
        ),
        masker=masker,
    )
    obs = _obs(1, 40, 72)
    _check_detections(det.detect(obs, QUERIES), 40, 72)


def test_sam_masks_one_per_box(sam_dir: Path) -> None:
    masker = SamMasker(SamMaskerConfig(model_path=str(sam_dir), device="cpu"))
    rgb = _obs().rgb
    boxes = [(2, 3, 30, 40), (10, 10, 60, 45), (0, 0, W, H)]
    masks = masker.masks(rgb, boxes)
    assert len(masks) == 3
    for m in masks:
        assert m.shape == (H, W) and m.dtype == np.bool_ and m.any()
    assert masker.masks(rgb, []) == []


def test_label_mapping_helpers() -> None:
    assert clean_queries([" Potted  Plant. ", "tv", "TV", ""]) == ["potted plant", "tv"]
    assert prompt_text(["chair", "potted plant"]) == "chair. potted plant."
    assert clip_box([-3.2, 1.5, 70.1, 47.9], 64, 48) == (0, 1, 64, 48)
    assert clip_box([64.0, 48.0, 64.0, 48.0], 64, 48) == (63, 47, 64, 48)
    label = GroundingDinoDetector._label
    assert label("potted plant [SEP]", QUERIES, None, None) == "potted plant"
    probs = torch.tensor([0.0, 0.1, 0.2, 0.9, 0.0, 0.3, 0.0])  # per token position
    spans = [[1], [3, 4], [5]]
    assert label("chair potted", QUERIES, spans, probs) == "potted plant"
    assert label("plant", QUERIES, None, None) == "potted plant"


# -- CLIP ---------------------------------------------------------------------------------
def test_clip_scorer_range_determinism_and_cache(clip_dir: Path) -> None:
    scorer = ClipImageTextScorer(
        ClipScorerConfig(
            model_path=str(clip_dir),
            device="cpu",
            prompt_template="seems like there is a {} ahead.",
        )
    )
    assert isinstance(scorer, ImageTextScorer)
    obs = _obs()
    s1 = scorer.score(obs, "chair")
    s2 = scorer.score(obs, "chair")
    assert isinstance(s1, float) and 0.0 <= s1 <= 1.0
    assert s1 == s2
    assert len(scorer._text_cache) == 1
    s3 = scorer.score(_obs(5), "tv")
    assert 0.0 <= s3 <= 1.0 and len(scorer._text_cache) == 2
    cos = float(scorer.image_embedding(obs) @ scorer.text_embedding("chair"))
    assert s1 == pytest.approx((cos + 1) / 2)


# -- Places365 ----------------------------------------------------------------------------
def test_resnet_keys_follow_torchvision_naming() -> None:
    keys = set(ResNet("resnet18").state_dict())
    for k in (
        "conv1.weight",
        "bn1.running_var",
        "layer1.0.conv1.weight",
        "layer1.1.bn2.bias",
        "layer2.0.downsample.0.weight",
        "layer2.0.downsample.1.running_mean",
        "layer4.1.conv2.weight",
        "fc.weight",
        "fc.bias",
    ):
        assert k in keys
    assert "layer1.0.downsample.0.weight" not in keys
    keys50 = set(ResNet("resnet50").state_dict())
    assert {"layer1.0.conv3.weight", "layer1.0.downsample.0.weight", "layer3.5.bn3.weight"} <= (
        keys50
    )
    assert ResNet("resnet50").fc.in_features == 2048


def test_places365_encoder_end_to_end(places_files: tuple[Path, Path]) -> None:
    weights, cats = places_files
    enc = Places365Encoder(
        Places365EncoderConfig(weights_path=str(weights), categories_path=str(cats), device="cpu")
    )
    assert isinstance(enc, SceneEncoder)
    out = enc.encode(_obs(0, 60, 80))
    room_types = load_vocabulary().room_types
    assert isinstance(out, SceneLogits)
    assert out.room_types == tuple(room_types)
    assert out.logits.shape == (3, 4, len(room_types)) and out.logits.dtype == np.float32
    assert np.isfinite(out.logits).all()
    probs = out.probabilities()
    np.testing.assert_allclose(probs.sum(axis=2), 1.0, rtol=1e-5)
    np.testing.assert_array_equal(enc.encode(_obs(0, 60, 80)).logits, out.logits)


def test_places365_patch_logits_average_to_image_logits(places_files: tuple[Path, Path]) -> None:
    """CAM property: fc at every location, averaged over the image, equals the image logits."""
    weights, cats = places_files
    enc = Places365Encoder(
        Places365EncoderConfig(
            weights_path=str(weights), categories_path=str(cats), device="cpu", grid=(1, 1)
        )
    )
    obs = _obs(2, 64, 64)
    with torch.inference_mode():
        image_logits = enc.model(enc.preprocess(obs.rgb))[0]
    per_patch = enc.class_logits(obs)[0, 0]
    torch.testing.assert_close(per_patch, image_logits, rtol=1e-4, atol=1e-4)
    # The room-type logit is the logsumexp of its mapped classes.
    mapping = load_mapping()
    idx = [enc.categories.index(n) for n in mapping["bedroom"]]
    expected = torch.logsumexp(image_logits[idx], dim=0)
    got = enc.encode(obs).logits[0, 0, enc.room_types.index("bedroom")]
    assert float(got) == pytest.approx(float(expected), abs=1e-3)


def test_places365_unmapped_room_type_is_an_error(
    places_files: tuple[Path, Path], tmp_path: Path
) -> None:
    weights, cats = places_files
    mapping = load_mapping()
    mapping["garage"] = ["car_park_that_does_not_exist", "another_missing_one"]
    mpath = tmp_path / "mapping.yaml"
    mpath.write_text(json.dumps(mapping))  # JSON is YAML
    cfg = Places365EncoderConfig(
        weights_path=str(weights), categories_path=str(cats), mapping_path=str(mpath), device="cpu"
    )
    with pytest.raises(PerceptionError, match=r"garage.*car_park_that_does_not_exist"):
        Places365Encoder(cfg)
    del mapping["garage"]
    mpath.write_text(json.dumps(mapping))
    with pytest.raises(PerceptionError, match="'garage' has no entry"):
        Places365Encoder(cfg)


def test_places365_categories_validation(tmp_path: Path) -> None:
    good = _write_categories(tmp_path / "c.txt", ["bedroom", "gymnasium/indoor"])
    names = load_categories(good)
    assert len(names) == 365 and names[:2] == ["bedroom", "gymnasium/indoor"]
    short = _write_categories(tmp_path / "short.txt", ["bedroom"], n=10)
    with pytest.raises(PerceptionError, match="10 categories, expected 365"):
        load_categories(short)
    assert len(load_categories(short, expected=None)) == 10
    bad = tmp_path / "bad.txt"
    bad.write_text("/b/bedroom 0\nkitchen one\n")
    with pytest.raises(PerceptionError, match=r"bad.txt:2: malformed line 'kitchen one'"):
        load_categories(bad, expected=None)
    dup = tmp_path / "dup.txt"
    dup.write_text("/b/bedroom 0\n/k/kitchen 0\n")
    with pytest.raises(PerceptionError, match="index 0 appears twice"):
        load_categories(dup, expected=None)
    with pytest.raises(PerceptionError, match="does not exist"):
        load_categories(tmp_path / "nope.txt")


def test_places365_bad_weights(tmp_path: Path, places_files: tuple[Path, Path]) -> None:
    _, cats = places_files
    missing = tmp_path / "resnet18_places365.pth.tar"
    with pytest.raises(PerceptionError, match=r"resnet18_places365\.pth\.tar.*does not exist"):
        Places365Encoder(
            Places365EncoderConfig(weights_path=str(missing), categories_path=str(cats))
        )
    wrong = tmp_path / "r50.pth"
    torch.save({"state_dict": ResNet("resnet18", 365).state_dict()}, wrong)
    with pytest.raises(PerceptionError, match="does not match a torchvision resnet50"):
        Places365Encoder(
            Places365EncoderConfig(
                weights_path=str(wrong), categories_path=str(cats), arch="resnet50", device="cpu"
            )
        )


# -- errors, devices, the extra -----------------------------------------------------------
@pytest.mark.parametrize(
    ("cls", "cfg_cls"),
    [
        (GroundingDinoDetector, GroundingDinoDetectorConfig),
        (SamMasker, SamMaskerConfig),
        (ClipImageTextScorer, ClipScorerConfig),
    ],
)
def test_missing_model_path_names_the_path(cls: Any, cfg_cls: Any, tmp_path: Path) -> None:
    missing = tmp_path / "no-such-model"
    with pytest.raises(PerceptionError, match=r"no-such-model.*does not exist.*huggingface-cli"):
        cls(cfg_cls(model_path=str(missing), device="cpu"))


def test_incomplete_model_dir_lists_missing_files(tmp_path: Path) -> None:
    (tmp_path / "config.json").write_text("{}")
    with pytest.raises(PerceptionError, match="lacks weights"):
        check_model_path(str(tmp_path), "GroundingDINO")
    (tmp_path / "config.json").unlink()
    (tmp_path / "model.safetensors").write_bytes(b"")
    with pytest.raises(PerceptionError, match=r"lacks config\.json"):
        check_model_path(str(tmp_path), "GroundingDINO")


def test_uncached_repo_id_is_an_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    with pytest.raises(PerceptionError, match="local Hugging Face cache"):
        check_model_path("sapnav-test/definitely-not-cached-model", "GroundingDINO")


@pytest.mark.skipif(torch.cuda.is_available(), reason="needs a machine without CUDA")
def test_cuda_on_cpu_machine_is_an_error(gdino_dir: Path) -> None:
    with pytest.raises(PerceptionError, match="CUDA is not available"):
        resolve_device("cuda")
    with pytest.raises(PerceptionError, match="CUDA is not available"):
        GroundingDinoDetector(
            GroundingDinoDetectorConfig(model_path=str(gdino_dir), device="cuda:1")
        )
    assert resolve_device("auto").type == "cpu"


def test_device_names() -> None:
    assert resolve_device("cpu").type == "cpu"
    with pytest.raises(PerceptionError, match="expected 'cpu'"):
        resolve_device("tpu")
    with pytest.raises(ValueError):
        ClipScorerConfig(model_path="x", device="gpu")


def test_missing_extra_says_how_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "transformers", None)
    with pytest.raises(SapNavError, match=r"pip install 'sapnav-bt\[hf\]'"):
        require_transformers()
    assert common.require_transformers is require_transformers


def test_package_import_does_not_import_transformers() -> None:
    code = (
        "import sys, sapnav_bt.perception.hf as h; "
        "assert 'transformers' not in sys.modules, 'transformers imported eagerly'; "
        "assert h.SamMaskerConfig.__name__ == 'SamMaskerConfig'"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


# -- the hf backend from the command line ----------------------------------------------------
def test_sapnav_run_with_the_hf_backend_end_to_end(
    tmp_path: Path,
    gdino_dir: Path,
    clip_dir: Path,
    places_files: tuple[Path, Path],
    capsys: pytest.CaptureFixture[str],
) -> None:
    """``sapnav run --perception hf`` builds GroundingDINO, CLIP and Places365 from the config's
    ``perception.hf`` and runs an episode with them (the tiny random models find nothing real,
    but every step goes through their pre- and post-processing)."""
    import yaml

    from sapnav_bt.cli import main
    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.perception.factory import make_perception

    weights, categories = places_files
    cfg = {
        "camera": {"width": 160, "height": 120},
        "agent": {"max_steps": 6},
        "perception": {
            "hf": {
                "detector": {"model_path": str(gdino_dir), "device": "cpu"},
                "image_text": {"model_path": str(clip_dir), "device": "cpu"},
                "scene_encoder": {
                    "weights_path": str(weights),
                    "categories_path": str(categories),
                    "device": "cpu",
                },
            }
        },
    }
    path = tmp_path / "hf.yaml"
    path.write_text(yaml.safe_dump(cfg))
    suite = make_perception(
        SapNavConfig.from_dict({**cfg, "perception": {**cfg["perception"], "backend": "hf"}})
    )
    assert isinstance(suite.detector, GroundingDinoDetector)
    assert isinstance(suite.image_text, ClipImageTextScorer)
    assert isinstance(suite.scene_encoder, Places365Encoder)
    args = ["run", "--tree", "vlfm", "--house", "0", "--config", str(path)]
    assert main([*args, "--perception", "hf", "--instruction", "find the bed"]) == 0
    assert "find the bed" in capsys.readouterr().out


def test_hf_backend_errors_name_the_field(tmp_path: Path, gdino_dir: Path) -> None:
    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.core.errors import ConfigError
    from sapnav_bt.perception.factory import make_perception

    def build(hf: dict[str, Any]) -> Any:
        return make_perception(SapNavConfig.from_dict({"perception": {"backend": "hf", "hf": hf}}))

    with pytest.raises(ConfigError, match="at least one of detector"):
        build({})
    with pytest.raises(ConfigError, match=r"unknown part.*segmenter"):
        build({"segmenter": {}})
    with pytest.raises(ConfigError, match=r"perception.hf.detector: .*box_threshold"):
        build({"detector": {"model_path": str(gdino_dir), "box_threshold": 3}})
    with pytest.raises(ConfigError, match="masker: SAM masks the boxes of a detector"):
        build({"masker": {"model_path": str(gdino_dir)}})
    with pytest.raises(SapNavError, match=r"names the path|not found|does not exist"):
        build({"detector": {"model_path": str(tmp_path / "missing")}})


def test_perception_hf_flag_without_models_is_a_one_line_error(
    capsys: pytest.CaptureFixture[str],
) -> None:
    from sapnav_bt.cli import main

    assert main(["run", "--house", "0", "--perception", "hf", "--instruction", "find a bed"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "perception.hf" in err[0]
