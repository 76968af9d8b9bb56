"""Compile a generated shader with Slang, the compiler the ``slangpy`` wheel ships: on the
CPU, with no GPU, graphics driver or display.

The wheel holds Slang's compiler as a shared library (``libslang-compiler``); it is driven
here through Slang's C API with :mod:`ctypes`, with the arguments ``slangc`` takes on a
command line, and slangpy itself is not imported (its import starts a device layer this
needs none of). HLSL or GLSL source goes in, and out comes SPIR-V from Slang's own code
generator, checked by spirv-val (Slang runs it under ``SLANG_RUN_SPIRV_VALIDATION=1``,
which :func:`compile_shader` sets), or the text Slang writes for another target (``hlsl``,
``glsl``). DXIL and DXBC, the bytecode Direct3D loads, Slang writes through Microsoft's dxc
and fxc, which the wheel does not hold: asked for, they fail naming them.

:func:`pixel_shader` wraps a snippet of :mod:`facerig.gamekit.shader`, a library of
functions, in a pixel shader that writes both of its results.
"""

from __future__ import annotations

import ctypes
import functools
import importlib.util
import os
from pathlib import Path

from facerig.errors import InputError, MissingBackend

__all__ = ["STAGES", "LANGUAGES", "SPIRV_MAGIC", "compile_shader", "pixel_shader"]

#: Shader stages by name, as Slang numbers them (``SlangStage``).
STAGES = {"vertex": 1, "fragment": 5}
#: Source languages by name, as Slang numbers them (``SlangSourceLanguage``).
LANGUAGES = {"hlsl": 2, "glsl": 3}
#: The first word of a SPIR-V module.
SPIRV_MAGIC = 0x07230203

# The compiler library, by platform: Linux, macOS, Windows.
_LIBRARIES = ("libslang-compiler.so*", "libslang-compiler*.dylib", "slang-compiler.dll")

_HLSL_ENTRY = """
struct FacerigTargets {{
    float4 normal : SV_Target0;{albedo_field}
}};

FacerigTargets main(float4 position : SV_Position, float2 uv : TEXCOORD0) {{
    FacerigTargets targets;
    targets.normal = float4(facerig_wrinkle_normal(uv) * 0.5 + 0.5, 1.0);{albedo}
    return targets;
}}
"""

_GLSL_ENTRY = """
in vec2 facerig_uv;
layout(location = 0) out vec4 facerig_normal_out;{albedo_field}

void main() {{
    facerig_normal_out = vec4(facerig_wrinkle_normal(facerig_uv) * 0.5 + 0.5, 1.0);{albedo}
}}
"""


class _GlobalSessionDesc(ctypes.Structure):
    """``SlangGlobalSessionDesc`` of slang.h."""

    _fields_ = [("structureSize", ctypes.c_uint32), ("apiVersion", ctypes.c_uint32),
                ("minLanguageVersion", ctypes.c_uint32), ("enableGLSL", ctypes.c_bool),
                ("reserved", ctypes.c_uint32 * 16)]


def _library_path() -> Path:
    try:
        spec = importlib.util.find_spec("slangpy")
    except (ImportError, ValueError):  # a broken install, or None in sys.modules for it
        spec = None
    if spec is None or not spec.submodule_search_locations:
        raise MissingBackend("compiling shaders", "slangpy", "not installed")
    folder = Path(next(iter(spec.submodule_search_locations)))
    for pattern in _LIBRARIES:
        found = sorted(folder.glob(pattern))
        if found:
            return found[0]
    raise MissingBackend("compiling shaders", "slangpy",
                         f"{folder} holds no Slang compiler library ({', '.join(_LIBRARIES)})")


@functools.cache
def _compiler() -> tuple[ctypes.CDLL, int]:
    """The compiler library with the C API's signatures, and one global session (GLSL on)."""
    path = _library_path()
    try:
        lib = ctypes.CDLL(str(path))
    except OSError as exc:
        raise MissingBackend("compiling shaders", "slangpy", exc) from exc
    pointer, text, size = ctypes.c_void_p, ctypes.c_char_p, ctypes.c_size_t
    for name, result, arguments in (
            ("slang_createGlobalSession2", ctypes.c_int32,
             [ctypes.POINTER(_GlobalSessionDesc), ctypes.POINTER(pointer)]),
            ("spCreateCompileRequest", pointer, [pointer]),
            ("spProcessCommandLineArguments", ctypes.c_int32,
             [pointer, ctypes.POINTER(text), ctypes.c_int]),
            ("spAddTranslationUnit", ctypes.c_int, [pointer, ctypes.c_int, text]),
            ("spAddTranslationUnitSourceString", None, [pointer, ctypes.c_int, text, text]),
            ("spAddEntryPoint", ctypes.c_int, [pointer, ctypes.c_int, text, ctypes.c_int]),
            ("spCompile", ctypes.c_int32, [pointer]),
            ("spGetDiagnosticOutput", text, [pointer]),
            ("spGetEntryPointCode", pointer, [pointer, ctypes.c_int, ctypes.POINTER(size)]),
            ("spGetCompileRequestCode", pointer, [pointer, ctypes.POINTER(size)]),
            ("spDestroyCompileRequest", None, [pointer])):
        function = getattr(lib, name)
        function.restype, function.argtypes = result, arguments
    # the language version slang_createGlobalSession gives; GLSL on, so GLSL source reads
    desc = _GlobalSessionDesc(ctypes.sizeof(_GlobalSessionDesc), 0, 2025, True)
    session = pointer()
    code = lib.slang_createGlobalSession2(ctypes.byref(desc), ctypes.byref(session))
    if code < 0 or not session.value:
        raise MissingBackend("compiling shaders", "slangpy",
                             f"Slang's global session did not start (result {code & 0xFFFFFFFF:#x})")
    return lib, session.value


