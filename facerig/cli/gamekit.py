"""Verbs for game engines: ``prepare`` and ``presets``."""

from __future__ import annotations

import argparse

__all__ = ["register"]


def _prepare(args: argparse.Namespace) -> None:
    from facerig.gamekit.prepare import plan_prepare, run_prepare

    plan = plan_prepare(args.config)
    s = plan.settings
    print(f"{args.config}: rig {plan.rig.name} ({plan.rig.method}), preset {s.preset}, "
          f"{plan.size}x{plan.size}, {s.convention.upper()} normals")
    for group, layers in plan.layout.groups.items():
        print(f"  group {group}: {', '.join(layers)}")
    if args.check:
        print(f"  OK: would write {len(plan.files)} file(s) to {plan.config.output}:")
        for name in plan.files:
            print(f"    {name}")
        return
    written = run_prepare(plan, progress=None if args.quiet else
                          (lambda path: print(f"  wrote {path}")))
    print(f"  {len(written)} file(s) in {plan.config.output}")


def _presets(args: argparse.Namespace) -> None:
    from facerig.gamekit.presets import SETTINGS, preset_names, settings

    for name in preset_names():
        print(f"{name:10s} {settings(name).description}")
    if args.settings:
        print("\nsettings (a preset's, or a prepare config's over them):")
        for setting in SETTINGS.values():
            print(f"  {setting.name:16s} {setting.help}; {setting.expected}"
                  + ("" if setting.name == "names" else f" (default {setting.shown})"))


def register(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "prepare", help="engine-ready wrinkle maps, packed masks, curves and shaders",
        description="Read CONFIG (rig, preset, exports) and write the engine's assets: baked "
                    "wrinkle maps and group layer maps, packed masks with a manifest, pose "
                    "maps, the take's weights as curve tables, DDS and shader snippets. "
                    "Every problem is reported before anything is written; the files are "
                    "moved into place only when all are complete. CONFIG holds rig, preset, "
                    "output, take, poses and any setting ('facerig presets --settings' lists "
                    "them).",
    )
    p.add_argument("config", metavar="CONFIG")
    p.add_argument("--check", action="store_true",
                   help="report what would be written and every problem; write nothing")
    p.add_argument("--quiet", action="store_true", help="print no progress")
    p.set_defaults(func=_prepare)

    p = subparsers.add_parser("presets", help="the target presets prepare knows",
                              description="List the presets (facerig/gamekit/presets/*.yaml).")
    p.add_argument("--settings", action="store_true",
                   help="also list every setting: what it does, what it must be, its default")
    p.set_defaults(func=_presets)
