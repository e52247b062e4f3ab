"""The gait designer (dany.design, dany design): its feasibility checks, its TOML files, and
the page itself driven in headless Chromium (Debian's chromium and chromium-driver, with
Selenium; installed by scripts/test.sh)."""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import socket
import subprocess
import sys
import time

import dany
import pytest
from dany import cli, design
from dany.trajectory import Gait
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

REQUIRE_BROWSER = os.environ.get("DANY_REQUIRE_BROWSER") == "1"


@pytest.fixture(scope="module")
def default_check():
    return design.check({})


def test_the_default_gait_is_feasible(default_check):
    r = default_check
    errors = [q["message"] for q in r["problems"] if q["severity"] == "error"]
    assert r["feasible"] and not errors, errors
    assert r["criterion_share"] >= 0.95
    assert r["worst_margin"] > 0
    assert set(r["use"]) == set(r["joints"]["names"]) and len(r["use"]) == 10
    # Every joint's peak use is a real share of its limits, below 1.
    for name, use in r["use"].items():
        assert 0 <= use["angle"] < 1 and 0 <= use["speed"] < 1 and 0 <= use["torque"] < 1, (name, use)
    assert [name for name, _ in r["joins"]] == ["lift-off", "T_1", "T_m", "T_p", "touch-down (T_s)", "end of step (T)"]


@pytest.mark.parametrize(
    ("change", "kind", "severity"),
    [
        ({"hip_height": 0.125}, "joint_angle", "error"),  # deep knee bend: hip and ankle rolls beyond range
        ({"t_m": 0.06}, "joint_speed", "error"),  # the apex right after lift-off: the leg whips
        ({"t_m": 0.06}, "zmp_criterion", "warning"),  # ... and the ZMP comes within 2 mm of the edge
        ({"lateral_shift": 0.0}, "zmp_outside", "error"),  # no weight shift: the ZMP leaves the stance foot
        ({"hip_height": 0.215}, "unreachable", "error"),  # the legs cannot stretch that far
        ({"lateral_shift": 2.4}, "unreachable", "error"),  # nor that far sideways
    ],
)
def test_each_limit_is_flagged(change, kind, severity):
    r = design.check(change)
    flagged = [q for q in r["problems"] if q["kind"] == kind]
    assert flagged, (kind, [q["message"] for q in r["problems"]])
    assert all(q["severity"] == severity for q in flagged)
    assert all(q["intervals"] for q in flagged if q["kind"] != "unreachable" or r["zmp"] is not None), "each says when"
    if severity == "error":
        assert not r["feasible"]


def test_the_torques_are_reported_against_the_effort(default_check):
    """No static gait the legs can reach loads a servo of the default robot beyond its
    <limit effort>: the largest use is the hip roll's, about half, and grows with the
    lateral shift (the weight held further out)."""
    base = default_check["use"]["left_hip_roll"]["torque"]
    wide = design.check({"lateral_shift": 2.0})["use"]["left_hip_roll"]["torque"]
    assert 0.3 < base < wide < 1.0


@settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    period=st.floats(1.2, 2.4),
    ts_share=st.floats(0.35, 0.6),
    tm_share=st.floats(0.3, 0.7),
    z_fm=st.floats(0.005, 0.02),
    step_length=st.floats(0.01, 0.04),
)
def test_the_cubics_join_smoothly_and_land_at_rest(period, ts_share, tm_share, z_fm, step_length):
    """Whatever the parameters, the chapter's cubics join with continuous position and
    velocity, and the swing foot lands at rest above the floor until T_s: those checks of
    the page never fire on a gait the model accepts (only accelerations may jump)."""
    t_s = ts_share * period
    params = {
        "period": period,
        "t_s": t_s,
        "t_p": t_s,
        "t1": 0.5 * t_s,
        "t_m": tm_share * t_s,
        "z_fm": z_fm,
        "step_length": step_length,
        "steps": 2,
        "t_hold": min(0.2, 0.4 * (period - t_s)),
    }
    try:
        r = design.check(params)
    except dany.DanyError:
        return  # a combination the model refuses (the message names it)
    kinds = {q["kind"] for q in r["problems"]}
    assert not kinds & {"jump_position", "jump_velocity", "touch_down_speed", "touches_floor"}, kinds


def test_bad_parameters_name_themselves():
    with pytest.raises(dany.DanyError, match="t_m"):
        design.check({"t_m": 5.0})


