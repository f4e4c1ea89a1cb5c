"""The base image's Debian mirror comes from this host's apt configuration only: the project names no
package host, so a host without one gets a clear error, not a public mirror nobody chose."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCRIPT = ROOT / "tools" / "docker" / "base-image.sh"


def test_no_package_host_is_written_into_the_script() -> None:
    lines = SCRIPT.read_text(encoding="utf-8").splitlines()
    code = [line for line in lines if not line.lstrip().startswith("#")]
    assert not [line for line in code if re.search(r"\w+://[\w.-]+", line)]


def test_a_host_without_an_apt_mirror_is_told_so_and_nothing_is_fetched(tmp_path: Path) -> None:
    (tmp_path / "sources.list.d").mkdir()
    (tmp_path / "sources.list").write_text("# deb http://commented.out/debian bookworm main\n")
    # `false` as the container engine: the image is "absent", so the script goes looking for a mirror.
    run = subprocess.run(
        ["bash", str(SCRIPT), "float-station-base:test", "false"],
        env={"PATH": "/usr/bin:/bin", "APT_ETC": str(tmp_path)},
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert run.returncode == 1
    assert "no Debian mirror in this host's apt configuration" in run.stderr
    assert str(tmp_path) in run.stderr
    assert "debootstrap" not in run.stdout
