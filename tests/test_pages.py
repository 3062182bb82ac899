"""The pages a user looks at, as headless Chromium renders them: MLflow's UI on a finished
store, a Snakemake report, and docs/screenshots.py, which photographs both for the README.

A page counts as rendered when its content is in the DOM after the page's scripts ran (the
run names, the captions), not when the server answers 200. Chromium is no Python package:
the README's set-up installs Debian's ``chromium``; without it these tests skip.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import load_screenshots

from robe.workflow.tracking import TrackingConfig, run, setup_store

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = "/usr/bin/chromium"
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))

pytestmark = pytest.mark.slow
needs_chromium = pytest.mark.skipif(
    not Path(CHROMIUM).exists(),
    reason=f"no headless Chromium at {CHROMIUM} (Debian: apt-get install chromium)",
)


shots = load_screenshots()

VARIANTS = {"gnn2d": 1.0, "gnn3d": 1.6}  # variant -> scale of its made-up losses
EPOCHS = 5
CAPTIONS = {
    "out/squares.txt": "Squares of the first numbers, one per line.",
    "out/picture.png": "A teal rectangle, drawn by the picture rule.",
}
DESCRIPTION = "A tiny workflow, to test the report page."
SNAKEFILE = """\
report: "report/workflow.rst"


rule all:
    input:
        "out/squares.txt",
        "out/picture.png",


rule squares:
    output:
        report("out/squares.txt", caption="report/squares.rst", category="Numbers"),
    shell:
        "for i in 1 2 3; do echo $((i * i)); done > {output}"


rule picture:
    output:
        report("out/picture.png", caption="report/picture.rst", category="Pictures"),
    run:
        from PIL import Image

        Image.new("RGB", (320, 200), "teal").save(output[0])
