"""The paper's planner against ours on the paper's own metric.

For each seabed (seed, n) the first round after the lawnmower is exported in the paper's domain
(``export --domain recon --planner-goal``, the metric of its Figure 8: mf rewards less the
distance) with our plan (``--objective mf --method auto --time-limit S``). POPF-TIF, the
paper's planner, gets the same domain and problem (``popf3-clp -n -t30 domain problem``); VAL
values both plans (``Validate -t 0.001``), and our own checker values POPF-TIF's plan too.
With ``--vehicles K`` the round is a fleet's, in the paper's form (``export --vehicles K
--domain recon``: domain ``recon-fleet-mf``, the window as timed initial literals, our plan the
better on the mf metric of the team round and the best one-vehicle mf tour).

POPF-TIF and VAL are built by hand outside the project (see the README) and named by path:

    python experiments/popf_comparison.py --popf PATH/popf3-clp --validate PATH/Validate \\
        [--seeds 1 2 3] [--sizes 10 12] [--flat 0.55] [--time-limit 1] \\
        [--popf-seconds 30] [--vehicles 1] [--rendezvous-every 1800]
        [--out experiments/results/runs/popf_comparison.csv] [--files DIR]

One CSV row per round: waypoints, our plan's VAL value and legs, POPF-TIF's VAL value, legs and
seconds (empty when it found no plan or failed; its exit code is kept), and who wins. With
``--files DIR`` (a new directory) the domain, problem and both plans of every round are kept.
"""

from __future__ import annotations

import argparse
import csv
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

OUT_DIR = Path("experiments/results/runs")
"""Where a study writes unless told: never over the committed results."""

_PLAN_LINE = re.compile(r"^\s*(\d+(?:\.\d+)?)\s*:\s*(\(.*?\))\s*\[(\d+(?:\.\d+)?)\]")
_FINAL = re.compile(r"Final value:\s*(-?\d+(?:\.\d+)?)")
_WAYPOINTS = re.compile(r"\(notVisited (wp_r\d+_c\d+)\)")

FIELDS = (
    "seed",
    "n",
    "vehicles",
    "flat",
    "waypoints",
    "ours_value",
    "ours_legs",
    "ours_check",
    "popf_value",
    "popf_legs",
    "popf_seconds",
    "popf_exit",
    "popf_check",
    "winner",
)


def popf_plan(output: str) -> list[str]:
    """The last plan POPF-TIF printed (it prints each better one), as plan-file lines."""
    plans: list[list[str]] = []
    current: list[str] = []
    for line in output.splitlines():
        m = _PLAN_LINE.match(line)
        if m:
            current.append(f"{float(m[1]):.3f}: {m[2]} [{float(m[3]):.3f}]")
        elif current:
            plans.append(current)
            current = []
    if current:
        plans.append(current)
    return plans[-1] if plans else []


def _legs(lines: list[str]) -> int:
    """The legs a plan flies (POPF-TIF writes its actions in lower case)."""
    return sum("(doleg " in line.lower() for line in lines)


def val_value(validate: str, files: tuple[Path, Path, Path]) -> float | None:
    """VAL's final value of a plan, or None when VAL does not say ``Plan valid``."""
    run = subprocess.run(
        [validate, "-t", "0.001", *map(str, files)], capture_output=True, text=True, check=False
    )
    if "Plan valid" not in run.stdout:
        return None
    m = _FINAL.search(run.stdout)
    return float(m[1]) if m else None


