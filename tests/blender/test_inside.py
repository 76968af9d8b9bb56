"""The script ``facerig blender`` writes, run by real Blender (bpy, headless): Cycles
bakes of its material equal ``facerig bake`` of the same frame within one 8-bit step for
every blend method and colour mode (at full size, but where Blender bends steep normals),
its drivers give ``facerig weights`` for random shape-key values, and its .blend plays the
bundled take on the bundled head and renders in Cycles and Eevee."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from facerig.blender import plan_blender, write_blender
from facerig.blender.export import inexpressible_methods
from facerig.cli import main
from facerig.curves.names import apple_raw_name, livelink_name
from facerig.io.images import read_image
from facerig.maps.blend import METHODS
from facerig.maps.colour import linear_to_srgb
from facerig.maps.modes import MODES
from facerig.rig.parse import load_rig
from facerig.rig.weights import load_curves, rig_weights

from support.blender import blender_python, eight_bit_steps, run_blender, run_job, shrunk_rig
from support.paths import ROOT

TAKE = ROOT / "configs" / "performances" / "demo.csv"
BUNDLED = ["arkit52", "facs", "metahuman"]
#: Every method with a node graph, each with a colour mode, so that one Blender run
#: bakes them all.
METHOD_MODES = [(method, list(MODES)[i % len(MODES)])
                for i, method in enumerate(m for m in METHODS if m not in inexpressible_methods())]


def _busiest_frame(rig_path: Path) -> tuple[int, dict[str, float]]:
    """The frame of the bundled take where the layers weigh most, and its input values."""
    rig = load_rig(rig_path)
    table = rig_weights(rig, load_curves(TAKE, 24.0), 24.0)
    i = int(np.argmax(np.sum(list(table.weights.values()), axis=0)))
    return int(table.frames[i]), {name: float(v[i]) for name, v in table.inputs.items()}


def _bake_both(folder: Path) -> dict[tuple[str, str], dict[str, tuple[np.ndarray, np.ndarray]]]:
    """Each method's rig (with its mode) baked by Blender and by facerig at the take's
    busiest frame: {(method, mode): {kind: (blender, facerig)}}."""
    frame, inputs = None, None
    bakes, references = [], {}
    for method, mode in METHOD_MODES:
        rig_path = shrunk_rig(folder, f"t_{method}", method=method, mode=mode)
        if frame is None:
            frame, inputs = _busiest_frame(rig_path)
        out = folder / method
        write_blender(plan_blender(load_rig(rig_path)), out, mkdir=True)
        assert main(["bake", str(rig_path), str(TAKE), "-o", str(out / "{channel}.####.png"),
                     "--frames", str(frame), "--channels", "normal,albedo", "--workers", "1",
                     "--quiet", "--mkdir"]) == 0
        references[method] = {kind: read_image(out / f"{kind}.{frame:04d}.png")[..., :3]
                              for kind in ("normal", "albedo")}
        bakes.append({"script": str(out / f"facerig_t_{method}.py"), "inputs": inputs,
                      "size": 128, "out": str(out / "blender"), "interpolation": "Closest"})
    run_job(folder, {"bakes": bakes})
    return {(method, mode): {kind: (np.load(folder / method / f"blender_{kind}.npy"),
                                    references[method][kind]) for kind in ("normal", "albedo")}
            for method, mode in METHOD_MODES}


def test_cycles_bakes_what_facerig_bakes_for_every_method_and_mode(tmp_path: Path) -> None:
    """One Blender run bakes every method (and so every mode): each within an 8-bit step."""
    blender_python()
    steps = {}
    for (method, mode), baked in _bake_both(tmp_path).items():
        blender, facerig = baked["normal"]
        assert np.abs(facerig - 0.5).max() > 0.05  # the frame is wrinkled, not flat
        steps[method] = eight_bit_steps(blender, facerig)
        blender, facerig = baked["albedo"]
        steps[f"{method} albedo ({mode})"] = eight_bit_steps(
            linear_to_srgb(np.clip(blender, 0, None)), facerig)
    assert max(steps.values()) <= 1.0, steps


def test_at_full_size_the_group_is_the_engine_and_cycles_bends_only_steep_normals(
        tmp_path: Path) -> None:
    """The bundled rig at its own 1024x1024 at the take's busiest frame: the group's normal
    output is the engine's everywhere; Cycles' shading normal (the Normal Map node's) is
    too, but where the normal tilts past 45 degrees, which Blender bends back towards the
    surface (its ensure_valid_reflection) and which few texels reach."""
    blender_python()
    rig_path = ROOT / "configs" / "arkit52.yaml"
    frame, inputs = _busiest_frame(rig_path)
    write_blender(plan_blender(load_rig(rig_path)), tmp_path, mkdir=True)
    assert main(["bake", str(rig_path), str(TAKE), "-o", str(tmp_path / "{channel}.####.png"),
                 "--frames", str(frame), "--workers", "1", "--quiet"]) == 0
    facerig = read_image(tmp_path / f"normal.{frame:04d}.png")[..., :3]
    run_job(tmp_path, {"bakes": [{"script": str(tmp_path / "facerig_arkit52.py"),
                                  "inputs": inputs, "size": 1024, "interpolation": "Closest",
                                  "out": str(tmp_path / "blender"), "kinds": ["group", "normal"]}]})
    assert eight_bit_steps(np.load(tmp_path / "blender_group.npy"), facerig) <= 1.0
    shaded = np.load(tmp_path / "blender_normal.npy")
    within = facerig[..., 2] * 2 - 1 > np.cos(np.radians(45.5))
    assert 0 < np.count_nonzero(~within) < 0.001 * within.size
    assert eight_bit_steps(shaded[within], facerig[within]) <= 1.0


def test_no_method_lacks_a_node_graph() -> None:
    """Every method's shader form is in the subset the node graph is built from."""
    assert inexpressible_methods() == {}


def test_drivers_give_the_rig_weights_for_random_shape_keys(tmp_path: Path) -> None:
    """Each bundled rig's group weights for 20 random input vectors, as Blender's drivers
    set them, are facerig's weights for the same inputs; every driver is simple."""
    blender_python()
    rng = np.random.default_rng(18)
    jobs, expected = [], {}
    for name in BUNDLED:  # the drivers as written, the maps shrunk (they play no part)
        rig = load_rig(shrunk_rig(tmp_path, name, size=32,
                                  source=ROOT / "configs" / f"{name}.yaml"))
        vectors = [{i: float(rng.uniform(*rig.input_range(i))) for i in rig.inputs}
                   for _ in range(20)]
        write_blender(plan_blender(rig), tmp_path / name, mkdir=True)
        # arkit52's plane has shape keys of its own, in Live Link's and Apple's spellings
        keys = [(livelink_name if k % 2 else apple_raw_name)(i)
                for k, i in enumerate(rig.inputs)] if name == "arkit52" else []
        jobs.append({"script": str(tmp_path / name / f"facerig_{name}.py"), "vectors": vectors,
                     "out": str(tmp_path / f"{name}.json"), "keys": keys})
        expected[name] = ([{k: float(v[0]) for k, v in rig.evaluate(vector).items()}
                           for vector in vectors], len(rig.layers))
    run_job(tmp_path, {"drivers": jobs})
    for name in BUNDLED:
        answer = json.loads((tmp_path / f"{name}.json").read_text())
        weights, layers = expected[name]
        assert load_rig(ROOT / "configs" / f"{name}.yaml").graph == load_rig(
            tmp_path / f"{name}.yaml").graph  # the bundled rig's drivers
        worst = max(abs(got[layer] - want[layer])
                    for got, want in zip(answer["weights"], weights) for layer in want)
        assert worst <= 1e-5, name
        assert any(w > 0.05 for want in weights for w in want.values())
        assert answer["count"] > layers and answer["simple"] == answer["invalid"] == [], name
        rig_inputs = load_rig(tmp_path / f"{name}.yaml").inputs
        if name == "arkit52":  # the drivers read the plane's own keys, and made none
            assert answer["keys"] == [(livelink_name if k % 2 else apple_raw_name)(i)
                                      for k, i in enumerate(rig_inputs)]
        else:  # one made per input
            assert answer["keys"] == rig_inputs


OPEN_AND_RENDER = """
import json, sys, bpy
from bpy_extras.object_utils import world_to_camera_view
blend, frame, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
bpy.ops.wm.open_mainfile(filepath=blend)
scene = bpy.context.scene
scene.frame_set(frame)
head = next(o for o in scene.objects if o.type == "MESH" and o.data.shape_keys)
keys = {k.name: k.value for k in head.data.shape_keys.key_blocks}
weights = {k[len("facerig "):]: float(head[k]) for k in head.keys() if k.startswith("facerig ")}
seen = [world_to_camera_view(scene, scene.camera, head.matrix_world @ v.co) for v in head.data.vertices]
scene.render.engine, scene.cycles.device, scene.cycles.samples = "CYCLES", "CPU", 4
scene.render.resolution_x = scene.render.resolution_y = 48
scene.render.filepath = out + "_wrinkled.png"
bpy.ops.render.render(write_still=True)
tree = head.active_material.node_tree
tree.links.remove(tree.nodes["facerig"].outputs["Normal"].links[0])  # the vertex normal only
scene.render.filepath = out + "_plain.png"
bpy.ops.render.render(write_still=True)
scene.render.engine = "BLENDER_EEVEE"  # the viewport's engine: the material must compile
scene.render.resolution_x = scene.render.resolution_y = 16
scene.render.filepath = out + "_eevee.png"
bpy.ops.render.render(write_still=True)
print("RESULT" + json.dumps({
    "keys": keys, "weights": weights, "fps": scene.render.fps / scene.render.fps_base,
    "range": [scene.frame_start, scene.frame_end], "objects": len(scene.objects),
    "in_view": sum(0 <= p.x <= 1 and 0 <= p.y <= 1 and p.z > 0 for p in seen) / len(seen)}))
"""


def test_the_blend_plays_the_take_on_the_head_and_renders(tmp_path: Path) -> None:
    python = blender_python()
    rig_path = ROOT / "configs" / "arkit52.yaml"
    assert main(["blender", str(rig_path), "-o", str(tmp_path / "out"), "--mkdir", "--head",
                 str(ROOT / "maps" / "head.glb"), "--take", str(TAKE), "--blend", "--blender",
                 str(python)]) == 0
    frame, inputs = _busiest_frame(rig_path)
    script = tmp_path / "open.py"
    script.write_text(OPEN_AND_RENDER)
    run = run_blender(script, tmp_path / "out" / "arkit52.blend", frame, tmp_path / "frame")
    result = json.loads(run.stdout.split("RESULT", 1)[1].splitlines()[0])
    table = rig_weights(load_rig(rig_path), load_curves(TAKE, 24.0), 24.0)
    i = list(table.frames).index(frame)
    assert result["fps"] == pytest.approx(24.0)
    assert result["range"] == [int(table.frames[0]), int(table.frames[-1])]
    shared = [name for name in inputs if name in result["keys"]]
    assert len(shared) == len(inputs)  # the head has a shape for every input of the rig
    for name in shared:
        assert result["keys"][name] == pytest.approx(inputs[name], abs=1e-6)
    for layer, weights in table.weights.items():
        assert result["weights"][layer] == pytest.approx(weights[i], abs=1e-5)
    assert result["in_view"] > 0.5 and result["objects"] == 3  # head (the neck cut), camera, light
    wrinkled = read_image(tmp_path / "frame_wrinkled.png")[..., :3]
    plain = read_image(tmp_path / "frame_plain.png")[..., :3]
    assert wrinkled.shape[:2] == (48, 48) and wrinkled.std() > 0.05  # the head, lit
    assert np.abs(wrinkled - plain).max() > 0.05  # its normals are the rig's
    # Eevee (software GL here) compiles the material: its textures fit the samplers
    log = run.stdout + run.stderr
    assert "too many samplers" not in log and "gpu.shader" not in log, log[-2000:]
    assert read_image(tmp_path / "frame_eevee.png")[..., :3].std() > 0.02
