"""`fti leaderboard --format csv|json|html`: the formats' content, and the web page opened in a real headless
browser (Debian's chromium through its chromedriver; skipped, with the reason, where they are absent)."""

import copy
import csv
import io
import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
import yaml
from conftest import short_scenario

from fti.cli import main
from fti.leaderboard import read_results
from fti.leaderboard_page import (CSV_COLUMNS, MAX_TRACE_POINTS, downsample, render_csv, render_html, render_json,
                                  suite_tables)

CHROMIUM, CHROMEDRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"
PAPER = ("lee_buss:paper", "pure_impedance:paper")  # the paper's gains fail at once: fast episodes


@pytest.fixture(scope="session")
def boards(tmp_path_factory):
    """Real results: two fast controllers on the paper suite, and on a small second suite ('mini': two
    paper presets cut to 1 s) the same two and lee_buss:tuned without its traces file."""
    root = tmp_path_factory.mktemp("boards")
    mini = root / "mini.yaml"
    mini.write_text(yaml.safe_dump({"name": "mini", "version": 1, "seeds": [0], "scenarios": [
        short_scenario(name, 1.0).to_config() for name in ("paper/fig6", "paper/fig7")]}))
    assert main(["eval", *PAPER, "--suite", "paper", "--backend", "batched", "--quiet",
                 "--out-dir", str(root / "paper")]) == 0
    assert main(["eval", *PAPER, "--suite", str(mini), "--backend", "batched", "--quiet",
                 "--out-dir", str(root / "mini")]) == 0
    assert main(["eval", "lee_buss:tuned", "--suite", str(mini), "--quiet", "--no-traces",
                 "--out", str(root / "mini" / "lee_buss-tuned.json")]) == 0
    paths = sorted((root / "paper").glob("*.json")) + sorted((root / "mini").glob("*.json"))
    return root, [read_results(p) for p in paths]


# ------------------------------------------------------------------ CSV and JSON (no browser)

def test_json_is_strict_and_ranks_as_the_markdown(boards, capsys):
    root, results = boards
    assert main(["leaderboard", str(root / "paper"), str(root / "mini"), "--format", "json"]) == 0
    text = capsys.readouterr().out

    def refuse(name):
        raise AssertionError(f"non-standard JSON constant {name}")

    board = json.loads(text, parse_constant=refuse)
    assert board["format"] == "fti-leaderboard" and board["version"] == 2
    assert [s["suite"] for s in board["suites"]] == ["paper", "mini"]
    paper = board["suites"][0]
    assert [r["controller"] for r in paper["rows"]] == ["pure_impedance:paper", "lee_buss:paper"]
    assert [r["rank"] for r in paper["rows"]] == [1, 2]
    assert paper["ceiling"] is None and len(paper["scenarios"]) == 7
    by_name = {r["controller"]: r for r in results if r["suite"] == "paper"}
    for row in paper["rows"]:
        s = by_name[row["controller"]]["aggregate"]["score"]
        assert row["score"]["mean"] == s["mean"] and row["failure"]["ci_high"] == s["failure_ci_high"]
        assert set(row["scenario_scores"]) == set(paper["scenarios"])
    # a metric without a value is null (the paper's gains never settle)
    assert paper["rows"][1]["metrics"]["settling_time"] == {"value": None, "n_missing": 7}
    assert "NaN" not in text


def test_csv_has_a_line_per_row_and_empty_cells_for_missing_values(boards, tmp_path):
    root, results = boards
    out = tmp_path / "board.csv"
    assert main(["leaderboard", str(root / "paper"), str(root / "mini"), "--format", "csv", "--out", str(out)]) == 0
    rows = list(csv.DictReader(io.StringIO(out.read_text())))
    assert list(rows[0]) == list(CSV_COLUMNS)
    assert [(r["suite"], r["controller"]) for r in rows] == [
        ("paper", "pure_impedance:paper"), ("paper", "lee_buss:paper"),
        ("mini", "lee_buss:tuned"), ("mini", "pure_impedance:paper"), ("mini", "lee_buss:paper")]
    failing = rows[1]
    assert failing["settling_time"] == "" and failing["settling_time_n_missing"] == "7"
    assert float(failing["score"]) == -100.0 and float(failing["failure_rate"]) == 1.0
    assert render_csv(results) == out.read_text()


def _fake(results: dict, controller: str, mean: float, kind: str = "controller") -> dict:
    """A copy of a results dict with another name, kind and headline mean."""
    r = copy.deepcopy(results)
    r["controller"], r["kind"] = controller, kind
    r["aggregate"]["score"].update(mean=mean, ci_low=mean - 1, ci_high=mean + 1)
    return r


