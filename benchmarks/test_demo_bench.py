"""Benchmark: ``make demo``'s main job (``featherstar demo``) end to end.

Target: at most 4 minutes on two cores — the locomotion analysis of the reference stroke, the
default 801 x 801 environment (observed chlorophyll and ice), its maps and the 15 thesis
scenarios on a local dask cluster, with the report.
"""

import pytest

from featherstar.environment.readers import ferret
from featherstar.report.demo import run_demo

HAVE_FERRET = all((ferret.FERRET_DATA / f).is_file() for f in ferret.FERRET_FILES.values())


@pytest.mark.slow
@pytest.mark.skipif(not HAVE_FERRET, reason="ferret-datasets not installed")
def test_demo_end_to_end(benchmark, tmp_path):
    benchmark.pedantic(run_demo, args=(tmp_path / "demo",), kwargs={"workers": 2}, rounds=1,
                       iterations=1)
    report = (tmp_path / "demo" / "report.md").read_text()
    assert "## Environment" in report and "## Dispersal" in report
    assert (tmp_path / "demo" / "dispersal" / "panel.png").is_file()
