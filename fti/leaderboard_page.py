"""The leaderboard as CSV, as JSON and as one static web page (``fti leaderboard --format csv|json|html``).

All three are made from :func:`suite_tables`, the same ranking as the Markdown table of
:mod:`fti.leaderboard`: results grouped by suite (refused unless their content hashes agree), each suite's
rows ranked 1..n by the headline mean score, each paired by scenario with the suite's best classical law
(:func:`fti.leaderboard.versus_best_classical`, the Markdown table's numbers): a row whose paired difference
has a 95 % CI containing 0 is **tied** with it (:func:`fti.score.tied`) and marked ``=``. A results file of
``"kind": "ceiling"`` (a score estimate no controller is expected to beat) is no row of the ranking: it is
the suite's ceiling, shown above the ranking and in the plot; today's results carry none.

**JSON** (strict JSON, RFC 8259: a missing value is ``null``, never ``NaN``)::

    {"format": "fti-leaderboard", "version": 1,
     "suites": [{"suite", "suite_version", "suite_hash", "score_version", "metrics_version", "seeds",
                 "n_scenarios", "scenarios": [scenario names],
                 "ceiling": a row or null,
                 "best_classical": its controller name or null,
                 "minimum_detectable_difference": points or null (the two best classical laws' comparison),
                 "rows": [{"rank", "tied", "controller", "kind", "note", "n_runs",
                           "versus_best_classical": {"mean_difference", "ci_low", "ci_high",
                                                     "probability_of_improvement", "poi_ci_low",
                                                     "poi_ci_high", "minimum_detectable_difference", "tied"}
                                                    or null (the best classical law itself),
                           "score": {"mean", "ci_low", "ci_high", "iqm"},
                           "failure": {"rate", "ci_low", "ci_high"},           (fractions in [0, 1])
                           "n_scenarios", "n_episodes",
                           "metrics": {name: {"value", "n_missing"}},
                           "scenario_scores": {scenario: mean score over its seeds and runs},
                           "results_file"}, ...]}, ...]}

**CSV**: one line per row of every suite (the ceiling too, with an empty rank), the columns of
:data:`CSV_COLUMNS`; an empty cell is a missing value.

**HTML** (:func:`render_html`): one self-contained page (inline CSS, JavaScript and SVG, nothing fetched):
a tab per suite; a table sortable by any column (click its header); a plot of the scores with their 95 %
CIs (and the ceiling); and the drill-down: the rows ticked in the table show their per-scenario scores and,
for the scenario chosen, the contact force f(t) over the desired force f_d(t), read from each results
file's traces (:func:`fti.evaluation.load_traces`: the first seed, the first training run), each trace cut
to at most :data:`MAX_TRACE_POINTS` points (the minimum and maximum of each time bucket, so a spike stays
visible). A results file without its traces shows its scores and no force plot.
"""

from __future__ import annotations

import csv
import html
import io
import json
import math
from collections import defaultdict

import numpy as np

from fti.leaderboard import COLUMNS, HEADERS, KIND_LABELS, SUITE_ORDER, group_by_suite, versus_best_classical
from fti.leaderboard import _fmt  # a metric value as the Markdown table writes it
from fti_env.validation import ConfigError

FORMAT_NAME = "fti-leaderboard"
FORMAT_VERSION = 2  # 2: ties are statistical (paired CI against the best classical law), not 0.1 apart
MAX_TRACE_POINTS = 400
CSV_COLUMNS = ("suite", "suite_hash", "rank", "tied", "controller", "kind", "note", "score", "score_ci_low",
               "score_ci_high", "vs_best_classical", "vs_ci_low", "vs_ci_high", "poi", "poi_ci_low", "poi_ci_high",
               "iqm", "failure_rate", "failure_ci_low", "failure_ci_high", "n_scenarios",
               "n_episodes", *COLUMNS, *(f"{c}_n_missing" for c in COLUMNS))


# ------------------------------------------------------------------ the ranking, as data

def _note(r: dict) -> str:
    """What the controller column says beside the name (as the Markdown table, without the Markdown)."""
    if r["kind"] == "method":
        s = r["aggregate"]["run_spread"]
        return f"{s['n_runs']} training runs, run headlines {s['min']:.1f}..{s['max']:.1f} (sd {s['std']:.1f})"
    return KIND_LABELS.get(r["kind"], r["kind"])


