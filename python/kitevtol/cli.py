"""The ``kitevtol`` console command."""

from __future__ import annotations

import json
import math
import pathlib
import sys
from typing import Any

import click

from .config import SystemConfig
from .errors import KitevtolError
from .sim import CASES, SimOptions, simulate

@click.group()
@click.version_option(package_name="kitevtol")
def cli() -> None:
    """kitevtol: launch and landing of flexible-wing kite power systems."""

@cli.command("config")
@click.option("--from", "source", type=click.Path(exists=True, dir_okay=False), help="TOML file to read and validate.")
def config_cmd(source: str | None) -> None:
    """Print the configuration (the paper's defaults, or a validated file) as TOML, each
    field with its description, unit and allowed range."""
    cfg = SystemConfig.from_toml(source) if source else SystemConfig.default()
    click.echo(cfg.commented_toml(), nl=False)


_FIGURES = {
    "fig4_parking_map": "figure4",
    "fig5_reel_map_pitch0": "figure5",
    "fig6_reel_map_pitch-7.5": "figure6",
    "fig7_shear_profiles": "shear_profiles",
    "fig9_release_altitude": "release_altitude_map",
}
"""File name of each figure of ``kitevtol analyze`` → the ``kitevtol.plot`` function drawing it."""


@cli.command("analyze")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default="results", show_default=True, help="Folder for the figures.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON instead of text.")
@click.option("--config", "config_path", type=click.Path(exists=True, dir_okay=False), help="System configuration (TOML).")
@click.option("--no-figures", is_flag=True, help="Skip the figures (summary only).")
def analyze_cmd(out_dir: str, as_json: bool, config_path: str | None, no_figures: bool) -> None:
    """Steady-state analysis: the paper's figures 4-7 and 9, and a summary of our numbers beside
    the paper's (equilibria, drone sizing, release altitudes, launch decisions)."""
    import dataclasses

    from . import report

    folder = None if no_figures else _output_folder(out_dir)
    cfg = SystemConfig.from_toml(config_path) if config_path else SystemConfig.default()
    summary = report.summary(cfg)
    written = []
    if folder is not None:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from . import plot

        with click.progressbar(list(_FIGURES.items()), label="figures", file=sys.stderr) as items:
            for name, func in items:
                fig = getattr(plot, func)(cfg)
                path = folder / f"{name}.png"
                fig.savefig(path, dpi=120, bbox_inches="tight")
                written.append(str(path))
                plt.close(fig)
    if as_json:
        def clean(v: object) -> object:
            """JSON has no NaN: undefined numbers become null."""
            return None if isinstance(v, float) and not math.isfinite(v) else v

        data = {
            "comparison": [{k: clean(v) for k, v in dataclasses.asdict(r).items()} for r in summary.rows],
            "drone": {k: clean(v) for k, v in dataclasses.asdict(summary.drone).items()},
            "decisions": {f"{w:g}": {k: clean(v) for k, v in dataclasses.asdict(d).items()} for w, d in summary.decisions.items()},
            "figures": written,
        }
        click.echo(json.dumps(data, indent=2))
    else:
        click.echo(report.format_summary(summary))
        for path in written:
            click.echo(f"wrote {path}")


def _output_folder(path: str) -> pathlib.Path:
    """``path`` created as a folder; a click error (exit 2, one line) if it cannot be."""
    folder = pathlib.Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / ".kitevtol-write-test"
        probe.touch()
        probe.unlink()
    except OSError as e:
        raise click.BadParameter(f"cannot write to {path}: {e.strerror or e}", param_hint="'--out'") from None
    return folder


_SIM_DEFAULTS = SimOptions()
"""The Python defaults (the engine's): the command line shows and uses the same."""


def _case(_ctx: click.Context, _param: click.Parameter, value: str) -> str:
    name = value.replace("-", "_")
    if name not in CASES:
        raise click.BadParameter(f"{value!r} is not one of {', '.join(CASES)} (or with '-')")
    return name