def compile_shader(source: str, stage: str, *, language: str = "hlsl", target: str = "spirv",
                   entry: str = "main", name: str | None = None, strict: bool = True) -> bytes:
    """``source``'s entry point ``entry`` for ``stage`` (vertex, fragment) compiled by Slang
    from ``language`` (hlsl, glsl) to ``target`` (spirv; or hlsl, glsl text): the code.

    A shader that does not compile, or under ``strict`` warns, raises :class:`InputError`
    with Slang's diagnostics, which place each problem at ``name`` (by default
    ``facerig.<language>``), line and column. No Slang compiler: :class:`MissingBackend`.
    """
    if stage not in STAGES:
        raise InputError(f"unknown shader stage {stage!r}; stages: {', '.join(STAGES)}")
    if language not in LANGUAGES:
        raise InputError(f"unknown shader language {language!r}; languages: "
                         f"{', '.join(LANGUAGES)}")
    lib, session = _compiler()
    os.environ["SLANG_RUN_SPIRV_VALIDATION"] = "1"  # spirv-val on what Slang emits
    name = name or f"facerig.{language}"
    request = lib.spCreateCompileRequest(session)
    try:
        arguments = ["-target", target] + (["-warnings-as-errors", "all"] if strict else [])
        argv = (ctypes.c_char_p * len(arguments))(*(a.encode() for a in arguments))
        if lib.spProcessCommandLineArguments(request, argv, len(arguments)) < 0:
            raise InputError(f"Slang refused the arguments {' '.join(arguments)}: "
                             f"{(lib.spGetDiagnosticOutput(request) or b'').decode().strip()}")
        unit = lib.spAddTranslationUnit(request, LANGUAGES[language], name.encode())
        if unit < 0:
            raise InputError(f"{name}: Slang took no {language} source (result {unit})")
        lib.spAddTranslationUnitSourceString(request, unit, name.encode(), source.encode())
        lib.spAddEntryPoint(request, unit, entry.encode(), STAGES[stage])
        failed = lib.spCompile(request) < 0
        diagnostics = (lib.spGetDiagnosticOutput(request) or b"").decode().strip()
        if failed or (strict and diagnostics):
            raise InputError(f"{name}: Slang did not compile the {language} {stage} shader "
                             f"to {target}:\n{diagnostics}")
        size = ctypes.c_size_t()
        # the entry point's code where Slang keeps it so, else the request's (SPIR-V)
        data = lib.spGetEntryPointCode(request, 0, ctypes.byref(size))
        if not data or not size.value:
            data = lib.spGetCompileRequestCode(request, ctypes.byref(size))
        if not data or not size.value:
            raise InputError(f"{name}: Slang compiled the {language} {stage} shader to "
                             f"{target} but gave no code")
        return ctypes.string_at(data, size.value)
    finally:
        lib.spDestroyCompileRequest(request)


def pixel_shader(snippet: str, language: str, albedo: bool) -> str:
    """A snippet of :func:`facerig.gamekit.shader.shader_source` (hlsl, glsl) as a whole
    pixel shader ``main``: the wrinkled normal, encoded 0..1, to the first target, and
    with ``albedo`` the wrinkled albedo to the second."""
    if language == "hlsl":
        return snippet + _HLSL_ENTRY.format(
            albedo_field="\n    float4 albedo : SV_Target1;" if albedo else "",
            albedo="\n    targets.albedo = float4(facerig_wrinkle_albedo(uv), 1.0);"
            if albedo else "")
    if language == "glsl":
        return "#version 330 core\n" + snippet + _GLSL_ENTRY.format(
            albedo_field="\nlayout(location = 1) out vec4 facerig_albedo_out;" if albedo else "",
            albedo="\n    facerig_albedo_out = vec4(facerig_wrinkle_albedo(facerig_uv), 1.0);"
            if albedo else "")
    raise InputError(f"no pixel shader for language {language!r}; languages: hlsl, glsl")