def _scenario_scores(r: dict) -> dict[str, float]:
    """{scenario: mean score over its episodes (seeds and runs)}, in the order the episodes list them."""
    by: dict[str, list[float]] = defaultdict(list)
    for e in r["episodes"]:
        by[e["scenario"]].append(float(e["score"]))
    return {name: float(np.mean(v)) for name, v in by.items()}


def _row(r: dict) -> dict:
    s = r["aggregate"]["score"]
    return {
        "rank": None, "tied": False, "controller": r["controller"], "kind": r["kind"], "note": _note(r),
        "n_runs": len(r["runs"]), "versus_best_classical": None,
        "score": {"mean": s["mean"], "ci_low": s["ci_low"], "ci_high": s["ci_high"], "iqm": s["iqm"]},
        "failure": {"rate": s["failure_rate"], "ci_low": s["failure_ci_low"], "ci_high": s["failure_ci_high"]},
        "n_scenarios": s["n_scenarios"], "n_episodes": s["n_episodes"],
        "metrics": {c: {"value": r["aggregate"]["metrics"][c]["value"],
                        "n_missing": r["aggregate"]["metrics"][c]["n_missing"]} for c in COLUMNS},
        "scenario_scores": _scenario_scores(r),
        "results_file": r["_path"],
    }


VERSUS_KEYS = ("mean_difference", "ci_low", "ci_high", "probability_of_improvement", "poi_ci_low", "poi_ci_high",
               "minimum_detectable_difference", "tied")


def _rank(rows: list[dict], vs: dict) -> None:
    """Ranks 1..n in headline order; each row's paired comparison with the best classical law (``vs``), tied
    when its difference's CI contains 0 (the best classical law itself: no comparison, not tied)."""
    for i, row in enumerate(rows, 1):
        row["rank"] = i
        p = vs["rows"].get(row["controller"]) if row["controller"] != vs["reference"] else None
        row["versus_best_classical"] = None if p is None else {k: p[k] for k in VERSUS_KEYS}
        row["tied"] = bool(p and p["tied"])


def suite_tables(results: list[dict]) -> list[dict]:
    """Per suite (paper, dev, test first, then by name): its identity, scenario names, ceiling and ranked rows."""
    groups = group_by_suite(results)
    order = sorted(groups, key=lambda s: (SUITE_ORDER.index(s) if s in SUITE_ORDER else len(SUITE_ORDER), s))
    out = []
    for suite in order:
        rs = groups[suite]
        ceilings = [r for r in rs if r["kind"] == "ceiling"]
        if len(ceilings) > 1:
            raise ConfigError(f"suite {suite!r}: more than one ceiling: {[r['_path'] for r in ceilings]}")
        ranked = sorted((r for r in rs if r["kind"] != "ceiling"), key=lambda r: -r["aggregate"]["score"]["mean"])
        rows = [_row(r) for r in ranked]
        vs = versus_best_classical(ranked)
        _rank(rows, vs)
        v = rs[0]
        names = list(dict.fromkeys(e["scenario"] for r in rs for e in r["episodes"]))
        out.append({"suite": suite, "suite_version": v["suite_version"], "suite_hash": v["suite_hash"],
                    "score_version": v["score_version"], "metrics_version": v["metrics_version"],
                    "seeds": v["seeds"], "n_scenarios": v["aggregate"]["score"]["n_scenarios"], "scenarios": names,
                    "ceiling": _row(ceilings[0]) if ceilings else None, "best_classical": vs["reference"],
                    "minimum_detectable_difference": vs["minimum_detectable_difference"], "rows": rows})
    return out


# ------------------------------------------------------------------ CSV and JSON

def render_json(results: list[dict]) -> str:
    """The leaderboard as strict JSON (the module docstring's schema)."""
    from fti.evaluation import strict_json

    return strict_json({"format": FORMAT_NAME, "version": FORMAT_VERSION, "suites": suite_tables(results)}) + "\n"


def _cell(x) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return ""
    if isinstance(x, bool):
        return "true" if x else "false"
    return str(x)