def test_ties_are_statistical_and_ranks_run_1_to_n(boards):
    """Tied = the paired difference against the best classical law has a 95 % CI containing 0 (the
    Markdown's rule, fti.leaderboard.versus_best_classical): here every row holds the same episodes under
    another name and headline, so each differs from the reference by exactly 0, whatever its headline."""
    base = [r for r in boards[1] if r["suite"] == "paper"][0]
    table = suite_tables([_fake(base, "a", 90.04), _fake(base, "b", 89.96), _fake(base, "c", 80.0),
                          _fake(base, "d", 95.0, kind="method")])[0]
    assert table["best_classical"] == "a"  # the best-ranked fixed controller; d is a learned method
    assert [(r["controller"], r["rank"], r["tied"]) for r in table["rows"]] == [
        ("d", 1, True), ("a", 2, False), ("b", 3, True), ("c", 4, True)]
    assert table["rows"][1]["versus_best_classical"] is None
    assert table["rows"][2]["versus_best_classical"]["mean_difference"] == 0.0


def test_a_ceiling_is_drawn_and_not_ranked(boards):
    base = [r for r in boards[1] if r["suite"] == "paper"][0]
    results = [_fake(base, "a", 50.0), _fake(base, "oracle", 94.9, kind="ceiling")]
    table = suite_tables(results)[0]
    assert [r["controller"] for r in table["rows"]] == ["a"] and table["ceiling"]["controller"] == "oracle"
    page = render_html(results)
    assert 'class="ceiling"' in page and "ceiling 94.9" in page and 'class="ceilrow"' in page
    assert 'class="ceiling"' not in render_html([results[0]])  # none today: none drawn


def test_downsample_keeps_the_ends_and_a_spike():
    t = np.arange(5001) / 500
    y = np.full(t.size, 50.0)
    y[1234] = 300.0
    idx = downsample(t, y)
    assert idx.size <= MAX_TRACE_POINTS and idx[0] == 0 and idx[-1] == t.size - 1 and 1234 in idx
    assert np.all(np.diff(idx) > 0)
    assert downsample(t[:100], y[:100]).tolist() == list(range(100))


def test_the_page_is_self_contained(boards):
    page = render_html(boards[1])
    # nothing fetched: no external script, style, image or link; the only URL is the SVG namespace
    for tag in ("<link", "<img", "<iframe", "src=", "@import", "url(http"):
        assert tag not in page
    assert page.replace("http://www.w3.org/2000/svg", "").count("http") == 0
    # every trace cut to at most MAX_TRACE_POINTS points, the traces kept in the page's data
    data = json.loads(page.split('<script type="application/json" id="fti-data">')[1].split("</script>")[0])
    traces = [tr["f"] for s in data for r in s["rows"] if r["traces"] for tr in r["traces"].values()]
    assert len(traces) == 2 * 7 + 2 * 2
    assert all(len(tr["t"]) == len(tr["y"]) <= MAX_TRACE_POINTS for tr in traces)
    no_traces = [r for s in data for r in s["rows"] if r["traces"] is None]
    assert [r["controller"] for r in no_traces] == ["lee_buss:tuned"]


# ------------------------------------------------------------------ the page in a headless browser

@pytest.fixture(scope="module")
def browser():
    if not (os.access(CHROMIUM, os.X_OK) and os.access(CHROMEDRIVER, os.X_OK)):
        pytest.skip(f"no headless browser: needs Debian's chromium and chromium-driver ({CHROMIUM}, "
                    f"{CHROMEDRIVER}; apt-get install chromium chromium-driver)")
    from selenium import webdriver  # the test extra: not skipped when missing
    from selenium.webdriver.chrome.service import Service

    profile = tempfile.mkdtemp(prefix="fti-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 f"--user-data-dir={profile}", "--window-size=1400,1800"):
        options.add_argument(flag)
    # the system chromedriver, named: Selenium Manager (which downloads drivers) never runs
    driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
    try:
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)


def _body_rows(panel):
    from selenium.webdriver.common.by import By

    return [tr.get_attribute("data-controller") for tr in panel.find_elements(By.CSS_SELECTOR, ".board tbody tr")]


