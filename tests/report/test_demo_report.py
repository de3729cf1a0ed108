"""The demo job writes its report, figures and results (the locomotion part; the environment
and dispersal parts are exercised by their own test suites and by `make demo`)."""

import json

from featherstar.report.demo import run_demo


def test_demo_locomotion_report(tmp_path):
    path = run_demo(tmp_path, environment=False)
    text = path.read_text()
    assert "total thrust" in text and "Stroke-frequency sweep" in text
    for name in ("fig5_7_arm_poses", "fig5_13_thrust", "fig5_19_cot"):
        assert (tmp_path / "figures" / f"{name}.png").stat().st_size > 0
        assert f"figures/{name}.png" in text
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["locomotion"]["swim"]["thrust_mN"] > 0
    assert len(res["locomotion"]["mrv"]["sweep"]) == 10


def test_demo_with_environment_and_dispersal(tmp_path):
    """The whole chain on a coarse default environment: env build -> maps -> scenarios."""
    import pytest

    from featherstar.environment.demo import ferret_paths

    try:
        ferret_paths()
    except Exception as exc:  # noqa: BLE001 - the Makefile installs ferret-datasets
        pytest.skip(f"ferret-datasets not installed: {exc}")
    path = run_demo(tmp_path, resolution=100_000.0, workers=1)
    text = path.read_text()
    assert "## Environment" in text and "## Dispersal" in text
    assert (tmp_path / "env.nc").stat().st_size > 0
    assert (tmp_path / "dispersal" / "panel.png").stat().st_size > 0
    res = json.loads((tmp_path / "results.json").read_text())
    assert 0 < res["environment"]["habitable_share"] < 1
    assert {r["scenario"] for r in res["dispersal"]} >= {"AS-swim75", "AS-drift75"}
