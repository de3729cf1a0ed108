"""The figure and tables of an environment comparison (``featherstar compare-environments``).

:func:`plot_comparison` draws one figure a reader can take into a report: the cells gained
and lost (map), the habitable area by sector side by side (bars) and the change of the
region connectivity matrix (heat map of B − A). :func:`environment_comparison_markdown` gives the
tables, :func:`write_comparison` writes ``comparison.png``, ``comparison.md`` and
``comparison.json`` atomically.
"""

from __future__ import annotations

import math
import textwrap
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from ..io import write_json_atomic, write_text_atomic
from .maps import draw_backdrop, grid_extent, image_origin, polar_axes, save_figure

if TYPE_CHECKING:
    from .._typing import PathLike
    from ..dispersal.env_compare import EnvironmentComparison

__all__ = ["environment_comparison_markdown", "plot_comparison", "write_comparison"]

#: Colours of the gained / lost cells and of the two environments' bars.
_GAINED, _LOST, _KEPT = "#1b9e77", "#d95f02", "#ffd700"
_BAR_A, _BAR_B = "#7570b3", "#e7298a"


def _pct(x: float | None) -> str:
    return "–" if x is None or not math.isfinite(x) else f"{100 * x:.1f} %"


def _num(x: float | None, digits: int = 3) -> str:
    return "never" if x is None or not math.isfinite(x) else f"{x:.{digits}g}"


def _side(label: str, productivity: str) -> str:
    return label if productivity == "max" else f"{label} ({productivity})"


def environment_comparison_markdown(c: EnvironmentComparison, *, title: str | None = None,
                        level: int = 1) -> str:
    """The comparison as Markdown: what was compared, the sector table, runs, connectivity."""
    a, b = (_side(lab, p) for lab, p in zip(c.labels, c.productivity, strict=True))
    h = "#" * level
    lines = [f"{h} {title or f'Environment {b} against {a}'}", ""]
    for label in c.labels:
        meta = c.environments.get(label, {})
        lines.append(f"- **{label}**: {meta.get('path') or 'in memory'}; source "
                     f"{meta.get('source') or '–'}, years {meta.get('years') or '–'}; "
                     f"what-if: {meta.get('perturbation') or 'none'}")
    lines += ["", f"{h}# Habitat by sector", "",
              f"| sector | habitable {a} | habitable {b} | area {a} [km²] | area {b} [km²] "
              "| cells gained | cells lost |", "|---|---|---|---|---|---|---|"]
    for r in c.sectors:
        name = "**all**" if r["sector"] == "all" else r["sector"]
        lines.append(f"| {name} | {_pct(r['share_a'])} | {_pct(r['share_b'])} | "
                     f"{r['area_a_km2']:.4g} | {r['area_b_km2']:.4g} | {r['gained']} | "
                     f"{r['lost']} |")
    lines += ["", "Habitable share: of the sector's ocean cells.", ""]
    if c.scenarios is not None:
        lines += [f"{h}# Scenarios", "", f"| scenario | origins | colonised {a} | colonised "
                  f"{b} | ring closed {a} [years] | ring closed {b} [years] |",
                  "|---|---|---|---|---|---|"]
        for r in c.scenarios:
            lines.append(f"| {r['scenario']} | {', '.join(r['origins'])} | "
                         f"{_pct(r['colonised_share_a'])} | {_pct(r['colonised_share_b'])} | "
                         f"{_num(r['ring_closed_years_a'])} | "
                         f"{_num(r['ring_closed_years_b'])} |")
        lines.append("")
    if c.connectivity is not None:
        names = c.connectivity["regions"]
        diff = np.asarray(c.connectivity["difference"], float)
        lines += [f"{h}# Region connectivity, {b} − {a}", "",
                  f"Change of the share of the source cells of a region (row) whose larvae "
                  f"reach a region (column) within {c.connectivity['pelagic_days']:g} days.",
                  "", "| from \\ to | " + " | ".join(names) + " |",
                  "|---|" + "---|" * len(names)]
        for i, name in enumerate(names):
            cells = ["–" if not np.isfinite(v) else f"{v:+.2f}" for v in diff[i]]
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines.append("")
    return "\n".join(lines)


