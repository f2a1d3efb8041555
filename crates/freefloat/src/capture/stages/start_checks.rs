//! The checks before any search: every body of the start configuration at least `d_safe` from
//! every obstacle (`invalid_start`), and the grasp point inside the annulus the end effector can
//! reach around the fixed system centre of mass (`unreachable_goal`).

use crate::capture::context::Context;
use crate::capture::outcome::Outcome;
use crate::capture::result::CaptureStatus;

/// `Done(())` when the start is clear and the grasp is within reach.
pub(crate) fn start_checks(ctx: &Context) -> Outcome<()> {
    let layer = &ctx.prep.layer;
    let arm = &layer.arm;
    let d_safe = ctx.options.clearance.d_safe_m;
    if let Some(c) = layer.obstacles.closest(arm, &ctx.start_pose) {
        if c.distance < d_safe {
            let msg = format!(
                "start configuration: `{}` is {:.4} m from {} (clearance.d_safe_m = {} m{})",
                arm.names[c.body],
                c.distance,
                layer.obstacles.column_name(arm, c.obstacle),
                d_safe,
                if c.distance <= 0.0 {
                    "; they touch"
                } else {
                    ""
                }
            );
            return Outcome::stop(CaptureStatus::InvalidStart, msg);
        }
    }
    // Zero momentum keeps the system centre of mass fixed: the end effector stays in an annulus
    // around it.
    let (r_min, r_max) = arm.reach_annulus();
    let g = &ctx.problem.grasp;
    let r = (g.point - layer.com).norm();
    if r > r_max + g.tolerance_m || r + g.tolerance_m < r_min {
        let msg = format!(
            "grasp point ({}, {}) is {:.4} m from the system centre of mass ({:.4}, {:.4}); the \
             end effector can only reach distances in [{:.4}, {:.4}] m (zero momentum keeps the \
             centre of mass fixed)",
            g.point.x, g.point.y, r, layer.com.x, layer.com.y, r_min, r_max
        );
        return Outcome::stop(CaptureStatus::UnreachableGoal, msg);
    }
    Outcome::Done(())
}