"""


@pytest.fixture(scope="module")
def workdir(tmp_path_factory) -> Path:
    """A finished workflow directory, as docs/screenshots.py expects one."""
    return tmp_path_factory.mktemp("finished")


@pytest.fixture(scope="module")
def store(workdir) -> tuple[str, dict[str, str]]:
    """The workflow's store, made by ``setup_store``, holding two training runs with a loss
    history each: (experiment id, run name -> run id)."""
    import mlflow

    cfg = TrackingConfig(
        uri=f"sqlite:///{workdir / 'results' / 'mlflow' / 'mlflow.db'}",
        artifact_root=str(workdir / "results" / "mlflow" / "artifacts"),
        experiment="robe",
    )
    runs = {}
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("MLFLOW_DISABLE_TELEMETRY", "true")
        mp.delenv("MLFLOW_TRACKING_URI", raising=False)
        try:
            exp_id = setup_store(cfg, workdir / "results" / "mlflow" / "experiment.json")
            for variant, scale in VARIANTS.items():
                with run(cfg, f"train-{variant}", tags={"variant": variant}) as r:
                    for epoch in range(1, EPOCHS + 1):
                        loss = {"train_loss": scale / epoch, "val_loss": 1.2 * scale / epoch}
                        mlflow.log_metrics(loss, step=epoch)
                    runs[f"train-{variant}"] = r.info.run_id
            with run(cfg, "eval-robe-gnn2d-training-0", parent_run_id=runs["train-gnn2d"]):
                mlflow.log_metric("robe_gnn2d_reference.f1_mean", 0.5)
        finally:
            mlflow.set_tracking_uri(None)
    return exp_id, runs


@pytest.fixture(scope="module")
def server(store, workdir, tmp_path_factory):
    """``mlflow server`` on the finished store (the port), stopped after the module."""
    scratch = tmp_path_factory.mktemp("server")
    with shots.mlflow_server(workdir / "results" / "mlflow" / "mlflow.db", scratch) as port:
        yield port


@pytest.fixture(scope="module")
def report(workdir, tmp_path_factory) -> Path:
    """A Snakemake report of a tiny workflow of two rules, each output flagged ``report``."""
    wf = tmp_path_factory.mktemp("tiny-workflow")
    (wf / "Snakefile").write_text(SNAKEFILE)
    (wf / "report").mkdir()
    (wf / "report" / "workflow.rst").write_text(DESCRIPTION + "\n")
    for path, caption in CAPTIONS.items():
        (wf / "report" / f"{Path(path).stem}.rst").write_text(caption + "\n")
    for args in (["--cores", "1"], ["--report", "report.html"]):
        proc = subprocess.run(
            [SNAKEMAKE, "-s", str(wf / "Snakefile"), "--directory", str(wf), *args],
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    out = workdir / "results" / "report.html"
    shutil.copy2(wf / "report.html", out)
    return out


def render(url: str, tmp_path: Path, **kwargs) -> tuple[str, str]:
    """(DOM, visible text) of ``url`` after its scripts ran."""
    dom = shots.chromium(CHROMIUM, url, tmp_path, **kwargs)
    return dom, shots.visible_text(dom)


# --------------------------------------------------------------------------- MLflow


@needs_chromium
def test_mlflow_experiment_page_lists_the_training_runs(server, store, tmp_path):
    exp_id, runs = store
    # MLflow 3.18 picks the UI's side from `workflowType` (else the browser's last choice,
    # GenAI by default), not from the experiment's mlflow.experimentKind tag.
    url = f"http://{shots.HOST_ALIAS}:{server}/#/experiments/{exp_id}?workflowType=machine_learning"
    _, text = render(url, tmp_path)
    for name in runs:  # the evaluation run is folded under its parent, train-gnn2d
        assert name in text, text[:2000]


@needs_chromium
def test_mlflow_chart_view_draws_the_loss_curves(server, store, tmp_path):
    exp_id, runs = store
    url = (
        f"http://{shots.HOST_ALIAS}:{server}/#/experiments/{exp_id}/runs"
        "?workflowType=machine_learning&compareRunsMode=CHART"
    )
    dom, text = render(url, tmp_path)
    assert all(name in text for name in runs), text[:2000]
    assert "val_loss" in text
    assert "train_loss" in text
    assert shots.drawn_lines(dom) >= 2 * len(runs)  # a line per run in each loss chart


@needs_chromium
def test_mlflow_compare_page_draws_the_validation_curves(server, store, tmp_path):
    exp_id, runs = store
    dom, text = render(shots.compare_url(server, exp_id, list(runs.values()), "val_loss"), tmp_path)
    assert f"Comparing {len(runs)} Runs" in text, text[:2000]
    assert all(name in text for name in runs)
    assert shots.drawn_lines(dom) >= len(runs)  # a line per run (points may add traces)


# --------------------------------------------------------------------------- Snakemake report


@needs_chromium
def test_report_opens_on_the_workflow(report, tmp_path):
    _, text = render(report.as_uri(), tmp_path, budget_ms=20_000)
    assert DESCRIPTION in text, text[:2000]
    assert "Numbers" in text
    assert "Pictures" in text
    assert CAPTIONS["out/squares.txt"] not in text  # captions show with their result


@needs_chromium
@pytest.mark.parametrize("path", list(CAPTIONS))
def test_report_shows_each_result_with_its_caption(report, tmp_path, path):
    viewer = tmp_path / "viewer.html"
    caption = shots.report_viewer(report, path, viewer)
    assert caption == CAPTIONS[path]
    dom, text = render(viewer.as_uri(), tmp_path, budget_ms=20_000)
    assert caption in text, text[:2000]
    assert path in text
    if path.endswith(".png"):
        assert '<img src="data:image/png' in dom  # the picture itself, not a link to it


# --------------------------------------------------------------------------- the script


def screenshots(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(ROOT / "docs" / "screenshots.py"), *args],
        capture_output=True,
        text=True,
        timeout=900,
    )


@needs_chromium
def test_screenshots_of_a_finished_workflow(store, report, workdir, tmp_path):
    from PIL import Image

    proc = screenshots(str(workdir), "--result", "picture.png", "--out", str(tmp_path / "img"))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for name in ("mlflow_compare.png", "report.png"):
        with Image.open(tmp_path / "img" / name) as image:
            assert image.size == (1400, 900)
            colours = image.convert("RGB").getcolors(maxcolors=1 << 16)
            assert colours is None or len(colours) > 20, name  # a page, not a blank


def test_screenshots_without_a_finished_workflow_says_so(tmp_path):
    proc = screenshots(str(tmp_path), "--out", str(tmp_path / "img"))
    assert proc.returncode == 1
    store = tmp_path / "results" / "mlflow" / "mlflow.db"
    assert proc.stderr.splitlines() == [
        f"screenshots.py: no MLflow store at {store}: run the workflow first"
    ]
    store.parent.mkdir(parents=True)
    store.touch()
    proc = screenshots(str(tmp_path), "--out", str(tmp_path / "img"))
    assert proc.returncode == 1
    report = tmp_path / "results" / "report.html"
    assert proc.stderr.splitlines() == [
        f"screenshots.py: no report at {report}: snakemake --report results/report.html"
    ]
    assert not (tmp_path / "img").exists()
