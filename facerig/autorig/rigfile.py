"""The fitted rig as an ordinary rig file: YAML with paths relative to it, comments that
say what was fitted and from what, so a user reads and edits it like a hand-written one.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import yaml

from facerig.autorig.gains import Driver
from facerig.autorig.regions import Region
from facerig.io.files import write_text

__all__ = ["FittedLayer", "rig_text", "write_rig"]


@dataclass(frozen=True)
class FittedLayer:
    """One layer of a fitted rig: its region, driver, normal map and mask files, and a
    note on how the map was chosen."""

    region: Region
    driver: Driver
    normal: Path
    mask: Path
    chosen: str


def _flow(value: object) -> str:
    """``value`` as one line of flow-style YAML."""
    text = yaml.safe_dump(value, default_flow_style=True, sort_keys=False, width=10_000)
    return text.removesuffix("\n...\n").strip()


def _relative(path: Path, folder: Path) -> str:
    return Path(os.path.relpath(Path(path).resolve(), folder.resolve())).as_posix()


def _fitted(driver: Driver) -> str:
    """The comment saying how a driver was fitted."""
    parts = [f"{t.input} {t.compression:.4f}" + ("" if t.gain == 1 else f" (gain {t.gain:g})")
             for t in driver.terms]
    if driver.pair is not None:
        parts.append(f"the twins together {driver.pair:.4f}, which sets the scale")
    nearer = {"sum": "their sum", "max": "the strongest's"}[driver.combine]
    how = (f"; combined by {driver.combine}: with all at 1 the compression is nearer {nearer}"
           if len(driver.terms) > 1 else "")
    gamma = f"; gamma {driver.gamma:g} from the response at half strength" \
        if driver.gamma != 1 else ""
    return f"mean compression at full strength: {', '.join(parts)}{how}{gamma}"


def rig_text(path: Path, name: str, head: Path, base: Path, layers: list[FittedLayer], *,
             method: str = "compound", custom_inputs: tuple[str, ...] = ()) -> str:
    """The rig file's text, paths relative to ``path``'s folder."""
    folder = Path(path).parent
    lines = [
        f"# Fitted by facerig autorig from the head {head.name}: each layer is a region where",
        "# the head's shapes compress the skin, its mask the strain there (1 where a shape",
        "# compresses the skin at least half as much as at its peak), its weight driven by the",
        "# inputs that compress it, gains fitted so the layer reaches 1 where its strongest",
        "# input is at full strain. Check it with: facerig validate " + Path(path).name,
        f"name: {_flow(name)}",
        f"method: {method}",
        "convention: gl",
        f"head: {_flow(_relative(head, folder))}",
        "base:",
        f"  normal: {_flow(_relative(base, folder))}",
    ]
    if custom_inputs:
        lines.append(f"custom_inputs: {_flow(list(custom_inputs))}  # head shapes no ARKit "
                     f"input names")
    lines.append("layers:")
    for layer in layers:
        driver = layer.driver
        lines += [
            f"  - name: {layer.region.name}",
            f"    # shapes: {', '.join(layer.region.shapes)}",
            f"    # {_fitted(driver)}",
            f"    maps: {{normal: {_flow(_relative(layer.normal, folder))}}}  # {layer.chosen}",
            f"    mask: {_flow(_relative(layer.mask, folder))}",
            f"    weight: {_flow(driver.expression())}",
            f"    tension: {{gain: {driver.tension_gain:.4g}}}  # 1 / mean compression at full",
        ]
    poses = dict.fromkeys(t.input for layer in layers for t in layer.driver.terms[:1])
    lines.append("poses:  # each layer's strongest input at full strength")
    lines += [f"  {_flow(p)}: {{{_flow(p)}: 1}}" for p in poses]
    return "\n".join(lines) + "\n"


def write_rig(path: str | os.PathLike, name: str, head: Path, base: Path,
              layers: list[FittedLayer], *, method: str = "compound",
              custom_inputs: tuple[str, ...] = ()) -> Path:
    """Write the rig file (atomically); its maps and masks are written beside it first."""
    path = Path(path)
    return write_text(path, rig_text(path, name, head, base, layers, method=method,
                                     custom_inputs=custom_inputs))
