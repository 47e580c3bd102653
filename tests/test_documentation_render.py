"""The FMU's documentation as a user sees it: the pages are taken out of the
packaged .fmu and loaded in real headless Chromium (Debian's package,
installed by tests/install_chromium.sh), which must lay out the MathML
formulas and the schematic itself, with no network.

Screenshots go to target/documentation-screenshots/ (model.png, index.png).
Without chromium the tests skip, except in CI (CI=true), where they fail.
"""

import os
import zipfile
from pathlib import Path

import pytest

from mrbd_validation.headless_chromium import HeadlessChromium, find_chromium

ROOT = Path(__file__).resolve().parents[1]
SCREENSHOTS = ROOT / "target" / "documentation-screenshots"

# Every formula: the box of what it draws (its contents, not the line a
# displayed formula occupies), how the browser lays it out, its LaTeX source.
MATH_BOXES = """[...document.querySelectorAll('math')].map(m => {
    const ink = document.createRange();
    ink.selectNodeContents(m);
    const r = ink.getBoundingClientRect();
    const tex = m.querySelector('annotation');
    return {w: r.width, h: r.height, display: getComputedStyle(m).display,
            tex: tex ? tex.textContent : ''};
})"""


@pytest.fixture(scope="module")
def browser():
    if find_chromium() is None:
        reason = "chromium is not installed (as root: bash tests/install_chromium.sh)"
        if os.environ.get("CI", "").lower() in ("true", "1", "yes"):
            pytest.fail(f"CI: {reason}")
        pytest.skip(reason)
    with HeadlessChromium() as b:
        yield b


@pytest.fixture(scope="module")
def documentation(fmu_path, tmp_path_factory):
    """The FMU's documentation/ folder, extracted."""
    out = tmp_path_factory.mktemp("fmu-doc")
    with zipfile.ZipFile(fmu_path) as z:
        z.extractall(out, [n for n in z.namelist() if n.startswith("documentation/")])
    return out / "documentation"


def load(browser, path: Path):
    page = browser.open(path.as_uri())
    # Every resource came from the extracted FMU (or is inline): nothing from the network.
    remote = [u for u in page.requests if not u.startswith(("file:", "data:", "about:"))]
    assert remote == [], f"{path.name} asked for {remote}"
    return page


def assert_formulas_rendered(page, name, at_least):
    boxes = page.evaluate(MATH_BOXES)
    assert len(boxes) >= at_least, f"{name}: {len(boxes)} formulas, expected at least {at_least}"
    # "block math" / "math" (inline) is how Chromium reports its own MathML layout.
    flat = [b for b in boxes if b["w"] <= 0 or b["h"] <= 0]
    assert flat == [], f"{name}: formulas without a box: {[b['tex'][:60] for b in flat]}"
    foreign = {b["display"] for b in boxes} - {"block math", "math"}
    assert not foreign, f"{name}: formulas not laid out as MathML: {foreign}"
    return boxes


def test_model_page_shows_the_schematic_and_the_equations(browser, documentation):
    page = load(browser, documentation / "model.html")
    assert page.evaluate("document.title").startswith("The model")

    figure = page.evaluate("""(() => {
        const img = document.querySelector('img[src="figures/half_car.svg"]');
        if (!img) return null;
        const r = img.getBoundingClientRect();
        return {complete: img.complete, natural: img.naturalWidth, w: r.width, h: r.height};
    })()""")
    assert figure is not None, "model.html has no <img> of figures/half_car.svg"
    # Measured: natural width 960 px, shown 748 x 554 px in a 1200 px wide window.
    assert figure["complete"] and figure["natural"] > 300, figure
    assert figure["w"] > 300 and figure["h"] > 200, figure

    boxes = assert_formulas_rendered(page, "model.html", at_least=50)  # measured 98
    front = [b for b in boxes if b["tex"].strip().startswith(r"F_1 = n_\mathrm{pad}")]
    assert front, "the front mount force equation is not on model.html"
    # Displayed, one line of symbols: measured 402 x 23 px (as raw LaTeX text it would be one 18 px line).
    assert front[0]["display"] == "block math" and front[0]["w"] > 200 and front[0]["h"] > 15, front[0]
    # The 6x6 kinematic matrix laid out as a table: measured 242 x 127 px (six rows).
    matrix = [b for b in boxes if b["tex"].strip().startswith(r"\mathbf A = \begin{bmatrix}")]
    assert matrix and matrix[0]["h"] > 80 and matrix[0]["w"] < 600, matrix

    anchor = page.evaluate("!!document.getElementById('front-mount-force')")
    assert anchor, "no #front-mount-force heading"

    SCREENSHOTS.mkdir(parents=True, exist_ok=True)
    shot = page.screenshot(SCREENSHOTS / "model.png")
    import matplotlib.image

    pixels = matplotlib.image.imread(shot)
    inked = (pixels[..., :3].mean(axis=2) < 0.9).mean()
    # Measured 5.2 % of the pixels darker than 90 % grey on the whole page.
    assert pixels.shape[0] > 3000 and inked > 0.005, (pixels.shape, inked)


def test_index_links_to_the_model_page(browser, documentation):
    page = load(browser, documentation / "index.html")
    href = page.evaluate("[...document.querySelectorAll('a')].map(a => a.getAttribute('href'))")
    assert "model.html" in href, href
    page.screenshot(SCREENSHOTS / "index.png")


def pages(documentation):
    return sorted(p for p in documentation.glob("*.html") if p.name not in ("index.html", "validation.html"))


def test_every_model_page_renders_its_formulas_and_its_links_resolve(browser, documentation):
    names = [p.name for p in pages(documentation)]
    assert {"model.html", "parameters.html", "paper-differences.html"} <= set(names), names
    ids = {}
    links = []
    for path in pages(documentation):
        page = load(browser, path)
        if path.name != "parameters.html":  # the parameter tables hold formulas too, but few
            assert_formulas_rendered(page, path.name, at_least=5)
        ids[path.name] = set(page.evaluate("[...document.querySelectorAll('[id]')].map(e => e.id)"))
        for href in page.evaluate(
            "[...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href'))"
        ):
            if "://" not in href:
                links.append((path.name, href))
    broken = []
    for source, href in links:
        file, _, fragment = href.partition("#")
        file = file or source
        if not (documentation / file).is_file():
            broken.append(f"{source} -> {href}: no file")
        elif fragment and file.endswith(".html") and fragment not in ids.get(file, set()):
            broken.append(f"{source} -> {href}: no #{fragment}")
    assert broken == [], broken
    assert len(links) > 40, len(links)  # measured 75
