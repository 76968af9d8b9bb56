"""The file depths every image test round-trips: (suffix, bits asked for, OpenImageIO type
on disk, largest absolute error of a 0..1 value), with their test ids."""

#: Half has 11 significant bits: half an ulp in [0.5, 1) is 2^-12.
HALF_ULP_AT_1 = 2.0**-12
CASES = [
    (".png", 8, "uint8", 0.5 / 255),
    (".png", 16, "uint16", 0.5 / 65535),
    (".tif", 8, "uint8", 0.5 / 255),
    (".tif", 16, "uint16", 0.5 / 65535),
    (".tif", 32, "float", 0.0),
    (".exr", "half", "half", HALF_ULP_AT_1),
    (".exr", 32, "float", 0.0),
    (".tga", 8, "uint8", 0.5 / 255),
]
IDS = [f"{suffix[1:]}-{bits}" for suffix, bits, _, _ in CASES]
