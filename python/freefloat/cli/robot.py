"""The robot-model commands of the ``freefloat`` CLI: ``robot info``, ``simulate`` and
``bench dynamics``. Registered on the app in :mod:`freefloat.cli`."""

from __future__ import annotations

import csv
import time
from pathlib import Path
from typing import Any

import numpy as np
import typer

from freefloat.cli.util import fail, guarded
from freefloat._outputs import check_dir_path, staged_dir
from freefloat.errors import FreefloatError, InvalidParameterError
from freefloat.json_output import strict_json
from freefloat.robot.model import Robot

#: The shipped robot files of a source checkout (``make`` installs freefloat editable from it).
ROBOTS_DIR = Path(__file__).resolve().parents[3] / "robots"


def _floats(name: str, text: str | None) -> np.ndarray | None:
    if text is None:
        return None
    try:
        return np.array([float(x) for x in text.replace(",", " ").split()], dtype=float)
    except ValueError:
        fail(ValueError(f"`--{name}` must be numbers separated by commas, got {text!r}"))


def robot_info(path: Path) -> None:
    """Prints the robot's kind, sizes, masses, inertias and limits."""
    try:
        robot = Robot.from_file(path)
    except FreefloatError as err:
        fail(err)
    typer.echo(f"{robot.name} ({robot.kind}): {robot.n_joints} joints, nq = {robot.nq}, nv = {robot.nv}, "
               f"total mass {robot.total_mass:.6g} kg")
    typer.echo(f"q = [{', '.join(_q_names(robot))}]")
    typer.echo(f"{'body':<10} {'kind':<10} {'parent':<8} {'mass kg':>9} {'Ixx':>9} {'Iyy':>9} {'Izz':>9}  limits (pos; vel; torque)")
    for b in robot.bodies():
        i = b["inertia_kg_m2"]
        limits = ""
        if b["kind"] in ("revolute", "prismatic"):
            lo, hi = b["position_limits"]
            limits = f"[{lo:.4g}, {hi:.4g}]; {b['velocity_limit']:.4g}; {b['torque_limit']:.4g}"
        typer.echo(f"{b['name']:<10} {b['kind']:<10} {b['parent'] or '-':<8} {b['mass_kg']:>9.4g} "
                   f"{i[0][0]:>9.4g} {i[1][1]:>9.4g} {i[2][2]:>9.4g}  {limits}")


def _q_names(robot: Robot) -> list[str]:
    base = ["x0", "y0", "theta0"] if robot.kind == "planar" else ["x0", "y0", "z0", "qx", "qy", "qz", "qw"]
    return base + robot.joint_names


def _v_names(robot: Robot) -> list[str]:
    base = ["vx0", "vy0", "omega0"] if robot.kind == "planar" else ["vx0", "vy0", "vz0", "wx0", "wy0", "wz0"]
    return base + [f"{j}_rate" for j in robot.joint_names]


def simulate(
    path: Path,
    out: Path,
    duration_s: float,
    dt_s: float,
    integrator: str,
    q0: str | None,
    v0: str | None,
    tau: str | None,
    record_every: int,
    tau_csv: Path | None = None,
    force: bool = False,
) -> None:
    """Simulates the full dynamics under joint torques (constant, or one CSV row per step);
    writes trajectory.csv and summary.json."""
    check_dir_path(out, "--out", "simulate", force)  # before the simulation
    try:
        robot = Robot.from_file(path)
        q = _floats("q0", q0)
        q = robot.neutral_configuration() if q is None else q
        torques = _floats("tau", tau)
        if tau_csv is not None:
            if torques is not None:
                fail(ValueError("give either `--tau` or `--tau-csv`, not both"))
            torques = _torque_table(tau_csv)
        result = robot.simulate(q, _floats("v0", v0), torques, dt_s=dt_s, duration_s=duration_s,
                                integrator=integrator, record_every=record_every)
    except FreefloatError as err:
        fail(err)
    final = out
    with staged_dir(final, "simulate", force) as out:
        summary = _write_simulation(out, path, robot, result, integrator, dt_s, duration_s)
    out = final
    d = summary["drift"]
    typer.echo(f"{summary['samples']} samples -> {out / 'trajectory.csv'}")
    typer.echo(f"drift: linear momentum {d['linear_momentum']:.3e} kg m/s, angular momentum "
               f"{d['angular_momentum']:.3e} kg m^2/s, energy {d['energy']:.3e} J "
               f"({d['energy_relative']:.3e} relative), CoM {d['com']:.3e} m")


