"""Run folder of an SPH scene (``simulate SCENE``): summary.json, the resolved scene, probes.csv."""

from __future__ import annotations

import csv
from pathlib import Path

from ..jsonio import dumps


def write_scene(result, scene: dict, folder: Path) -> None:
    """Write a :class:`~reservoir_slosh.tier2.results.SceneResult` into ``folder`` (a staging folder)."""
    folder = Path(folder)
    (folder / "summary.json").write_text(dumps(result), encoding="utf-8")
    (folder / "scene.resolved.json").write_text(dumps(scene), encoding="utf-8")
    t, eta = result.time_s, result.eta_m
    with (folder / "probes.csv").open("w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "eta_left_m", "eta_right_m"])
        for k in range(len(t)):
            w.writerow([f"{t[k]:.6g}", f"{eta[k, 0]:.6g}", f"{eta[k, 1]:.6g}"])