def own_check(files: tuple[Path, Path, Path]) -> str:
    """Our checker's verdict and metric, as it prints them."""
    run = subprocess.run(
        [sys.executable, "-m", "recon_opt", "check", *map(str, files), "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    return run.stdout.strip().replace("\n", " ")


def one_round(args: argparse.Namespace, seed: int, n: int, work: Path) -> dict[str, object]:
    ours = work / f"s{seed}_n{n}"
    form = ["--planner-goal", "--objective", "mf"]
    if args.vehicles > 1:
        form = ["--vehicles", str(args.vehicles), "--rendezvous-every", str(args.rendezvous_every)]
    subprocess.run(
        [
            sys.executable, "-m", "recon_opt", "export", "--seed", str(seed), "--n", str(n),
            "--flat", str(args.flat), "--domain", "recon", *form,
            "--method", "auto", "--time-limit", str(args.time_limit), "--out", str(ours),
        ],
        check=True,
        capture_output=True,
    )  # fmt: skip
    domain, problem, plan = ours / "domain.pddl", ours / "problem.pddl", ours / "plan.pddl"
    row: dict[str, object] = {"seed": seed, "n": n, "vehicles": args.vehicles, "flat": args.flat}
    row["waypoints"] = len(set(_WAYPOINTS.findall(problem.read_text())))
    row["ours_value"] = val_value(args.validate, (domain, problem, plan))
    row["ours_legs"] = _legs(plan.read_text().splitlines())
    row["ours_check"] = own_check((domain, problem, plan))
    began = time.perf_counter()
    try:
        run = subprocess.run(
            [args.popf, "-n", f"-t{args.popf_seconds:g}", str(domain), str(problem)],
            capture_output=True,
            text=True,
            timeout=args.popf_seconds + 30,
            check=False,
        )
        output, row["popf_exit"] = run.stdout, run.returncode
    except subprocess.TimeoutExpired as exc:
        out = exc.stdout or b""
        output = out.decode() if isinstance(out, bytes) else out
        row["popf_exit"] = "timeout"
    row["popf_seconds"] = round(time.perf_counter() - began, 2)
    lines = popf_plan(output)
    row["popf_value"] = row["popf_legs"] = row["popf_check"] = ""
    if lines:
        theirs = ours / "popf_plan.pddl"
        theirs.write_text("\n".join(lines) + "\n")
        row["popf_value"] = val_value(args.validate, (domain, problem, theirs))
        row["popf_legs"] = _legs(lines)
        row["popf_check"] = own_check((domain, problem, theirs))
    mine, theirs_value = row["ours_value"], row["popf_value"]
    if not isinstance(theirs_value, float):
        row["winner"] = "ours (POPF-TIF invalid)" if lines else "ours (POPF-TIF no plan)"
    elif not isinstance(mine, float):
        row["winner"] = "popf-tif (ours invalid)"
    else:
        row["winner"] = "ours" if mine >= theirs_value - 1e-6 else "popf-tif"
    return row


def _shown(value: object) -> str:
    return "none" if value in ("", None) else str(value)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--popf", required=True, help="path of POPF-TIF's popf3-clp")
    ap.add_argument("--validate", required=True, help="path of VAL's Validate")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10, 12])
    ap.add_argument("--flat", type=float, default=0.55)
    ap.add_argument("--time-limit", type=float, default=1.0, help="our seconds per round")
    ap.add_argument("--popf-seconds", type=float, default=30.0)
    ap.add_argument(
        "--vehicles",
        type=int,
        default=1,
        help="K > 1: the fleet's round in the paper's form (export --vehicles K --domain recon)",
    )
    ap.add_argument(
        "--rendezvous-every", type=float, default=1800.0, help="a fleet's window opens then (s)"
    )
    ap.add_argument("--out", type=Path, default=OUT_DIR / "popf_comparison.csv")
    ap.add_argument("--files", type=Path, help="a new directory to keep every round's files in")
    args = ap.parse_args(argv)
    for tool in (args.popf, args.validate):
        if not Path(tool).is_file():
            ap.error(f"no such program: {tool}")
    if args.out.exists():
        ap.error(f"{args.out} exists: name another --out (results are never overwritten)")
    if args.files is not None and args.files.exists():
        ap.error(f"{args.files} exists: name a new directory for --files")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp) if args.files is None else args.files
        for seed in args.seeds:
            for n in args.sizes:
                row = one_round(args, seed, n, work)
                rows.append(row)
                print(
                    f"seed {seed:3d} n {n:3d}: {row['waypoints']:4} waypoints, ours "
                    f"{row['ours_value']}, POPF-TIF {_shown(row['popf_value'])} "
                    f"({row['popf_seconds']} s, exit {row['popf_exit']}): {row['winner']}",
                    flush=True,
                )
    part = args.out.with_suffix(".part")
    with part.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    part.replace(args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
