"""`seaslug log`: a run's tlog (SITL, lockstep or the boat) as survey data, a map or a summary.

    seaslug log export RUN.tlog --format netcdf -o RUN.nc     # or csv, geojson, gpx
    seaslug log plot RUN.tlog --map temperature -o RUN.png     # depth, temperature, salinity, speed
    seaslug log summary RUN.tlog [--json]

A failure prints one sentence to stderr, exits 1 and leaves no output file behind.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from survey.exports import FORMATS, SUFFIXES, ExportError, export
from survey.maps import MAP_VARIABLES, NO_SALINITY, MapError, format_summary, plot_map, summary
from survey.runlog import RunLogError, read_run

EXIT_ERROR = 1
TLOG_HELP = "a tlog the autopilot wrote (SITL, boat or evaluate --log)"


def configure(parser: argparse.ArgumentParser) -> None:
    sub = parser.add_subparsers(dest="action", metavar="ACTION", required=True)
    out = sub.add_parser("export", help="the run's measurements as one time series: netcdf (CF-1.8), csv, geojson, gpx")
    out.add_argument("tlog", type=Path, help=TLOG_HELP)
    out.add_argument("--format", required=True, help=f"one of {', '.join(FORMATS)}")
    out.add_argument("-o", "--output", type=Path, help="file to write (default: the tlog's name with the format's suffix)")
    plot = sub.add_parser("plot", help="a map of the track coloured by a measurement, with a colour bar")
    plot.add_argument("tlog", type=Path, help=TLOG_HELP)
    plot.add_argument("--map", required=True, metavar="VARIABLE", help=f"one of {', '.join(MAP_VARIABLES)}")
    plot.add_argument("-o", "--output", type=Path, help="PNG to write (default: the tlog's name, -VARIABLE.png)")
    info = sub.add_parser("summary", help="duration, distance, modes, faults, energy and data coverage")
    info.add_argument("tlog", type=Path, help=TLOG_HELP)
    info.add_argument("--json", action="store_true", help="print the figures as JSON")


def _fail(text: str) -> int:
    print(f"seaslug log: {text}", file=sys.stderr)
    return EXIT_ERROR


def run(args: argparse.Namespace) -> int:
    # Option values are checked before the (possibly long) read of the log.
    if args.action == "export" and args.format not in FORMATS:
        return _fail(f"unknown format {args.format!r}: choose one of {', '.join(FORMATS)}")
    if args.action == "plot" and args.map not in MAP_VARIABLES:
        return _fail(f"unknown map variable {args.map!r}: choose one of {', '.join(MAP_VARIABLES)}")
    if args.action == "plot" and args.map == "salinity":   # no tlog carries it: say so before a long read
        return _fail(f"{args.tlog.name} {NO_SALINITY}")
    try:
        log = read_run(args.tlog)
        if args.action == "export":
            path = args.output or args.tlog.with_suffix(SUFFIXES[args.format])
            print(f"wrote {export(log, args.format, path)} ({log.table['time'].size} samples)")
        elif args.action == "plot":
            path = args.output or args.tlog.with_name(f"{args.tlog.stem}-{args.map}.png")
            print(f"wrote {plot_map(log, args.map, path)}")
        else:
            figures = summary(log)
            print(json.dumps(figures, indent=2) if args.json else format_summary(figures))
    except (RunLogError, ExportError, MapError) as exc:
        return _fail(str(exc))
    except OSError as exc:
        return _fail(f"cannot write {getattr(exc, 'filename', None) or 'the output'}: {exc.strerror or exc}")
    return 0
