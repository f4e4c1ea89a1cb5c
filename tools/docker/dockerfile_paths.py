"""What the Dockerfile copies, read from the Dockerfile itself: its stages and their COPY lines.

`make test` uses it to rebuild the image's file trees without a container engine (tests/container):
the build stage's sources are configured with CMake as the image would, and the runtime stage's tree
is served by the station's own app, so a page, a module or an artefact the Dockerfile forgets fails
a test instead of a pool deck. Standard library only.
"""

from __future__ import annotations

import shlex
from dataclasses import dataclass, field
from pathlib import Path


@dataclass
class Copy:
    sources: list[str]
    dest: str
    from_stage: str | None  # None: the build context (the repository)


@dataclass
class Stage:
    name: str | None
    workdir: str = "/"
    copies: list[Copy] = field(default_factory=list)
    runs: list[str] = field(default_factory=list)


def _instructions(text: str) -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) with line continuations joined and comments dropped."""
    out: list[tuple[str, str]] = []
    pending = ""
    for raw in text.splitlines():
        line = raw.strip()
        if not pending and (not line or line.startswith("#")):
            continue
        if line.startswith("#"):  # a comment inside a continued instruction
            continue
        if line.endswith("\\"):
            pending += line[:-1] + " "
            continue
        whole = (pending + line).strip()
        pending = ""
        word, _, rest = whole.partition(" ")
        out.append((word.upper(), rest.strip()))
    return out


def stages(dockerfile: Path) -> list[Stage]:
    found: list[Stage] = []
    for word, rest in _instructions(dockerfile.read_text()):
        if word == "FROM":
            parts = rest.split()
            name = parts[2] if len(parts) >= 3 and parts[1].upper() == "AS" else None
            found.append(Stage(name=name))
        elif not found:
            continue
        elif word == "WORKDIR":
            found[-1].workdir = rest
        elif word == "RUN":
            found[-1].runs.append(rest)
        elif word == "COPY":
            args = shlex.split(rest)
            flags = [a for a in args if a.startswith("--")]
            paths = [a for a in args if not a.startswith("--")]
            src = next((f.split("=", 1)[1] for f in flags if f.startswith("--from=")), None)
            found[-1].copies.append(Copy(sources=paths[:-1], dest=paths[-1], from_stage=src))
    return found


def in_workdir(stage: Stage, dest: str) -> str:
    """A COPY destination as a path under the stage's WORKDIR ('' is the WORKDIR itself)."""
    path = dest if dest.startswith("/") else f"{stage.workdir.rstrip('/')}/{dest}"
    root = stage.workdir.rstrip("/") + "/"
    if not (path + "/").startswith(root):
        raise ValueError(f"COPY destination {dest} lies outside WORKDIR {stage.workdir}")
    return path[len(root) :].strip("/")