@cli.command("simulate")
@click.argument("case", callback=_case, metavar="CASE")
@click.option("--duration", type=float, default=_SIM_DEFAULTS.duration, show_default=True, help="Simulated time [s].")
@click.option("--warmup", type=float, default=_SIM_DEFAULTS.warmup, show_default=True, help="Flown before the record starts [s] (winch held, controllers on).")
@click.option("--w20", type=float, default=None, help="Mean wind at 20 ft [m/s] (default: the configuration's).")
@click.option("--seed", type=int, default=None, help="Turbulence seed (default: the configuration's).")
@click.option("--tether-length", type=float, default=None, help="Initial tether length [m] (default: 100 m; hover: its lift-off length).")
@click.option("--segments", type=int, default=None, help="Tether segments (default: the configuration's).")
@click.option("--reel-speed", type=float, default=_SIM_DEFAULTS.reel_speed, show_default=True, help="Reel-out speed [m/s] (reel-out; negative: reel-in).")
@click.option("--min-tether-length", type=float, default=_SIM_DEFAULTS.min_tether_length, show_default=True, help="A reel-in stops at this length [m].")
@click.option("--steering", type=float, default=_SIM_DEFAULTS.steering, show_default=True, help="Constant u_s after the delay (steering).")
@click.option("--steering-delay", type=float, default=_SIM_DEFAULTS.steering_delay, show_default=True, help="Heading control before the constant u_s [s] (steering).")
@click.option("--heading-command", type=float, default=math.degrees(_SIM_DEFAULTS.heading_command), show_default=True, help="Commanded heading [deg] (0 = zenith).")
@click.option("--hover-height", type=float, default=_SIM_DEFAULTS.hover_height, show_default=True, help="Height of the KCU [m] (hover).")
@click.option("--control-rate", type=float, default=_SIM_DEFAULTS.control_rate, show_default=True, help="Control rate [Hz].")
@click.option("--output-rate", type=float, default=_SIM_DEFAULTS.output_rate, show_default=True, help="Output rate [Hz] (a divisor of the control rate).")
@click.option("--config", "config_path", type=click.Path(exists=True, dir_okay=False), help="System configuration (TOML).")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default=None, help="Folder for the series (series.csv, metadata.json, result.npz) and the figure.")
@click.option("--no-figures", is_flag=True, help="With --out: skip the figure.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON (radians, SI units).")
def simulate_cmd(case: str, config_path: str | None, out_dir: str | None, no_figures: bool, as_json: bool, heading_command: float, **options: Any) -> None:
    """Simulate CASE: parked (heading control), reel-out (or reel_out: imposed reel speed),
    steering (constant u_s after a delay, open loop) or hover (the drone holding the kite on
    the link; calm air: --w20 0). Prints the final state, how the run ended (completed, or
    a physical end such as ground contact, with its time) and the speed of the run."""
    folder = _output_folder(out_dir) if out_dir else None
    cfg = SystemConfig.from_toml(config_path) if config_path else SystemConfig.default()
    options["heading_command"] = math.radians(heading_command)
    result = simulate(case, cfg, **options)
    summary = result.summary()
    if folder is not None:
        written = result.write(folder, figures=not no_figures)
        if not as_json:
            for path in written:
                click.echo(f"wrote {path}", err=True)
    if as_json:
        click.echo(json.dumps(_clean(summary), indent=2))
        return
    _print_summary(summary)


def _scenario(_ctx: click.Context, _param: click.Parameter, value: str) -> str:
    from .scenario import SCENARIOS, scenario_name

    try:
        return scenario_name(value)
    except KitevtolError:
        raise click.BadParameter(f"{value!r} is not one of {', '.join(SCENARIOS)} (or with '_')") from None


