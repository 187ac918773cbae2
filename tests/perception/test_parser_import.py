"""The parser imports ``inflect`` without typeguard's instrumentation (a 3–4 s start-up cost).

Run in a fresh interpreter, so the result does not depend on what other tests imported first.
"""

from __future__ import annotations

import subprocess
import sys

CHECK = """
import sapnav_bt.perception.parser as p
import inflect, typeguard, typeguard._decorators as d
names = inflect.engine.plural_noun.__code__.co_names
assert not any("typeguard" in n for n in names), names  # not instrumented
assert typeguard.typechecked is d.typechecked  # restored for everyone else
assert p.plural("chest of drawers") == "chests of drawers"
assert p.singular("mice") == "mouse" and p.singular("bookshelves") == "bookshelf"
print("ok")
"""


def test_inflect_is_imported_without_typeguard_instrumentation() -> None:
    out = subprocess.run(
        [sys.executable, "-c", CHECK], capture_output=True, text=True, timeout=120, check=False
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_an_inflect_imported_first_is_used_as_it_is() -> None:
    check = "import inflect\n" + CHECK.replace("assert not any", "assert any").replace(
        "# not instrumented", "# instrumented by its own import"
    )
    out = subprocess.run(
        [sys.executable, "-c", check], capture_output=True, text=True, timeout=120, check=False
    )
    assert out.returncode == 0, out.stderr
