"""``dsmt-grasp bench``: single-frame latency, batch throughput and memory, and the baseline.

``--frame FRAME.yaml`` benchmarks the pipeline of that frame (default the shipped one).

A thin layer over :mod:`cli.bench` (issue 5; SPEC section 8); ``--scale`` measures the belief
library instead (``classic`` fusion of 10 sources on n = 4, 5 and the hyper-power set n = 5).
"""
from __future__ import annotations

import argparse
import json

from cli.errors import EXIT_OK, UsageError
from cli.pipeline.params import add_frame_argument

__all__ = ["NAME", "HELP", "EXAMPLE", "add_arguments", "run", "format_table"]

NAME = "bench"
HELP = "measure decision latency, batch throughput and memory against a hand-written baseline"
EXAMPLE = ("  dsmt-grasp bench\n"
           "  dsmt-grasp bench --json --frames 200000 --calls 20000\n"
           "  dsmt-grasp bench --scale --json\n"
           "  dsmt-grasp bench --frame docs/examples/four-shapes/frame.yaml --frames 200000\n"
           "  dsmt-grasp bench --statespace --json")


#: The batch run's size SPEC section 8's targets are stated for (and --frames' default).
TARGET_FRAMES = 1_000_000

#: Upper bounds of --frames and --calls: their inputs are held in memory (48 bytes a frame,
#: about 200 bytes a timed call), so larger values would fail allocating, not measure.
MAX_FRAMES = 20_000_000
MAX_CALLS = 1_000_000


def _count(flag: str, most: int):
    def parse(text: str) -> int:
        expected = f"expected a whole number in [1, {most:,}] ({flag} {most:,} at most: its inputs are held in memory)"
        try:
            number = float(text) if any(c in text for c in ".eE") else int(text)
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"{text[:40]!r}: {expected}") from None
        if isinstance(number, float) and not number.is_integer():
            raise argparse.ArgumentTypeError(f"{text[:40]!r}: {expected}")
        if not 1 <= number <= most:
            raise argparse.ArgumentTypeError(f"{text[:40]!r}: {expected}")
        return int(number)
    return parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    parser.add_argument("--frames", type=_count("--frames", MAX_FRAMES), default=TARGET_FRAMES, metavar="N",
                        help="frames of the batch run (default 1000000)")
    parser.add_argument("--calls", type=_count("--calls", MAX_CALLS), default=20_000, metavar="N",
                        help="single-frame calls timed (default 20000)")
    parser.add_argument("--scale", action="store_true",
                        help="measure classic fusion of 10 sources (n = 4, 5) and D^Θ for n = 5")
    parser.add_argument("--seed", type=int, default=0, help="seed of --scale's random sources")
    parser.add_argument("--statespace", action="store_true",
                        help="measure the state-space explorer on Ciardo's Kanban net (N = 4)")
    add_frame_argument(parser)


_ROWS = (
    ("single decision, median", "single_us_median", "µs"),
    ("single decision, p99", "single_us_p99", "µs"),
    ("baseline decision, median", "baseline_us_median", "µs"),
    ("single / baseline", "single_over_baseline", "x (target <= 2)"),
    ("batch throughput", "batch_frames_per_s", "frames/s"),
    ("baseline throughput", "baseline_frames_per_s", "frames/s"),
    ("batch / baseline", "batch_over_baseline", "x (target >= 50)"),
    ("batch peak memory (fresh process)", "batch_peak_mib", "MiB (target <= 1536)"),
    ("decide --input, CSV log", "csv_rows_per_s", "rows/s, end to end (cli.bench_logs)"),
    ("decide --input, Parquet log", "parquet_rows_per_s", "rows/s, end to end"),
    ("decide --input, JSON Lines log", "jsonl_rows_per_s", "rows/s, end to end"),
)


def format_table(figures: dict) -> str:
    """The figures as an aligned text table."""
    lines = [f"{'measure':36} {'value':>14}  unit"]
    for label, key, unit in _ROWS:
        if key not in figures:  # e.g. the log figures of cli.bench_logs
            continue
        value = figures[key]
        text = f"{value:,.0f}" if value >= 1000 else f"{value:.2f}"
        lines.append(f"{label:36} {text:>14}  {unit}")
    backend = figures.get("batch_backend")
    lines.append(f"(batch over {figures['batch_frames']:,} frames"
                 + (f", {backend} backend" if backend else "")
                 + (f"; frame {figures['frame']}: {', '.join(figures['frame_ids'])})"
                    if "frame" in figures else ")"))
    if figures["batch_frames"] < TARGET_FRAMES:
        lines.append(f"note: the targets are for {TARGET_FRAMES:,} frames; over "
                     f"{figures['batch_frames']:,} the batch path's fixed costs (start-up, "
                     "kernel compilation, threads) weigh more, so batch / baseline reads low: "
                     "run without --frames for figures to compare with the targets")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    from cli import bench
    from cli.pipeline import Pipeline

    if args.frame is not None:
        Pipeline(frame=args.frame)  # a bad frame (or one without its nets): refused at once
    if args.statespace:
        from cli import bench_statespace

        figures = bench_statespace.run()
        print(json.dumps(figures) if args.json else "\n".join(f"{k}: {v}" for k, v in figures.items()))
        return EXIT_OK
    if args.scale:
        figures = bench.scale(args.seed)
        if args.json:
            print(json.dumps(figures))
        else:
            for row in figures["scale"]:
                print(f"classic fusion, {row['sources']} sources, n = {row['n']}: "
                      f"{row['seconds']:.4f} s")
            print(f"hyper-power set n = 5: {figures['hyperpower_n5_seconds']:.4f} s")
        return EXIT_OK
    if args.frames < 1 or args.calls < 1:  # pragma: no cover - argparse checks
        raise UsageError("--frames and --calls must be >= 1")
    figures = bench.run_all(frames=args.frames, calls=args.calls, frame=args.frame)
    from cli import bench_logs  # logs of --frames rows: read, decide, write (issue 12)

    figures.update(bench_logs.figures(args.frames))
    print(json.dumps(figures) if args.json else format_table(figures))
    return EXIT_OK
