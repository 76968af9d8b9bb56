"""facerig's wrinkles inside Blender: the script ``facerig blender`` writes, a rig baked in.

Runs in Blender's own Python with nothing but bpy, numpy and the standard library: the
export fills in ``RIG`` (the rig's node program, drivers, images, inputs and take as
JSON). Run it from Blender's Text Editor with the head selected, or from a shell::

    blender --background --python facerig_<rig>.py -- [--target OBJECT] [--save FILE.blend] [--empty]

It builds a node group that composites the rig's maps as facerig's engine does, a
material that wires the group into a Principled BSDF through a tangent-space Normal Map
node, a shape key for every rig input the mesh lacks, a driver per layer weight reading
the shape keys (simple expressions: no script auto-run needed) and, where the export
holds them, imports the head (glTF, its morph targets as shape keys) and keys the take
on its shape keys at the export's frame rate.
"""

import json  # the export fills RIG in as json.loads(...)
import os
import sys

import bpy

RIG = None  # filled in by facerig blender

_VECTOR_VALUE = {"DOT_PRODUCT", "LENGTH"}
_LINEAR = 1  # a keyframe's interpolation, LINEAR, as foreach_set takes it


def folder():
    """The folder the export wrote, where this script lies (run from the Text Editor,
    ``__file__`` is the text's name: its file is the text's path)."""
    here = os.path.abspath(__file__)
    if not os.path.isfile(here):
        text = bpy.data.texts.get(os.path.basename(__file__))
        if text is not None and text.filepath:
            here = bpy.path.abspath(text.filepath)
    return os.path.dirname(here)


def load_images():
    """The rig's images, colour maps as sRGB and the others as data."""
    images = []
    for spec in RIG["images"]:
        image = bpy.data.images.load(os.path.join(folder(), spec["file"]), check_existing=True)
        image.colorspace_settings.name = "Non-Color" if spec["data"] else "sRGB"
        image.alpha_mode = "CHANNEL_PACKED"
        images.append(image)
    return images


def _identified(sockets, identifier):
    return next(s for s in sockets if s.identifier == identifier)


def _socket_in(node, kind, operation, index):
    if kind == "mix":
        return _identified(node.inputs, ("Factor_Float", "A_Vector", "B_Vector")[index])
    if kind == "vector" and operation == "SCALE" and index == 1:
        return node.inputs["Scale"]
    return node.inputs[index]


def _socket_out(node, kind, operation, index):
    if kind == "vector":
        return node.outputs["Value" if operation in _VECTOR_VALUE else "Vector"]
    if kind == "mix":
        return _identified(node.outputs, "Result_Vector")
    return node.outputs[index]


_NODE_TYPES = {"vector": "ShaderNodeVectorMath", "math": "ShaderNodeMath",
               "split": "ShaderNodeSeparateXYZ", "join": "ShaderNodeCombineXYZ",
               "mix": "ShaderNodeMix", "group": "ShaderNodeGroup"}


def _new_tree(name):
    old = bpy.data.node_groups.get(name)
    if old is not None:
        bpy.data.node_groups.remove(old)
    return bpy.data.node_groups.new(name, "ShaderNodeTree")


