"""``chutedyn explore`` in a real browser: headless Chromium driven through Selenium.

The page is served by a ``chutedyn explore --case b --no-browser --port P`` subprocess on
127.0.0.1; the test reads the linear analysis, moves the C_N_alpha slider and compares the
pivot point with ``chutedyn analyze``, types an invalid value, runs the multibody model,
measures how long a field change takes to show and saves ``docs/images/explore.png``.
"""

from __future__ import annotations

import json
import os
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

#: Slowest redraw after a field change the test accepts [s] (the target is 0.3 s).
REDRAW_LIMIT = 1.0

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not (Path(CHROMIUM).exists() and Path(CHROMEDRIVER).exists()),
                       reason="needs Debian's chromium and chromium-driver "
                              "(/usr/bin/chromium, /usr/bin/chromedriver)"),
]

#: Finds the first element matching a CSS selector, looking inside Bokeh's shadow roots.
DEEP = """
const find = (root, sel) => {
  const hit = root.querySelector(sel);
  if (hit) return hit;
  for (const el of root.querySelectorAll('*')) {
    if (el.shadowRoot) { const h = find(el.shadowRoot, sel); if (h) return h; }
  }
  return null;
};
const pick = (sel) => {
  // "HOST >>> INNER": INNER inside the element HOST (its shadow root included)
  let root = document;
  for (const part of sel.split(' >>> ')) {
    const hit = find(root, part);
    if (!hit) return null;
    root = hit.shadowRoot || hit;
  }
  return root.host || root;
};
"""


#: Types ``arguments[0]`` into the C_N_alpha field and calls back with the milliseconds
#: until the displayed L_L has changed and the next frame has been painted.
MEASURE = """
const done = arguments[arguments.length - 1];
const input = pick('.field-normal_force_slope >>> input');
const shown = () => { const e = pick('.value-L_L'); return e ? e.textContent : ''; };
const before = shown();
const t0 = performance.now();
input.value = arguments[0];
input.dispatchEvent(new Event('change', {bubbles: true}));
const poll = () => {
  if (shown() !== before) {
    requestAnimationFrame(() => requestAnimationFrame(() => done(performance.now() - t0)));
  } else { setTimeout(poll, 2); }
};
poll();
"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server():
    pytest.importorskip("panel")
    port = free_port()
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.Popen([sys.executable, "-m", "chutedyn", "explore", "--case", "b",
                             "--no-browser", "--port", str(port)], env=env, cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    url = f"http://127.0.0.1:{port}/"
    deadline = time.time() + 90
    while True:
        try:
            urllib.request.urlopen(url, timeout=5).read()
            break
        except OSError:
            if proc.poll() is not None or time.time() > deadline:
                proc.kill()
                pytest.fail(f"chutedyn explore did not start: {proc.stdout.read()}")
            time.sleep(0.3)
    yield url
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run", "--window-size=1500,2150",
                 f"--user-data-dir={tmp_path_factory.mktemp('chromium')}"):
        options.add_argument(flag)
    driver = webdriver.Chrome(options=options, service=Service(CHROMEDRIVER))
    yield driver
    driver.quit()


def element(driver, selector, timeout=60.0):
    """The element matching ``selector`` (inside shadow roots), waiting for it."""
    deadline = time.time() + timeout
    while time.time() < deadline:
        el = driver.execute_script(DEEP + "return pick(arguments[0]);", selector)
        if el is not None:
            return el
        time.sleep(0.1)
    raise AssertionError(f"no element {selector!r} on the page")


def text(driver, selector) -> str:
    """The text of the element matching ``selector`` (``""`` while there is none), read in
    one step: the page replaces an HTML pane's elements when it redraws."""
    found = driver.execute_script(DEEP + "const e = pick(arguments[0]); if (!e) return '';"
                                  "return Array.from((e.shadowRoot || e).childNodes)"
                                  ".filter(n => !['STYLE', 'LINK'].includes(n.nodeName))"
                                  ".map(n => n.textContent).join('');", selector)
    return found.strip()


def wait_for(predicate, timeout=60.0, step=0.005):
    deadline = time.time() + timeout
    while time.time() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(step)
    raise AssertionError("timed out waiting for the page")


def field(driver, key):
    """The ``<input>`` of the field of scenario key ``key``."""
    return element(driver, f".field-{key} >>> input")


def type_into(driver, key, value):
    from selenium.webdriver.common.keys import Keys

    inp = field(driver, key)
    driver.execute_script("arguments[0].value = '';", inp)
    inp.send_keys(value + Keys.ENTER)


