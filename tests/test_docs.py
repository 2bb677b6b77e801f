"""The documentation site: what `make docs` built renders in a real browser, and says what it should.

The site (docs/_build/html) is built by `make docs`, which executes every example as a
notebook (minutes), so these tests read a built site and do not build it: run `make docs`
first. Without a site (or without Chromium) they are skipped on a developer's machine and
fail under CI (``CI=true``), where `.ci/run` builds the site and installs Debian's
chromium before the tests.

The browser checks open the landing page and one gallery page in headless Chromium and
check that they render: the screenshot is not blank, every <img> resolves to a file, and
the console shows no JavaScript error. Screenshots are kept in docs/_build/screenshots/.
"""

from __future__ import annotations

import html.parser
import os
import re
import shutil
import subprocess
import tempfile
import types
from pathlib import Path
from urllib.parse import unquote, urlparse

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
SITE = DOCS / "_build" / "html"
SHOTS = DOCS / "_build" / "screenshots"
PAPER = ROOT.parent / "shared" / "paper" / "wetting_ridge_dissipation.tex"
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")

MODULES = ("materials", "scene", "units", "linear", "asymptotics", "tip", "dissipation", "kernel", "rheology",
           "force_velocity", "fit", "sweep", "data", "plotting", "export", "solver_cache", "compilation")
GALLERY_PAGE = "gallery/getting_started.html"
# the paper's printed equation numbers used on the physics page, and the label each one carries
EQUATIONS = {1: "definitionbeta", 2: "W_Neo_Hookean", 3: "ftot", 4: "theta_s", 5: "lin_ridgeheight",
             14: "work_split", 18: "P_psi", 22: "epsilon_def", 23: "CT_fourier", 26: "alpha_def",
             28: "localwork_nondim", 29: "beta_num", 30: "beta_lin", 34: "epsilonasymptotic", 36: "W_Gent",
             37: "gent_beta_scaling"}


def _missing(what: str):
    """Skip on a developer's machine, fail in CI (where .ci/run provides it)."""
    if IN_CI:
        pytest.fail(f"{what} (CI builds the site with `make docs` and installs chromium before the tests)")
    pytest.skip(what)


@pytest.fixture(scope="module")
def site() -> Path:
    if not (SITE / "index.html").is_file():
        _missing(f"no built site in {SITE}: run `make docs` first")
    return SITE


@pytest.fixture(scope="module")
def chromium() -> str:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        _missing("no chromium (apt-get install -y chromium)")
    return exe