def _write_simulation(out: Path, path: Path, robot: Robot, result: Any, integrator: str, dt_s: float, duration_s: float) -> dict[str, Any]:
    """Writes trajectory.csv and summary.json into ``out``; returns the summary (with NaN where
    the file has null)."""
    header = (["t_s"] + _q_names(robot) + _v_names(robot) + ["ee_x_m", "ee_y_m", "ee_z_m", "com_x_m", "com_y_m", "com_z_m",
              "px", "py", "pz", "lx", "ly", "lz", "energy_j", "work_j"])
    with (out / "trajectory.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        cols = [result.t[:, None], result.q, result.v, result.ee, result.com,
                result.linear_momentum, result.angular_momentum, result.energy[:, None], result.work[:, None]]
        for row in np.hstack(cols):
            w.writerow([f"{x:.17g}" for x in row])
    summary: dict[str, Any] = {
        "robot": str(path),
        "integrator": integrator,
        "dt_s": dt_s,
        "duration_s": duration_s,
        "samples": int(result.t.shape[0]),
        "drift": result.drift.to_dict(),
        "units": {"linear_momentum": "kg m/s", "angular_momentum": "kg m^2/s (about the inertial origin)",
                  "energy": "J (|E - E0 - W|)", "com": "m (from uniform motion)"},
    }
    (out / "summary.json").write_text(strict_json(summary))
    return summary


def _torque_table(path: Path) -> np.ndarray:
    """Rows of joint torques (N m), one per step; a first row that is not numeric is a header."""
    try:
        with path.open() as f:
            rows = list(csv.reader(f))
    except OSError as err:
        fail(ValueError(f"{path}: cannot be read: {err.strerror}"))
    if rows and rows[0] and not _is_number(rows[0][0]):
        rows = rows[1:]
    try:
        table = np.array([[float(x) for x in row] for row in rows if row], dtype=float)
    except ValueError as err:
        fail(ValueError(f"{path}: every torque must be a number ({err})"))
    if table.ndim != 2 or table.shape[0] == 0:
        fail(ValueError(f"{path}: expected rows of joint torques, got shape {table.shape}"))
    return table


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _per_call_us(fn, calls: int) -> float:
    fn()
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - t0) / calls)
    return best * 1e6


#: Bounds of `bench dynamics`: a timing needs one call at least; beyond these the run takes hours
#: or the J* batch (batch × nq doubles in, batch × 2 × 7 out) needs gigabytes.
BENCH_CALLS_RANGE = (1, 10_000_000)
BENCH_BATCH_RANGE = (1, 10_000_000)


