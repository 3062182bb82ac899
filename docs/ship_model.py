"""Copy a trained model into the package (robe/shipped/), named by the configuration hash.

    .venv/bin/python docs/ship_model.py [--variant NAME] [--workdir .] [--trained-as NAME]
        [--configfile extra.yaml ...]

The variant is the configuration's main one (``evaluate.main_variant``) unless named.

The hash (12 hex digits of SHA-256) covers what made the model: the seed and the data, graph,
train and models.<variant> sections of the configuration in effect (``robe config``; a
coverage head's trunk's section too), and the
model file's own checksum goes into the metrics file beside it, with what made the model: the
commit of the run's checkout (``--workdir``) and the configuration files; the run's
calibration of its predicted F1 (``calibration.json``) goes beside it. Every earlier
shipped model is removed: the package ships one, ``robe plan``'s default. ``--trained-as
NAME`` ships the file a run trained under another variant name (for example the ablation's
``gnn2d_surface``) when that variant's settings, defaults filled in, are exactly the shipped
variant's; anything else is refused.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import subprocess
import sys
from pathlib import Path

from robe.files import sha256, write_bytes, write_json
from robe.workflow.config import effective_config

ROOT = Path(__file__).resolve().parents[1]


def config_hash(config: dict, variant: str) -> str:
    made_by = {k: config[k] for k in ("seed", "data", "graph", "train")}
    made_by["model"] = config["models"][variant]
    trunk = made_by["model"].get("coverage_of")
    if trunk:  # a coverage head is made by its trunk too
        made_by["trunk"] = config["models"][trunk]
    text = json.dumps(made_by, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def commit_of(workdir: Path) -> str:
    """The commit checked out in the run's folder; "unknown" outside a git checkout."""
    proc = subprocess.run(
        ["git", "-C", str(workdir), "rev-parse", "HEAD"], capture_output=True, text=True
    )
    return proc.stdout.strip() if proc.returncode == 0 else "unknown"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variant", help="default: the configuration's main variant")
    parser.add_argument("--workdir", type=Path, default=ROOT)
    parser.add_argument("--configfile", nargs="*", default=[])
    parser.add_argument("--trained-as", help="the variant name the run trained it under")
    args = parser.parse_args()
    config = effective_config(
        [ROOT / "config" / "config.yaml", *args.configfile], ROOT / "config" / "schema.yaml"
    )
    args.variant = args.variant or config["evaluate"]["main_variant"]
    source = args.trained_as or args.variant
    model = args.workdir / "results" / "models" / source / "model.pt"
    metrics = model.with_name("metrics.json")
    if not model.is_file() or not metrics.is_file():
        sys.exit(f"error: {model} or its metrics.json is missing: run the workflow first")
    if model.stat().st_size > 1 << 20:
        sys.exit(f"error: {model} is over 1 MB; the package ships small models only")
    models = config["models"]
    if source not in models or models[source] != models[args.variant]:
        sys.exit(
            f"error: {source}'s settings {models.get(source)} are not {args.variant}'s "
            f"{models[args.variant]}"
        )
    stem = f"{args.variant}-{config_hash(config, args.variant)}"
    out = ROOT / "robe" / "shipped"
    for old in [*out.glob("*.pt"), *out.glob("*.metrics.json"), *out.glob("*.calibration.json")]:
        old.unlink()
    write_bytes(out / f"{stem}.pt", model.read_bytes())
    calibration = model.with_name("calibration.json")  # the run's, on its plans
    if calibration.is_file():
        write_bytes(out / f"{stem}.calibration.json", calibration.read_bytes())
    info = json.loads(metrics.read_text())
    info["model_sha256"] = sha256(model)
    info["made_by"] = {
        "commit": commit_of(args.workdir),
        "config": ["config/config.yaml", *map(str, args.configfile)],
        "variant": source,
    }
    write_json(out / f"{stem}.metrics.json", info)
    print(out / f"{stem}.pt")


if __name__ == "__main__":
    main()