class _Tags(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.images: list[str] = []
        self.links: list[tuple[str, tuple]] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "img":
            self.images.append(a.get("src") or "")
        if tag == "a" and a.get("href"):
            self.links.append((a["href"], tuple((a.get("class") or "").split())))


def _parse(page: Path) -> _Tags:
    tags = _Tags()
    tags.feed(page.read_text(encoding="utf-8"))
    return tags


def _local_file(page: Path, ref: str) -> Path | None:
    """The file a relative reference of a page points to (None for a data: URI)."""
    url = urlparse(ref)
    if url.scheme == "data":
        return None
    assert not url.scheme and not url.netloc, f"{page.name}: {ref!r} is not a local file (the site is offline)"
    return (page.parent / unquote(url.path)).resolve()


def _render(chromium: str, page: Path, shot: Path) -> str:
    """Screenshot of a page in headless Chromium; returns the browser's log (console included)."""
    shot.parent.mkdir(parents=True, exist_ok=True)
    shot.unlink(missing_ok=True)
    with tempfile.TemporaryDirectory() as profile:
        cmd = [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
               "--disable-background-networking", "--disable-component-update", "--disable-sync",
               f"--user-data-dir={profile}", "--enable-logging=stderr", "--v=0",
               "--virtual-time-budget=10000",  # let the page's scripts (theme, MathJax) run before the shot
               f"--screenshot={shot}", "--window-size=1280,2000", page.as_uri()]
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    log = run.stdout + run.stderr
    assert shot.is_file(), f"chromium wrote no screenshot (exit {run.returncode}):\n{log[-3000:]}"
    return log


def _console(log: str) -> list[str]:
    """The page's console messages in Chromium's log: ``INFO:CONSOLE:12] "message", source: …``."""
    return [line for line in log.splitlines() if ":CONSOLE" in line]


def _check_page(site: Path, chromium: str, name: str) -> np.ndarray:
    page = site / name
    assert page.is_file(), f"{name} is not in the built site"
    for src in _parse(page).images:
        path = _local_file(page, src)
        assert path is None or (path.is_file() and path.stat().st_size > 0), f"{name}: broken image {src!r}"
    shot = SHOTS / (name.replace("/", "_").removesuffix(".html") + ".png")
    log = _render(chromium, page, shot)
    errors = [m for m in _console(log) if re.search(r"Uncaught|Error|Failed|Refused|not allowed", m)]
    assert not errors, f"{name}: JavaScript errors in the console:\n" + "\n".join(errors)
    import matplotlib.image

    pixels = matplotlib.image.imread(shot)
    assert pixels.ndim == 3 and pixels.shape[0] >= 1000, f"{shot}: unexpected size {pixels.shape}"
    colours = pixels[..., :3].reshape(-1, 3)
    assert np.ptp(colours, axis=0).max() > 0.2, f"{shot} is blank (one colour)"
    background = np.median(colours, axis=0)
    inked = np.abs(colours - background).max(axis=1) > 0.1
    assert inked.mean() > 0.01, f"{shot}: almost nothing drawn ({inked.mean():.2%} of the pixels)"
    return pixels


def test_landing_page_renders(site, chromium):
    _check_page(site, chromium, "index.html")
    tags = _parse(site / "index.html")
    assert any(Path(src).name.startswith("schematic") for src in tags.images), "the ridge picture is missing"


def test_gallery_page_renders(site, chromium):
    _check_page(site, chromium, GALLERY_PAGE)
    text = (site / GALLERY_PAGE).read_text(encoding="utf-8")
    assert "cell_output" in text, "the example was not executed (no cell outputs)"


def test_physics_page_renders_its_equations(site, chromium):
    _check_page(site, chromium, "physics.html")
    assert (site / "_static" / "mathjax" / "tex-chtml.js").is_file(), "MathJax is not served by the site itself"


def test_no_broken_image_on_any_page(site):
    pages = sorted(site.rglob("*.html"))
    assert len(pages) > 30
    broken = [f"{page.relative_to(site)}: {src}" for page in pages for src in _parse(page).images
              if (path := _local_file(page, src)) is not None and not path.is_file()]
    assert not broken, "broken images:\n" + "\n".join(broken)


def test_gallery_holds_every_example_with_its_downloads(site):
    examples = sorted(p.stem for p in (ROOT / "examples").glob("*.py"))
    assert examples
    for stem in examples:
        page = site / "gallery" / f"{stem}.html"
        assert page.is_file(), f"examples/{stem}.py has no gallery page"
        downloads = {Path(unquote(urlparse(href).path)).name: href
                     for href, classes in _parse(page).links if "download" in classes}
        for name in (f"{stem}.ipynb", f"{stem}.py"):
            assert name in downloads, f"{page.name}: no download link for {name}"
            path = _local_file(page, downloads[name])
            assert path.is_file() and path.stat().st_size > 0, f"{page.name}: {name} is not in the site"


def test_api_reference_documents_every_public_name(site):
    import softridge

    assert (site / "api" / "index.html").is_file()
    ids = _parse(site / "api" / "softridge.html").ids
    module_ids = set()
    for m in MODULES:
        page = site / "api" / f"{m}.html"
        assert page.is_file(), f"softridge.{m} has no API page"
        module_ids |= _parse(page).ids
        assert f"module-softridge.{m}" in module_ids
    for name in softridge.__all__:
        obj = getattr(softridge, name)
        if isinstance(obj, types.ModuleType):
            assert f"module-softridge.{name}" in module_ids, f"module softridge.{name} is not documented"
        elif f"softridge.{name}" not in ids:  # a function that hides its module's name is documented there
            canonical = f"{getattr(obj, '__module__', '?')}.{getattr(obj, '__qualname__', name)}"
            assert canonical in module_ids, f"softridge.{name} is not documented"


def test_physics_page_uses_the_printed_equation_numbers(site):
    text = (site / "physics.html").read_text(encoding="utf-8")
    tags = [int(t) for t in re.findall(r"\\tag\{(\d+)\}", text)]
    assert sorted(tags) == sorted(EQUATIONS), f"equation numbers on the physics page: {tags}"
    if not PAPER.is_file():
        pytest.skip(f"no paper at {PAPER}")
    printed = _printed_numbers(PAPER.read_text(encoding="utf-8"))
    wrong = {n: (label, printed.get(n)) for n, label in EQUATIONS.items() if printed.get(n) != label}
    assert not wrong, f"number: (label used here, label printed with that number in the paper): {wrong}"


def _printed_numbers(tex: str) -> dict[int, str]:
    """Printed number → label of the paper's numbered equations (counted in order, as LaTeX does)."""
    tex = re.sub(r"(?<!\\)%.*", "", tex)
    numbers, count = {}, 0
    for m in re.finditer(r"\\begin\{(equation|align|eqnarray|gather|multline)\}(.*?)\\end\{\1\}", tex, re.S):
        env, body = m.groups()
        rows = [body] if env in ("equation", "multline") else re.split(r"\\\\", body)
        for row in rows:
            if not row.strip() or re.search(r"\\nonumber|\\notag", row):
                continue
            count += 1
            for label in re.findall(r"\\label\{eq:([^}]*)\}", row):
                numbers[count] = label
    return numbers