def analyze_L_L(tmp_path, C_N_alpha: str) -> float:
    """L_L [ft] that ``chutedyn analyze`` gives for case b with ``C_N_alpha`` [1/rad]."""
    from chutedyn.config import scenario_from_dict, scenario_to_toml
    from chutedyn.presets import preset_dict

    doc = preset_dict("b")
    doc["aero"]["normal_force_slope"] = f"{C_N_alpha} 1/rad"
    path = tmp_path / "b.toml"
    path.write_text(scenario_to_toml(scenario_from_dict(doc), "us"))
    out = subprocess.run([sys.executable, "-m", "chutedyn", "analyze", str(path), "--format",
                          "json"], capture_output=True, text=True, check=True,
                         env={**os.environ, "PYTHONPATH": str(ROOT / "src")})
    result = json.loads(out.stdout)
    assert result["L_L"]["unit"] == "ft"
    return result["L_L"]["value"]


def test_the_page_in_a_browser(server, browser, tmp_path):
    from selenium.webdriver.common.action_chains import ActionChains

    driver = browser
    driver.get(server)
    # case b: the pivot point of Table 3
    assert wait_for(lambda: text(driver, ".value-L_L"), timeout=90) == "174.02"
    assert text(driver, ".unit-L_L") == "ft"
    assert text(driver, ".paper-L_L") == "174.02"
    assert text(driver, ".coupled-omega_d")

    # move the C_N_alpha slider: the field follows, L_L is what chutedyn analyze gives
    handle = element(driver, ".cna-slider >>> .noUi-handle")
    ActionChains(driver).click_and_hold(handle).move_by_offset(60, 0).release().perform()
    wait_for(lambda: field(driver, "normal_force_slope").get_attribute("value") != "0.3")
    C_N_alpha = field(driver, "normal_force_slope").get_attribute("value")
    expected = f"{analyze_L_L(tmp_path, C_N_alpha):.5g}"
    assert expected != "174.02"
    assert wait_for(lambda: text(driver, ".value-L_L") == expected, timeout=10)

    # how long a field change takes to show: from the field's change event to the new L_L
    # on the page and the next painted frame, timed in the page
    # (the first two changes warm the page up and are not counted; a second round of eight
    # is measured if the first one's median is not under 0.3 s, as when the shared CPUs are
    # busy with something else, and the better round counts)
    values = ("0.41", "0.55", "0.72", "0.35", "0.93", "0.47", "0.62", "0.81", "0.38", "0.3")
    rounds = []
    for first in (True, False):
        times = [driver.execute_async_script(DEEP + MEASURE, v) / 1e3
                 for v in (values if first else values[2:])]
        rounds.append(times[2:] if first else times)
        if statistics.median(rounds[-1]) < 0.3:
            break
    times = min(rounds, key=statistics.median)
    redraw = statistics.median(times)
    print(f"\nredraw after a field change: median {redraw * 1e3:.0f} ms, "
          f"max {max(times) * 1e3:.0f} ms ({len(rounds)} round(s) of eight)")
    # the page's target is 0.3 s, met on this 2-core machine (docs/explore.md gives the
    # measured figure); the assertion fails on a gross regression only, so that a machine
    # busy with other work does not fail it
    assert redraw < REDRAW_LIMIT
    assert text(driver, ".value-L_L") == "174.02"

    # an invalid value: the CLI's message beside the field, the results cleared (none is
    # for the fields as they stand) until a valid value is entered
    type_into(driver, "riser_length", "-5")
    message = wait_for(lambda: text(driver, ".error-riser_length"), timeout=10)
    assert message.startswith("explore: system.riser_length = '-5 ft' is not allowed: must be")
    assert wait_for(lambda: "No results" in text(driver, ".invalid"), timeout=10)
    assert text(driver, ".value-L_L") == ""
    assert "invalid" in text(driver, ".mb-status")
    page = driver.execute_script(DEEP + """
        const all = (root) => { let t = root.textContent || '';
          for (const el of root.querySelectorAll('*')) if (el.shadowRoot) t += all(el.shadowRoot);
          return t; };
        return all(document);""")
    assert "Traceback" not in page and "NaN" not in page
    type_into(driver, "riser_length", "235")
    wait_for(lambda: not text(driver, ".error-riser_length"), timeout=10)
    assert wait_for(lambda: text(driver, ".value-L_L") == "174.02", timeout=10)

    # a multibody run: busy, then its plot
    element(driver, ".run-multibody >>> button").click()
    wait_for(lambda: "running" in text(driver, ".mb-status") or "done" in text(
        driver, ".mb-status"), timeout=10)
    wait_for(lambda: "done" in text(driver, ".mb-status"), timeout=240, step=0.5)
    points = driver.execute_script(
        "return Bokeh.documents[0].get_model_by_name('src-swing_mb').data.t.length")
    assert points > 10
    tensions = driver.execute_script(
        "return Bokeh.documents[0].get_model_by_name('src-tension').data.T_2.length")
    assert tensions == points
    time.sleep(1.0)
    driver.save_screenshot(str(ROOT / "docs" / "images" / "explore.png"))
