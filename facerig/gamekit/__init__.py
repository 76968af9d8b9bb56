"""Config-driven game-engine exports: presets as data, baked wrinkle maps and group layer
maps, masks packed four to an RGBA texture with a manifest, mips and block-compressed DDS,
take weights as engine curves, and run-time shader snippets of the same blend.

May import, of facerig: ``errors``, ``maps``, ``io``, ``curves``, ``rig``, ``engine``, and
``gl`` (the headless GL context its GLSL runner shares with review). etcpak is imported
only when a DDS is written.
"""

from facerig.gamekit.presets import Settings, preset_names, settings
from facerig.gamekit.prepare import Plan, plan_prepare, run_prepare

__all__ = ["Plan", "Settings", "plan_prepare", "preset_names", "run_prepare", "settings"]
