"""The small public API: ``from sapnav_bt import ...`` gives what a user needs, lazily, and
the custom-tree example stays short and equal to its YAML twin."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import sapnav_bt
from sapnav_bt.trees import build_tree
from sapnav_bt.trees.files import build_from_file, load_tree_file

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "custom_tree.py"


def test_every_exported_name_resolves() -> None:
    assert set(sapnav_bt.__all__) - {"__version__"} == set(sapnav_bt._EXPORTS)
    for name in sapnav_bt.__all__:
        assert getattr(sapnav_bt, name) is not None, name


def test_importing_the_package_is_light() -> None:
    code = (
        "import sys, sapnav_bt; "
        "print(sorted(m for m in sys.modules if m.startswith(('sapnav_bt.', 'torch', 'cv2'))"
        " and m != 'sapnav_bt._version'))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout


def test_the_custom_tree_example_is_short() -> None:
    lines = EXAMPLE.read_text(encoding="utf-8").splitlines()
    imports = [ln for ln in lines if ln.startswith(("import ", "from "))]
    assert len(lines) <= 40 and len(imports) <= 5, (len(lines), imports)


def _example_module() -> object:
    spec = importlib.util.spec_from_file_location("custom_tree_example", EXAMPLE)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _shape(root: object) -> list[tuple[str, str]]:
    return [(type(n).__name__, n.name) for n in root.iterate()]  # type: ignore[attr-defined]


def test_the_yaml_twin_builds_the_same_tree_as_the_python_slot() -> None:
    mod = _example_module()
    leaf = mod.AvoidRoomType("bathroom")  # type: ignore[attr-defined]
    py = build_tree("sapnav", "room", slots={"candidate_checks": leaf})
    tf = load_tree_file(ROOT / "examples" / "yaml_tree" / "avoid_room.yaml")
    yml = build_from_file(tf, "room")
    assert _shape(py)[:-1] == _shape(yml)[:-1]  # the root (last) is named after the tree
    assert any(n.name == "AvoidRoomType" for n in yml.iterate())
