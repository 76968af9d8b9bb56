"""Weight plots (facerig.review.plots): the file types matplotlib's Agg canvas writes are
taken in any case and others refused before any work; a 12 x 7 inch figure at 100 dpi,
every input and weight named in its legend, the first series in tab20's first colour,
the title drawn; nothing written for a refused path."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.errors import InputError
from facerig.io.images import read_image
from facerig.review.plots import check_plot_path, plot_weights
from facerig.rig.weights import WeightTable


def _table(inputs=3, weights=2, frames=30):
    seconds = np.arange(frames) / 30.0
    return WeightTable(np.arange(frames), seconds,
                       {f"input{i}": np.sin(seconds * (i + 1)) for i in range(inputs)},
                       {f"layer{i}": np.cos(seconds * (i + 1)) ** 2 for i in range(weights)})


@pytest.mark.parametrize("name", ["w.png", "w.PNG", "w.svg", "w.pdf", "w.jpg"])
def test_agg_file_types_are_taken(name):
    check_plot_path(name)


@pytest.mark.parametrize("name, words", [("w.xyz", "'xyz' file"), ("weights", "suffix-less"),
                                         ("w.png.txt", "'txt' file")])
def test_other_file_types_are_refused_listing_the_taken(tmp_path, name, words):
    with pytest.raises(InputError, match=words) as error:
        plot_weights(tmp_path / name, _table())
    assert "png" in str(error.value) and "svg" in str(error.value)
    assert list(tmp_path.iterdir()) == []


def test_a_png_of_twelve_by_seven_inches_with_the_first_colour_of_tab20(tmp_path):
    path = plot_weights(tmp_path / "weights.png", _table(), title="a take")
    assert path == tmp_path / "weights.png"
    image = read_image(path)
    assert image.shape[:2] == (700, 1200)
    rgb = np.rint(image[..., :3] * 255).astype(int)
    blue = np.all(np.abs(rgb - (31, 119, 180)) <= 2, axis=-1)  # tab20's first: input0, layer0
    assert blue.sum() > 200
    assert blue[:350].any() and blue[350:].any()  # drawn in both panels


def test_every_series_and_the_title_are_in_the_svg(tmp_path):
    table = _table(inputs=22, weights=3)  # past 20 colours: the 21st on is dashed
    path = plot_weights(tmp_path / "weights.svg", table, title="take seven")
    text = path.read_text()
    for name in [*table.inputs, *table.weights, "take seven", "seconds", "input", "weight"]:
        assert f"<!-- {name} -->" in text, name
    assert "stroke-dasharray" in text
    assert "stroke-dasharray" not in plot_weights(tmp_path / "few.svg", _table()).read_text()