def _build_nodes(tree, program, named, trees):
    """The nodes of ``program`` in ``tree``, its named inputs the sockets ``named``, its
    group nodes calling ``trees``; returns how to feed a socket one of its values."""
    made = []

    def feed(socket, arg):
        if isinstance(arg, str):
            tree.links.new(named[arg], socket)
        elif isinstance(arg, list):
            kind, operation, _ = program["nodes"][arg[0]]
            tree.links.new(_socket_out(made[arg[0]], kind, operation, arg[1]), socket)
        elif isinstance(arg, dict):
            socket.default_value = arg["v"]
        else:
            socket.default_value = arg

    for i, (kind, operation, args) in enumerate(program["nodes"]):
        node = tree.nodes.new(_NODE_TYPES[kind])
        node.location = (200 * (i // 20), -160 * (i % 20))
        if kind in ("vector", "math"):
            node.operation = operation
        elif kind == "mix":
            node.data_type, node.factor_mode, node.clamp_factor = "VECTOR", "UNIFORM", False
        elif kind == "group":
            node.node_tree = trees[operation]
        for index, arg in enumerate(args):
            feed(_socket_in(node, kind, operation, index), arg)
        made.append(node)
    return feed


def _socket_type(size):
    return "NodeSocketFloat" if size == 1 else "NodeSocketVector"


def build_groups():
    """The groups the rig's program calls (the decode, the layer step, each colour mode),
    each a small node group of its own, by name."""
    trees = {}
    for name, spec in RIG["program"]["groups"].items():
        tree = _new_tree(f"facerig {RIG['rig']} {name}")
        for i, size in enumerate(spec["inputs"]):
            tree.interface.new_socket(f"in{i}", in_out="INPUT", socket_type=_socket_type(size))
        tree.interface.new_socket("out", in_out="OUTPUT", socket_type=_socket_type(spec["size"]))
        inputs, outputs = tree.nodes.new("NodeGroupInput"), tree.nodes.new("NodeGroupOutput")
        inputs.location = (-300, 0)
        named = {f"in{i}": inputs.outputs[i] for i in range(len(spec["inputs"]))}
        _build_nodes(tree, spec, named, trees)(outputs.inputs["out"], spec["outputs"]["out"])
        outputs.location = (200 * (len(spec["nodes"]) // 20 + 1), 0)
        trees[name] = tree
    return trees


def build_group(images, interpolation="Closest"):
    """The node group of the rig's blend: a weight input per layer, a texture node per
    image sampled by ``interpolation`` (Closest: texel for texel, as the engine), the
    program's nodes, an output per channel."""
    group = _new_tree(f"facerig {RIG['rig']}")
    for layer in RIG["layers"]:
        socket = group.interface.new_socket(f"w {layer}", in_out="INPUT",
                                            socket_type="NodeSocketFloat")
        socket.default_value = 0.0
    for output in RIG["program"]["outputs"]:
        kind = "NodeSocketColor" if output in ("Normal", "Albedo") else "NodeSocketFloat"
        group.interface.new_socket(output, in_out="OUTPUT", socket_type=kind)
    inputs = group.nodes.new("NodeGroupInput")
    inputs.location = (-900, 300)
    named = {f"w{j}": inputs.outputs[j] for j in range(len(RIG["layers"]))}
    for i, image in enumerate(images):
        texture = group.nodes.new("ShaderNodeTexImage")
        texture.image, texture.interpolation = image, interpolation
        texture.location = (-600, -300 * i)
        named[f"rgb{i}"], named[f"alpha{i}"] = texture.outputs["Color"], texture.outputs["Alpha"]
    feed = _build_nodes(group, RIG["program"], named, build_groups())
    outputs = group.nodes.new("NodeGroupOutput")
    outputs.location = (200 * (len(RIG["program"]["nodes"]) // 20 + 1), 0)
    for name, arg in RIG["program"]["outputs"].items():
        feed(outputs.inputs[name], arg)
    return group


def build_material(obj, group):
    """A material on ``obj`` whose Principled BSDF takes the group's normal and colour."""
    name = f"facerig {RIG['rig']}"
    material = bpy.data.materials.get(name) or bpy.data.materials.new(name)
    if material.node_tree is None:  # Blender before 5
        material.use_nodes = True
    tree = material.node_tree
    tree.nodes.clear()
    out = tree.nodes.new("ShaderNodeOutputMaterial")
    bsdf = tree.nodes.new("ShaderNodeBsdfPrincipled")
    node = tree.nodes.new("ShaderNodeGroup")
    node.node_tree, node.name = group, "facerig"
    normal_map = tree.nodes.new("ShaderNodeNormalMap")
    normal_map.space = "TANGENT"
    uv = obj.data.uv_layers.active
    if uv is not None:
        normal_map.uv_map = uv.name
    node.location, normal_map.location, bsdf.location, out.location = (
        (-600, 0), (-300, -300), (0, 0), (300, 0))
    tree.links.new(node.outputs["Normal"], normal_map.inputs["Color"])
    tree.links.new(normal_map.outputs["Normal"], bsdf.inputs["Normal"])
    for output, socket in (("Albedo", "Base Color"), ("Roughness", "Roughness")):
        if output in node.outputs:
            tree.links.new(node.outputs[output], bsdf.inputs[socket])
    tree.links.new(bsdf.outputs["BSDF"], out.inputs["Surface"])
    slots = obj.material_slots
    face = next((i for i, slot in enumerate(slots)
                 if slot.material is not None and "face" in slot.material.name.lower()), 0)
    if len(slots):
        slots[face].material = material
    else:
        obj.data.materials.append(material)
    return material


def _shape_keys(obj):
    if obj.data.shape_keys is None:
        obj.shape_key_add(name="Basis", from_mix=False)
    return obj.data.shape_keys


def _find(key, spellings):
    return [block for block in key.key_blocks[1:] if block.name.lower() in spellings]


def input_keys(obj):
    """Each rig input's shape key on ``obj``: its own where the mesh has one (any
    spelling), else an empty one made for it, its slider over the input's range."""
    key = _shape_keys(obj)
    found = {}
    for name, spec in RIG["inputs"].items():
        blocks = _find(key, set(spec["spellings"]))
        if not blocks:
            block = obj.shape_key_add(name=name, from_mix=False)
            block.slider_max, block.slider_min = spec["range"][1], spec["range"][0]
            blocks = [block]
        found[name] = blocks[0]
    return found


def add_drivers(obj, material, keys):
    """A driven custom property of ``obj`` per named value, in the rig's order, and the
    group's weight inputs reading the layers'; each driver's result is scaled back by its
    F-curve's generator (facerig.blender.drivers.SCALE says why)."""
    shape_keys = obj.data.shape_keys
    for driver in RIG["drivers"]:
        prop = f"facerig {driver['name']}"
        obj[prop] = 0.0
        obj.driver_remove(f'["{prop}"]')
        d = obj.driver_add(f'["{prop}"]').driver
        d.type = "SCRIPTED"
        for var, source in driver["variables"].items():
            v = d.variables.new()
            v.name, v.type = var, "SINGLE_PROP"
            target = v.targets[0]
            if "input" in source:
                block = bpy.utils.escape_identifier(keys[source["input"]].name)
                target.id_type, target.id = "KEY", shape_keys
                target.data_path = f'key_blocks["{block}"].value'
            else:
                target.id_type, target.id = "OBJECT", obj
                target.data_path = f'["facerig {source["value"]}"]'
        d.expression = driver["expression"]
        curve = obj.animation_data.drivers.find(f'["{prop}"]')
        curve.modifiers.new("GENERATOR").coefficients = (0.0, 1.0 / RIG["driver_scale"])
    tree = material.node_tree
    for j, layer in enumerate(RIG["layers"]):
        path = f'nodes["facerig"].inputs[{j}].default_value'
        tree.driver_remove(path)
        curve = tree.driver_add(path)
        curve.modifiers.new("GENERATOR").coefficients = (0.0, 1.0 / RIG["driver_scale"])
        d = curve.driver
        d.type, d.expression = "SCRIPTED", f"{RIG['driver_scale']} * w"
        v = d.variables.new()
        v.name, v.type = "w", "SINGLE_PROP"
        v.targets[0].id_type, v.targets[0].id = "OBJECT", obj
        v.targets[0].data_path = f'["facerig {layer}"]'


def apply(obj, interpolation="Closest"):
    """The rig on mesh ``obj``: group, material, input shape keys and drivers; returns the
    material."""
    group = build_group(load_images(), interpolation)
    material = build_material(obj, group)
    add_drivers(obj, material, input_keys(obj))
    return material


def import_head():
    """The exported head (glTF), its morph targets as shape keys: the mesh with most."""
    bpy.ops.import_scene.gltf(filepath=os.path.join(folder(), RIG["head"]))
    meshes = [o for o in bpy.context.selected_objects if o.type == "MESH"]
    return max(meshes, key=lambda o: len(o.data.shape_keys.key_blocks)
               if o.data.shape_keys else 0)


def key_take(obj, keys):
    """The take as keyframes on the shape keys, one per frame, at the take's rate."""
    from bpy_extras import anim_utils

    take = RIG["take"]
    scene = bpy.context.scene
    fps = take["fps"]
    scene.render.fps = max(1, round(fps))
    scene.render.fps_base = scene.render.fps / fps
    count = len(next(iter(take["keys"].values()))["values"])
    frames = [take["start"] + i for i in range(count)]
    scene.frame_start, scene.frame_end = frames[0], frames[-1]
    shape_keys = obj.data.shape_keys
    for channel, spec in take["keys"].items():
        blocks = _find(shape_keys, set(spec["spellings"]))
        if not blocks and channel in keys:
            blocks = [keys[channel]]
        for block in blocks:
            block.value = spec["values"][0]
            block.keyframe_insert("value", frame=frames[0])
            bag = anim_utils.action_get_channelbag_for_slot(
                shape_keys.animation_data.action, shape_keys.animation_data.action_slot)
            curve = bag.fcurves.find(f'key_blocks["{bpy.utils.escape_identifier(block.name)}"].value')
            points = curve.keyframe_points
            points.add(len(frames) - 1)
            points.foreach_set("co", [c for f, v in zip(frames, spec["values"]) for c in (f, v)])
            points.foreach_set("interpolation", [_LINEAR] * len(frames))
            curve.update()
    scene.frame_set(frames[0])


def frame_view(obj):
    """A camera facing the head, the scene's, and a light where the scene has none."""
    import mathutils

    scene = bpy.context.scene
    corners = [obj.matrix_world @ mathutils.Vector(c) for c in obj.bound_box]
    centre = sum(corners, mathutils.Vector()) / 8
    size = max((max(c[i] for c in corners) - min(c[i] for c in corners)) for i in range(3))
    if scene.camera is None or scene.camera.name != "facerig camera":
        camera = bpy.data.objects.new("facerig camera", bpy.data.cameras.new("facerig camera"))
        scene.collection.objects.link(camera)
        camera.location = centre + mathutils.Vector((0.0, -2.2 * size, 0.1 * size))
        camera.rotation_euler = (1.52, 0.0, 0.0)
        scene.camera = camera
    if not any(o.type == "LIGHT" for o in scene.objects):
        light = bpy.data.objects.new("facerig light", bpy.data.lights.new("facerig light", "SUN"))
        light.rotation_euler = (0.9, 0.3, -0.5)
        light.data.energy = 3.0
        scene.collection.objects.link(light)


def _arguments(argv):
    import argparse

    parser = argparse.ArgumentParser(prog=os.path.basename(__file__))
    parser.add_argument("--target", help="the mesh to carry the rig (default: the exported "
                                         "head, else the active object)")
    parser.add_argument("--save", metavar="FILE.blend", help="write the scene to a .blend")
    parser.add_argument("--empty", action="store_true",
                        help="start from an empty scene (not Blender's cube)")
    parser.add_argument("--interpolation", default="Closest", choices=["Closest", "Linear"],
                        help="texture sampling: Closest, texel for texel as facerig's engine "
                             "(default), or Linear, smoother close up")
    return parser.parse_args(argv[argv.index("--") + 1:] if "--" in argv else argv[1:])


def main(argv):
    args = _arguments(argv)
    if args.empty:
        bpy.ops.wm.read_factory_settings(use_empty=True)
    if args.target:
        obj = bpy.data.objects[args.target]
    elif RIG["head"]:
        obj = import_head()
        frame_view(obj)
    else:
        obj = bpy.context.active_object
    if obj is None or obj.type != "MESH":
        raise SystemExit("facerig: select the head mesh (or give --target) to carry the rig")
    apply(obj, args.interpolation)
    keys = input_keys(obj)
    if RIG["take"]:
        key_take(obj, keys)
    for method, reason in RIG["inexpressible"].items():
        print(f"facerig: no node graph for blend method {method}: {reason}")
    if args.save:
        bpy.ops.wm.save_as_mainfile(filepath=os.path.abspath(args.save))
    print(f"facerig: rig {RIG['rig']} ({RIG['method']}) on {obj.name}: "
          f"{len(RIG['layers'])} layers, {len(RIG['drivers'])} drivers")


if __name__ == "__main__":
    main(sys.argv)
