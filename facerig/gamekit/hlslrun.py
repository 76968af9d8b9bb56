"""Run a generated HLSL snippet on the CPU, with slangpy's CPU device, and read back its
output: the HLSL's counterpart of :mod:`facerig.gamekit.glrun`, with no GPU.

Slang compiles the snippet, with a compute kernel that calls its entry point with ``uv`` at
each texel centre, to C++, which the machine's C++ compiler (gcc or clang, found on the
PATH) builds and slangpy runs. The CPU device cannot upload texture data, so the snippet's
``Texture2D`` declarations are the one line of it changed: each is declared a
``FacerigTexture``, a struct holding the texels in a buffer whose ``Sample`` reads the
nearest texel (as :mod:`facerig.gamekit.glrun` samples). Every function of the snippet runs
as written, so every pixel read back is the snippet evaluated at one texel.
"""

from __future__ import annotations

import functools
import hashlib
import re
from collections.abc import Mapping, Sequence

import numpy as np

from facerig.errors import FacerigError, InputError, MissingBackend, require
from facerig.gamekit.glrun import rgba

__all__ = ["run_hlsl"]

_TEXTURE = """\
// What Texture2D is to the snippet, from a buffer: the nearest texel to uv, row 0 first.
struct FacerigTexture {
    StructuredBuffer<float4> texels;
    uint2 size;
    float4 Sample(SamplerState sampler, float2 uv) {
        uint2 at = min(uint2(uv * float2(size)), size - 1);
        return texels[at.y * size.x + at.x];
    }
};
"""

_KERNEL = """
RWStructuredBuffer<float4> facerig_result;
uniform uint2 facerig_size;

[shader("compute")]
[numthreads(8, 8, 1)]
void facerig_kernel(uint3 id : SV_DispatchThreadID) {{
    if (any(id.xy >= facerig_size)) return;
    float2 uv = (float2(id.xy) + 0.5) / float2(facerig_size);
    uint texel = (id.y * facerig_size.x + id.x) * {count};
{calls}}}
"""
_CALL = "    facerig_result[texel + {k}] = float4({entry}(uv), 1.0);\n"

_DECLARATION = re.compile(r"^Texture2D (\w+);$", re.MULTILINE)


@functools.cache
def _device():
    spy = require("slangpy", "running HLSL on the CPU")
    spy.Logger.get().level = spy.LogLevel.error  # not its notes on the CPU's shader model
    try:
        # unoptimised: each kernel runs once, and the C++ builds in half the time or less
        return spy, spy.Device(type=spy.DeviceType.cpu, enable_hot_reload=False,
                               compiler_options={"optimization":
                                                 spy.SlangOptimizationLevel.none})
    except RuntimeError as exc:
        raise MissingBackend("running HLSL on the CPU", "slangpy",
                             f"its CPU device did not start: {exc}") from exc


def run_hlsl(snippet: str, entries: Sequence[str], textures: Mapping[str, np.ndarray],
             uniforms: Mapping[str, float]) -> list[np.ndarray]:
    """Each of ``entries`` (functions of uv returning float3) of ``snippet`` at every
    texel: HxWx3 float32 each, in order, from one build of the snippet (a C++ compile).

    ``textures`` maps the snippet's ``Texture2D`` names to HxWxC arrays (values as sampled,
    row 0 first), all of one size, and must hold every one it declares; ``uniforms`` maps
    float uniforms to values.
    """
    shapes = {array.shape[:2] for array in textures.values()}
    if len(shapes) != 1:
        raise InputError(f"textures differ in size: {sorted(shapes)}")
    height, width = shapes.pop()
    declared = _DECLARATION.findall(snippet)
    missing = sorted(set(declared) - set(textures))
    if missing:
        raise InputError(f"the snippet samples {', '.join(missing)}, which textures lacks")
    spy, device = _device()
    source = _TEXTURE + _DECLARATION.sub(r"FacerigTexture \1;", snippet) \
        + _KERNEL.format(count=len(entries), calls="".join(
            _CALL.format(k=k, entry=entry) for k, entry in enumerate(entries)))
    name = "facerig_hlslrun_" + hashlib.sha1(source.encode()).hexdigest()[:16]  # one a source
    try:
        module = device.load_module_from_source(name, source)
    except spy.SlangCompileError as exc:
        raise InputError(f"Slang did not compile the HLSL snippet: {exc}") from exc
    try:
        kernel = device.create_compute_kernel(
            device.link_program([module], [module.entry_point("facerig_kernel")]))
    except RuntimeError as exc:
        raise FacerigError(f"Slang did not build the HLSL snippet for the CPU "
                           f"(it needs gcc or clang on the PATH): {exc}") from exc
    size = spy.uint2(width, height)
    bound: dict[str, object] = {name: float(value) for name, value in uniforms.items()}
    for name in declared:
        texels = device.create_buffer(element_count=height * width, struct_size=16,
                                      usage=spy.BufferUsage.shader_resource,
                                      data=rgba(textures[name]).reshape(-1, 4))
        bound[name] = {"texels": texels, "size": size}
    result = device.create_buffer(element_count=height * width * len(entries),
                                  struct_size=16, usage=spy.BufferUsage.unordered_access)
    kernel.dispatch(thread_count=[width, height, 1],
                    vars={**bound, "facerig_result": result, "facerig_size": size})
    out = result.to_numpy().view(np.float32).reshape(height, width, len(entries), 4)
    return [out[:, :, k, :3].copy() for k in range(len(entries))]
