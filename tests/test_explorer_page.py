"""The explorer page (explorer/web/, the model compiled to WebAssembly) as a user opens it: from
file:// of the packaged FMU's documentation/explorer/, in Debian's headless Chromium
(tests/install_chromium.sh), with every request off the machine blocked.

The figures the page shows must equal the native FMU's, run through fmpy with the same settings
(20 s at 1 ms), for the paper's nine scenarios, an ISO 8608 road, a bump and the semi-active
controller. One screenshot per case goes to target/explorer-screenshots/. The driver is the
project's own (mrbd_validation.headless_chromium: the DevTools protocol over a pipe, standard
library only; mrbd_validation.explorer_page drives the page), with the flags of a browser that
cannot reach the network.

Without chromium, or in an FMU built without the WebAssembly target, the tests skip; under
CI=true they fail (tests/conftest.py).
"""

from pathlib import Path

import numpy as np
import pytest

from mrbd_validation.explorer_page import Explorer
from mrbd_validation.headless_chromium import HeadlessChromium, find_chromium
from mrbd_validation.paper import scenarios as paper

ROOT = Path(__file__).resolve().parents[1]
SCREENSHOTS = ROOT / "target" / "explorer-screenshots"
STOP_TIME = 20.0
OUTPUT_INTERVAL = 1e-3
# The capability's promise. Measured: the samples equal the FMU's bit for bit, the figures to at most
# 1.8e-14 (the RMS: JavaScript sums the squares in order, numpy pairwise).
RTOL = 1e-12

FIGURES = ("fig-ptp-z", "fig-rms-a", "fig-peak-a", "fig-peak-front-force", "fig-peak-rear-force")
SINE = {"road-profile": "1", "road-amplitude": "35", "road-wavelength": "2"}  # the FMU's default road


def _paper_case(s):
    controls = {
        "config": "bolted" if s.mount == paper.MOUNT_BOLTED else "mre",
        "speed": f"{s.speed_kmh:g}",
        **SINE,
    }
    if s.current_a is not None:
        controls["current"] = f"{s.current_a:g}"
    parameters = {
        "speed": s.speed_kmh / 3.6,
        "mount": s.mount,
        "road.profile": 1,
        "road.amplitude": 0.035,
        "road.wavelength": 2.0,
    }
    if s.mount == paper.MOUNT_MRE:
        parameters.update({"control.mode": 1, "current": s.current_a})
    return pytest.param(controls, parameters, s, id=s.name)


CASES = [_paper_case(s) for s in paper.scenarios()] + [
    pytest.param(
        {
            "config": "mre",
            "current": "1",
            "speed": "30",
            "road-profile": "2",
            "road-iso-class": "4",
            "road-iso-seed": "7",
        },
        {
            "speed": 30 / 3.6,
            "mount": 2,
            "control.mode": 1,
            "current": 1.0,
            "road.profile": 2,
            "road.iso.class": 4,
            "road.iso.seed": 7,
        },
        None,
        id="30kmh_mre_1A_iso_D_seed7",
    ),
    pytest.param(
        {
            "config": "bolted",
            "speed": "20",
            "road-profile": "3",
            "road-bump-height": "50",
            "road-bump-length": "0.8",
        },
        {"speed": 20 / 3.6, "mount": 1, "road.profile": 3, "road.bump.height": 0.05, "road.bump.length": 0.8},
        None,
        id="20kmh_bolted_bump_50mm",
    ),
    pytest.param(
        {"config": "semiActive", "speed": "20", **SINE},
        {
            "speed": 20 / 3.6,
            "mount": 2,
            "control.mode": 2,
            "road.profile": 1,
            "road.amplitude": 0.035,
            "road.wavelength": 2.0,
        },
        None,
        id="20kmh_semi_active",
    ),
]


@pytest.fixture(scope="module")
def site(unzipdir):
    page = Path(unzipdir) / "documentation" / "explorer" / "index.html"
    if not page.is_file():
        pytest.skip(
            "the FMU has no documentation/explorer/ (packaged without the wasm32-unknown-unknown target: "
            "rustup target add wasm32-unknown-unknown, then bash validation/build_fmu.sh)"
        )
    return page


@pytest.fixture(scope="module")
def explorer(site):
    if find_chromium() is None:
        pytest.skip("chromium is not installed (as root: bash tests/install_chromium.sh)")
    with HeadlessChromium() as browser:
        yield Explorer(browser, site.as_uri())


# What each control that names a variable shows: value, bounds, unit, options.
CONTROLS = """Object.fromEntries([...document.querySelectorAll('[data-variable]')].map(el => {
    const unit = el.closest('label').querySelector('.unit');
    return [el.dataset.variable, {
        value: el.value, min: el.min, max: el.max, unit: unit ? unit.textContent : '',
        options: el.tagName === 'SELECT' ? [...el.options].map(o => o.textContent) : null}];
}))"""


def remote(urls):
    return [u for u in urls if not u.startswith(("file:", "data:", "blob:", "about:"))]


