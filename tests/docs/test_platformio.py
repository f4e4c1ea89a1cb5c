"""platformio.ini pins every library and everything a library pulls in, gives each board env only the
libraries its main links, and keeps ESPB's protocol line free of the core's log. (PlatformIO cannot
run here; this reads the file as PlatformIO does and follows the includes as its dependency finder
does in its default `chain` mode.)"""

from __future__ import annotations

import configparser
import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FIRMWARE = ROOT / "firmware"
# What each pinned library declares it needs (its library.properties `depends=` or library.json
# `dependencies` for espressif32, at the pinned version). `pio run` installs these, taking the newest
# of any not already installed, so each must be pinned ahead of the library that pulls it in.
DECLARED_DEPENDENCIES = {
    "Adafruit INA219": ("Adafruit NeoPixel", "Adafruit GFX Library", "Adafruit SSD1306", "Adafruit BusIO"),
    "Adafruit GFX Library": ("Adafruit BusIO",),
    "Adafruit SSD1306": ("Adafruit GFX Library",),
    "ESPAsyncWebServer": ("AsyncTCP",),
}
# The header of each third-party library an adapter includes -> the library's lib_deps name.
LIBRARY_OF_HEADER = {
    "FastAccelStepper.h": "FastAccelStepper",
    "vl53l7cx_class.h": "VL53L7CX",
    "MS5837.h": "BlueRobotics_MS5837_Library",
    "Adafruit_INA219.h": "Adafruit INA219",
    "ESPAsyncWebServer.h": "ESPAsyncWebServer",
}
REGISTRY_PIN = re.compile(r"^[\w.-]+/[^@/]+@\d+\.\d+\.\d+$")  # owner/name@exact version
GIT_PIN = re.compile(r"^https://\S+\.git#[0-9a-f]{40}$")  # full commit, never a tag or short SHA
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]+)[>"]', re.MULTILINE)


def _ini() -> configparser.ConfigParser:
    ini = configparser.ConfigParser(interpolation=None, inline_comment_prefixes=(";",))
    ini.read(ROOT / "platformio.ini")
    return ini


def _option(ini: configparser.ConfigParser, env: str, key: str) -> str:
    """An env's option with `extends` followed and ${section.option} references expanded."""
    section = f"env:{env}"
    while not ini.has_option(section, key) and ini.has_option(section, "extends"):
        section = ini.get(section, "extends")
        section = section if section.startswith("env:") or ini.has_section(section) else f"env:{section}"
    text = ini.get(section, key, fallback="")
    for _ in range(5):
        text = re.sub(r"\$\{([^.}]+)\.([^}]+)\}", lambda m: ini.get(m[1], m[2], fallback=m[0]), text)
    return text


def _lines(text: str) -> list[str]:
    return [v.strip() for v in text.splitlines() if v.strip()]


def _name(dep: str) -> str:
    if dep.startswith("https://"):
        return dep.split("#")[0].rsplit("/", 1)[-1].removesuffix(".git")
    return dep.split("/", 1)[-1].split("@")[0]


def _envs(ini: configparser.ConfigParser) -> list[str]:
    return [s.removeprefix("env:") for s in ini.sections() if s.startswith("env:")]


def _linked_libraries(env: str, ini: configparser.ConfigParser) -> tuple[set[str], set[str]]:
    """(project libraries, third-party libraries) the env's main reaches through its includes."""
    src_dir = re.fullmatch(r"\+<(\w+)/>", _option(ini, env, "build_src_filter").strip())
    assert src_dir, f"{env}: build_src_filter is not one folder of firmware/src"
    libs = {p.name: p for p in (FIRMWARE / "lib").iterdir() if (p / "include").is_dir()}
    pending = list((FIRMWARE / "src" / src_dir[1]).rglob("*.cpp"))
    seen_files: set[Path] = set()
    project: set[str] = set()
    third_party: set[str] = set()
    while pending:
        path = pending.pop()
        if path in seen_files:
            continue
        seen_files.add(path)
        for header in INCLUDE.findall(path.read_text(encoding="utf-8")):
            if header in LIBRARY_OF_HEADER:
                third_party.add(LIBRARY_OF_HEADER[header])
            if (FIRMWARE / "include" / header).is_file():
                pending.append(FIRMWARE / "include" / header)
            for name, lib in libs.items():
                if (lib / "include" / header).is_file() and name not in project:
                    # The finder builds the whole library and follows its sources' includes too.
                    project.add(name)
                    pending += list(lib.rglob("*.cpp")) + list(lib.rglob("*.h"))
    return project, third_party


def test_every_library_and_what_it_pulls_in_is_pinned_ahead_of_its_user() -> None:
    ini = _ini()
    for env in _envs(ini):
        deps = _lines(_option(ini, env, "lib_deps"))
        for dep in deps:
            assert REGISTRY_PIN.match(dep) or GIT_PIN.match(dep), f"{env}: {dep} is not pinned"
        names = [_name(d) for d in deps]
        for i, name in enumerate(names):
            for needed in DECLARED_DEPENDENCIES.get(name, ()):
                assert needed in names[:i], f"{env}: {name} pulls in {needed}: pin it before {name}"


def test_the_pin_check_refuses_tags_short_shas_and_ranges() -> None:
    for loose in (
        "https://github.com/stm32duino/VL53L7CX.git#1.0.3",
        "https://github.com/bluerobotics/BlueRobotics_MS5837_Library.git#ef6f095",
        "adafruit/Adafruit INA219@^1.2.3",
        "adafruit/Adafruit INA219",
    ):
        assert not (REGISTRY_PIN.match(loose) or GIT_PIN.match(loose)), loose


@pytest.mark.parametrize("env", ["espA", "espA_pool", "espB", "espA_manual_keyboard", "espA_core3"])
def test_each_env_lists_only_the_libraries_its_main_links(env: str) -> None:
    ini = _ini()
    _, linked = _linked_libraries(env, ini)
    listed = {_name(d) for d in _lines(_option(ini, env, "lib_deps"))}
    pulled_in = {d for lib in linked for d in DECLARED_DEPENDENCIES.get(lib, ())}
    pulled_in |= {d for lib in pulled_in for d in DECLARED_DEPENDENCIES.get(lib, ())}
    assert linked <= listed, f"{env}: links {linked - listed} without pinning it"
    assert listed <= linked | pulled_in, f"{env}: downloads {listed - linked - pulled_in} it never links"


def test_espb_builds_no_stepper_tof_sensor_or_ota_adapter() -> None:
    project, third_party = _linked_libraries("espB", _ini())
    assert "esp32" in project and not {"esp32_stepper", "esp32_tof", "esp32_sensors", "esp32_ota"} & project
    assert third_party == set()


def test_ignored_libraries_are_only_the_never_compiled_ones_a_pinned_library_pulls_in() -> None:
    ini = _ini()
    ignored = set(_lines(ini.get("esp32", "lib_ignore")))
    for env in _envs(ini):
        listed = {_name(d) for d in _lines(_option(ini, env, "lib_deps"))}
        _, linked = _linked_libraries(env, ini)
        assert not ignored & linked, f"{env}: ignores a library it links"
        assert (listed - linked) <= ignored | {"Adafruit BusIO", "AsyncTCP"}, env


def test_protocol_json_is_not_compiled_for_the_boards() -> None:
    manifest = json.loads((FIRMWARE / "lib" / "protocol" / "library.json").read_text(encoding="utf-8"))
    assert "-<protocol_json.cpp>" in manifest["build"]["srcFilter"]
    board_sources = [p for p in (FIRMWARE / "src").rglob("*.cpp")] + [
        p for lib in (FIRMWARE / "lib").glob("esp32*") for p in lib.rglob("*.*")
    ]
    for path in board_sources:
        assert "protocol_json.h" not in path.read_text(encoding="utf-8"), path


def test_espb_is_built_with_the_core_log_off() -> None:
    ini = _ini()
    assert "-DCORE_DEBUG_LEVEL=0" in _option(ini, "espB", "build_flags")
    assert "-DCORE_DEBUG_LEVEL=3" not in _option(ini, "espB", "build_flags")
    for env in ("espA", "espA_pool", "espA_manual_keyboard"):
        assert len(re.findall(r"-DCORE_DEBUG_LEVEL=\d", _option(ini, env, "build_flags"))) == 1, env


def test_no_env_without_anything_to_build() -> None:
    ini = _ini()
    for section in ini.sections():
        if section.startswith("env:"):
            assert ini.get(section, "build_src_filter", fallback="") != "-<*>", section
