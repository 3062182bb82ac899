"""Screenshots of the pages a user looks at, for docs/model.md: MLflow comparing the model
variants' validation curves, and the Snakemake report.

.venv/bin/python docs/screenshots.py [WORKDIR] [--out docs/img] [--metric val_loss]
    [--result f1_by_method.png]

WORKDIR (default: the repository root) is a finished workflow: its MLflow store
``results/mlflow/mlflow.db`` and its report ``results/report.html`` (``snakemake --report
results/report.html``). Writes OUT/mlflow_compare.png (MLflow's comparison of every
``train-*`` run on one metric, the page that "Compare" on the runs page and then a metric's
name open) and OUT/report.png (the report showing one result and its caption). It serves
the store with its own ``mlflow server`` on a free local port, stopped at the end, and draws
both pages with headless Chromium (Debian: ``apt-get install chromium``).
"""

from __future__ import annotations

import argparse
import contextlib
import html
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.parse
import urllib.request
from collections.abc import Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MLFLOW = str(Path(sys.executable).with_name("mlflow"))
CHROMIUM = "/usr/bin/chromium"
#: The name the browser reaches the server by. MLflow's UI opens its Assistant panel on
#: first load when the page's host is literally localhost or 127.0.0.1; any other name keeps
#: it closed. Chromium maps this one to 127.0.0.1 (--host-resolver-rules), never DNS.
HOST_ALIAS = "mlflow.localhost"
STARTUP_S = 180


class Failure(SystemExit):
    """One line for the user, exit status 1."""

    def __init__(self, message: str) -> None:
        super().__init__(f"screenshots.py: {message}")


# --------------------------------------------------------------------------- MLflow


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@contextlib.contextmanager
def mlflow_server(store: Path, scratch: Path) -> Iterator[int]:
    """``mlflow server`` on ``store`` (a SQLite file) on a free port of 127.0.0.1; yields the
    port and stops the server (by its process id, then its process group) however it ends."""
    port = free_port()
    env = {
        **os.environ,
        "MLFLOW_DISABLE_TELEMETRY": "true",
        "MLFLOW_SERVER_ENABLE_JOB_EXECUTION": "false",  # no GenAI job runner
    }
    env.pop("MLFLOW_TRACKING_URI", None)
    hosts = [f"{h}:{port}" for h in (HOST_ALIAS, "127.0.0.1", "localhost")]
    cmd = [
        MLFLOW,
        "server",
        "--host",
        "127.0.0.1",
        "--port",
        str(port),
        "--backend-store-uri",
        f"sqlite:///{store.resolve()}",
        "--artifacts-destination",
        str(scratch / "artifacts"),  # unused: the pages read metrics only
        "--workers",
        "1",
        "--allowed-hosts",
        ",".join(hosts),
        "--cors-allowed-origins",
        f"http://{HOST_ALIAS}:{port}",
    ]
    log = scratch / "mlflow-server.log"
    with log.open("w") as out:
        proc = subprocess.Popen(
            cmd, cwd=scratch, env=env, stdout=out, stderr=subprocess.STDOUT, start_new_session=True
        )
    try:
        deadline = time.monotonic() + STARTUP_S
        while True:
            if proc.poll() is not None:
                last = log.read_text(errors="replace").strip().splitlines()[-1:]
                raise Failure(f"mlflow server exited: {' '.join(last)}")
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=5):
                    break
            except OSError:
                if time.monotonic() > deadline:
                    raise Failure(f"mlflow server not up after {STARTUP_S} s") from None
                time.sleep(0.5)
        yield port
    finally:
        stop(proc)


