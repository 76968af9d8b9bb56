"""Channel specs: ``FILE:CHANNEL`` split at the last colon, Windows drive letters kept."""

from __future__ import annotations

import pytest

from facerig.maps.channels import parse_mask_spec


@pytest.mark.parametrize("spec, expected", [
    ("m.png", ("m.png", None)), ("m.png:G", ("m.png", "G")), ("m.png:a", ("m.png", "a")),
    ("m.png:2", ("m.png", "2")), ("C:/maps/m.png", ("C:/maps/m.png", None)),
    ("C:/maps/m.png:B", ("C:/maps/m.png", "B")),
])
def test_parse_mask_spec(spec, expected):
    assert parse_mask_spec(spec) == expected
