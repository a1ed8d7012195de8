"""Command line: ``python -m replicate simulate | sweep | data | digitize``.

Bad arguments print one line, ``replicate: error: ...``, and exit with status 2.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from . import data, digitize
from .cases import case
from .procedure import SCHEMES, Numerics, simulate, sweep


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, no usage dump
        raise SystemExit(_fail(message))


def _fail(message: str) -> int:
    print(f"replicate: error: {message}", file=sys.stderr)
    return 2


def parse_velocities(text: str) -> np.ndarray:
    """Velocities in m/s from ``START:STOP:STEP`` (STOP included) or a comma-separated list."""
    try:
        if ":" in text:
            start, stop, step = (float(x) for x in text.split(":"))
            if not step > 0 or stop < start:
                raise ValueError
            return np.arange(start, stop + 0.5 * step, step)
        return np.array([float(x) for x in text.split(",")])
    except ValueError:
        raise ValueError(f"--velocities must be START:STOP:STEP with STEP > 0 and STOP >= START, "
                         f"or a comma-separated list of m/s, got {text!r}") from None


def _model_args(parser):
    parser.add_argument("--case", type=int, required=True, help="paper case: 3 or 5")
    parser.add_argument("--no-abrasion", action="store_true", help="rigid projectile")
    parser.add_argument("--scheme", choices=SCHEMES, default="godunov")
    parser.add_argument("--friction", type=float, default=0.0, help="friction coefficient mu (default 0)")
    parser.add_argument("--dt", type=float, default=None, help="largest time step in s (default: the scheme's)")
    parser.add_argument("--nodes", type=int, default=Numerics().nodes, help="cells on the nose")


def _setup(args):
    c = case(args.case)
    kwargs = dict(forcing=c.forcing, abrasion=not args.no_abrasion, friction=args.friction,
                  scheme=args.scheme, numerics=Numerics(dt=args.dt, nodes=args.nodes))
    return c, kwargs


def _simulate(args) -> int:
    c, kwargs = _setup(args)
    res = simulate(c.projectile, c.target, args.velocity, **kwargs)
    out = {"case": c.number, "striking_velocity_m_s": res.velocity, "scheme": res.scheme,
           "abrasion": res.abrasion, "depth_m": res.depth, "mass_loss": res.mass_loss,
           "final_mass_kg": float(res.m[-1]), "nose_length_m": res.nose.length,
           "duration_s": res.duration, "steps": res.steps, "reason": res.reason}
    if args.json:
        print(json.dumps(out))
    else:
        print(f"case {c.number}, Vs = {res.velocity:.1f} m/s, scheme {res.scheme}, "
              f"abrasion {'on' if res.abrasion else 'off'}: depth {res.depth:.4f} m, "
              f"mass loss {100 * res.mass_loss:.3f} %, nose length {1e3 * res.nose.length:.2f} mm, "
              f"{res.reason} after {1e3 * res.duration:.3f} ms ({res.steps} steps)")
    return 0


def _sweep(args) -> int:
    c, kwargs = _setup(args)
    table = sweep(c.projectile, c.target, parse_velocities(args.velocities), **kwargs)
    table.insert(0, "case", c.number)
    if args.out:
        table.to_csv(args.out, index=False)
        print(f"wrote {len(table)} rows to {args.out}")
    else:
        print(table.to_csv(index=False), end="")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m replicate",
                     description="Abrasion of ogive-nose projectiles in concrete: the paper's procedure.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    p = sub.add_parser("simulate", help="one penetration of a paper case")
    _model_args(p)
    p.add_argument("--velocity", type=float, required=True, help="striking velocity in m/s")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(func=_simulate)
    p = sub.add_parser("sweep", help="penetrations over a range of striking velocities")
    _model_args(p)
    p.add_argument("--velocities", required=True, help="START:STOP:STEP or a list, in m/s")
    p.add_argument("--out", help="CSV file to write (default: standard output)")
    p.set_defaults(func=_sweep)
    data.register_cli(sub)
    digitize.register_cli(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit status (2 on bad input, with a one-line message)."""
    try:
        args = build_parser().parse_args(argv)
        return args.func(args)
    except SystemExit as exc:
        return exc.code if isinstance(exc.code, int) else _fail(str(exc.code))
    except (ValueError, OSError) as exc:
        return _fail(str(exc).splitlines()[0] if str(exc) else type(exc).__name__)
