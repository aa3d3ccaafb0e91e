"""The ``plectrum`` command (DESIGN.md, "CLI"). Stable: scripts depend on its flags and keys."""

from __future__ import annotations

import argparse
import json
import math
import sys

from .parameters import ParameterError, baseline


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2, no usage dump
        self.exit(2, f"plectrum: error: {message}\n")


def _finite(text):
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not finite: {text!r}")
    return value


def _positive(text):
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"must be > 0: {text!r}")
    return value


def _common(sub):
    sub.add_argument("--units", default="nd", choices=("nd", "si"),
                     help="nd: dimensionless (default); si: run a tabulated harvester (--table)"
                     " and report in s, mm, V, uJ")
    sub.add_argument("--table", choices=("1", "A1"), help="harvester table for --units si")
    sub.add_argument("--load", type=_positive, help="load resistance in ohm (--units si; "
                     "default: the load giving the paper's rho = 4.78)")
    sub.add_argument("--radius", type=_finite, help="plectrum radius R (default 300)")
    sub.add_argument("--overlap", type=_finite, help="overlap length w_d (default 3.0)")
    sub.add_argument("--gamma", type=_finite, help="cubic stiffness gamma (default 0)")
    sub.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    sub.add_argument("--out", metavar="FILE.parquet", help="write the time series to Parquet")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="plectrum", description=__doc__)
    subs = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    single = subs.add_parser("single", help="one pluck of the beam at rest")
    single.add_argument("--speed", type=_finite, required=True, help="plucking speed v_p = R omega")
    single.add_argument("--method", default="rk", choices=("rk", "mdtm", "taylor"))
    single.add_argument("--t-end", type=_finite, default=500.0, help="end time (default 500)")
    _common(single)

    periodic = subs.add_parser("periodic", help="periodic plucking from rest")
    periodic.add_argument("--omega", type=_finite, required=True, help="plectrum frequency")
    periodic.add_argument("--revolutions", type=int, default=5)
    periodic.add_argument("--zone", default="rising", choices=("rising", "symmetric"))
    periodic.add_argument("--phase", type=_finite, default=0.0, help="plectrum phase phi0")
    periodic.add_argument("--method", default="rk", choices=("rk", "mdtm", "taylor"))
    _common(periodic)
    params = subs.add_parser("params", help="dimensional and dimensionless parameters of a "
                             "tabulated harvester")
    params.add_argument("--table", choices=("1", "A1"), required=True)
    params.add_argument("--load", type=_positive, help="load resistance in ohm (default: the "
                        "load giving the paper's rho = 4.78)")
    params.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    return parser


def _params(args):
    changes = {}
    if args.radius is not None:
        changes["R"] = args.radius
    if args.overlap is not None:
        changes["w_d"] = args.overlap
    if args.gamma is not None:
        changes["gamma"] = args.gamma
    if getattr(args, "phase", None) is not None:
        changes["phi0"] = args.phase
    return baseline(**changes)


def _print(summary: dict, as_json: bool):
    if as_json:
        print(json.dumps(summary))
        return
    width = max(len(k) for k in summary)
    for key, value in summary.items():
        print(f"{key:<{width}}  {value}")


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    from . import physical
    from .simulate import SimulationError, periodic_pluck, single_pluck
    from .tables import write_table

    try:
        if args.command == "params":
            _print(physical.parameter_report(args.table, baseline(), args.load), args.json)
            return 0
        params = _params(args)
        scales = None
        if args.units == "si":
            if args.table is None:
                raise ParameterError("table", None, "is required with --units si (1 or A1)")
            params, scales = physical.si_model(args.table, params, args.load)
        elif args.table is not None or args.load is not None:
            raise ParameterError("units", args.units, "--table/--load need --units si")
        if args.command == "single":
            result = single_pluck(params, speed=args.speed, t_end=args.t_end,
                                  method=args.method)
        else:
            result = periodic_pluck(params, omega=args.omega, revolutions=args.revolutions,
                                    zone=args.zone, method=args.method)
    except ParameterError as exc:
        print(f"plectrum: error: {exc}", file=sys.stderr)
        return 2
    except SimulationError as exc:
        print(f"plectrum: simulation failed: {exc}", file=sys.stderr)
        return 1
    summary = result.summary()
    if scales is not None:
        convert = (physical.single_summary_si if args.command == "single"
                   else physical.periodic_summary_si)
        summary = convert(summary, result.params, scales)
    if args.out:
        extra = {"command": args.command}
        if scales is not None:  # the series stays dimensionless; the scales convert it
            extra["si_scales"] = {"T_s": scales.T, "W_m": scales.W, "V_v": scales.V,
                                  "load_ohm": scales.load_ohm, "table": args.table}
        write_table(result.series, args.out, params=result.params, method=result.method,
                    extra=extra)
    _print(summary, args.json)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
