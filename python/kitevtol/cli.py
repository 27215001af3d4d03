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
