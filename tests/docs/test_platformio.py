"""platformio.ini pulls only what the boards use, at pinned versions, and keeps ESPB's protocol
line free of the core's log. (PlatformIO cannot run here; this reads the file as PlatformIO does.)"""

from __future__ import annotations

import configparser
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# What Adafruit INA219 1.2.3 declares in library.properties (depends=...): BusIO is what it uses.
INA219_DEPENDS = ("Adafruit NeoPixel", "Adafruit GFX Library", "Adafruit SSD1306", "Adafruit BusIO")


def _ini() -> configparser.ConfigParser:
    ini = configparser.ConfigParser(interpolation=None, inline_comment_prefixes=(";",))
    ini.read(ROOT / "platformio.ini")
    return ini


def _values(ini: configparser.ConfigParser, section: str, key: str) -> list[str]:
    return [v.strip() for v in ini.get(section, key, fallback="").splitlines() if v.strip()]


def _flags(ini: configparser.ConfigParser, env: str) -> str:
    """An env's build_flags with ${section.option} references expanded (and `extends` followed)."""
    section = f"env:{env}"
    while not ini.has_option(section, "build_flags"):
        section = ini.get(section, "extends")
    text = ini.get(section, "build_flags")
    for _ in range(5):
        text = re.sub(r"\$\{([^.}]+)\.([^}]+)\}", lambda m: ini.get(m[1], m[2], fallback=m[0]), text)
    return text


def test_every_library_is_pinned_and_ina219s_display_dependencies_are_ignored() -> None:
    ini = _ini()
    deps = _values(ini, "esp32", "lib_deps")
    for dep in deps:
        assert re.search(r"@\d+\.\d+\.\d+$", dep) or re.search(r"\.git#[\w.]+$", dep), dep
    names = {d.split("/", 1)[-1].split("@")[0] for d in deps}
    ignored = set(_values(ini, "esp32", "lib_ignore"))
    for dep in INA219_DEPENDS:
        assert (dep in names) != (dep in ignored), f"{dep}: pin it or ignore it, not both or neither"
    assert "Adafruit BusIO" in names


def test_espb_is_built_with_the_core_log_off() -> None:
    ini = _ini()
    assert "-DCORE_DEBUG_LEVEL=0" in _flags(ini, "espB")
    assert "-DCORE_DEBUG_LEVEL=3" not in _flags(ini, "espB")
    for env in ("espA", "espA_pool", "espA_manual_keyboard"):
        assert len(re.findall(r"-DCORE_DEBUG_LEVEL=\d", _flags(ini, env))) == 1, env


def test_no_env_without_anything_to_build() -> None:
    ini = _ini()
    for section in ini.sections():
        if section.startswith("env:"):
            assert ini.get(section, "build_src_filter", fallback="") != "-<*>", section
