"""The one-page HTML run report: what ``hybridsim run`` did, on one page a browser
opens from disk with no server — status, run summary, pot listing, setup checks,
overload lamps, pacing and events, and the run's PNG plots beside it.

The page is written from the same data as the JSON summary (nothing recomputed), with
every value escaped.  The plots are linked by file name (they sit in the same folder),
so the folder can be moved or zipped whole.  A few lines of script count the plots that
loaded and say so at the top when one is missing (``data-images`` on ``<body>`` holds
"loaded/total", which the test reads in headless Chromium).
"""
from __future__ import annotations

import html
import math
from pathlib import Path
from typing import Any, Iterable, Mapping

from .files import write_text

STYLE = """
body { font-family: system-ui, sans-serif; margin: 1.5em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.4em; margin-bottom: 0.2em; } h2 { font-size: 1.1em; margin-top: 1.6em; }
.status { padding: 0.4em 0.8em; border-radius: 4px; display: inline-block; font-weight: bold; }
.ok { background: #dff3df; } .bad { background: #f8d7d7; } .warn { background: #fff1c9; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.4em 0; }
th, td { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
img { max-width: 100%; border: 1px solid #ddd; margin: 0.4em 0; }
#missing { display: none; } .note { color: #666; font-size: 0.85em; }
"""

SCRIPT = """
window.addEventListener('load', function () {
  var imgs = document.querySelectorAll('img'), ok = 0;
  imgs.forEach(function (im) { if (im.complete && im.naturalWidth > 0) ok++; });
  document.body.dataset.images = ok + '/' + imgs.length;
  if (ok < imgs.length) {
    var m = document.getElementById('missing');
    m.textContent = (imgs.length - ok) + ' of ' + imgs.length + ' plots could not be loaded '
      + '(keep the PNG files beside this page).';
    m.style.display = 'block';
  }
});
"""


def _fmt(v: Any) -> str:
    if isinstance(v, bool) or v is None:
        return "–" if v is None else ("yes" if v else "no")
    if isinstance(v, float):
        return "–" if not math.isfinite(v) else f"{v:.6g}"
    if isinstance(v, (list, tuple)):
        return ", ".join(_fmt(x) for x in v)
    if isinstance(v, dict):
        return ", ".join(f"{k}: {_fmt(x)}" for k, x in v.items())
    return str(v)


