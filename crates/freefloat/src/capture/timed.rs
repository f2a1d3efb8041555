//! A tracked joint path timed by the time law and sampled at the output rate: the trajectory the
//! robot executes, and the objective of the dynamic layers measured on it.

use super::options::CaptureOptions;
use crate::error::{Error, Result};
use crate::layers::tracking::Tracked;
use crate::layers::KinematicLayer;
use crate::math::Real;
use crate::model::{kinetic_energy, Data, Robot};
use crate::trajectory::plan_simulation::{sample_trajectory, PlanSimulationOptions, Reference, Trajectory};
use crate::trajectory::time_law::{TimeLaw, TimeLawTiming};

/// The executed trajectory of one tracked path.
pub(crate) struct Timed<'l> {
    /// The reference the simulation follows.
    pub reference: Reference<'l>,
    /// Its samples at `simulation.sample_dt_s`, with the inverse-dynamics torques.
    pub traj: Trajectory,
    /// What the timing changed, for the plan's message ("" when nothing).
    pub note: String,
}

/// Most trajectory samples one plan may have (1e6 rows of 25 numbers: 200 MB); the shipped
/// scenarios have about 6e3.
pub const MAX_SAMPLES: Real = 1e6;

/// Most RK4 steps of the forward simulation of one plan (about a minute of work; the shipped
/// scenarios take about 6e3).
pub const MAX_SIMULATION_STEPS: Real = 1e7;

/// Rejects a timing whose sample or simulation-step count would exceed the bounds above, before
/// anything is allocated (issue 11: `duration_s = 1e9` at 5 ms is 2e11 samples).
pub(crate) fn check_counts(duration: Real, options: &CaptureOptions) -> Result<()> {
    let timing_key = match options.time_law.timing {
        TimeLawTiming::Duration(_) => "time_law.duration_s",
        TimeLawTiming::MaxEeSpeed(_) => "time_law.max_ee_speed_m_s",
    };
    let sim = &options.simulation;
    let default = PlanSimulationOptions::default();
    for (count, limit, what, step_key, step, default_step) in [
        (duration / sim.sample_dt_s, MAX_SAMPLES, "trajectory samples", "simulation.sample_dt_s", sim.sample_dt_s, default.sample_dt_s),
        (duration / sim.dt_s, MAX_SIMULATION_STEPS, "simulation steps", "simulation.dt_s", sim.dt_s, default.dt_s),
    ] {
        if count <= limit {
            continue;
        }
        // Name what the user changed: a step below its default (the motion itself is of a
        // usual length), else the timing that made the motion this long.
        let shortest = duration / limit;
        return Err(if step < default_step && duration / default_step <= limit {
            Error::invalid(
                step_key,
                format!("{step:e}"),
                format!(
                    "a step of at least {shortest:.3e} s: this motion lasts {duration:.3e} s \
                     ({timing_key}), which at {step:e} s is {count:.1e} {what}; the limit is {limit:.0e}"
                ),
            )
        } else {
            Error::invalid(
                timing_key,
                format!("a duration of {duration:.3e} s"),
                format!(
                    "a timing with at most {limit:.0e} {what}: {duration:.3e} s at \
                     {step_key} = {step} s is {count:.1e}; shorten the motion or raise {step_key}"
                ),
            )
        });
    }
    Ok(())
}

/// With a given duration (`time_law.duration_s`, which the law does not stretch): the peak joint
/// rates (rad/s) of the timed path at its output rows and the duration (s), when a rate exceeds
/// its limit; `None` otherwise and with a peak-speed timing (stretched to the limits). Computed
/// from the spline and the law alone, before the inverse dynamics: a motion far over the rate
/// limits (1e-9 s for the paper robot's path: ~1e9 rad/s) puts the dynamics' inputs past the
/// model's magnitude bounds, and such a plan can only end `limits_violated` anyway.
pub(crate) fn duration_rates_over_limits(
    layer: &KinematicLayer,
    tracked: &Tracked,
    options: &CaptureOptions,
) -> Result<Option<(Vec<Real>, Real)>> {
    let TimeLawTiming::Duration(_) = options.time_law.timing else {
        return Ok(None);
    };
    let robot = &layer.robot;
    let length = *tracked.s.last().unwrap_or(&0.0);
    let law = TimeLaw::new(length, &options.time_law)?;
    check_counts(law.duration, options)?;
    let peaks = rate_peaks(tracked, &law, options.simulation.sample_dt_s, robot.n_joints());
    let over = (0..robot.n_joints()).any(|k| !(peaks[k] <= robot.joint_body(k).velocity_limit * (1.0 + 1e-9)));
    Ok(over.then_some((peaks, law.duration)))
}

