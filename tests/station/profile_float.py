"""A scripted float that keeps a profile, on top of FakeEspb: CONFIG_GET answers its fields in parts
and the end packet with the hash; the setters change it (float32, like ESPA); STATUS carries
`` | CFG <hash>``. The hash is the station's own implementation: what this stand-in proves is the
station's side; float-sim's real firmware is flown in tests/integration/test_float_profile_sim.py."""

from __future__ import annotations

import json

from fake_espb import Behaviour, FakeEspb

from float_station import contract_gen
from float_station.float_profile import f32 as float32
from float_station.float_profile import profile_hash as config_hash
from float_station.profiles.document import defaults
from float_station.profiles.schema import BY_NAME, FIELDS

# FakeEspb's float, when no test keeps a profile for it, is a team's: its company number is no
# placeholder (GO refuses EX01). ProfileFloat starts from the factory defaults, EX01 included.
TEAM_COMPANY = "EX42"


def team_values() -> dict[str, object]:
    return {**defaults().values, "company": TEAM_COMPANY}


PROFILE_SET_PARAMS = [f.set_by.split(".", 1)[1] for f in FIELDS if f.set_by.startswith("PROFILE_SET.")]


class ProfileFloat:
    def __init__(self, espb: FakeEspb) -> None:
        self.espb = espb
        self.values = dict(defaults().values)  # a float as it leaves the factory (EX01)
        self.sets: list[str] = []  # the setter lines received, in order
        self.refuse: dict[str, str] = {}  # command name -> its ERR refused line
        self._orig_on_line = espb._on_line
        espb._on_line = self._on_line  # type: ignore[method-assign]
        self._orig_status = espb.status_line
        espb.status_line = self.status_line  # type: ignore[method-assign]

    @property
    def hash(self) -> str:
        return config_hash(self.values)

    def status_line(self) -> str:
        suffix = contract_gen.STATUS["cfg_suffix"]
        return f"{self._orig_status()}{suffix}{self.hash}"

    def _on_line(self, line: str) -> None:
        name, *args = line.split(" ")
        if name in self.refuse:
            self.espb.next_behaviours.setdefault(name, []).append(Behaviour(ack=self.refuse[name], idle=None))
        elif name == "CONFIG_GET":
            self.espb.next_behaviours.setdefault(name, []).append(Behaviour(lines=self.config_lines()))
        elif name in (
            "COMPANY_SET",
            "SURFACE_OFFSET",
            "CONTROLLER_SET",
            "CASCADE_SET",
            "CONFIG_SET",
            "PROFILE_SET",
        ):
            self.sets.append(line)
            self._set(name, args)
        elif name == "CONFIG_RESET":
            self.values = dict(defaults().values)
        self._orig_on_line(line)

    def _set(self, name: str, args: list[str]) -> None:
        if name == "COMPANY_SET":
            self.values["company"] = args[0]
        elif name == "SURFACE_OFFSET":
            self.values["surface_offset_m"] = float32(float(args[0]))
        elif name == "CONTROLLER_SET":
            self.values["controller"] = args[0]
        elif name in ("CASCADE_SET", "CONFIG_SET"):
            self.values[args[0]] = float32(float(args[1]))
        else:
            for key, text in zip(PROFILE_SET_PARAMS, args, strict=True):
                f = BY_NAME[key]
                self.values[key] = int(text) if f.type == "i32" else float32(float(text))

    def config_lines(self) -> list[str]:
        return config_lines(self.values)


def config_lines(values: dict[str, object] | None = None) -> list[str]:
    """CONFIG_GET's answer like ESPA's: parts of a few fields each, f32 as %.9g, then the end packet."""
    values = values if values is not None else team_values()
    items = []
    for f in FIELDS:
        v = values[f.name]
        text = json.dumps(v) if f.type == "text" else (f"{v:.9g}" if f.type == "f32" else str(v))
        items.append(f"{json.dumps(f.name)}:{text}")
    lines = []
    for part, i in enumerate(range(0, len(items), 6)):
        lines.append(f'{{"type":"float_profile","part":{part},"fields":{{{",".join(items[i : i + 6])}}}}}')
    end = {"type": "float_profile_end", "version": 1, "fields": len(items), "source": "stored"}
    lines.append(json.dumps({**end, "hash": config_hash(values)}))
    return lines