def _table(header: Iterable[str], rows: Iterable[Iterable[Any]], table_id: str = "") -> str:
    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = []
    for r in rows:
        cells = []
        for v in r:
            cls = ' class="num"' if isinstance(v, (int, float)) and not isinstance(v, bool) else ""
            cells.append(f"<td{cls}>{html.escape(_fmt(v))}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    tid = f' id="{table_id}"' if table_id else ""
    return f"<table{tid}><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _section(title: str, content: str) -> str:
    return f"<h2>{html.escape(title)}</h2>\n{content}\n"


def html_report(summary: Mapping[str, Any], *, pots: list[dict] | None = None,
                setup: Mapping[str, Any] | None = None,
                images: Mapping[str, str | Path] | None = None) -> str:
    """The page's HTML from the run summary (as in ``*_summary.json``), the pot listing,
    the setup report (``setup.json``) and the plots (label → file beside the page)."""
    status = str(summary.get("status", "?"))
    cls = "ok" if status == "completed" else "bad"
    parts = [f"<h1>{html.escape(str(summary.get('name', 'run')))}</h1>",
             f"<p class=\"note\">run tape {html.escape(str(summary.get('tape', '')))}; patchboard "
             f"{html.escape(str(summary.get('patchboard', '')))}</p>",
             f"<p><span class=\"status {cls}\">{html.escape(status)}</span> "
             f"{html.escape(str(summary.get('reason', '')))}</p>",
             '<p id="missing" class="status warn"></p>']
    keys = [("steps", "steps"), ("problem_time_s", "problem time [s]"), ("wall_time_s", "wall time [s]"),
            ("achieved_time_scale", "achieved time scale [× real time]"), ("ns_per_step", "ns per step"),
            ("method", "method"), ("step_s", "step [s]"), ("interrupt_s", "interrupt [s]"),
            ("time_scale", "time scale β of the tape"), ("kernel", "kernel")]
    parts.append(_section("Run summary", _table(["", "value"], [(label, summary.get(k)) for k, label in keys
                                                                if k in summary], "summary")))
    lamps = summary.get("overloads") or []
    parts.append(_section("Overload lamps", _table(
        ["amplifier", "first lit at [s]", "peak [MU]"],
        [(o.get("id"), o.get("first_time_s"), o.get("peak_mu")) for o in lamps] or [("none", None, None)],
        "overloads")))
    listing = pots if pots is not None else (setup or {}).get("pots")
    if listing:
        cols = [("id", "id"), ("kind", "kind"), ("requested", "requested"), ("dialled", "dialled"),
                ("error", "rel. error"), ("flag", "flag"), ("feeds", "feeds"), ("gain", "gain"),
                ("expression", "realises"), ("value", "value"), ("advice", "advice")]
        cols = [c for c in cols if any(c[0] in p for p in listing)]
        parts.append(_section("Pot listing", _table([c[1] for c in cols],
                                                    [[p.get(k) for k, _ in cols] for p in listing], "pots")))
    if setup:
        st, dy = setup.get("static_check"), setup.get("dynamic_check")
        checks = []
        if st:
            bad = [r for r in st.get("rows", []) if r.get("flag") != "ok"]
            checks.append(f"<p>static check: <b>{'passed' if st.get('passed') else 'FAILED'}</b> "
                          f"({len(st.get('rows', []))} values, {len(bad)} off)</p>")
            checks.append(_table(["id", "kind", "quantity", "expected", "measured", "difference", "flag"],
                                 [[r.get(k) for k in ("id", "kind", "quantity", "expected", "measured",
                                                      "difference", "flag")] for r in st.get("rows", [])],
                                 "static_check"))
        if dy:
            checks.append(f"<p>dynamic check: <b>{'passed' if dy.get('passed') else 'FAILED'}</b> over "
                          f"{_fmt(dy.get('length_s'))} s, tolerance {_fmt(dy.get('tolerance_percent_fs'))} % FS</p>")
            errs = dy.get("max_error_percent_fs") or {}
            tube = dy.get("tube_error_percent_fs")
            if tube:     # a time tolerance: the tube error decides, the pointwise error beside it
                checks.append(f"<p>in a tube of ±{_fmt(dy.get('time_tolerance_s'))} s in time</p>")
                checks.append(_table(["variable", "max error [% FS]", "at t [s]", "tube error [% FS]", "at t [s]"],
                                     [(v, e, (dy.get("at_time") or {}).get(v), tube.get(v),
                                       (dy.get("tube_at_time") or {}).get(v)) for v, e in errs.items()],
                                     "dynamic_check"))
                sw = dy.get("switchings") or {}
                checks.append(_table(["element", "machine", "digital", "largest shift [s]", "at t [s]", "result"],
                                     [(k, x.get("hybrid_count"), x.get("digital_count"), x.get("largest_shift_s"),
                                       x.get("at_time"), "pass" if x.get("passed") else x.get("why"))
                                      for k, x in sw.items()], "switchings"))
            else:
                checks.append(_table(["variable", "max error [% FS]", "at t [s]"],
                                     [(v, e, (dy.get("at_time") or {}).get(v)) for v, e in errs.items()],
                                     "dynamic_check"))
        parts.append(_section("Setup checks", "\n".join(checks) or "<p>none</p>"))
    pace = summary.get("pace") or {}
    if pace.get("mode") == "paced":
        rows = [("time scale requested / final", f"{_fmt(pace.get('time_scale_requested'))} / "
                                                 f"{_fmt(pace.get('time_scale_final'))}"),
                ("interrupts", pace.get("interrupts")), ("overruns", pace.get("overruns")),
                ("time-scale drops", pace.get("time_scale_drops")), ("analog in HOLD [s]", pace.get("hold_s"))]
        for k in ("cycle_us", "digital_us", "analog_us"):
            if isinstance(pace.get(k), dict):
                rows.append((k.replace("_us", " time [µs]"), pace[k]))
        rt = pace.get("realtime") or {}
        if rt.get("requested"):
            rows.append(("real-time scheduling", "granted: " + (", ".join(rt.get("granted", [])) or "nothing")
                         + ("; refused: " + ", ".join(rt["refused"]) if rt.get("refused") else "")))
        body = _table(["", "value"], rows, "pacing")
        events = summary.get("events") or []
        if events:
            body += _table(["interrupt", "t [s]", "event"],
                           [(e.get("interrupt"), e.get("t"), e.get("text") or e.get("kind")) for e in events],
                           "events")
        parts.append(_section("Pacing", body))
    if images:
        figs = [f"<figure><img src=\"{html.escape(Path(p).name, quote=True)}\" alt=\"{html.escape(label)}\">"
                f"<figcaption class=\"note\">{html.escape(label)}</figcaption></figure>"
                for label, p in images.items()]
        parts.append(_section("Plots", "\n".join(figs)))
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(str(summary.get('name', 'run')))} — hybridsim run report</title>"
            f"<style>{STYLE}</style></head>\n<body>\n" + "\n".join(parts)
            + f"\n<script>{SCRIPT}</script>\n</body></html>\n")


def write_html_report(path: str | Path, summary: Mapping[str, Any], **kw) -> Path:
    """Write the page (whole or not at all); ``kw`` as for :func:`html_report`."""
    return write_text(path, html_report(summary, **kw))