def _settings(_ctx: click.Context, _param: click.Parameter, values: tuple[str, ...]) -> dict[str, Any]:
    """``key=value`` pairs as options: the value read as JSON (numbers, true/false, null,
    lists, objects) or else kept as text; a dotted key sets a field of a section
    (``heading.kp=2``)."""
    out: dict[str, Any] = {}
    for item in values:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or not key:
            raise click.BadParameter(f"{item!r} is not key=value", param_hint="'--set'")
        try:
            value: Any = json.loads(text)
        except json.JSONDecodeError:
            value = text
        if text.strip().lower().lstrip("+-") in ("nan", "inf", "infinity"):
            raise click.BadParameter(f"{key} = {text}: must be a finite number", param_hint="'--set'")
        *sections, leaf = key.split(".")
        node = out
        for section in sections:
            node = node.setdefault(section, {})
            if not isinstance(node, dict):
                raise click.BadParameter(f"{key!r}: {section} is set to a value and a section", param_hint="'--set'")
        node[leaf] = value
    return out


@cli.command("run")
@click.argument("name", callback=_scenario, metavar="NAME")
@click.option("--w20", type=float, default=None, help="Mean wind at 20 ft [m/s] (default: the scenario's: assisted launch 5, mast launch 8, landing 7).")
@click.option("--seed", type=click.IntRange(min=0), default=None, help="Turbulence seed (default: the configuration's).")
@click.option("--config", "config_path", type=click.Path(exists=True, dir_okay=False), help="TOML: the system configuration's sections and a [scenario] table of options.")
@click.option("--set", "settings", multiple=True, metavar="KEY=VALUE", callback=_settings, help="A scenario option by name, as kitevtol.run takes it (SI units, radians), e.g. reel_speed=-3 or heading.kp=2; repeatable.")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default=None, help="Folder for the series (series.csv, metadata.json, result.npz) and the standard plots.")
@click.option("--no-figures", is_flag=True, help="With --out: skip the plots.")
@click.option("--animation", "animate", is_flag=True, help="With --out: also write animation.gif.")
@click.option("--json", "as_json", is_flag=True, help="Print the verdict and the metrics as JSON (SI units, radians).")
def run_cmd(name: str, w20: float | None, seed: int | None, config_path: str | None, settings: dict[str, Any], out_dir: str | None, no_figures: bool, animate: bool, as_json: bool) -> None:
    """Run the scenario NAME (assisted-launch, mast-launch, landing) to its verdict. Prints
    the verdict and the metrics; the exit status is 0 for every completed run, whatever its
    verdict, and 2 for bad input."""
    from .scenario import run

    folder = _output_folder(out_dir) if out_dir else None
    overrides = dict(settings)
    for key, value in (("w20", w20), ("seed", seed)):
        if value is not None:
            overrides[key] = value
    show = not as_json and sys.stderr.isatty()
    if show:
        with click.progressbar(length=1000, label=name, file=sys.stderr, show_percent=True) as bar:

            def progress(t: float, limit: float) -> None:
                done = min(int(1000 * t / limit), 1000) if limit > 0 else 0
                if done > bar.pos:
                    bar.update(done - bar.pos)

            result = run(name, config_path, progress=progress, **overrides)
            # A run that ends before its time limit (a verdict) is complete all the same.
            bar.update(1000 - bar.pos)
    else:
        result = run(name, config_path, **overrides)
    summary = result.summary()
    written = result.write(folder, figures=not no_figures, animation=animate) if folder is not None else []
    if as_json:
        click.echo(json.dumps(summary, indent=2))
        return
    verdict = "success" if result.success else f"FAILURE ({result.reason})"
    click.echo(f"{result.scenario}: {verdict} at t = {result.t_end:.2f} s: {result.message}")
    click.echo("phases: " + ", ".join(f"{n} at {t:.1f} s" for n, t in result.phases))
    for key, value in result.metrics.items():
        if value is None:
            click.echo(f"{key:>20}: -")
        elif key == "max_elevation":
            click.echo(f"{key:>20}: {math.degrees(value):10.3f} deg")
        else:
            click.echo(f"{key:>20}: {value:10.4g} {_METRIC_UNITS.get(key, '')}".rstrip())
    click.echo(f"{'wall_time':>20}: {result.wall_time:10.4g} s")
    click.echo(f"{'real_time_factor':>20}: {result.real_time_factor:10.4g}")
    for path in written:
        click.echo(f"wrote {path}", err=True)


