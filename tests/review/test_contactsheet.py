"""Contact sheets (facerig.review.contactsheet): the canvas's size from the cards, tiles
and gaps by hand; each tile at its slot, untouched by the titles and notes; the titles
drawn on the background; resize keeping an image of the size, filling grey into RGB and
clipping the filter's ringing to the source's range; labelled darkening only its band."""

from __future__ import annotations

import numpy as np
import pytest

from facerig.review.contactsheet import Card, contact_sheet, labelled, resize

BACKGROUND = np.float32(0.12)


def _tile(value, size=40):
    rng = np.random.default_rng(int(value * 100))
    return np.full((size, size, 3), value, np.float32) + rng.uniform(0, 0.01, (size, size, 3)
                                                                        ).astype(np.float32)


def test_the_canvas_size_by_hand():
    cards = [Card("a", [_tile(0.5)] * 2, ["n"]), Card("b", [_tile(0.6)]), Card("c", [])]
    sheet = contact_sheet(cards, columns=2, tile=40, gap=8, font=15)
    # card: 2 slots of 40 + one gap = 88 wide; title 25 + tile 40 + one note of 12 + 4 = 81
    # tall; two columns and two rows, with 16-texel margins between and around
    assert sheet.shape == (2 * 81 + 3 * 16, 2 * 88 + 3 * 16, 3)
    assert sheet.dtype == np.float32


def test_each_tile_lies_at_its_slot_and_the_rest_is_background_or_text():
    tiles = {(0, 0): _tile(0.3), (0, 1): _tile(0.5), (1, 0): _tile(0.7), (2, 1): _tile(0.9)}
    cards = [Card("first", [tiles[0, 0], tiles[0, 1]], ["a note"]),
             Card("second", [tiles[1, 0]]),
             Card("third", [np.zeros((40, 40), np.float32), tiles[2, 1]])]
    sheet = contact_sheet(cards, columns=2, tile=40, gap=8, font=15)
    card_w, card_h = 88, 81
    covered = np.zeros(sheet.shape[:2], bool)
    for index, card in enumerate(cards):
        row, col = divmod(index, 2)
        x0, y0 = 16 + col * (card_w + 16), 16 + row * (card_h + 16)
        for slot, image in enumerate(card.tiles):
            x, y = x0 + slot * 48, y0 + 25
            np.testing.assert_array_equal(sheet[y:y + 40, x:x + 40], resize(image, 40))
            covered[y:y + 40, x:x + 40] = True
    # the card slot that has no tile (the second card's) and the margins: background,
    # except where a title or note is drawn in the text colour over it
    rest = sheet[~covered]
    assert (rest >= BACKGROUND - 1e-6).all() and (rest <= 0.92 + 1e-6).all()
    assert np.isclose(rest, BACKGROUND).mean() > 0.9
    first_title = sheet[16:16 + 20, 16:16 + 88]
    assert (first_title > 0.5).any()  # text was drawn above the first card's tiles
    empty_slot = sheet[16 + 25:16 + 65, 16 + 88 + 16 + 48:16 + 88 + 16 + 88]
    np.testing.assert_array_equal(empty_slot, BACKGROUND)


def test_resize_keeps_an_image_of_the_size_and_makes_grey_rgb():
    grey = np.random.default_rng(0).random((16, 16)).astype(np.float32)
    out = resize(grey, 16)
    assert out.shape == (16, 16, 3)
    for c in range(3):
        np.testing.assert_array_equal(out[..., c], grey)
    rgba = np.random.default_rng(1).random((16, 16, 4)).astype(np.float32)
    np.testing.assert_array_equal(resize(rgba, 16), rgba[..., :3])


@pytest.mark.parametrize("source, size", [(32, 8), (8, 32), (17, 40)])
def test_resize_stays_within_the_source_range(source, size):
    # a hard checkerboard rings under a filtered resize; the ringing is clipped away
    checker = (np.indices((source, source)).sum(axis=0) % 2).astype(np.float32) * 0.5 + 0.25
    out = resize(checker, size)
    assert out.shape == (size, size, 3)
    assert out.min() >= 0.25 and out.max() <= 0.75
    # a flat image stays flat, at its value
    np.testing.assert_allclose(resize(np.full((source, source), 0.4, np.float32), size), 0.4,
                               atol=1e-6)


def test_labelled_darkens_only_its_band_and_draws_the_text_there():
    image = np.full((60, 80, 3), 0.6, np.float32)
    out = labelled(image, "frame 12", font=15)
    np.testing.assert_array_equal(image, np.float32(0.6))  # a copy: the image itself is untouched
    np.testing.assert_array_equal(out[23:], image[23:])
    band = out[:23]
    dark = np.float32(0.6) * np.float32(0.35) + np.float32(BACKGROUND * 0.65)
    assert np.isclose(band, dark, atol=1e-6).mean() > 0.6
    assert band.max() > 0.8  # the text, brighter than the band
    # a band taller than the image is the whole image
    assert labelled(np.full((10, 30), 0.6, np.float32), "x").max() <= 0.92 + 1e-6
