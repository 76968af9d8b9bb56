"""Run inside Blender (``python blender_job.py JOB.json``, a Python with bpy): loads
scripts that ``facerig blender`` wrote, puts each rig on a UV-mapped plane and asks
Blender what it makes of it. Writes its answers as .npy and .json files where the job
says. No facerig here: what Blender does is measured, facerig's side is the test's.

The job is JSON: ``bakes``, each ``{"script", "inputs", "size", "interpolation", "out"}``
(and ``kinds``, default normal and albedo): the plane's shape keys set to ``inputs``,
Cycles (CPU, one sample at each texel centre) bakes the tangent-space normal
(``out``_normal.npy, encoded 0..1), the group's albedo through an emission shader
(``out``_albedo.npy, linear) and, as ``group``, its normal output likewise.
``drivers``, each ``{"script", "vectors", "out"}`` (and ``keys``, shape keys the plane has
first): for each input vector the weight inputs of the group as the drivers set them,
whether every driver is a simple expression, and the plane's shape keys (``out``.json).
"""

import importlib.util
import json
import sys

import bpy
import numpy as np


def load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def plane(name):
    mesh = bpy.data.meshes.new(name)
    mesh.from_pydata([(-1, -1, 0), (1, -1, 0), (1, 1, 0), (-1, 1, 0)], [], [(0, 1, 2, 3)])
    uv = mesh.uv_layers.new(name="UVMap")
    for loop, corner in zip(mesh.loops, [(0, 0), (1, 0), (1, 1), (0, 1)]):
        uv.data[loop.index].uv = corner
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def set_inputs(module, obj, inputs):
    keys = module.input_keys(obj)
    for name, block in keys.items():
        block.value = inputs.get(name, 0.0)
    bpy.context.view_layer.update()


#: The group output each emitted bake shows: the albedo, and the normal before Blender's
#: Normal Map node and shading see it (encoded 0..1).
EMITTED = {"albedo": "Albedo", "group": "Normal"}


def bake(obj, material, size, kind):
    image = bpy.data.images.new(f"{obj.name} {kind}", size, size, float_buffer=True, is_data=True)
    tree = material.node_tree
    node = tree.nodes.new("ShaderNodeTexImage")
    node.image = image
    tree.nodes.active = node
    for other in bpy.context.scene.objects:
        other.select_set(other == obj)
    bpy.context.view_layer.objects.active = obj
    if kind == "normal":
        bpy.ops.object.bake(type="NORMAL", normal_space="TANGENT", margin=0, use_clear=True)
    else:  # a group output as it is, through an emission shader, for this bake only
        surface = tree.nodes["Material Output"].inputs["Surface"]
        shader = surface.links[0].from_socket
        emission = tree.nodes.new("ShaderNodeEmission")
        tree.links.new(tree.nodes["facerig"].outputs[EMITTED[kind]], emission.inputs["Color"])
        tree.links.new(emission.outputs["Emission"], surface)
        bpy.ops.object.bake(type="EMIT", margin=0, use_clear=True)
        tree.links.new(shader, surface)
    pixels = np.empty(size * size * 4, np.float32)
    image.pixels.foreach_get(pixels)
    return pixels.reshape(size, size, 4)[::-1, :, :3]  # Blender's rows go up


def main(job):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 1
    for i, spec in enumerate(job.get("bakes", [])):
        module = load(spec["script"], f"bake{i}")
        obj = plane(f"bake{i}")
        material = module.apply(obj, spec["interpolation"])
        set_inputs(module, obj, spec["inputs"])
        for kind in spec.get("kinds", ["normal", "albedo"]):
            np.save(f"{spec['out']}_{kind}.npy", bake(obj, material, spec["size"], kind))
    for i, spec in enumerate(job.get("drivers", [])):
        module = load(spec["script"], f"drivers{i}")
        obj = plane(f"drivers{i}")
        if spec.get("keys"):
            obj.shape_key_add(name="Basis", from_mix=False)
            for name in spec["keys"]:
                obj.shape_key_add(name=name, from_mix=False)
        material = module.apply(obj)
        group = material.node_tree.nodes["facerig"]
        weights = []
        for inputs in spec["vectors"]:
            set_inputs(module, obj, inputs)
            weights.append({layer: group.inputs[j].default_value
                            for j, layer in enumerate(module.RIG["layers"])})
        drivers = [fc.driver for fc in [*obj.animation_data.drivers,
                                        *material.node_tree.animation_data.drivers]]
        with open(spec["out"], "w") as handle:
            json.dump({"weights": weights,
                       "simple": [d.expression for d in drivers if not d.is_simple_expression],
                       "invalid": [d.expression for d in drivers if not d.is_valid],
                       "count": len(drivers),
                       "keys": [k.name for k in obj.data.shape_keys.key_blocks[1:]]}, handle)


if __name__ == "__main__":
    with open(sys.argv[-1]) as handle:
        main(json.load(handle))