def stop(proc: subprocess.Popen) -> None:
    """Stop a server by its process id: SIGTERM (mlflow forwards it to its uvicorn workers),
    then SIGKILL to its whole process group (its own session) if anything lingers."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=30)
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)  # a worker left behind in its group


def rest(port: int, endpoint: str, body: dict | None = None, **params) -> dict:
    """One call of MLflow's REST API (POST with a body, else GET)."""
    url = f"http://127.0.0.1:{port}/api/2.0/mlflow/{endpoint}"
    if params:
        url += "?" + urllib.parse.urlencode(params)
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(url, data=data, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            return json.load(r)
    except urllib.error.HTTPError as e:
        message = json.loads(e.read() or b"{}").get("message", e.reason)
        raise Failure(f"MLflow {endpoint}: {message}") from None


def train_runs(port: int, experiment: str) -> tuple[str, dict[str, str]]:
    """The experiment's id and its ``train-*`` runs (name -> run id), by name."""
    exp = rest(port, "experiments/get-by-name", experiment_name=experiment)["experiment"]
    body = {
        "experiment_ids": [exp["experiment_id"]],
        "filter": "attributes.run_name LIKE 'train-%'",
        "max_results": 1000,
    }
    runs = rest(port, "runs/search", body).get("runs", [])
    named = {r["info"]["run_name"]: r["info"]["run_id"] for r in runs}
    return exp["experiment_id"], dict(sorted(named.items()))


def compare_url(port: int, experiment_id: str, run_ids: list[str], metric: str) -> str:
    """MLflow's page comparing runs on one metric (MLflow 3.18's ``getMetricPageRoute``)."""
    query = {
        "runs": json.dumps(run_ids),
        "metric": json.dumps(metric),
        "experiments": json.dumps([experiment_id]),
        "plot_metric_keys": json.dumps([metric]),
        "plot_layout": "{}",
        "x_axis": "step",
        "y_axis_scale": "linear",
        "line_smoothness": "0",
        "show_point": "true",
        "deselected_curves": "[]",
        "last_linear_y_axis_range": "[]",
        # The "Model training" side of the UI (sidebar and pages), not the GenAI one.
        "workflowType": "machine_learning",
    }
    return f"http://{HOST_ALIAS}:{port}/#/metric?{urllib.parse.urlencode(query)}"


# --------------------------------------------------------------------------- Snakemake report


def report_data(report: Path) -> tuple[dict, dict]:
    """The ``results`` and ``categories`` a Snakemake report embeds (JSON in its scripts)."""
    text = report.read_text(errors="replace")
    out = []
    for name in ("results", "categories"):
        m = re.search(rf'<script id="{name}">\s*var {name} = (.*?);\s*</script>', text, re.S)
        if not m:
            raise Failure(f"{report} is not a Snakemake report (no {name})")
        out.append(json.loads(m.group(1)))
    return out[0], out[1]


#: Clicks through the report as a user does: the category in the menu (or "Results" when
#: there is only one), its subcategory where it has several, then the result's view and info
#: buttons (the picture, and the caption).
NAVIGATE = """<script>
window.addEventListener("load", () => {
  const nav = %s;
  const link = (text) => [...document.querySelectorAll("a")].find(
    (a) => a.textContent.trim() === text);
  const buttons = () => [...[...document.querySelectorAll("tr")].find(
    (tr) => [...tr.children].some((td) => td.textContent.trim() === nav.path)
  ).querySelectorAll("a")];
  const steps = [
    () => link(nav.menu).click(),
    () => nav.subcategory && link(nav.subcategory).click(),
    () => nav.view && buttons()[0].click(),  // a picture or page; other files download
    () => buttons().at(-1).click(),
  ];
  steps.forEach((step, i) => setTimeout(step, 500 * (i + 1)));
});
</script>"""


def find_result(results: dict, name: str) -> str:
    """The path of the result called ``name`` (a path or a file name)."""
    for path in results:
        if path == name or Path(path).name == name:
            return path
    names = ", ".join(sorted(Path(p).name for p in results)) or "none"
    raise Failure(f"no result {name!r} in the report (it has: {names})")


def report_viewer(report: Path, path: str, out: Path) -> str:
    """A copy of ``report`` that opens on the result ``path`` with its caption; returns the
    caption's text."""
    results, categories = report_data(report)
    category = next(c for c, subs in categories.items() if any(path in v for v in subs.values()))
    subs = categories[category]
    nav = {
        "menu": "Results" if len(categories) == 1 else category,
        "subcategory": next(s for s, v in subs.items() if path in v) if len(subs) > 1 else None,
        "path": path,
        "view": results[path].get("mime_type", "").startswith(("image/", "text/html")),
    }
    text = report.read_text(errors="replace")
    end = text.rindex("</body>")
    out.write_text(text[:end] + NAVIGATE % json.dumps(nav) + text[end:])
    return visible_text(results[path].get("caption") or "")


# --------------------------------------------------------------------------- Chromium


def visible_text(dom: str) -> str:
    """A page's text as shown: no scripts or styles, tags and runs of blanks collapsed."""
    dom = re.sub(r"<(script|style)\b.*?</\1>", " ", dom, flags=re.S | re.I)
    return re.sub(r"\s+", " ", html.unescape(re.sub(r"<[^>]+>", " ", dom))).strip()


def chromium(
    browser: str,
    url: str,
    scratch: Path,
    *,
    screenshot: Path | None = None,
    size: tuple[int, int] = (1400, 900),
    budget_ms: int = 60_000,
) -> str:
    """Load ``url`` in headless Chromium (a fresh profile) and return the DOM after
    ``budget_ms`` of virtual time (time a page spends waiting on the network does not count),
    writing a screenshot as well if asked."""
    profile = Path(tempfile.mkdtemp(prefix="chromium-", dir=scratch))
    cmd = [
        browser,
        "--headless=new",
        "--disable-gpu",
        "--no-sandbox",  # root in a container
        "--disable-dev-shm-usage",
        "--hide-scrollbars",
        "--no-first-run",
        "--force-device-scale-factor=1",
        f"--user-data-dir={profile}",
        f"--host-resolver-rules=MAP {HOST_ALIAS} 127.0.0.1",
        f"--window-size={size[0]},{size[1]}",
        f"--virtual-time-budget={budget_ms}",
        "--dump-dom",
    ]
    if screenshot is not None:
        cmd.append(f"--screenshot={screenshot}")
    proc = subprocess.run([*cmd, url], capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        raise Failure(f"chromium failed ({proc.returncode}): {proc.stderr.strip()[-300:]}")
    shutil.rmtree(profile, ignore_errors=True)
    return proc.stdout


def drawn_lines(dom: str) -> int:
    """Lines Plotly drew (one trace per run) in the page."""
    return len(re.findall(r'class="trace scatter', dom))


# --------------------------------------------------------------------------- main


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("workdir", nargs="?", type=Path, default=ROOT)
    parser.add_argument("--store", type=Path, help="default WORKDIR/results/mlflow/mlflow.db")
    parser.add_argument("--report", type=Path, help="default WORKDIR/results/report.html")
    parser.add_argument("--experiment", default="robe")
    parser.add_argument("--metric", default="val_loss")
    parser.add_argument("--result", default="f1_by_method.png", help="the report's result")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "img")
    parser.add_argument("--chromium", default=CHROMIUM)
    args = parser.parse_args(argv)
    store = args.store or args.workdir / "results" / "mlflow" / "mlflow.db"
    report = args.report or args.workdir / "results" / "report.html"
    if not store.is_file():
        raise Failure(f"no MLflow store at {store}: run the workflow first")
    if not report.is_file():
        raise Failure(f"no report at {report}: snakemake --report results/report.html")
    browser = shutil.which(args.chromium)
    if browser is None:
        raise Failure(f"no Chromium at {args.chromium} (Debian: apt-get install chromium)")
    path = find_result(report_data(report)[0], args.result)
    args.out.mkdir(parents=True, exist_ok=True)
    compare_png, report_png = args.out / "mlflow_compare.png", args.out / "report.png"

    with tempfile.TemporaryDirectory(prefix="screenshots-") as tmp:
        scratch = Path(tmp)
        with mlflow_server(store, scratch) as port:
            exp_id, runs = train_runs(port, args.experiment)
            if not runs:
                raise Failure(f"no train-* runs in experiment {args.experiment!r} of {store}")
            url = compare_url(port, exp_id, list(runs.values()), args.metric)
            for budget in (60_000, 240_000):  # a busy machine answers slowly
                dom = chromium(browser, url, scratch, screenshot=compare_png, budget_ms=budget)
                if drawn_lines(dom) >= len(runs) and all(n in visible_text(dom) for n in runs):
                    break
            else:
                raise Failure(f"MLflow's page did not draw the {len(runs)} runs: {url}")

        caption = report_viewer(report, path, scratch / "report.html")
        dom = chromium(browser, (scratch / "report.html").as_uri(), scratch, screenshot=report_png)
        if caption not in visible_text(dom):
            raise Failure(f"the report did not show {path} with its caption")
    print(f"{compare_png}: {args.metric} of {', '.join(runs)}")
    print(f"{report_png}: {path}")


if __name__ == "__main__":
    main()
