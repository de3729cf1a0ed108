"""Why a Sec 5.8 statement fails on an environment: the mechanism, with the run's numbers.

:func:`explain` is called by :func:`.dispersal_outcomes.outcome_rows` for every ✗ row; the
texts are conditioned on the facts of the runs (:func:`.dispersal_outcomes.thesis_outcomes`),
so a statement is explained by what the runs on *this* environment did.
"""

from __future__ import annotations

from ..dispersal.outputs import NAMED_SECTORS
from ..dispersal.scenario import NAMED_ORIGINS

__all__ = ["EAST_SECTORS", "WEST", "explain", "sector_codes"]

#: The West Antarctic origins of Tab 5.10 and the sectors of East Antarctica.
WEST = ("AP", "AS", "RS")
EAST_SECTORS = ("Indian Ocean", "Western Pacific Ocean")
_SHORT = {"Weddell Sea": "WS", "Indian Ocean": "IO", "Western Pacific Ocean": "WP",
          "Ross Sea": "RS", "Bellingshausen-Amundsen Seas": "BA"}


def sector_codes(f: dict) -> str:
    """``WS/IO/…``: the named sectors a run reached, in the order of NAMED_SECTORS."""
    return "/".join(_SHORT[k] for k in NAMED_SECTORS if k in f["sectors"]) or "none"


def _explain_a(f: dict) -> list[str]:
    """(a): why West Antarctic swimmers miss East Antarctica or the Weddell Sea."""
    parts = []
    rs = f["RS", "swim75"]
    if rs["share"] == 0.0:
        parts.append(
            "the RS position of Tab 5.10 lies on deep water below the habitability threshold "
            "(as in every bathymetry at hand: ETOPO5 here, 2 164 m in the 16 km GEBCO 2024 "
            f"grid) and the nearest habitable cell is {rs['nearest_habitable_km']:.0f} km "
            "away, beyond the 50 km snap radius; its own cell is seeded (SPEC §9), swims "
            "nowhere and its larvae reach no habitable cell in 75 d, so every RS run "
            "colonises nothing")
    stopped = [o for o in ("AP", "AS") if not (set(EAST_SECTORS) | {"Weddell Sea"})
               <= set(f[o, "swim75"]["sectors"])]
    if stopped:
        parts.append(
            "the " + " and ".join(stopped) + " colonies stop where the habitable shelf breaks ("
            + "; ".join(f"{o} reaches {sector_codes(f[o, 'swim75'])}" for o in stopped)
            + "): a gap wider than a year's swim and a 75-day drift bridge; the best-year map "
            "is the per-cell maximum of years that differ by their sea ice only (one observed "
            "chlorophyll year), so the thesis's nearly closed best-year habitat (Fig 5.35a) "
            "is not there")
    return parts


def _explain_d(f: dict) -> list[str]:
    """(d): why 10 pelagic days colonise as much or join West and East Antarctica."""
    parts = []
    joined = [o for o in WEST if set(EAST_SECTORS) & set(f[o, "swim10"]["sectors"])]
    if joined:
        parts.append("the habitable shelf is contiguous here, so swimming alone links it "
                     "and a shorter larval drift only slows the spread")
    same = [o for o in NAMED_ORIGINS if f[o, "swim10"]["share"] >= f[o, "swim75"]["share"]]
    if same:
        parts.append("none of " + ", ".join(same) + " leaves its own patch: their larvae "
                     "reach no other habitable patch even in 75 d")
    return parts


def explain(key: str, f: dict) -> str:
    """Why a statement fails on this environment: the mechanism, with the run's numbers."""
    parts = []
    rs, kp, ws = f["RS", "swim75"], f["KP", "swim75"], f["WS", "swim75"]
    if key == "f":
        bits = []
        if rs["share"] == 0.0:
            bits.append("RS colonises nothing (see (a))")
        if len(ws["sectors"]) > 2:
            bits.append("WS colonises the whole coast (see (b))")
        return " and ".join(bits)
    if key == "a":
        parts += _explain_a(f)
    if key == "b" and len(ws["sectors"]) > 2:
        parts.append(
            "this environment's habitat runs on along the east coast of the Antarctic "
            "Peninsula, so the WS colony swims round the Peninsula and along the whole coast; "
            "the thesis's barrier "
            "between the western Weddell Sea and the Peninsula (perennial thick ice, Fig 5.35a) "
            "is not in this environment, and with it a West-East difference of origins")
    if key == "b" and not kp["shelf"] and kp["nearest_shelf_km"] is not None:
        parts.append(
            f"the nearest habitable continental cell is {kp['nearest_shelf_km']:.0f} km from "
            "KP, farther than one 75-day drift carries larvae on the 1° Levitus geostrophy, "
            "and the deep ocean between them cannot be swum (no food)")
    if key == "d":
        parts += _explain_d(f)
    if key == "e":
        as_, ap = f["AS", "drift75"], f["AP", "drift75"]
        if len(as_["sectors"]) < 4:
            parts.append(
                "drift-only spread needs every stretch of the coastal current to settle larvae "
                "in habitable cells within 75 d; the AS larvae reach "
                f"{len(as_['sectors'])} sector(s) and stop where the habitable strip breaks")
        if any("Weddell Sea" not in f[o, "drift75"]["sectors"] for o in ("RS", "KP")):
            parts.append("the RS larvae come from a seeded cell that reaches no habitat and the "
                         "KP larvae do not cross to the continent in 75 d (see (a), (b))")
        if ap["median_lat"] is not None and not (ap["median_lat"] > ap["origin_lat"]
                                                 and ap["median_dlon"] > 0):
            parts.append("the AP larvae mostly follow the westward coastal current from the "
                         "Peninsula's tip into the Bellingshausen Sea instead of being picked "
                         "up by the ACC to the north-east")
    if key == "c":
        parts.append("the westward coastal current speeds the spread less than it slows it "
                     "upstream here")
    return "; ".join(parts)