def plot_comparison(c: EnvironmentComparison, env: xr.Dataset, path: PathLike, *,
                    dpi: int = 130) -> Path:
    """The comparison figure (PNG, atomic): gained / lost map, sector bars, connectivity change.

    Parameters
    ----------
    c : EnvironmentComparison
        :func:`~featherstar.dispersal.env_compare.compare_environments`.
    env : xarray.Dataset
        Environment A (bathymetry and land of the map).
    path : str or Path
        Output image.
    """
    from matplotlib.colors import ListedColormap
    from matplotlib.figure import Figure  # no pyplot: the caller's backend is left alone
    from matplotlib.patches import Patch

    a, b = (_side(lab, p) for lab, p in zip(c.labels, c.productivity, strict=True))
    panels = 3 if c.connectivity is not None else 2
    fig = Figure(figsize=(5.8 * panels, 5.6), dpi=dpi)
    ax, proj = polar_axes(fig, 1, panels, 1, env)
    draw_backdrop(ax, proj, env)
    kept = c.habitable_a & c.habitable_b
    classes = np.where(c.gained, 3.0, np.where(c.lost, 1.0, np.where(kept, 2.0, np.nan)))
    ax.imshow(classes, extent=grid_extent(env), origin=image_origin(env), transform=proj,
              cmap=ListedColormap([_LOST, _KEPT, _GAINED]), vmin=0.5, vmax=3.5,
              interpolation="nearest", zorder=2)
    ax.legend(handles=[Patch(color=_GAINED, label=f"gained ({int(c.gained.sum())} cells)"),
                       Patch(color=_LOST, label=f"lost ({int(c.lost.sum())} cells)"),
                       Patch(color=_KEPT, label="habitable in both")],
              loc="lower left", fontsize=7)
    ax.set_title(f"Habitat: {b} against {a}", fontsize=10)

    bar = fig.add_subplot(1, panels, 2)
    rows = [r for r in c.sectors if r["sector"] != "all"]
    x = np.arange(len(rows))
    bar.bar(x - 0.2, [r["area_a_km2"] / 1e3 for r in rows], 0.4, color=_BAR_A, label=a)
    bar.bar(x + 0.2, [r["area_b_km2"] / 1e3 for r in rows], 0.4, color=_BAR_B, label=b)
    bar.set_xticks(x, [textwrap.fill(r["sector"], 12) for r in rows], fontsize=7)
    bar.set_ylabel("habitable area [10³ km²]")
    bar.set_title("Habitable area by sector", fontsize=10)
    bar.legend(fontsize=8)

    if c.connectivity is not None:
        hm = fig.add_subplot(1, panels, 3)
        names = c.connectivity["regions"]
        diff = np.asarray(c.connectivity["difference"], float)
        lim = max(float(np.nanmax(np.abs(diff))) if np.isfinite(diff).any() else 0.0, 0.05)
        im = hm.imshow(diff, cmap="RdBu", vmin=-lim, vmax=lim)
        hm.set_xticks(range(len(names)), names, rotation=45, ha="right", fontsize=7)
        hm.set_yticks(range(len(names)), names, fontsize=7)
        for (i, j), v in np.ndenumerate(diff):
            if np.isfinite(v):
                hm.text(j, i, f"{v:+.2f}", ha="center", va="center", fontsize=7)
        hm.set_xlabel("target region")
        hm.set_ylabel("source region")
        hm.set_title(f"Connectivity change {b} − {a} "
                     f"({c.connectivity['pelagic_days']:g} d drift)", fontsize=10)
        fig.colorbar(im, ax=hm, shrink=0.8, label="change of the connected share")
    fig.tight_layout()
    return save_figure(fig, path)


def write_comparison(c: EnvironmentComparison, env: xr.Dataset, out: PathLike, *,
                     dpi: int = 130) -> dict[str, Path]:
    """Write ``comparison.png``, ``comparison.md`` and ``comparison.json`` into *out* (atomic).

    Returns
    -------
    dict
        ``{"figure": …, "markdown": …, "json": …}`` paths.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    png = plot_comparison(c, env, out / "comparison.png", dpi=dpi)
    text = environment_comparison_markdown(c) + f"\n![comparison]({png.name})\n"
    md = write_text_atomic(out / "comparison.md", text)
    data: dict[str, Any] = c.as_dict()
    js = write_json_atomic(out / "comparison.json", data)
    return {"figure": png, "markdown": md, "json": js}
