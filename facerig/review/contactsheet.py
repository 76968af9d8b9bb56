"""Contact sheets: titled cards of image tiles laid out on a grid."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import OpenImageIO as oiio

__all__ = ["Card", "resize", "contact_sheet", "labelled"]

_BACKGROUND = 0.12
_TEXT = (0.92, 0.92, 0.92)


@dataclass(frozen=True)
class Card:
    """A title above a row of tiles (each HxW or HxWx3, 0..1, any size), notes below."""

    title: str
    tiles: Sequence[np.ndarray]
    notes: Sequence[str] = ()


def _rgb(image: np.ndarray) -> np.ndarray:
    image = np.asarray(image, dtype=np.float32)
    if image.ndim == 2:
        image = image[..., None]
    return np.repeat(image, 3, axis=2) if image.shape[2] == 1 else image[..., :3]


def resize(image: np.ndarray, size: int) -> np.ndarray:
    """Resample an image to ``size`` x ``size`` with OpenImageIO's filtered resize.

    The filter's ringing is clipped to the source's range, so 0..1 tiles stay in 0..1.
    """
    image = _rgb(image)
    if image.shape[:2] == (size, size):
        return image
    source = oiio.ImageBuf(np.ascontiguousarray(image))
    target = oiio.ImageBufAlgo.resize(source, roi=oiio.ROI(0, size, 0, size, 0, 1, 0, 3))
    pixels = np.asarray(target.get_pixels(oiio.FLOAT), dtype=np.float32).reshape(size, size, 3)
    return np.clip(pixels, image.min(), image.max())


def _draw_titles(canvas: np.ndarray, titles: Sequence[tuple[int, int, str, int]]) -> None:
    """Render each ``(x, y, text, size)`` onto ``canvas``: one copy into OpenImageIO and back."""
    buffer = oiio.ImageBuf(canvas)
    for x, y, text, size in titles:
        oiio.ImageBufAlgo.render_text(buffer, x, y, text, size, "DroidSans", list(_TEXT))
    canvas[...] = buffer.get_pixels(oiio.FLOAT).reshape(canvas.shape)


def labelled(image: np.ndarray, text: str, *, font: int = 15) -> np.ndarray:
    """A copy of ``image`` (HxWx3 0..1) with ``text`` on a dark band along its top."""
    out = _rgb(image).copy()
    band = min(out.shape[0], font + 8)
    out[:band] = out[:band] * 0.35 + _BACKGROUND * 0.65
    _draw_titles(out, [(6, font + 1, text, font)])
    return out


def contact_sheet(
    cards: Sequence[Card], *, columns: int = 2, tile: int = 160, gap: int = 8, font: int = 15
) -> np.ndarray:
    """Lay ``cards`` out ``columns`` to a row; every card has as many tile slots as the widest."""
    slots = max(len(card.tiles) for card in cards)
    title = font + 10
    note = font - 3
    notes = max(len(card.notes) for card in cards)
    card_w = slots * tile + (slots - 1) * gap
    card_h = title + tile + notes * (note + 4)
    rows = -(-len(cards) // columns)
    width = columns * card_w + (columns + 1) * gap * 2
    height = rows * card_h + (rows + 1) * gap * 2
    canvas = np.full((height, width, 3), _BACKGROUND, dtype=np.float32)
    titles = []
    for index, card in enumerate(cards):
        row, col = divmod(index, columns)
        x0 = gap * 2 + col * (card_w + gap * 2)
        y0 = gap * 2 + row * (card_h + gap * 2)
        titles.append((x0, y0 + font, card.title, font))
        for slot, image in enumerate(card.tiles):
            x = x0 + slot * (tile + gap)
            canvas[y0 + title : y0 + title + tile, x : x + tile] = resize(image, tile)
        titles += [(x0, y0 + title + tile + (line + 1) * (note + 4), text, note)
                   for line, text in enumerate(card.notes)]
    _draw_titles(canvas, titles)  # each title lies above its card's tiles, notes below
    return canvas
