"""RepositionState: the paper's three repositions, then verification with the best-s view."""

from __future__ import annotations

import pytest

from sapnav_bt.avv.retry import RepositionState
from sapnav_bt.core.config import AVVConfig
from sapnav_bt.core.errors import InputError

TAU = 7


def test_three_attempts_then_best_s_fallback() -> None:
    st = RepositionState.from_config(AVVConfig())
    assert st.max_repositions == 3
    scores = [4, 6, 5, 3]  # initial view + three repositions, never >= τ
    st.record(scores[0], "obs0", "view0")
    for i, s in enumerate(scores[1:], start=1):
        assert st.should_reposition(TAU)
        assert not st.exhausted(TAU)
        st.start_reposition(f"choice{i}")
        assert st.moving and not st.exhausted(TAU)
        st.arrived()
        assert not st.exhausted(TAU)  # not yet scored after arriving
        st.record(s, f"obs{i}", f"view{i}")
    assert st.attempts == 3
    assert not st.should_reposition(TAU)
    assert st.exhausted(TAU)
    assert st.best() == (6, "obs1", "view1")
    with pytest.raises(InputError):
        st.start_reposition("one too many")


def test_reaching_tau_at_attempt_two_stops() -> None:
    st = RepositionState(3, tau=TAU)
    st.record(5, "o0", "v0")
    for i, s in enumerate([6, 8], start=1):
        assert st.should_reposition()
        st.start_reposition(i)
        st.arrived()
        st.record(s, f"o{i}", f"v{i}")
    assert st.attempts == 2
    assert st.sufficient()
    assert not st.should_reposition()
    assert not st.exhausted()
    assert st.best() == (8, "o2", "v2")


def test_sufficient_first_view_needs_no_reposition() -> None:
    st = RepositionState(3)
    st.record(9, "o", "v")
    assert st.sufficient(TAU) and not st.should_reposition(TAU) and not st.exhausted(TAU)


def test_best_keeps_first_max_and_reset() -> None:
    st = RepositionState(3)
    st.record(6, "a", 1)
    st.start_reposition("c")
    st.arrived()
    st.record(6, "b", 2)
    assert st.best() == (6, "a", 1)
    assert [h.score for h in st.history] == [6, 6]
    assert st.target == "c"
    st.reset()
    assert st.attempts == 0 and st.last_score is None
    with pytest.raises(InputError):
        st.best()


def test_zero_repositions_exhausts_immediately() -> None:
    st = RepositionState(0)
    st.record(3, "o", "v")
    assert not st.should_reposition(TAU)
    assert st.exhausted(TAU)


def test_misuse_raises() -> None:
    st = RepositionState(3)
    with pytest.raises(InputError):
        st.arrived()
    with pytest.raises(InputError):
        st.record(11, "o", "v")
    st.record(3, "o", "v")
    with pytest.raises(InputError):
        st.should_reposition()  # no τ anywhere
    st.start_reposition("c")
    with pytest.raises(InputError):
        st.record(5, "o", "v")  # still moving
    with pytest.raises(InputError):
        st.start_reposition("c2")
    with pytest.raises(InputError):
        RepositionState(-1)