_METRIC_UNITS = {
    "release_time": "s", "release_altitude": "m", "peak_tether_force": "N", "peak_link_force": "N", "saturation_time": "s",
    "drone_energy": "J", "battery_energy": "J", "duration": "s", "min_clearance": "m", "final_altitude": "m", "final_tether_length": "m",
}


_UNITS = {"wind_speed_at_kite": "m/s", "winch_force": "N", "tether_length": "m", "reel_speed": "m/s", "wall_time": "s", "duration": "s", "warmup": "s", "outcome_time": "s"}


def _print_summary(summary: dict[str, Any]) -> None:
    deg = {"elevation", "pitch", "heading"}
    for key, value in summary.items():
        if key in deg:
            click.echo(f"{key:>20}: {math.degrees(value):10.3f} deg")
        elif key == "outcome_reason":
            click.echo(f"{'why':>20}: {value}")
        elif isinstance(value, str):
            click.echo(f"{key:>20}: {value}")
        else:
            click.echo(f"{key:>20}: {value:10.4g} {_UNITS.get(key, '')}".rstrip())


def _clean(data: dict[str, Any]) -> dict[str, Any]:
    """JSON has no NaN: undefined numbers become null."""
    return {k: None if isinstance(v, float) and not math.isfinite(v) else v for k, v in data.items()}


def _only(_ctx: click.Context, _param: click.Parameter, value: str | None) -> list[int]:
    from .figures import parse_only

    try:
        return parse_only(value)
    except KitevtolError as exc:
        raise click.BadParameter(str(exc)) from None


@cli.command("figures")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default="figures", show_default=True, help="Folder for figNN_*.png and the gallery index.md.")
@click.option("--only", callback=_only, default=None, metavar="LIST", help="Figures to make, e.g. 4,7,10-12 (default: 4-21).")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Turbulence seed of every scenario run.")
@click.option("--workers", type=click.IntRange(min=1), default=None, help="Scenario runs at a time (default: the CPU count).")
def figures_cmd(out_dir: str, only: list[int], seed: int, workers: int | None) -> None:
    """The paper's figures 4-21 as PNG and a gallery page (index.md) with the paper's claim
    beside our measured values for each; figures 10-21 run the scenarios they need
    concurrently (about 17 runs). A failed run is drawn with its verdict; the exit status is
    0 whatever the verdicts, 2 for bad input."""
    from .figures import make

    folder = _output_folder(out_dir)
    if sys.stderr.isatty():
        with click.progressbar(length=1000, label="scenario runs", file=sys.stderr, show_percent=True) as bar:

            def progress(share: float) -> None:
                done = min(int(1000 * share), 1000)
                if done > bar.pos:
                    bar.update(done - bar.pos)

            outcomes = make(folder, only, seed, workers, progress=progress)
    else:
        outcomes = make(folder, only, seed, workers)
    for o in outcomes:
        state = f"wrote {o.image}" if o.image is not None else "NOT DRAWN"
        click.echo(f"fig. {o.figure.number:2d}: {state}" + (f" ({o.error})" if o.error else ""))
    click.echo(f"wrote {folder / 'index.md'}")


def main() -> None:
    """Entry point: runs the command group, turning kitevtol errors into a one-line message."""
    try:
        cli(standalone_mode=False)
    except click.exceptions.Abort:
        sys.exit(130)
    except click.UsageError as exc:  # bad input on the command line: one line, no usage
        click.echo(f"kitevtol: error: {exc.format_message()}", err=True)
        sys.exit(exc.exit_code)
    except click.ClickException as exc:
        exc.show()
        sys.exit(exc.exit_code)
    except KitevtolError as exc:
        click.echo(f"kitevtol: error: {exc}", err=True)
        sys.exit(2)
    except OSError as exc:  # a file that cannot be read or written
        click.echo(f"kitevtol: error: {exc}", err=True)
        sys.exit(2)
    except ImportError as exc:  # an optional dependency not installed: its message says which extra
        click.echo(f"kitevtol: error: {exc}", err=True)
        sys.exit(2)


