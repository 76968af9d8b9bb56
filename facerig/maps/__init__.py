"""Pure array maths of texture maps: the normal codec and layer weighting, the blend
methods and the stack fold, channel names and mask specs, colour transfer.

No file I/O and no processes. May import, of facerig: ``errors`` only.
"""