def test_the_page_in_a_browser(boards, browser, tmp_path):
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select

    root, results = boards
    page = tmp_path / "LEADERBOARD.html"
    assert main(["leaderboard", str(root / "paper"), str(root / "mini"), "--format", "html", "--out", str(page)]) == 0
    browser.get(page.as_uri())
    assert browser.execute_script("return typeof DATA") == "object"  # the script ran
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors

    paper, mini = browser.find_elements(By.CSS_SELECTOR, "section.panel")
    assert paper.is_displayed() and not mini.is_displayed()
    # the rows, ranked, with the score and its CI as in the results
    assert _body_rows(paper) == ["pure_impedance:paper", "lee_buss:paper"]
    s = next(r for r in results if r["suite"] == "paper" and r["controller"] == "pure_impedance:paper")
    s = s["aggregate"]["score"]
    first = paper.find_elements(By.CSS_SELECTOR, ".board tbody tr")[0].text
    assert f"{s['mean']:.1f} [{s['ci_low']:.1f}, {s['ci_high']:.1f}]" in first
    assert len(paper.find_elements(By.CSS_SELECTOR, "svg.scoreplot circle.mean")) == 2

    # sorting: the score column, ascending then descending; the controller column by name
    score_th = paper.find_element(By.XPATH, ".//thead//th[starts-with(normalize-space(.), 'score')]")
    score_th.click()
    assert score_th.get_attribute("aria-sort") == "ascending"
    assert _body_rows(paper) == ["lee_buss:paper", "pure_impedance:paper"]
    score_th.click()
    assert _body_rows(paper) == ["pure_impedance:paper", "lee_buss:paper"]
    paper.find_element(By.XPATH, ".//thead//th[normalize-space(.)='controller']").click()
    assert _body_rows(paper) == ["lee_buss:paper", "pure_impedance:paper"]

    # drill-down: the leader is ticked at the start; tick the other row and choose fig11
    assert len(paper.find_elements(By.CSS_SELECTOR, ".forceplot polyline.trace")) == 1
    paper.find_element(By.CSS_SELECTOR, 'tr[data-controller="lee_buss:paper"] input.pick').click()
    Select(paper.find_element(By.CSS_SELECTOR, "select.scenario")).select_by_visible_text("paper/fig11")
    lines = paper.find_elements(By.CSS_SELECTOR, ".forceplot polyline.trace")
    assert sorted(x.get_attribute("data-controller") for x in lines) == ["lee_buss:paper", "pure_impedance:paper"]
    assert len(paper.find_elements(By.CSS_SELECTOR, ".forceplot polyline.fd")) == 1
    # the per-scenario scores of both picked rows, the chosen scenario marked
    table = paper.find_element(By.CSS_SELECTOR, "table.byscenario")
    assert len(table.find_elements(By.CSS_SELECTOR, "tbody tr")) == 7
    assert len(table.find_elements(By.CSS_SELECTOR, "thead th")) == 3
    assert table.find_element(By.CSS_SELECTOR, "tr.chosen").get_attribute("data-scenario") == "paper/fig11"
    # f_d spans the whole episode (10 s), as wide as the longest trace, not the 0.15 s of the failing one
    fd = paper.find_element(By.CSS_SELECTOR, ".forceplot polyline.fd").get_attribute("points").split()
    full = [x for x in lines if x.get_attribute("data-controller") == "pure_impedance:paper"][0]
    short = [x for x in lines if x.get_attribute("data-controller") == "lee_buss:paper"][0]
    def last_x(points: str) -> float:  # "x,y x,y ...": the x of the last point, in pixels
        return float(points.split()[-1].split(",")[0])

    first_x = float(fd[0].split(",")[0])
    end_fd, end_full, end_short = (last_x(x.get_attribute("points")) for x in
                                   (paper.find_element(By.CSS_SELECTOR, ".forceplot polyline.fd"), full, short))
    assert end_fd == pytest.approx(end_full) and end_short - first_x < 0.05 * (end_fd - first_x)

    # tabs: the second suite; its row without traces shows its scores and says it has no traces
    browser.find_element(By.CSS_SELECTOR, '.tabs button[data-suite="mini"]').click()
    assert mini.is_displayed() and not paper.is_displayed()
    assert _body_rows(mini) == ["lee_buss:tuned", "pure_impedance:paper", "lee_buss:paper"]
    assert "(no traces)" in mini.find_element(By.CSS_SELECTOR, ".legend").text
    assert len(mini.find_elements(By.CSS_SELECTOR, ".forceplot polyline.trace")) == 0
    assert mini.find_elements(By.CSS_SELECTOR, ".forceplot polyline.fd")  # f_d from the other rows' traces
    mini.find_element(By.CSS_SELECTOR, 'tr[data-controller="pure_impedance:paper"] input.pick').click()
    assert len(mini.find_elements(By.CSS_SELECTOR, ".forceplot polyline.trace")) == 1

    # a screenshot that is not blank
    browser.find_element(By.CSS_SELECTOR, '.tabs button[data-suite="paper"]').click()
    shot = tmp_path / "leaderboard.png"
    assert browser.save_screenshot(str(shot))
    from PIL import Image

    with Image.open(shot) as img:
        colours = img.convert("RGB").getcolors(maxcolors=1 << 20)
    assert colours is not None and len(colours) > 50, f"{shot}: {len(colours or [])} colours"
    if os.environ.get("FTI_SCREENSHOT"):  # keep it to look at
        shutil.copy(shot, os.environ["FTI_SCREENSHOT"])
