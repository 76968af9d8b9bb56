"""The run-time shader snippets as text: each language names every layer's weight and
every packed mask texture in its own idiom. The GLSL run against the engine's frame:
test_glrun.py."""

from __future__ import annotations


def test_shader_snippets_name_every_weight_and_texture(prepared):
    _, out = prepared
    for suffix in (".glsl", ".hlsl", ".gdshader"):
        text = (out / f"tiny_wrinkles{suffix}").read_text()
        for layer in ("brow_L", "brow_R", "cheek_L", "cheek_R"):
            assert f"facerig_w_{layer}" in text
        assert "facerig_masks_masks1" in text
    hlsl = (out / "tiny_wrinkles.hlsl").read_text()
    assert "float3" in hlsl and "vec" not in hlsl and "texture(" not in hlsl
    assert "NORMAL_MAP" in (out / "tiny_wrinkles.gdshader").read_text()