def render_csv(results: list[dict]) -> str:
    """The leaderboard as CSV: one line per row of every suite (:data:`CSV_COLUMNS`)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(CSV_COLUMNS)
    for table in suite_tables(results):
        rows = ([table["ceiling"]] if table["ceiling"] else []) + table["rows"]
        for row in rows:
            s, f, m = row["score"], row["failure"], row["metrics"]
            v = row.get("versus_best_classical") or {}  # none for the best classical law and the ceiling
            w.writerow([_cell(x) for x in (
                table["suite"], table["suite_hash"], row["rank"], row["tied"], row["controller"], row["kind"],
                row["note"], s["mean"], s["ci_low"], s["ci_high"], v.get("mean_difference"), v.get("ci_low"),
                v.get("ci_high"), v.get("probability_of_improvement"), v.get("poi_ci_low"), v.get("poi_ci_high"),
                s["iqm"], f["rate"], f["ci_low"], f["ci_high"],
                row["n_scenarios"], row["n_episodes"], *(m[c]["value"] for c in COLUMNS),
                *(m[c]["n_missing"] for c in COLUMNS))])
    return buf.getvalue()


# ------------------------------------------------------------------ traces for the drill-down

def downsample(t: np.ndarray, y: np.ndarray, max_points: int = MAX_TRACE_POINTS) -> np.ndarray:
    """Indices of at most ``max_points`` samples that keep the shape of y(t): the first and last sample, and
    each of (max_points - 2) / 2 equal time buckets' minimum and maximum, in time order."""
    n = len(t)
    if n <= max_points:
        return np.arange(n)
    keep = {0, n - 1}
    for bucket in np.array_split(np.arange(n), (max_points - 2) // 2):
        values = y[bucket]
        if np.all(np.isnan(values)):
            keep.add(int(bucket[0]))
            continue
        keep.update((int(bucket[np.nanargmin(values)]), int(bucket[np.nanargmax(values)])))
    return np.array(sorted(keep))


def _series(t: np.ndarray, y: np.ndarray) -> dict:
    idx = downsample(t, y)
    return {"t": [round(float(v), 4) for v in t[idx]],
            "y": [round(float(v), 2) if math.isfinite(v) else None for v in y[idx]]}


def _traces(r: dict) -> dict[str, dict] | None:
    """{scenario: {"t", "f", "f_d"}} of the first seed's first run, or None when the results have no traces."""
    from fti.evaluation import load_traces

    try:
        traces = load_traces(r["_path"])
    except ConfigError:
        return None
    out = {}
    for ep, tr in zip(r["episodes"], traces):
        if ep["seed"] != r["seeds"][0] or ep["run"] != 0 or ep["scenario"] in out:
            continue
        t = np.asarray(tr["t_s"], dtype=float)
        out[ep["scenario"]] = {"f": _series(t, np.asarray(tr["f_true_n"], dtype=float)),
                               "f_d": _series(t, np.asarray(tr["f_d_n"], dtype=float)),
                               "end": ep.get("termination_reason")}
    return out


def page_data(results: list[dict]) -> list[dict]:
    """:func:`suite_tables` with each row's traces (``traces``: {scenario: ...} or null) and each suite's f_d
    per scenario (``f_d``: from the longest trace of that scenario)."""
    by_path = {r["_path"]: r for r in results}
    tables = suite_tables(results)
    for table in tables:
        table["f_d"] = {}
        for row in ([table["ceiling"]] if table["ceiling"] else []) + table["rows"]:
            traces = _traces(by_path[row["results_file"]])
            row["traces"] = None if traces is None else {k: {"f": v["f"], "end": v["end"]} for k, v in traces.items()}
            for name, v in (traces or {}).items():
                known = table["f_d"].get(name)
                if known is None or v["f_d"]["t"][-1] > known["t"][-1]:
                    table["f_d"][name] = v["f_d"]
    return tables


# ------------------------------------------------------------------ HTML

def score_plot_svg(table: dict, width: int = 760) -> str:
    """The suite's scores as an inline SVG: one line per row (rank order), a dot at the mean and a bar over the
    95 % CI; the ceiling (when the results carry one) as a dashed vertical line over its CI band."""
    rows, ceiling = table["rows"], table["ceiling"]
    every = rows + ([ceiling] if ceiling else [])
    lo = min(r["score"]["ci_low"] for r in every)
    hi = max(r["score"]["ci_high"] for r in every)
    lo, hi = math.floor(min(lo, 0.0) / 10) * 10, math.ceil(max(hi, 0.0) / 10) * 10
    hi = max(hi, lo + 10)
    left, right, top, line = 260, 20, 24, 18
    height = top + line * len(rows) + 40

    def x(v: float) -> float:
        return left + (v - lo) / (hi - lo) * (width - left - right)

    e = html.escape
    out = [f'<svg class="scoreplot" xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
           f'viewBox="0 0 {width} {height}" role="img" aria-label="scores of suite {e(table["suite"])} with 95% CIs">']
    step = 10 if hi - lo <= 60 else 20 if hi - lo <= 120 else 50
    for v in range(int(lo), int(hi) + 1, step):
        out.append(f'<line x1="{x(v):.1f}" x2="{x(v):.1f}" y1="{top - 6}" y2="{height - 28}" class="grid"/>'
                   f'<text x="{x(v):.1f}" y="{height - 16}" class="tick">{v}</text>')
    out.append(f'<text x="{(left + width - right) / 2:.0f}" y="{height - 2}" class="axis">score '
               f'(mean, 95% CI; 0 = applies no force, 100 = exact)</text>')
    if ceiling:
        c = ceiling["score"]
        band = max(x(c["ci_high"]) - x(c["ci_low"]), 1.0)
        out.append(f'<rect x="{x(c["ci_low"]):.1f}" y="{top - 6}" width="{band:.1f}" '
                   f'height="{line * len(rows) + 6}" class="ceilband"/>'
                   f'<line x1="{x(c["mean"]):.1f}" x2="{x(c["mean"]):.1f}" y1="{top - 6}" '
                   f'y2="{top + line * len(rows)}" class="ceiling"/>'
                   f'<text x="{x(c["mean"]):.1f}" y="{top - 10}" class="ceiltext">ceiling {c["mean"]:.1f}</text>')
    for i, r in enumerate(rows):
        y = top + line * i + line / 2
        s = r["score"]
        rank = f'{r["rank"]}{"=" if r["tied"] else ""}'
        out.append(f'<text x="{left - 8}" y="{y + 4:.1f}" class="name">{e(rank)} {e(r["controller"])}</text>'
                   f'<line x1="{x(s["ci_low"]):.1f}" x2="{x(s["ci_high"]):.1f}" y1="{y:.1f}" y2="{y:.1f}" class="ci"/>'
                   f'<circle cx="{x(s["mean"]):.1f}" cy="{y:.1f}" r="4" class="mean">'
                   f'<title>{e(r["controller"])}: {s["mean"]:.1f} [{s["ci_low"]:.1f}, {s["ci_high"]:.1f}]</title>'
                   f'</circle>')
    out.append("</svg>")
    return "".join(out)


def _td(text: str, value, cls: str = "") -> str:
    """A cell showing ``text`` and sorting by ``value`` (a number, a string, or None: last)."""
    v = "" if value is None else (f"{value:.10g}" if isinstance(value, (int, float)) else str(value))
    c = f' class="{cls}"' if cls else ""
    return f'<td data-v="{html.escape(v)}"{c}>{text}</td>'


def _table_row(row: dict, ceiling: bool = False) -> str:
    e = html.escape
    s, f = row["score"], row["failure"]
    rank = "ceiling" if ceiling else f'{row["rank"]}{"=" if row["tied"] else ""}'
    name = f'<code>{e(row["controller"])}</code>' + (f' <span class="note">({e(row["note"])})</span>'
                                                     if row["note"] else "")
    if row["traces"] is None:
        name += ' <span class="note">(no traces)</span>'
    cells = [
        f'<td><input type="checkbox" class="pick" aria-label="show {e(row["controller"])} by scenario"></td>',
        _td(e(rank), -1 if ceiling else row["rank"], "tied" if row["tied"] else ""),
        _td(name, row["controller"]),
        _td(f'{s["mean"]:.1f} <span class="ci">[{s["ci_low"]:.1f}, {s["ci_high"]:.1f}]</span>', s["mean"]),
        _td(f'{100 * f["rate"]:.0f}% <span class="ci">[{100 * f["ci_low"]:.0f}, {100 * f["ci_high"]:.0f}]</span>',
            f["rate"]),
        _td(f'{s["iqm"]:.1f}', s["iqm"]),
        _td(f'{row["n_scenarios"]} / {row["n_episodes"]}', row["n_episodes"]),
    ]
    for c in COLUMNS:
        m = row["metrics"][c]
        text = e(_fmt(m["value"])) + (f' <span class="na">({m["n_missing"]} n/a)</span>' if m["n_missing"] else "")
        cells.append(_td(text, m["value"]))
    cls = ' class="ceilrow"' if ceiling else ""
    return f'<tr data-controller="{e(row["controller"])}"{cls}>' + "".join(cells) + "</tr>"


def _suite_panel(table: dict, index: int) -> str:
    e = html.escape
    heads = ["", "rank", "controller", "score [95% CI]", "failed [95% CI]", "IQM", "scenarios / episodes",
             *HEADERS]
    types = ["", "num", "str", "num", "num", "num", "num", *(["num"] * len(HEADERS))]
    th = "".join(f'<th data-col="{i}" data-type="{t}"{" class=sortable" if t else ""}>{e(h)}</th>'
                 for i, (h, t) in enumerate(zip(heads, types)))
    body = (_table_row(table["ceiling"], ceiling=True) if table["ceiling"] else "") + \
        "".join(_table_row(r) for r in table["rows"])
    ties = (f' <b>=</b> marks rows tied with the best classical law <code>{e(table["best_classical"])}</code> '
            f'(their paired difference\'s 95% CI contains 0).' if any(r["tied"] for r in table["rows"]) else "")
    if table["minimum_detectable_difference"] is not None:
        ties += f' Minimum detectable difference: {table["minimum_detectable_difference"]:.2f} points.'
    meta = (f'v{table["suite_version"]}, hash <code>{e(table["suite_hash"])}</code>, '
            f'score v{e(str(table["score_version"]))}, metrics v{e(str(table["metrics_version"]))}, '
            f'seeds {e(str(table["seeds"]))}; {table["n_scenarios"]} scenarios')
    hidden = "" if index == 0 else " hidden"
    return f'''<section class="panel" id="panel-{index}" data-suite="{e(table["suite"])}"{hidden}>
<h2>Suite <code>{e(table["suite"])}</code></h2>
<p class="meta">{meta}.{ties}
Click a header to sort; tick rows to see them by scenario below.</p>
<div class="scroll"><table class="board"><thead><tr>{th}</tr></thead><tbody>{body}</tbody></table></div>
<h3>Scores with their 95% CIs</h3>
{score_plot_svg(table)}
<h3>By scenario</h3>
<p class="hint">Tick rows in the table. Choose a scenario (or click its line) for the force over time.</p>
<div class="drill">
<div class="scroll"><table class="byscenario"></table></div>
<div><label>scenario <select class="scenario"></select></label>
<div class="forceplot"></div><div class="legend"></div></div>
</div>
</section>'''


_CSS = """
body{font:14px/1.4 system-ui,-apple-system,"Segoe UI",sans-serif;margin:1.2em 2em;color:#222;background:#fff}
h1{font-size:1.5em;margin:.2em 0}h2{font-size:1.2em}h3{font-size:1.05em;margin:1.2em 0 .3em}
.intro,.meta,.hint{max-width:70em;color:#444}
.tabs{margin:1em 0 .5em;border-bottom:2px solid #2b6cb0}
.tabs button{font:inherit;padding:.4em 1.2em;border:1px solid #bbb;border-bottom:none;background:#f2f2f2;
 cursor:pointer;margin-right:.2em;border-radius:4px 4px 0 0}
.tabs button[aria-selected=true]{background:#2b6cb0;color:#fff;border-color:#2b6cb0}
.scroll{overflow-x:auto}
table{border-collapse:collapse;font-size:13px}
th,td{border:1px solid #ddd;padding:3px 7px;text-align:right;white-space:nowrap}
.board td:nth-child(3),.board th:nth-child(3),.byscenario td:first-child{text-align:left}
th{background:#f4f6f8;position:sticky;top:0}
th.sortable{cursor:pointer}th.sortable:hover{background:#e2e8f0}
th[aria-sort=ascending]::after{content:" \\25B2"}th[aria-sort=descending]::after{content:" \\25BC"}
tbody tr:nth-child(even){background:#fafafa}tr.picked{background:#fff7d6!important}
tr.ceilrow{background:#eef6ee!important;font-style:italic}
td.tied{color:#b7791f;font-weight:bold}
.ci,.note,.na{color:#777;font-size:.9em}.na{color:#c53030}
svg text{font:12px system-ui,sans-serif}
.scoreplot .grid{stroke:#e2e2e2}.scoreplot .tick{text-anchor:middle;fill:#555}
.scoreplot .axis{text-anchor:middle;fill:#333}.scoreplot .name{text-anchor:end;fill:#222}
.scoreplot .ci{stroke:#2b6cb0;stroke-width:3}.scoreplot .mean{fill:#1a365d}
.scoreplot .ceiling{stroke:#2f855a;stroke-width:2;stroke-dasharray:6 3}.ceilband{fill:#c6f6d5;opacity:.6}
.scoreplot .ceiltext{fill:#2f855a;text-anchor:middle}
.drill{display:flex;flex-wrap:wrap;gap:1.5em;align-items:flex-start}
.byscenario tr{cursor:pointer}.byscenario tr.chosen{background:#e6f0fb!important}
.forceplot svg{border:1px solid #ddd;background:#fff}
.legend span{display:inline-block;margin-right:1em;font-size:12px}
.legend i{display:inline-block;width:18px;height:3px;vertical-align:middle;margin-right:4px}
"""

# The page's script: tabs, sorting, and the drill-down (per-scenario scores, the force plot as SVG).
_JS = r"""
const DATA = JSON.parse(document.getElementById('fti-data').textContent);
const COLORS = ['#1f77b4','#ff7f0e','#2ca02c','#d62728','#9467bd','#8c564b','#e377c2','#7f7f7f','#bcbd22','#17becf'];
const SVGNS = 'http://www.w3.org/2000/svg';

function showTab(i) {
  document.querySelectorAll('.tabs button').forEach((b, j) => b.setAttribute('aria-selected', String(i === j)));
  document.querySelectorAll('.panel').forEach((p, j) => { p.hidden = i !== j; });
}

function sortTable(th) {
  const table = th.closest('table'), body = table.tBodies[0], col = Number(th.dataset.col);
  const asc = th.getAttribute('aria-sort') !== 'ascending';
  table.querySelectorAll('th').forEach(h => h.removeAttribute('aria-sort'));
  th.setAttribute('aria-sort', asc ? 'ascending' : 'descending');
  const key = tr => tr.cells[col].dataset.v;
  const rows = Array.from(body.rows);
  rows.sort((a, b) => {
    const x = key(a), y = key(b);
    if (x === '' || y === '') return (x === '') - (y === '');   // missing values last, either way
    const d = th.dataset.type === 'num' ? Number(x) - Number(y) : x.localeCompare(y);
    return asc ? d : -d;
  });
  rows.forEach(r => body.appendChild(r));
}

// about n round tick values (steps of 1, 2 or 5 times a power of ten) from lo to hi
function ticks(lo, hi, n) {
  const raw = (hi - lo) / n, mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = [1, 2, 5, 10].map(m => m * mag).find(s => s >= raw);
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) out.push(Number(v.toPrecision(6)));
  return out;
}

function el(name, attrs, parent) {
  const e = document.createElementNS(SVGNS, name);
  for (const k in attrs) e.setAttribute(k, attrs[k]);
  if (parent) parent.appendChild(e);
  return e;
}

// the suite's rows (the ceiling first) in rank order: a row's colour is its place here, whatever the sorting
function rowsOf(suite) {
  return (suite.ceiling ? [suite.ceiling] : []).concat(suite.rows);
}

function drill(panel) {
  const suite = DATA[Number(panel.id.split('-')[1])];
  const ticked = new Set(Array.from(panel.querySelectorAll('.board tbody tr'))
    .filter(tr => tr.querySelector('.pick').checked).map(tr => tr.dataset.controller));
  const picked = rowsOf(suite).map((r, i) => ({r: r, color: COLORS[i % COLORS.length]}))
    .filter(p => ticked.has(p.r.controller));
  panel.querySelectorAll('.board tbody tr')
    .forEach(tr => tr.classList.toggle('picked', tr.querySelector('.pick').checked));
  const select = panel.querySelector('select.scenario');
  const scenario = select.value;
  // per-scenario scores of the picked rows
  const t = panel.querySelector('table.byscenario');
  t.innerHTML = '';
  const head = t.createTHead().insertRow();
  ['scenario'].concat(picked.map(p => p.r.controller)).forEach(h => {
    const th = document.createElement('th'); th.textContent = h; head.appendChild(th);
  });
  const body = t.createTBody();
  suite.scenarios.forEach(name => {
    const tr = body.insertRow();
    tr.dataset.scenario = name;
    if (name === scenario) tr.classList.add('chosen');
    tr.insertCell().textContent = name;
    picked.forEach(p => {
      const v = p.r.scenario_scores[name];
      tr.insertCell().textContent = v === undefined || v === null ? 'n/a' : v.toFixed(1);
    });
    tr.addEventListener('click', () => { select.value = name; drill(panel); });
  });
  forcePlot(panel, suite, picked, scenario);
}

function forcePlot(panel, suite, picked, scenario) {
  const box = panel.querySelector('.forceplot'), legend = panel.querySelector('.legend');
  box.innerHTML = ''; legend.innerHTML = '';
  const fd = suite.f_d[scenario];
  const lines = picked.map(p => ({r: p.r, color: p.color, tr: p.r.traces ? p.r.traces[scenario] : undefined}));
  if (!fd) { box.textContent = 'No traces for ' + scenario + ' in these results.'; return; }
  const W = 620, H = 300, L = 48, R = 12, T = 12, B = 36;
  const tEnd = fd.t[fd.t.length - 1];
  // the force axis holds f_d with 60 % headroom and every trace that ran the whole episode
  let fMax = 1.6 * Math.max(...fd.y.filter(v => v !== null));
  lines.forEach(l => {
    if (l.tr && l.tr.f.t[l.tr.f.t.length - 1] >= tEnd - 1e-9)
      fMax = Math.max(fMax, ...l.tr.f.y.filter(v => v !== null));
  });
  fMax = Math.max(fMax, 1);
  const fMin = -0.05 * fMax;
  const X = v => L + v / tEnd * (W - L - R), Y = v => T + (fMax - v) / (fMax - fMin) * (H - T - B);
  const svg = el('svg', {width: W, height: H, viewBox: `0 0 ${W} ${H}`, class: 'force'}, box);
  const clip = el('clipPath', {id: panel.id + '-clip'}, el('defs', {}, svg));
  el('rect', {x: L, y: T, width: W - L - R, height: H - T - B}, clip);
  ticks(0, tEnd, 6).forEach(tv => {
    el('line', {x1: X(tv), x2: X(tv), y1: T, y2: H - B, stroke: '#eee'}, svg);
    el('text', {x: X(tv), y: H - B + 14, 'text-anchor': 'middle', fill: '#555'}, svg).textContent = String(tv);
  });
  ticks(fMin, fMax, 5).forEach(fv => {
    el('line', {x1: L, x2: W - R, y1: Y(fv), y2: Y(fv), stroke: '#eee'}, svg);
    el('text', {x: L - 4, y: Y(fv) + 4, 'text-anchor': 'end', fill: '#555'}, svg).textContent = String(fv);
  });
  el('text', {x: (L + W - R) / 2, y: H - 4, 'text-anchor': 'middle'}, svg).textContent = 't [s]';
  el('text', {x: 12, y: (T + H - B) / 2, 'text-anchor': 'middle', transform: `rotate(-90 12 ${(T + H - B) / 2})`},
     svg).textContent = 'contact force [N]';
  el('rect', {x: L, y: T, width: W - L - R, height: H - T - B, fill: 'none', stroke: '#999'}, svg);
  const path = s => s.t.map((tv, i) => s.y[i] === null ? null : `${X(tv).toFixed(1)},${Y(s.y[i]).toFixed(1)}`)
    .filter(p => p !== null).join(' ');
  const drawn = el('g', {'clip-path': `url(#${panel.id}-clip)`}, svg);
  lines.forEach(l => {
    if (l.tr) el('polyline', {points: path(l.tr.f), fill: 'none', stroke: l.color, 'stroke-width': 1.4,
                              class: 'trace', 'data-controller': l.r.controller}, drawn);
  });
  el('polyline', {points: path(fd), fill: 'none', stroke: '#000', 'stroke-width': 1.2, 'stroke-dasharray': '6 3',
                  class: 'fd'}, drawn);
  const item = (color, text, dash) => {
    const s = document.createElement('span'), i = document.createElement('i');
    i.style.background = dash ? 'repeating-linear-gradient(90deg,#000 0 6px,transparent 6px 9px)' : color;
    s.appendChild(i); s.appendChild(document.createTextNode(text)); legend.appendChild(s);
  };
  item('#000', 'f_d (desired)', true);
  lines.forEach(l => item(l.color, 'f ' + l.r.controller + (l.tr ? (l.tr.end ? ' (' + l.tr.end + ')' : '')
                                                              : ' (no traces)'), false));
}

document.querySelectorAll('.tabs button').forEach((b, i) => b.addEventListener('click', () => showTab(i)));
document.querySelectorAll('th.sortable').forEach(th => th.addEventListener('click', () => sortTable(th)));
document.querySelectorAll('.panel').forEach((panel, i) => {
  const select = panel.querySelector('select.scenario');
  DATA[i].scenarios.forEach(name => {
    const o = document.createElement('option'); o.value = name; o.textContent = name; select.appendChild(o);
  });
  select.addEventListener('change', () => drill(panel));
  panel.querySelectorAll('.pick').forEach(c => c.addEventListener('change', () => drill(panel)));
  // start with the leader ticked, so the drill-down shows something
  const first = Array.from(panel.querySelectorAll('.board tbody tr')).find(tr => !tr.classList.contains('ceilrow'));
  if (first) first.querySelector('.pick').checked = true;
  drill(panel);
});
"""


def render_html(results: list[dict], title: str = "fti leaderboard") -> str:
    """The leaderboard as one self-contained HTML page (the module docstring says what it holds)."""
    tables = page_data(results)
    e = html.escape
    tabs = "".join(f'<button type="button" role="tab" aria-selected="{str(i == 0).lower()}" '
                   f'data-suite="{e(t["suite"])}">{e(t["suite"])}</button>' for i, t in enumerate(tables))
    panels = "\n".join(_suite_panel(t, i) for i, t in enumerate(tables))
    # inside <script>, "</" could close the element: JSON allows the escaped form "<\/"
    # compact strict JSON (a missing value is already null: the results files are strict, traces made so)
    data = json.dumps(tables, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>{e(title)}</title><style>{_CSS}</style></head>
<body>
<h1>{e(title)}</h1>
<p class="intro">Per episode, score = 100 (1 - RMS(f - f_d) / RMS(f_d)) over the whole episode: 100 = zero force
error, 0 = applies no force, floor -100, a failed episode at the floor. Ranked by the mean over scenarios of the
seed-mean score with a 95% bootstrap CI (scenarios resampled, seeds nested); <i>failed</i> is the mean over
scenarios of each scenario's fraction of failed episodes, with a Wilson 95% CI; IQM (secondary) is over the
scenario means. Metric columns: mean over scenarios of the seed-mean, "(k n/a)" = k episodes without a value.
Results are ranked together only when their suite content hash agrees. Definitions: docs/benchmark.md.</p>
<nav class="tabs" role="tablist">{tabs}</nav>
{panels}
<script type="application/json" id="fti-data">{data}</script>
<script>{_JS}</script>
</body></html>
"""


RENDERERS = {"csv": render_csv, "json": render_json, "html": render_html}


def render_format(results: list[dict], fmt: str) -> str:
    """The leaderboard of ``results`` in ``fmt`` (csv, json or html)."""
    return RENDERERS[fmt](results)
