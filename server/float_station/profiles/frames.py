"""CONFIG_GET's frames checked for the shape ESPA writes them in (firmware instant_json.cpp), before
the station orders, hashes, shows or stores them: a corrupted frame or a hostile ESPB is a clear error
(NoReply), never a crash or a stored oddity."""

from __future__ import annotations

import json
import math
import re
from typing import Any

from ..errors import NoReply
from .schema import ProfileField

HASH_RE = re.compile(r"[0-9a-f]{8}")  # ESPA's %08lx, as in STATUS's `` | CFG <hash>``
MAX_SOURCE = 96  # characters of the end packet's source (ESPA writes %.96s)


def check_frames(parts: list[dict[str, Any]], end: dict[str, Any]) -> None:
    """The frames' own fields as ESPA writes them (instant_json.cpp), or NoReply: a part number that is
    no integer cannot be ordered; a hash, source or experiment of another shape would be stored."""
    for p in parts:
        part = p.get("part", 0)
        if isinstance(part, bool) or not isinstance(part, int):
            raise NoReply(f"CONFIG_GET's answer is not a profile: part {json.dumps(part)[:40]} is no integer")
    h, source, experiment = end.get("hash"), end.get("source", ""), end.get("experiment", False)
    if not isinstance(h, str) or not HASH_RE.fullmatch(h):
        raise NoReply(f"CONFIG_GET's end packet: hash {json.dumps(h)[:40]} is not 8 hex digits")
    if not isinstance(source, str) or len(source) > MAX_SOURCE:
        raise NoReply(f"CONFIG_GET's end packet: source must be text of at most {MAX_SOURCE} characters")
    if not isinstance(experiment, bool):
        raise NoReply(
            f"CONFIG_GET's end packet: experiment {json.dumps(experiment)[:40]} is not true or false"
        )


def fits_type(f: ProfileField, v: Any) -> bool:
    """Whether a value the float sent has its field's type (its range is another matter: what the
    float holds is shown even when this station would not set it)."""
    if f.type == "text":
        return isinstance(v, str)
    return isinstance(v, int) and not isinstance(v, bool) or isinstance(v, float) and math.isfinite(v)