def fmu_figures(unzipdir, model_description, parameters, scenario):
    """The page's figures, computed from the native FMU's run (fmpy) with the same settings."""
    if scenario is not None:  # the paper's own run of its scenario
        result = paper.run_scenario(
            unzipdir, scenario, model_description=model_description, log=lambda m: None
        )
    else:
        result = paper.run_fmu(
            unzipdir,
            parameters,
            "explorer",
            STOP_TIME,
            OUTPUT_INTERVAL,
            model_description,
            log=lambda m: None,
        )
    # summarize() takes the scenario for its labels only.
    summary = paper.summarize(scenario or paper.Scenario(0.0, paper.MOUNT_BOLTED, None), result)
    return result, {
        "fig-ptp-z": summary["ptp_z_mm"],
        "fig-rms-a": summary["rms_a"],
        "fig-peak-a": summary["peak_a"],
        "fig-peak-front-force": float(np.max(np.abs(result["mount.front.force"]))),
        "fig-peak-rear-force": float(np.max(np.abs(result["mount.rear.force"]))),
    }


def test_the_fmu_documentation_links_the_explorer(unzipdir, site):
    index = (Path(unzipdir) / "documentation" / "index.html").read_text(encoding="utf-8")
    assert 'href="explorer/index.html"' in index


def test_the_page_loads_offline_and_simulates(explorer):
    shown = explorer.wait_until_settled()
    assert shown["state"] == "done", shown["error"]
    assert shown["runs"] == 1
    assert all(isinstance(shown["figures"][f], float) and shown["figures"][f] > 0 for f in FIGURES), shown
    assert remote(explorer.requests) == []
    assert any(u.endswith("/explorer/index.html") for u in explorer.requests)


def test_the_controls_come_from_the_variable_table(explorer, model_description):
    variables = {v.name: v for v in model_description.modelVariables}
    controls = explorer.page.evaluate(CONTROLS)
    speed = variables["speed"]
    assert controls["speed"]["unit"] == f"[{speed.displayUnit}]" == "[km/h]"
    assert float(controls["speed"]["value"]) == pytest.approx(float(speed.start) * 3.6, rel=1e-12)
    assert controls["current"]["max"] == str(float(variables["current"].max)).removesuffix(".0")
    assert controls["road.amplitude"]["value"] == "35" and controls["road.amplitude"]["unit"] == "[mm]"
    iso = [item.name for item in variables["road.iso.class"].declaredType.items]
    assert controls["road.iso.class"]["options"] == iso
    profiles = [item.name for item in variables["road.profile"].declaredType.items]
    assert controls["road.profile"]["options"] == profiles == ["sine", "iso8608", "bump"]


@pytest.mark.parametrize(("controls", "parameters", "scenario"), CASES)
def test_the_figures_equal_the_fmus(
    explorer, unzipdir, model_description, controls, parameters, scenario, request
):
    before = explorer.page.evaluate("Number(document.body.dataset.runs)")
    shown = explorer.apply({**controls, "stop-time": "20"})
    assert shown["state"] == "done", shown["error"]
    assert shown["runs"] == before + 1  # the scripted change simulated again, once
    assert shown["parameters"] == parameters
    case = request.node.callspec.id
    explorer.screenshot(SCREENSHOTS / f"{case}.png")

    result, expected = fmu_figures(unzipdir, model_description, parameters, scenario)
    errors = {f: abs(shown["figures"][f] - expected[f]) / abs(expected[f]) for f in FIGURES}
    print(
        f"{case}: page {shown['figures']['fig-simulation-time']:.3f} s, worst relative difference "
        f"{max(errors.values()):.1e}"
    )
    assert max(errors.values()) <= RTOL, (errors, shown["figures"], expected)
    # The samples themselves: the same time grid and the same battery displacement.
    np.testing.assert_array_equal(explorer.trace("time"), result["time"])
    z = result["battery.z"]
    np.testing.assert_allclose(explorer.trace("battery.z"), z, rtol=0, atol=RTOL * np.max(np.abs(z)))


def test_dragging_across_a_plot_zooms_all_four_in_time(explorer):
    explorer.apply({"config": "mre", "current": "2", "speed": "20", **SINE, "stop-time": "20"})
    box = explorer.page.evaluate(
        "(() => { const r = document.getElementById('plot-battery-a').getBoundingClientRect();"
        " return {x: r.left, y: r.top, w: r.width, h: r.height}; })()"
    )
    left, right, y = box["x"] + 62, box["x"] + box["w"] - 12, box["y"] + box["h"] / 2  # the frame
    mouse = lambda kind, x, clicks=1: explorer.page.call(  # noqa: E731
        "Input.dispatchMouseEvent", {"type": kind, "x": x, "y": y, "button": "left", "clickCount": clicks}
    )
    mouse("mousePressed", left + 0.25 * (right - left))
    mouse("mouseMoved", left + 0.4 * (right - left))
    mouse("mouseReleased", left + 0.5 * (right - left))
    zoom = explorer.page.evaluate("explorer.zoom")
    assert zoom == pytest.approx([5.0, 10.0], abs=0.05)  # a quarter to half of 0..20 s
    explorer.screenshot(SCREENSHOTS / "zoomed.png")
    for clicks in (1, 2):
        mouse("mousePressed", left + 10, clicks)
        mouse("mouseReleased", left + 10, clicks)
    assert explorer.page.evaluate("explorer.zoom") is None


def test_a_bad_value_shows_the_models_error(explorer):
    shown = explorer.apply({"config": "mre", "current": "3"})
    assert shown["state"] == "error"
    assert "current = 3 A is outside its range [0, 2] A" in shown["error"]  # the FMU's wording
    assert all(shown["figures"][f] is None for f in FIGURES)  # no stale figures beside the error
    shown = explorer.apply({"current": "2"})
    assert shown["state"] == "done" and shown["error"] == ""


def test_nothing_left_the_machine(explorer):
    assert remote(explorer.requests) == []
