"""Frame ranges to files: a performance baked as one map sequence per channel, on local
worker processes or a Dask cluster, with a manifest that lets a killed bake resume.

May import, of facerig: ``engine`` and everything below it (``errors``, ``maps``, ``io``,
``curves``, ``rig``), and ``workers`` (processes and Dask). The engine, tqdm and Dask are imported inside the functions that
need them, never on ``facerig --help``.
"""

from facerig.batch.bake import BakeSummary, bake, run_plan
from facerig.batch.manifest import read_manifest
from facerig.batch.outputs import CHANNELS, DEFAULT_EXR_COMPRESSION, parse_channels
from facerig.batch.plan import BakePlan, Chunk, plan_bake

__all__ = [
    "bake",
    "plan_bake",
    "run_plan",
    "BakePlan",
    "BakeSummary",
    "Chunk",
    "CHANNELS",
    "DEFAULT_EXR_COMPRESSION",
    "parse_channels",
    "read_manifest",
]