/// The peak joint rates (rad/s) of `tracked` timed by `law`, at the output rows `sample_dt` apart
/// (the rows `sample_trajectory` writes), from the spline and the law alone: no dynamics.
fn rate_peaks(tracked: &Tracked, law: &TimeLaw, sample_dt: Real, n: usize) -> Vec<Real> {
    let knots: Vec<Real> = tracked.s[1..tracked.s.len().saturating_sub(1)]
        .iter()
        .map(|&s| law.time_at(s))
        .collect();
    let times = crate::trajectory::torque_profile::knot_sample_times(&knots, law.duration, sample_dt);
    let (mut q, mut d1, mut d2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut peaks = vec![0.0; n];
    for t in times {
        let (s, sd, _) = law.eval(t);
        tracked.spline.eval(s, &mut q, &mut d1, &mut d2);
        for k in 0..n {
            peaks[k] = Real::max(peaks[k], (d1[k] * sd).abs());
        }
    }
    peaks
}

/// The largest `value(k) / limit(k)` over the robot's joints (0 for none): how many times too
/// fast (or too strong) a timing is.
fn largest_ratio(robot: &Robot, value: impl Fn(usize) -> Real, limit: impl Fn(usize) -> Real) -> Real {
    (0..robot.n_joints()).map(|k| value(k) / limit(k)).fold(0.0, Real::max)
}

/// Peak |column `col`| over rows of `width`.
pub(crate) fn peak(rows: &[Real], width: usize, col: usize) -> Real {
    rows.chunks_exact(width)
        .map(|r| r[col].abs())
        .fold(0.0, Real::max)
}

/// Times `tracked` by the time law and samples it. Joint rate limits: with a peak-speed timing
/// the duration is stretched to respect them (said in `note`); with a given duration they are
/// only reported by the summary.
pub(crate) fn time_tracked<'l>(
    layer: &'l KinematicLayer,
    tracked: &Tracked,
    options: &CaptureOptions,
) -> Result<Timed<'l>> {
    let robot = &layer.robot;
    let nv = robot.nv();
    let length = *tracked.s.last().unwrap_or(&0.0);
    let mut law = TimeLaw::new(length, &options.time_law)?;
    check_counts(law.duration, options)?;
    // A speed so high that the joint rates exceed their limits is stretched to them before the
    // inverse dynamics runs (issue 11: at 1e12 m/s the accelerations leave the model's range);
    // the stretch after the sampling below then only has the torques left to bring in.
    let mut pre_stretch = 1.0;
    if let TimeLawTiming::MaxEeSpeed(_) = options.time_law.timing {
        let peaks = rate_peaks(tracked, &law, options.simulation.sample_dt_s, robot.n_joints());
        let kinematic_ratio = largest_ratio(robot, |k| peaks[k], |k| robot.joint_body(k).velocity_limit);
        if kinematic_ratio > 1.0 {
            pre_stretch = kinematic_ratio * 1.01;
            check_counts(law.duration * pre_stretch, options)?;
            law = law.with_duration(law.duration * pre_stretch);
        }
    }
    let mut reference = Reference {
        arm: layer,
        spline: tracked.spline.clone(),
        s: tracked.s.clone(),
        theta0: tracked.theta0.clone(),
        dtheta0_ds: tracked.dtheta0_ds.clone(),
        law,
        warp: None,
    };
    let dt = options.simulation.sample_dt_s;
    let mut traj = sample_trajectory(&reference, dt)?;
    let rate_ratio = largest_ratio(robot, |k| peak(&traj.v, nv, 3 + k), |k| robot.joint_body(k).velocity_limit);
    // Without gravity the torques of a path run c times slower are exactly 1/c² of its torques
    // (τ = H q̈ + C(q, q̇) q̇, both terms quadratic in the time scale), so √ of the torque ratio
    // is the stretch that brings them within the limits.
    let n = robot.n_joints();
    let torque_ratio = largest_ratio(robot, |k| peak(&traj.tau, n, k), |k| robot.joint_body(k).torque_limit);
    let ratio = rate_ratio.max(torque_ratio.sqrt());
    let mut note = String::new();
    if pre_stretch > 1.0 {
        note = format!("; duration stretched by {pre_stretch:.3} to respect the joint rate limits");
    }
    if ratio > 1.0 {
        if let TimeLawTiming::MaxEeSpeed(_) = options.time_law.timing {
            check_counts(law.duration * ratio * 1.01, options)?;
            reference.law = law.with_duration(law.duration * ratio * 1.01);
            traj = sample_trajectory(&reference, dt)?;
            note = format!(
                "; duration stretched by {:.3} to respect the joint {} limits",
                pre_stretch * ratio * 1.01,
                if pre_stretch > 1.0 {
                    "rate and torque"
                } else if rate_ratio >= torque_ratio.sqrt() {
                    "rate"
                } else {
                    "torque"
                }
            );
        }
    }
    Ok(Timed {
        reference,
        traj,
        note,
    })
}

/// `∫ (w_E T + w_τ ‖τ‖²) dt` over the samples of `traj` (trapezoid rule): the objective of the
/// dynamic layers (the torque layer's, [`crate::layers::torque`]) on the executed motion, with
/// `T` the system kinetic energy (eq. 13, base included) and `τ` the joint torques.
pub(crate) fn executed_objective(
    robot: &Robot,
    traj: &Trajectory,
    weight_energy: Real,
    weight_torque: Real,
) -> Result<Real> {
    let (nq, nv) = (robot.nq(), robot.nv());
    let mut data = Data::new(robot);
    let mut stage = Vec::with_capacity(traj.t.len());
    for i in 0..traj.t.len() {
        let energy = if weight_energy > 0.0 {
            kinetic_energy(
                robot,
                &mut data,
                &traj.q[i * nq..(i + 1) * nq],
                &traj.v[i * nv..(i + 1) * nv],
            )?
        } else {
            0.0
        };
        let n = robot.n_joints();
        let tau2: Real = traj.tau[i * n..(i + 1) * n].iter().map(|x| x * x).sum();
        stage.push(weight_energy * energy + weight_torque * tau2);
    }
    Ok(super::summary::trapezoid(&traj.t, |i| stage[i]))
}
