"""The ``kitevtol`` console command."""

from __future__ import annotations

import sys

import click

from .config import SystemConfig
from .errors import KitevtolError

@click.group()
@click.version_option(package_name="kitevtol")
def cli() -> None:
    """kitevtol: launch and landing of flexible-wing kite power systems."""

@cli.command("config")
@click.option("--from", "source", type=click.Path(exists=True, dir_okay=False), help="TOML file to read and validate.")
def config_cmd(source: str | None) -> None:
    """Print the configuration (the paper's defaults, or a validated file) as TOML."""

    from . import _core

    cfg = SystemConfig.from_toml(source) if source else SystemConfig.default()
    click.echo(_core.config_to_toml(cfg.to_json()), nl=False)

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
    import json
    import math
    import pathlib

    from . import report

    cfg = SystemConfig.from_toml(config_path) if config_path else SystemConfig.default()
    summary = report.summary(cfg)
    written = []
    if not no_figures:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from . import plot

        folder = pathlib.Path(out_dir)
        folder.mkdir(parents=True, exist_ok=True)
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


@cli.command("simulate")
@click.argument("case", type=click.Choice(["parked", "reel-out", "steering", "hover"]))
@click.option("--duration", type=float, default=60.0, show_default=True, help="Simulated time [s].")
@click.option("--warmup", type=float, default=0.0, show_default=True, help="Flown before the record starts [s] (winch held, controllers on).")
@click.option("--w20", type=float, default=None, help="Mean wind at 20 ft [m/s] (default: the configuration's).")
@click.option("--seed", type=int, default=None, help="Turbulence seed (default: the configuration's).")
@click.option("--reel-speed", type=float, default=1.0, show_default=True, help="Reel-out speed [m/s] (reel-out).")
@click.option("--steering", type=float, default=0.1, show_default=True, help="Constant u_s (steering).")
@click.option("--config", "config_path", type=click.Path(exists=True, dir_okay=False), help="System configuration (TOML).")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON (radians, SI units).")
def simulate_cmd(case: str, duration: float, warmup: float, w20: float | None, seed: int | None, reel_speed: float, steering: float, config_path: str | None, as_json: bool) -> None:
    """Simulate the parked kite (heading control), reel-out at an imposed speed, constant
    steering or the drone hovering with the kite on the link (calm air: --w20 0), and print the final state and the speed of the run."""
    import json
    import math

    from .sim import simulate

    cfg = SystemConfig.from_toml(config_path) if config_path else SystemConfig.default()
    result = simulate(case, duration=duration, warmup=warmup, config=cfg, w20=w20, seed=seed, reel_speed=reel_speed, steering=steering)
    summary = result.summary()
    if as_json:
        click.echo(json.dumps(summary, indent=2))
        return
    deg = {"elevation", "pitch", "heading"}
    units = {"wind_speed_at_kite": "m/s", "winch_force": "N", "tether_length": "m", "reel_speed": "m/s", "wall_time": "s", "duration": "s", "warmup": "s"}
    for key, value in summary.items():
        if key in deg:
            click.echo(f"{key:>20}: {math.degrees(value):10.3f} deg")
        elif isinstance(value, str):
            click.echo(f"{key:>20}: {value}")
        else:
            click.echo(f"{key:>20}: {value:10.4g} {units.get(key, '')}".rstrip())


def main() -> None:
    """Entry point: runs the command group, turning kitevtol errors into a one-line message."""
    try:
        cli(standalone_mode=False)
    except click.exceptions.Abort:
        sys.exit(130)
    except click.ClickException as exc:
        exc.show()
        sys.exit(exc.exit_code)
    except KitevtolError as exc:
        click.echo(f"kitevtol: error: {exc}", err=True)
        sys.exit(2)