def bench_dynamics(calls: int, batch: int, robots_dir: Path = ROBOTS_DIR) -> None:
    """Per-call times (µs) from Python of H, C v, J*, forward dynamics for the paper robot and the
    spatial 7-joint arm (``robots_dir``/paper_3link.toml, spatial_7dof.toml), with Pinocchio's
    beside them when ``pin`` is installed."""
    for option, value, (lo, hi) in (("--calls", calls, BENCH_CALLS_RANGE), ("--batch", batch, BENCH_BATCH_RANGE)):
        if not lo <= value <= hi:
            fail(InvalidParameterError(f"invalid value for `{option}`: {value}; allowed: an integer from {lo} to {hi:,}"))
    for name in ("paper_3link", "spatial_7dof"):
        if not (robots_dir / f"{name}.toml").is_file():
            fail(FileNotFoundError(
                f"`--robots` {robots_dir}: no {name}.toml there; the benchmark uses the robot files of a source "
                "checkout (robots/), found automatically with the editable install `make bench` does"))
    try:
        import pinocchio as pin

        from freefloat.robot.pinocchio_model import build
    except ImportError:
        pin = None
    from freefloat._progress import Progress

    rows = []
    with Progress("bench dynamics", total=2) as bar:
        for name in ("paper_3link", "spatial_7dof"):
            bar.step(f"timing {name}")
            robot = Robot.from_file(robots_dir / f"{name}.toml")
            rng = np.random.default_rng(0)
            q = robot.neutral_configuration()
            q[robot.nq_base:] = rng.uniform(-1, 1, robot.n_joints)
            v = rng.uniform(-0.5, 0.5, robot.nv)
            tau = rng.uniform(-1, 1, robot.n_joints)
            ours = {
                "H": _per_call_us(lambda: robot.mass_matrix(q), calls),
                "C v": _per_call_us(lambda: robot.nonlinear_effects(q, v), calls),
                "J*": _per_call_us(lambda: robot.generalized_jacobian(q), calls),
                "forward dynamics": _per_call_us(lambda: robot.forward_dynamics(q, v, tau), calls),
            }
            qs = np.tile(q, (batch, 1))
            t0 = time.perf_counter()
            robot.generalized_jacobian_batch(qs)
            batch_s = time.perf_counter() - t0
            theirs: dict[str, float] = {}
            if pin is not None:
                p = build(robot.spec)
                m, d, b = p.model, p.data, p.nvb
                v_pin = p.T(q) @ v
                tau_pin = np.concatenate([np.zeros(b), tau])

                def jstar() -> np.ndarray:
                    pin.computeJointJacobians(m, d, q)
                    pin.updateFramePlacements(m, d)
                    j = pin.getFrameJacobian(m, d, p.ee_frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
                    h = pin.crba(m, d, q)
                    h = np.triu(h) + np.triu(h, 1).T
                    return j[:, b:] - j[:, :b] @ np.linalg.solve(h[:b, :b], h[:b, b:])

                theirs = {
                    "H": _per_call_us(lambda: pin.crba(m, d, q), calls),
                    "C v": _per_call_us(lambda: pin.nonLinearEffects(m, d, q, v_pin), calls),
                    "J*": _per_call_us(jstar, calls),
                    "forward dynamics": _per_call_us(lambda: pin.aba(m, d, q, v_pin, tau_pin), calls),
                }
            for key, us in ours.items():
                rows.append((name, robot.nv, key, us, theirs.get(key)))
            rows.append((name, robot.nv, f"J* batch of {batch} rows, per row (total {batch_s * 1e3:.1f} ms)",
                         batch_s / batch * 1e6, None))
            bar.advance(name)
    typer.echo("| robot | nv | quantity | freefloat from Python, µs/call | Pinocchio from Python, µs/call |")
    typer.echo("|---|---|---|---|---|")
    for name, nv, key, us, pin_us in rows:
        pin_text = "—" if pin_us is None else f"{pin_us:.2f}"
        typer.echo(f"| {name} | {nv} | {key} | {us:.2f} | {pin_text} |")


def register(app: typer.Typer, bench_app: typer.Typer) -> None:
    """Adds ``robot info``, ``simulate`` and ``bench dynamics`` to the CLI."""
    robot_app = typer.Typer(help="Robot model files.", no_args_is_help=True)
    app.add_typer(robot_app, name="robot")

    @robot_app.command("info")
    @guarded
    def _info(path: Path = typer.Argument(..., metavar="PATH", help="Robot TOML file (docs/robot-format.md).")) -> None:
        """Print the robot's kind, DOF, masses, inertias and limits."""
        robot_info(path)

    @app.command("simulate")
    @guarded
    def _simulate(
        path: Path = typer.Argument(..., metavar="PATH", help="Robot TOML file."),
        out: Path = typer.Option(Path("out/simulate"), "--out", help="Output directory (trajectory.csv, summary.json)."),
        duration_s: float = typer.Option(10.0, "--duration-s", help="Simulated time, s."),
        dt_s: float = typer.Option(1e-3, "--dt-s", help="Fixed time step, s."),
        integrator: str = typer.Option("rk4", "--integrator", help="rk4 or rk4_projected (energy-respecting)."),
        q0: str = typer.Option(None, "--q0", help="Initial q, comma-separated (default: neutral)."),
        v0: str = typer.Option(None, "--v0", help="Initial v, comma-separated (default: zero)."),
        tau: str = typer.Option(None, "--tau", help="Constant joint torques, N m, comma-separated (default: zero)."),
        tau_csv: Path = typer.Option(None, "--tau-csv", help="CSV of joint torques, one row per step (held; last row after)."),
        record_every: int = typer.Option(10, "--record-every", help="Write every this many steps."),
        force: bool = typer.Option(False, "--force", help="Write into a non-empty --out folder that is not a previous `simulate` output (docs/errors.md)."),
    ) -> None:
        """Simulate the full free-floating dynamics and report momentum/energy/CoM drift."""
        simulate(path, out, duration_s, dt_s, integrator, q0, v0, tau, record_every, tau_csv, force=force)

    @bench_app.command("dynamics")
    @guarded
    def _bench_dynamics(
        calls: int = typer.Option(20000, "--calls", help="Calls per timing."),
        batch: int = typer.Option(100000, "--batch", help="Rows of the J* batch."),
        robots: Path = typer.Option(ROBOTS_DIR, "--robots", help="Folder with paper_3link.toml and spatial_7dof.toml."),
    ) -> None:
        """Per-call times of H, C v, J*, forward dynamics from Python, beside Pinocchio's."""
        bench_dynamics(calls, batch, robots)
