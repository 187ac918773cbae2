"""The project's standing quality gates, run as part of the test suite.

ruff (lint + format), mypy (strict, on the package) and import-linter (docs/architecture.md's
dependency direction and the no-ground-truth contract) must all pass; CI runs this file.
"""

from __future__ import annotations

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PKG = ROOT / "sapnav_bt"
AGENT_PACKAGES = ("mapping", "qssr", "avv", "behaviours", "trees", "blackboard", "robot")


def _tool(name: str) -> list[str]:
    exe = Path(sys.executable).with_name(name)
    if exe.exists():
        return [str(exe)]
    found = shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is not installed: install the test extra (pip install -e '.[test]')")
    return [found]


def _run(cmd: list[str]) -> None:
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{proc.stdout}\n{proc.stderr}"


def test_ruff_lint() -> None:
    _run([*_tool("ruff"), "check", "sapnav_bt", "tests", "benchmarks", "examples"])


def test_ruff_format() -> None:
    _run([*_tool("ruff"), "format", "--check", "sapnav_bt", "tests", "benchmarks", "examples"])


def test_mypy_package() -> None:
    _run([sys.executable, "-m", "mypy", "sapnav_bt"])


def test_import_contracts() -> None:
    _run([*_tool("lint-imports"), "--no-cache"])


def _agent_files() -> list[Path]:
    files: list[Path] = []
    for sub in AGENT_PACKAGES:
        files.extend(sorted((PKG / sub).rglob("*.py")))
    return files


def leaks_in(source: str, rel: Path) -> list[str]:
    """Ground-truth leaks in one agent module: sim imports and ``privileged`` accesses."""
    offenders: list[str] = []
    tree = ast.parse(source, filename=str(rel))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr == "privileged":
            offenders.append(f"{rel}:{node.lineno} reads .privileged")
        if isinstance(node, ast.Constant) and node.value == "privileged":
            offenders.append(f"{rel}:{node.lineno} names 'privileged' (getattr?)")
        if isinstance(node, ast.ImportFrom):
            mod = node.module or ""
            if node.level:
                parts = rel.with_suffix("").parts[: -node.level]
                mod = ".".join([*parts, mod]) if mod else ".".join(parts)
            if mod.startswith(("sapnav_bt.sim", "sapnav_bt.perception.sim")):
                offenders.append(f"{rel}:{node.lineno} imports {mod}")
            if mod in ("sapnav_bt", "sapnav_bt.perception") and any(
                a.name == "sim" for a in node.names
            ):
                offenders.append(f"{rel}:{node.lineno} imports sim from {mod}")
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith(("sapnav_bt.sim", "sapnav_bt.perception.sim")):
                    offenders.append(f"{rel}:{node.lineno} imports {alias.name}")
    return offenders


def test_agent_code_never_reads_ground_truth() -> None:
    """No agent module imports the simulator or touches ``Observation.privileged``."""
    files = _agent_files()
    assert files, "agent packages must exist"
    offenders = [
        o for path in files for o in leaks_in(path.read_text("utf-8"), path.relative_to(ROOT))
    ]
    assert not offenders, "agent code touches simulator ground truth:\n" + "\n".join(offenders)


def test_ground_truth_guard_catches_leaks() -> None:
    """The guard is not vacuous: each kind of planted leak is reported."""
    rel = Path("sapnav_bt/mapping/leaky.py")
    cases = {
        "from ..sim.house import House\n": "imports sapnav_bt.sim.house",
        "from ..perception.sim import x\n": "imports sapnav_bt.perception.sim",
        "import sapnav_bt.sim.env\n": "imports sapnav_bt.sim.env",
        "from sapnav_bt import sim\n": "imports sim from sapnav_bt",
        "def f(o):\n    return o.privileged\n": "reads .privileged",
        "def f(o):\n    return getattr(o, 'privileged')\n": "names 'privileged'",
    }
    for src, expected in cases.items():
        found = leaks_in(src, rel)
        assert any(expected in f for f in found), (src, found)
    assert leaks_in("from ..core.types import Observation\n", rel) == []


def test_no_print_in_package() -> None:
    offenders = []
    for path in PKG.rglob("*.py"):
        if path.name == "cli.py" or "cli" in path.relative_to(PKG).parts[:-1]:
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "print":
                offenders.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert not offenders, "print() inside the package: " + ", ".join(offenders)


def test_no_unsafe_loaders() -> None:
    """yaml.safe_load only; no pickle or eval of user files."""
    import re

    bad = re.compile(
        r"yaml\.load\(|yaml\.unsafe_load|yaml\.full_load|pickle\.loads?\(|(?<![.\w])eval\(|"
        r"(?<![.\w])exec\("
    )
    offenders = []
    for path in PKG.rglob("*.py"):
        for i, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
            unsafe_torch = "torch.load(" in line and "weights_only=True" not in line
            if bad.search(line) or (unsafe_torch and not line.lstrip().startswith("``")):
                offenders.append(f"{path.relative_to(ROOT)}:{i}: {line.strip()}")
    assert not offenders, "unsafe loaders: " + ", ".join(offenders)


# public names of the standard library that start with an underscore
_STDLIB_UNDERSCORE = frozenset({"_exit", "_asdict", "_replace", "_fields", "_make"})


def _private(name: str) -> bool:
    return name.startswith("_") and not name.startswith("__") and name not in _STDLIB_UNDERSCORE


def _own_private_names(tree: ast.Module) -> set[str]:
    """Private names a module defines: ``self._x = ...``, class fields, functions, globals."""
    own: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
            own.add(node.attr)
        elif isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
            own.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            own.add(node.target.id)
        elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
            own.add(node.id)
    return {n for n in own if _private(n)}


def private_reach_ins(source: str, where: str) -> list[str]:
    """``obj._name`` and ``from m import _name`` where ``_name`` belongs to another module."""
    tree = ast.parse(source)
    own = _own_private_names(tree)
    out: list[str] = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and _private(node.attr) and node.attr not in own:
            out.append(f"{where}:{node.lineno}: {ast.unparse(node)}")
        elif isinstance(node, ast.ImportFrom):
            out += [
                f"{where}:{node.lineno}: from {node.module} import {a.name}"
                for a in node.names
                if _private(a.name)
            ]
    return out


def test_no_module_reaches_into_another_modules_private_names() -> None:
    found: list[str] = []
    for path in sorted(PKG.rglob("*.py")):
        found += private_reach_ins(path.read_text(encoding="utf-8"), str(path.relative_to(ROOT)))
    assert not found, "private names used outside their module:\n" + "\n".join(found)


def test_the_private_name_guard_catches_reach_ins() -> None:
    assert private_reach_ins("def f(w):\n    return w._goal_memo\n", "x.py") == [
        "x.py:2: w._goal_memo"
    ]
    assert private_reach_ins("from a.b import _hidden\n", "x.py")
    assert not private_reach_ins("class A:\n    def f(self, o):\n        o._n = 1\n", "x.py")


def test_no_leaf_reads_an_ablation_flag() -> None:
    """Ablations are tree shapes: no leaf looks at a service's ``variant``."""
    found = []
    for path in sorted((PKG / "behaviours").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr == "variant":
                found.append(f"{path.relative_to(ROOT)}:{node.lineno}")
    assert not found, found
