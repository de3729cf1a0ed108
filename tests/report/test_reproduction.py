"""docs/reproduction.md must be what the code computes (every number comes from running it)."""

import re
from pathlib import Path

import numpy as np
import pytest

from featherstar.report.dispersal_outcomes import BEGIN
from featherstar.report.reproduction import reproduction_markdown

DOC = Path(__file__).resolve().parents[2] / "docs" / "reproduction.md"
NUMBER = re.compile(r"[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


@pytest.mark.slow
def test_committed_reproduction_matches_the_code():
    fresh = reproduction_markdown()
    committed = DOC.read_text(encoding="utf-8").partition(BEGIN)[0]  # locomotion part
    a = [float(x) for x in NUMBER.findall(fresh)]
    b = [float(x) for x in NUMBER.findall(committed)]
    assert len(a) == len(b), "docs/reproduction.md is stale: run `featherstar reproduction`"
    np.testing.assert_allclose(a, b, rtol=0.011, atol=0.051,
                               err_msg="docs/reproduction.md is stale")
