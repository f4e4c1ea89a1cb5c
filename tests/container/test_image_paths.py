"""The container is the product: the image's file trees, rebuilt from the Dockerfile without a container
engine, hold everything the build and every page need.

The build stage's sources are copied as its COPY lines say and configured with CMake as the image
does; the runtime stage's tree is served by the station's own app, every page of web/ is fetched with
every script, style and module it loads; and the artefacts the station looks for (float-sim, the fit's
plant library) are where it looks. `make docker-check` builds the real image; this is the check that
runs in `make test`, where no container engine is needed."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path
from urllib.parse import urljoin, urlparse

import pytest
from fastapi.testclient import TestClient

from float_station import settings as settings_mod
from float_station.app import create_app
from float_station.fit import plant
from float_station.settings import Settings

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "tools" / "docker"))
import dockerfile_paths as dfp  # noqa: E402

DOCKERFILE = REPO / "Dockerfile"
STAGES = dfp.stages(DOCKERFILE)
BUILD = next(s for s in STAGES if s.name == "build")
RUNTIME = STAGES[-1]
# What the build stage must make for each artefact the runtime copies out of it.
TARGET_OF = {"build/float-sim": "float-sim", "build/libfloat_plant.so": "float_plant"}


def _tracked(path: str) -> list[Path]:
    out = subprocess.run(
        ["git", "ls-files", "-z", "--", path], cwd=REPO, capture_output=True, check=True
    ).stdout.decode()
    return [REPO / p for p in out.split("\0") if p]


def _place(src: Path, rel_src: str, dest: str, into: Path, *, many: bool) -> None:
    """Docker's COPY rules: a directory's contents go into dest; a file goes to dest, or into it when
    dest ends with '/' or the line has several sources."""
    target = into / dest
    if src.is_dir():
        for f in _tracked(rel_src) or [p for p in src.rglob("*") if p.is_file()]:
            out = target / f.relative_to(src)
            out.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(f, out)
        return
    if many or dest.endswith("/") or dest in ("", "."):
        target = target / src.name
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copy2(src, target)


def _context_copy(stage: dfp.Stage, copy: dfp.Copy, into: Path) -> None:
    dest = dfp.in_workdir(stage, copy.dest) + ("/" if copy.dest.endswith("/") else "")
    for rel in copy.sources:
        src = REPO / rel
        assert src.exists(), f"Dockerfile: COPY {rel} names a path the repository does not have"
        _place(src, rel, dest, into, many=len(copy.sources) > 1)


def _build_stage_tree(into: Path) -> None:
    for copy in BUILD.copies:
        assert copy.from_stage is None
        _context_copy(BUILD, copy, into)


def _built_targets() -> set[str]:
    targets: set[str] = set()
    for run in BUILD.runs:
        for m in re.finditer(r"--target\s+((?:[\w.-]+\s*)+)", run):
            targets.update(m[1].split())
    return targets


def test_the_build_stage_configures_from_exactly_what_it_copies(tmp_path):
    """A directory CMake adds but the Dockerfile does not copy (bench/fit, once) fails here."""
    src = tmp_path / "app"
    _build_stage_tree(src)
    generator = ["-G", "Ninja"] if shutil.which("ninja") else []
    done = subprocess.run(
        ["cmake", "-S", str(src), "-B", str(tmp_path / "b"), *generator, "-DFLOAT_FUZZ=OFF"],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, "the image's CMake configure fails:\n" + done.stderr[-3000:]


def test_the_build_stage_makes_every_artefact_the_runtime_copies():
    built = _built_targets()
    for copy in RUNTIME.copies:
        if copy.from_stage != "build":
            continue
        for source in copy.sources:
            rel = dfp.in_workdir(BUILD, source)
            if rel.startswith("build/"):
                assert rel in TARGET_OF, f"runtime copies {rel}: say which CMake target makes it"
                assert TARGET_OF[rel] in built, (
                    f"runtime copies {rel} but the build stage builds only {sorted(built)}"
                )


def _runtime_tree(into: Path) -> None:
    """The runtime stage's /app: context copies from the repository, build-stage copies from this
    checkout's own build (the same paths: the build stage's /app mirrors the repository)."""
    for copy in RUNTIME.copies:
        if copy.from_stage is None:
            _context_copy(RUNTIME, copy, into)
            continue
        assert copy.from_stage == "build", f"COPY --from={copy.from_stage}: unknown stage"
        dest = dfp.in_workdir(RUNTIME, copy.dest) + ("/" if copy.dest.endswith("/") else "")
        for source in copy.sources:
            rel = dfp.in_workdir(BUILD, source)
            if rel == ".venv":
                continue  # the interpreter's packages: this test runs in the venv it was made from
            local = REPO / rel
            assert local.exists(), f"{rel} is missing in this checkout: run `make build` / `make setup`"
            _place(local, rel, dest, into, many=len(copy.sources) > 1)


def _station_needs() -> list[str]:
    """The artefacts the station and the fit look for, as paths relative to the install root."""
    default_sim = settings_mod.REPO_ROOT / "build" / "float-sim"
    lib = plant.REPO / "build" / "libfloat_plant.so"
    return [str(default_sim.relative_to(settings_mod.REPO_ROOT)), str(lib.relative_to(plant.REPO))]


# A path the station's code builds from the install root: `REPO_ROOT / "build" / "float-sim"`.
CODE_PATH = re.compile(r"""\b(?:REPO_ROOT|REPO)\s*/\s*((?:"[^"]+"\s*/\s*)*"[^"]+")""")
RUNTIME_DATA = ("var",)  # made at run time (the compose volume), never copied


def _code_paths() -> set[str]:
    """Every install-root path named in the station's sources (the fit, float-sim, pages, data)."""
    found: set[str] = set()
    for py in (REPO / "server" / "float_station").rglob("*.py"):
        for m in CODE_PATH.finditer(py.read_text()):
            found.add("/".join(re.findall(r'"([^"]+)"', m[1])))
    return found


def test_the_runtime_image_holds_what_the_station_and_the_fit_load(tmp_path):
    _runtime_tree(tmp_path)
    for rel in _station_needs():
        assert (tmp_path / rel).is_file(), f"the image has no {rel}, which the station loads"


def test_the_runtime_image_holds_every_path_the_stations_code_names(tmp_path):
    """A new `REPO_ROOT / "some" / "file"` in server/ (a scenario folder, a data file) fails here
    until the Dockerfile copies it."""
    named = _code_paths()
    assert {"build/float-sim", "build/libfloat_plant.so", "web"} <= named, sorted(named)
    _runtime_tree(tmp_path)
    missing = sorted(
        rel for rel in named if rel.split("/")[0] not in RUNTIME_DATA and not (tmp_path / rel).exists()
    )
    assert not missing, f"the station's code loads {missing}, which the Dockerfile does not copy"


PAGE_REFS = re.compile(r"""(?:src|href)\s*=\s*["']([^"'#]+)["']""")
MODULE_REFS = re.compile(r"""(?:\bfrom\s*|\bimport\s*\(?\s*)["']([^"']+)["']""")
CSS_REFS = re.compile(r"""(?:url\(\s*["']?|@import\s+["'])([^"')]+)""")


def _pages(web: Path) -> list[str]:
    skip = {"node_modules", "test"}
    pages = [p.parent.relative_to(web) for p in web.rglob("index.html")]
    kept = [rel for rel in pages if not skip & set(rel.parts)]
    return sorted("/" if rel == Path(".") else f"/{rel.as_posix()}/" for rel in kept)


def _client(web: Path, db: Path) -> TestClient:
    # The app's static files only: no lifespan, so no station and no float-sim start.
    return TestClient(create_app(Settings(web_dir=web, db_path=db)), base_url="http://127.0.0.1:8000")


def _crawl(client: TestClient, pages: list[str]) -> dict[str, int]:
    seen: dict[str, int] = {}
    todo = list(pages)
    while todo:
        url = todo.pop()
        if url in seen:
            continue
        r = client.get(url)
        seen[url] = r.status_code
        if r.status_code != 200:
            continue
        kind = r.headers.get("content-type", "")
        refs = PAGE_REFS.findall(r.text) if "html" in kind else []
        if "javascript" in kind:
            refs = MODULE_REFS.findall(r.text)
        if "css" in kind:
            refs = CSS_REFS.findall(r.text)
        for ref in refs:
            absolute = urljoin("http://station" + url, ref)
            parts = urlparse(absolute)
            if parts.netloc == "station" and not parts.path.startswith(("/api/", "/docs")):
                todo.append(parts.path)
    return seen


def test_every_page_and_everything_it_loads_is_served_from_the_image(tmp_path):
    _runtime_tree(tmp_path)
    repo_pages = _pages(REPO / "web")
    assert "/judge/" in repo_pages and "/replay/" in repo_pages
    image = _client(tmp_path / "web", tmp_path / "s.sqlite3")
    repo = _client(REPO / "web", tmp_path / "r.sqlite3")
    wanted = _crawl(repo, repo_pages)
    assert all(code == 200 for code in wanted.values()), wanted  # the crawl itself is sound
    assert len(wanted) > 20, sorted(wanted)
    served = _crawl(image, repo_pages)
    missing = sorted(u for u in wanted if served.get(u) != 200)
    assert not missing, f"the image does not serve {missing}: add them to the Dockerfile's runtime stage"


@pytest.mark.parametrize("page", ["/", "/judge/", "/replay/"])
def test_the_crawl_finds_the_pages_modules(page, tmp_path):
    """The crawler follows module imports, so a page's forgotten module would show up missing."""
    repo = _client(REPO / "web", tmp_path / "r.sqlite3")
    found = _crawl(repo, [page])
    assert any(u.endswith(".js") for u in found), found
