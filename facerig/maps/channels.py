"""Channel names and mask specs: ``R``, ``G``, ``B``, ``A`` or an index, and ``FILE:CHANNEL``.

Text only: a rig, the CLI and the mask reader all name channels through these.
"""

from __future__ import annotations

from facerig.errors import InputError

__all__ = ["CHANNEL_NAMES", "channel_value", "channel_index", "channel_list", "parse_mask_spec"]

CHANNEL_NAMES = ("R", "G", "B", "A")


def channel_value(text: str | int | None) -> str | int | None:
    """A channel as written (``r``, ``B``, ``2``) in its normal form (``R``, ``B``, ``2``);
    None when it is neither a channel name nor an index."""
    if isinstance(text, int) and not isinstance(text, bool):
        return text if text >= 0 else None
    if not isinstance(text, str):
        return None
    if text.upper() in CHANNEL_NAMES:
        return text.upper()
    return int(text) if text.isdigit() else None


def channel_list(count: int) -> str:
    """The channels an image of ``count`` channels has, as a message shows them."""
    return ", ".join(CHANNEL_NAMES[:count]) if count <= 4 else f"0..{count - 1}"


def channel_index(channel: str | int | None, count: int, source: str) -> int:
    """The index of ``channel`` (None: the first) in an image of ``count`` channels.

    ``source`` names the file in the error for a channel that is malformed or absent.
    """
    if channel is None:
        return 0
    value = channel_value(channel)
    if value is None:
        raise InputError(f"{source}: mask channel {channel!r} is not one of R, G, B, A or an index")
    index = CHANNEL_NAMES.index(value) if isinstance(value, str) else value
    if not index < count:
        raise InputError(f"{source}: mask channel {channel!r} does not exist; "
                         f"it has {channel_list(count)}")
    return index


def parse_mask_spec(spec: str) -> tuple[str, str | None]:
    """Split ``FILE`` or ``FILE:CHANNEL`` (channel R, G, B, A or an index)."""
    head, sep, tail = spec.rpartition(":")
    if sep and head and channel_value(tail) is not None:
        return head, tail
    return spec, None
