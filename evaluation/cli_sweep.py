"""`seaslug sweep`: many lockstep evaluations over a grid or random sample of conditions, on Dask.

    seaslug sweep --mission bowtie --grid sea_state=calm,beaufort2 --grid L2_TSTAR=8,12,16 --out sweep.csv
    seaslug sweep --random 20 --range YAW_RATE_K=0:1 --range current_e=-0.3:0.3 --out sweep.parquet
"""
from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

from evaluation.arguments import positive_count, positive_seconds
from evaluation.sweep import SweepError, check_conditions, grid_conditions, parse_axis, parse_range, run_sweep, sampled_conditions
from seaslug.outputs import OutputError, check_output_file
from sim.ocean import check_ocean_spec

MACHINE_CORES = os.cpu_count() or 1
TABLE_FORMATS = (".csv", ".parquet")
PLOT_FORMATS = (".png",)
MAX_SERIES = 8         # more values of the second axis than this are drawn as one series


def configure(parser: argparse.ArgumentParser) -> None:
    from sim.cli import add_current_argument

    parser.add_argument("--mission", default="trapezoid", help="mission of every run unless an axis sets it (default %(default)s)")
    add_current_argument(parser)
    parser.add_argument("--grid", action="append", default=[], metavar="AXIS=V1,V2,...",
                        help="grid axis: mission, sea_state, current_n, current_e, seed or a PARAMETER (repeatable; "
                             "default: none)")
    parser.add_argument("--random", type=int, default=None, metavar="N", help="draw N random conditions instead (default: the grid)")
    parser.add_argument("--range", action="append", default=[], metavar="AXIS=LOW:HIGH",
                        help="numeric axis range for --random (repeatable; default: none)")
    parser.add_argument("--sample-seed", type=int, default=0, help="seed of the random draw (default %(default)s)")
    parser.add_argument("--ocean", type=check_ocean_spec, default="flat", metavar="OCEAN",
                        help="ocean of every run: flat, shelf[:...], front[:...] or a NetCDF grid (default %(default)s)")
    parser.add_argument("--horizon", type=positive_seconds, default=None, metavar="S",
                        help="mission time limit of each run (default: until the mission completes)")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="an existing Dask scheduler (tcp://...); default: a local cluster")
    parser.add_argument("--workers", type=positive_count, default=MACHINE_CORES,
                        help=f"local cluster worker processes, one run each at a time (default {MACHINE_CORES}: "
                             "this machine's cores)")
    parser.add_argument("--out", type=Path, default=Path("sweep.csv"),
                        help="table: .csv or .parquet, in a folder that exists (default sweep.csv)")
    parser.add_argument("--plot", type=Path, default=None, metavar="PNG",
                        help="summary plot (default: the table's name with .png)")


def conditions_from_args(args: argparse.Namespace) -> list[dict]:
    if args.random is not None:
        if args.grid:
            raise SweepError("give either --grid axes or --random with --range axes, not both")
        if not args.range:
            raise SweepError("--random needs at least one --range AXIS=LOW:HIGH")
        return sampled_conditions([parse_range(text) for text in args.range], args.random, args.sample_seed)
    if args.range:
        raise SweepError("--range axes need --random N")
    if not args.grid:
        raise SweepError("nothing to sweep: give --grid AXIS=V1,V2,... or --random N --range AXIS=LOW:HIGH")
    return grid_conditions([parse_axis(text) for text in args.grid])


def write_table(rows: list[dict], path: Path) -> None:
    import pandas as pd

    table = pd.DataFrame(rows)
    if path.suffix.lower() == ".parquet":
        table.to_parquet(path, index=False)
    else:
        table.to_csv(path, index=False)


def plot_sweep(rows: list[dict], axes: list[str], path: Path) -> Path:
    """Crosstrack std and fraction within 2 m of every run against the first axis, one series per value
    of the second axis (when there is one and it takes few values)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first = axes[0]
    xs = [row.get(first) for row in rows]
    numeric = all(isinstance(x, (int, float)) for x in xs)
    names = sorted(set(map(str, xs)))
    positions = xs if numeric else [names.index(str(x)) for x in xs]
    series_axis = axes[1] if len(axes) > 1 and len({str(r.get(axes[1])) for r in rows}) <= MAX_SERIES else None
    series = sorted({str(r.get(series_axis)) for r in rows}) if series_axis else [""]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for ax, key, label in ((left, "crosstrack.std", "crosstrack std (m)"),
                           (right, "crosstrack.within_2m", "fraction within 2.0 m")):
        for value in series:
            chosen = [k for k, row in enumerate(rows) if not series_axis or str(row.get(series_axis)) == value]
            ax.scatter([positions[k] for k in chosen], [rows[k].get(key, math.nan) for k in chosen],
                       label=f"{series_axis}={value}" if series_axis else None)
        ax.set_xlabel(first)
        ax.set_ylabel(label)
        if not numeric:
            ax.set_xticks(range(len(names)), names)
        if series_axis:
            ax.legend(fontsize="small")
    fig.suptitle(f"sweep of {len(rows)} runs")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def run(args: argparse.Namespace) -> int:
    from dask.distributed import Client, LocalCluster
    from tqdm import tqdm

    from evaluation.runner import EvaluationSpec

    base = EvaluationSpec(mission=args.mission, current_ne=tuple(args.current), horizon_s=args.horizon,
                          ocean=args.ocean)
    try:
        conditions = conditions_from_args(args)
        check_conditions(base, conditions)
    except SweepError as exc:
        print(f"seaslug sweep: {exc}", file=sys.stderr)
        return 2
    plot_path = args.plot if args.plot is not None else args.out.with_suffix(".png")
    try:
        check_output_file(args.out, TABLE_FORMATS)
        check_output_file(plot_path, PLOT_FORMATS)
    except OutputError as exc:
        print(f"seaslug sweep: {exc}", file=sys.stderr)
        return 2
    cluster = None
    if args.scheduler is None:
        # processes, loopback only, no dashboard: nothing listens beyond 127.0.0.1
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None)
    try:
        with Client(cluster if cluster is not None else args.scheduler) as client, \
                tqdm(total=len(conditions), unit="run", desc="sweep", file=sys.stderr) as bar:
            rows = run_sweep(base, conditions, client, on_done=lambda: bar.update(1))
    finally:
        if cluster is not None:
            cluster.close()
    write_table(rows, args.out)
    print(f"wrote {len(rows)} runs to {args.out}")
    failed = [row for row in rows if row["error"]]
    for row in failed:
        print(f"run failed: {row['error']}", file=sys.stderr)
    axes = list(conditions[0].keys())
    print(f"wrote {plot_sweep(rows, axes, plot_path)}")
    return 1 if failed else 0
