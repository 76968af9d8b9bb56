"""What a bake's manifest vouches for, and the frames a bake plans.

A map or the rig rewritten between the plan (which hashes them) and the workers' read of
them stops the bake, naming the file, and no frame is made from it; a range given with
``--frames`` is baked whatever span the curves have; the curves' file is named in the
errors about their span (``facerig turntable`` names it too: review/test_jobs.py).
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from facerig.batch import plan_bake, read_manifest, run_plan
from facerig.curves.timing import MAX_FRAMES
from facerig.errors import InputError
from facerig.io.mapfiles import write_normals
from support.bake import bake, run, sha256, tilted_normals, write_rig


#: Keys at frames 1 and 2,000,001: a span of 2,000,001 frames, twice the limit.
LONG_KEYS = """
tangent: linear
channels:
  browInnerUp:
    keys: [{frame: 1, value: 0}, {frame: 2000001, value: 1}]
"""


# --- inputs that change between the plan and the read --------------------------------------

@pytest.mark.parametrize("workers, dask", [(1, None), (2, None), (2, "local")])
def test_a_map_changed_after_the_plan_stops_the_bake(tmp_path: Path, workers: int,
                                                     dask: str | None) -> None:
    """The plan hashes squint.png; it is rewritten before the workers (this process, two
    worker processes, a Dask cluster's) read it: the bake stops naming it, writes no
    frame, and its manifest vouches for no frame. The bake run again reads, hashes and
    records the new map, and its frames are made from it."""
    rig_path, keys = write_rig(tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    template = out / "n.####.png"
    plan = plan_bake(rig_path, keys, template, fps=24.0, frames="1-4")
    planned = sha256(tmp_path / "squint.png")
    assert plan.manifest.source["inputs"]["squint.png"] == planned
    write_normals(tmp_path / "squint.png", tilted_normals(np.random.default_rng(1), 64, 0.3))
    changed = sha256(tmp_path / "squint.png")
    assert changed != planned

    with pytest.raises(InputError) as caught:
        run_plan(plan, workers=workers, dask=dask, progress=False)
    message = str(caught.value)
    assert f"{tmp_path / 'squint.png'}: changed since the bake was planned" in message
    assert f"sha256 {planned[:12]}" in message and f"{changed[:12]}" in message
    assert sorted(p.name for p in out.iterdir()) == ["n.manifest.json"]
    assert all(not r.files for r in read_manifest(out / "n.manifest.json").frames.values())

    again = bake(rig_path, keys, template, frames="1-4", resume=True, workers=workers,
                 dask=dask)
    assert (again.baked, again.reused) == (4, 0)
    manifest = read_manifest(out / "n.manifest.json")
    assert manifest.source["inputs"]["squint.png"] == changed
    fresh = tmp_path / "fresh"
    fresh.mkdir()
    bake(rig_path, keys, fresh / "n.####.png", frames="1-4")
    for frame in range(1, 5):  # the frames of a bake that only ever saw the new map
        name = f"n.{frame:04d}.png"
        assert (out / name).read_bytes() == (fresh / name).read_bytes()


def test_a_rig_changed_after_the_plan_stops_the_bake(tmp_path: Path) -> None:
    """The workers read the rig again to build their stacks: a rig rewritten after the
    plan (another blend method) is named, and nothing is baked from it."""
    rig_path, keys = write_rig(tmp_path)
    plan = plan_bake(rig_path, keys, tmp_path / "n.####.png", fps=24.0, frames="1-2")
    rig_path.write_text(rig_path.read_text().replace("method: compound", "method: whiteout"))
    with pytest.raises(InputError, match=f"{rig_path}: changed since the bake was planned"):
        run_plan(plan, workers=1, progress=False)
    assert not list(tmp_path.glob("n.*.png"))


def test_a_map_changed_after_the_read_changes_no_frame(tmp_path: Path) -> None:
    """A stack once read and checked is what every later frame of this process is made
    of: a map rewritten after it (mid-bake) changes no frame and the manifest's hash is
    the one the frames were made from."""
    rig_path, keys = write_rig(tmp_path)
    plan = plan_bake(rig_path, keys, tmp_path / "n.####.png", fps=24.0, frames="1-3")
    planned = sha256(tmp_path / "squint.png")
    run_plan(plan, workers=1, progress=False)
    first = {p.name: p.read_bytes() for p in tmp_path.glob("n.*.png")}
    write_normals(tmp_path / "squint.png", tilted_normals(np.random.default_rng(1), 64, 0.3))
    run_plan(plan, workers=1, progress=False)  # the same plan: the stack this process holds
    assert {p.name: p.read_bytes() for p in tmp_path.glob("n.*.png")} == first
    assert read_manifest(tmp_path / "n.manifest.json").source["inputs"]["squint.png"] == planned


def test_a_tile_s_map_changed_after_the_plan_stops_that_tile(tmp_path: Path) -> None:
    """Each UDIM tile's stack checks the files it read: tile 1001's frames are made from
    its unchanged maps; tile 1002's base, rewritten after the plan, stops the bake there,
    named, before any of its frames is made."""
    from support.udim import write_udim_rig

    rig_path, keys = write_udim_rig(tmp_path)
    plan = plan_bake(rig_path, keys, tmp_path / "n.<UDIM>.####.png", fps=24.0, frames="1-2")
    write_normals(tmp_path / "base.1002.png", tilted_normals(np.random.default_rng(1), 32, 0.3))
    with pytest.raises(InputError, match=f"frame 1 of tile 1002: {tmp_path / 'base.1002.png'}: "
                                         f"changed since the bake was planned"):
        run_plan(plan, workers=1, progress=False)
    assert sorted(p.name for p in tmp_path.glob("n.*.png")) == ["n.1001.0001.png",
                                                                "n.1001.0002.png"]


# --- frames: a range within a long take ----------------------------------------------------

def test_a_range_is_baked_from_curves_whose_span_is_past_the_limit(tmp_path: Path,
                                                                   capsys) -> None:
    rig_path, keys = write_rig(tmp_path, keys=textwrap.dedent(LONG_KEYS).lstrip("\n"))
    code, printed, err = run(capsys, "bake", rig_path, keys, "-o", tmp_path / "n.####.png",
                             "--frames", "1-10")
    assert code == 0, err
    assert "baked 10 of 10 frame(s) (1-10)" in printed and "note:" not in printed
    frames = read_manifest(tmp_path / "n.manifest.json").frames
    for frame in range(1, 11):  # a linear ramp from 0 at frame 1 to 1 at frame 2,000,001
        assert frames[frame].weights["raise"] == pytest.approx((frame - 1) / 2_000_000)

    # past both ends of the span's limit, the note names the curves' ends
    code, printed, err = run(capsys, "bake", rig_path, keys, "-o", tmp_path / "m.####.png",
                             "--frames=-1-0,2000002")
    assert code == 0, err
    assert "note: frames -1-0 lie before the curves start (frames 1-2000001 at 24 fps)" in printed
    assert "note: frames 2000002 lie after the curves end (frames 1-2000001 at 24 fps)" in printed

    # without a range, the span is refused, naming the file
    code, _, err = run(capsys, "bake", rig_path, keys, "-o", tmp_path / "s.####.png")
    assert code == 2
    assert err.startswith(f"facerig ERROR: bake: {keys}: the curves span frames 1 ")
    assert f"to 2000001 (channels.browInnerUp) at 24 fps, 2,000,001 frames, past the limit " \
           f"of {MAX_FRAMES:,} frames" in err
    assert not list(tmp_path.glob("s.*"))