def test_the_toml_round_trip(tmp_path):
    params = {**Gait().params, "t_m": 0.35, "steps": 4, "first_stance": "right"}
    text = design.design_toml(params, {"ge": 40.0, "gu": 0.005})
    path = tmp_path / "g.toml"
    path.write_text(text)
    assert Gait.from_toml(str(path)).params == Gait(**params).params
    assert dany.config.load(path)["walk"]["fuzzy_pd"]["gu"] == 0.005
    # Gait.to_toml writes a whole settings file that reads back to the same gait.
    again = tmp_path / "again.toml"
    Gait(**params).to_toml(str(again))
    assert Gait.from_toml(str(again)).params == Gait(**params).params
    # Errors name the key and the line.
    bad = tmp_path / "bad.toml"
    bad.write_text("[gait]\nt_m = 0.3\nstep_lenght = 0.03\n")
    with pytest.raises(dany.DanyError, match=r"line 3.*step_lenght"):
        Gait.from_toml(str(bad))
    with pytest.raises(dany.DanyError, match="t_m"):
        design.design_toml({**params, "t_m": 9.0})


def test_the_cli_walks_a_saved_design(tmp_path, capsys):
    path = tmp_path / "two.toml"
    path.write_text(design.design_toml({**Gait().params, "steps": 2}))
    assert cli.main(["walk", "--gait", str(path), "--no-plots", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["steps"] == 2 and report["fell"] is False


# ---------------------------------------------------------------------------------------
# The page in a real browser


def _browser() -> tuple[str, str]:
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if chromium and driver:
        return chromium, driver
    message = "chromium and chromium-driver are not installed (bash scripts/test.sh installs them as root)"
    if REQUIRE_BROWSER:
        pytest.fail(message)
    pytest.skip(message)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def page():
    chromium, driver_path = _browser()
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    port = _free_port()
    server = subprocess.Popen(
        [sys.executable, "-m", "dany.cli", "design", "--no-browser", "--port", str(port)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    deadline = time.time() + 60
    while time.time() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            break
        except OSError:
            time.sleep(0.2)
    options = webdriver.ChromeOptions()
    options.binary_location = chromium
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--window-size=1400,1100"):
        options.add_argument(arg)
    browser = webdriver.Chrome(service=Service(driver_path), options=options)
    browser.get(f"http://127.0.0.1:{port}/")
    yield browser
    browser.quit()
    server.terminate()
    server.wait(timeout=10)


def _wait(predicate, timeout: float = 30.0, what: str = ""):
    deadline = time.time() + timeout
    while time.time() < deadline:
        try:
            value = predicate()
        except Exception:
            value = None
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def _field(browser, role: str, name: str):
    from selenium.webdriver.common.by import By

    return browser.find_element(By.CSS_SELECTOR, f'[id=\'{{"name":"{name}","role":"{role}"}}\']')


def _swing_z(browser) -> list[float]:
    # The step plot's fourth trace is the swing foot's z (row 1, column 2).
    return browser.execute_script("return document.querySelector('#graph-step .js-plotly-plot').data[3].y;")


def _type(browser, role: str, name: str, value: str) -> None:
    from selenium.webdriver.common.keys import Keys

    box = _field(browser, role, name)
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(value, Keys.ENTER)


def test_the_page_in_a_browser(page, tmp_path):
    from selenium.webdriver.common.by import By

    browser = page
    _wait(lambda: _swing_z(browser), 60, "the first drawing")
    assert "Feasible" in browser.find_element(By.ID, "verdict").text
    before = _swing_z(browser)
    # The redraw as the page sees it: from the Enter key to Plotly's end of drawing.
    browser.execute_script(
        "window.__redraw = {};"
        "document.querySelector('#graph-step .js-plotly-plot')"
        ".on('plotly_afterplot', () => { window.__redraw.drawn = performance.now(); });"
        "document.addEventListener('keydown', e => {"
        " if (e.key === 'Enter') { window.__redraw = {enter: performance.now()}; } }, true);"
    )
    # Move T_m: the swing foot's trajectory changes and the verdict says why it is no
    # longer feasible (the apex right after lift-off whips the leg beyond its servo speed).
    started = time.perf_counter()
    _type(browser, "input", "t_m", "0.06")
    after = _wait(lambda: (z := _swing_z(browser)) != before and z, 30, "the swing-foot plot to change")
    seen = time.perf_counter() - started
    page_ms = browser.execute_script("return window.__redraw.drawn - window.__redraw.enter;")
    print(
        f"\nredraw after a change of T_m: {page_ms:.0f} ms from the Enter key to the plot drawn "
        f"(the page's clock); {seen * 1e3:.0f} ms as the test saw it (typing and polling included)"
    )
    assert after != before
    assert "Not feasible" in browser.find_element(By.ID, "verdict").text
    assert "speed beyond its limit" in browser.find_element(By.ID, "problems").text
    # An out-of-range value: the field says what is accepted, the last drawing stays.
    _type(browser, "input", "t_m", "99")
    message = _wait(lambda: _field(browser, "msg", "t_m").text, 20, "the range message")
    assert "accepted" in message and _swing_z(browser) == after
    # Back to a feasible design of 2 steps, then simulate it.
    _type(browser, "input", "t_m", "0.4")
    _wait(lambda: "Feasible" in browser.find_element(By.ID, "verdict").text, 20, "a feasible verdict")
    _type(browser, "input", "steps", "2")
    _wait(lambda: browser.find_element(By.ID, "verdict").text.startswith("Feasible (2 steps"), 20, "the 2-step design")
    browser.find_element(By.ID, "simulate").click()
    result = _wait(
        lambda: "Simulated" in (t := browser.find_element(By.ID, "sim-result").text) and t, 180, "the simulation"
    )
    assert "2 of 2 steps" in result and "no fall" in result
    browser.save_screenshot(str(tmp_path / "designer.png"))
    if os.environ.get("DANY_SCREENSHOT"):
        shutil.copy(tmp_path / "designer.png", os.environ["DANY_SCREENSHOT"])
    # Save it, and walk it with the CLI.
    target = tmp_path / "designed.toml"
    from selenium.webdriver.common.keys import Keys

    box = browser.find_element(By.ID, "save-path")
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(str(target))
    browser.find_element(By.ID, "save").click()
    _wait(lambda: "saved to" in browser.find_element(By.ID, "save-msg").text, 20, "the save")
    assert Gait.from_toml(str(target)).params["steps"] == 2
    done = subprocess.run(
        [sys.executable, "-m", "dany.cli", "walk", "--gait", str(target), "--no-plots", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    report = json.loads(done.stdout.strip().splitlines()[-1])
    assert report["steps"] == 2 and report["fell"] is False
    assert pathlib.Path(target).read_text().startswith("# A Dany walker gait")


def test_the_page_loads_a_file_and_resets(page, tmp_path):
    from selenium.webdriver.common.by import By

    browser = page
    _wait(lambda: _swing_z(browser), 60, "the drawing")
    upload = browser.find_element(By.CSS_SELECTOR, "#load input[type=file]")
    bad = tmp_path / "bad.toml"
    bad.write_text("[gait]\nt_m = 0.3\nstep_lenght = 0.03\n")
    upload.send_keys(str(bad))
    message = _wait(
        lambda: "not loaded" in (t := browser.find_element(By.ID, "load-msg").text) and t, 20, "the refusal"
    )
    assert "line 3" in message and "step_lenght" in message
    good = tmp_path / "good.toml"
    good.write_text(design.design_toml({**Gait().params, "t_m": 0.35, "steps": 3}))
    upload = browser.find_element(By.CSS_SELECTOR, "#load input[type=file]")
    upload.send_keys(str(good))
    _wait(lambda: browser.find_element(By.ID, "load-msg").text == "loaded", 20, "the load")
    _wait(lambda: _field(browser, "input", "t_m").get_attribute("value") == "0.35", 20, "the loaded T_m")
    _wait(lambda: "(3 steps" in browser.find_element(By.ID, "verdict").text, 20, "the loaded design drawn")
    browser.find_element(By.ID, "reset").click()
    _wait(lambda: _field(browser, "input", "t_m").get_attribute("value") == "0.4", 20, "the reset")
    _wait(lambda: "(10 steps" in browser.find_element(By.ID, "verdict").text, 20, "the defaults drawn")


def test_dragging_the_t_m_slider_moves_its_box_and_the_plot(page):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    browser = page
    _wait(lambda: _swing_z(browser), 60, "the drawing")
    slider = _field(browser, "slider", "t_m")
    handle = slider.find_element(By.CSS_SELECTOR, "[role='slider']")
    browser.execute_script("arguments[0].scrollIntoView({block: 'center'});", handle)
    box_before = _field(browser, "input", "t_m").get_attribute("value")
    before = _swing_z(browser)
    ActionChains(browser).click_and_hold(handle).move_by_offset(-25, 0).release().perform()
    _wait(lambda: _field(browser, "input", "t_m").get_attribute("value") != box_before, 20, "the box to follow")
    _wait(lambda: _swing_z(browser) != before, 30, "the plot to follow the slider")
    assert float(_field(browser, "input", "t_m").get_attribute("value")) < float(box_before)
