"""Every FMU's default experiment gives, bit for bit, the outputs recorded in tests/golden/default_experiments.json
(movesim.golden): the guard of changes that must not change behaviour (issue 12's refactorings). A change meant to
change an FMU re-records them with scripts/record_default_experiments.py and says so in its commit."""

from __future__ import annotations

import pytest

from movesim.golden import CASES, case_name, fingerprint, recorded


CASE_LIST = [(n, v) for n, cases in CASES.items() for v in cases]


@pytest.mark.parametrize("name, values", CASE_LIST, ids=[case_name(n, v) for n, v in CASE_LIST])
def test_default_experiment_is_unchanged(name, values):
    want = recorded()[case_name(name, values)]
    got = fingerprint(name, values)
    assert (got["rows"], got["outputs"]) == (want["rows"], want["outputs"]), (got, want)
    # the values shown first, so a failure says which output moved and by how much
    assert got["last"] == want["last"], {k: (got["last"][k], want["last"].get(k)) for k in got["last"]}
    assert got["sha256"] == want["sha256"], f"{name}: the outputs differ from the recorded ones (not in the first {len(got['last'])})"