@cli.command("sweep")
@click.argument("sweep_file", type=click.Path(exists=True, dir_okay=False), metavar="SWEEP.toml")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False), help="Results file (Parquet); finished runs are kept in OUT.parts/ until the sweep ends.")
@click.option("--workers", type=click.IntRange(1, 1024), default=None, help="Threads (default: one per core); with --scheduler local, the Dask worker processes.")
@click.option("--scheduler", default=None, metavar="ADDRESS", help="Run on a Dask cluster: its scheduler address (tcp://host:8786), or 'local' for a LocalCluster on this machine.")
@click.option("--chunk-size", type=click.IntRange(1, 10_000), default=None, help="With --scheduler: runs per Dask task (default: about four tasks per worker thread, at most 50).")
@click.option("--resume", is_flag=True, help="Continue the sweep in OUT: the runs already there are not run again. Without it, an existing OUT is an error.")
@click.option("--series", is_flag=True, help="Also keep every run's time series, one Parquet file per run in OUT.series/.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON (and no progress line).")
def sweep_cmd(sweep_file: str, out: str, workers: int | None, scheduler: str | None, chunk_size: int | None, resume: bool, series: bool, as_json: bool) -> None:
    """Run the sweep of SWEEP.toml (a scenario, a [grid] of parameters, seeds; docs/batches.md)
    into a Parquet file, one row per run; the file is checked in full before the first run.
    Prints the successes and the failures by reason. Ctrl-C stops it (exit 130), keeping
    every finished run; run it again with --resume to finish it."""
    from .batch import Sweep, sweep
    from .batch.series import series_folder
    from .batch.store import parts_folder

    spec = Sweep.from_toml(sweep_file)
    target = pathlib.Path(out)
    if not resume and (target.exists() or parts_folder(target).exists()):
        raise click.BadParameter(f"{out} exists: pass --resume to continue its sweep, or remove it", param_hint="'--out'")
    if scheduler not in (None, "local") and not as_json:
        click.echo(f"connecting to the Dask scheduler at {scheduler} …", err=True)
    df = sweep(spec, out=out, workers=workers, scheduler=scheduler, resume=True, chunk_size=chunk_size, progress=False if as_json else None, series=series)
    reasons = {str(k): int(v) for k, v in df["reason"].value_counts().items()}
    summary = {"scenario": spec.scenario, "runs": len(df), "successes": int(df["success"].sum()), "reasons": reasons, "out": str(target)}
    if series:
        summary["series"] = str(series_folder(target))
    if as_json:
        click.echo(json.dumps(summary, indent=2))
        return
    click.echo(f"{spec.scenario}: {summary['successes']} of {summary['runs']} runs succeeded")
    for reason, count in sorted(reasons.items(), key=lambda kv: -kv[1]):
        click.echo(f"{reason:>24}: {count}")
    click.echo(f"wrote {target}" + (f" and {summary['series']}/" if series else ""), err=True)


@cli.command("envelope")
@click.argument("results", type=click.Path(dir_okay=False), metavar="RESULTS.parquet")
@click.option("--out", "out_dir", type=click.Path(file_okay=False), default="envelopes", show_default=True, help="Folder for envelope.csv and the maps.")
def envelope_cmd(results: str, out_dir: str) -> None:
    """Success probabilities of a sweep with Wilson 95 % intervals, as envelope.csv and maps
    over (W20, h_r) for the assisted launch or (W20, v̄_ro) for the mast launch and the
    landing, with the paper's analytic boundaries on top (docs/batches.md)."""
    from .batch import envelope

    folder = _output_folder(out_dir)
    for path in envelope.write(results, folder):
        click.echo(f"wrote {path}")
