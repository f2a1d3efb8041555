//! Composite rigid body algorithm: the joint-space mass matrix H(q) with its base block H_b,
//! coupling block H_bm and manipulator block H_m (paper eqs. 5–6).
//!
//! With every inertia taken about the one reference point `data.origin`, the composite inertia of a subtree is the
//! plain sum of its bodies' inertias. Column j of H is then `S_iᵀ (I^c_j S_j)` for every
//! coordinate i on the path from the base to joint j (all other entries are zero).

use super::data::Data;
use super::kinematics::forward_kinematics_unchecked;
use super::robot::Robot;
use crate::error::Result;
use crate::math::Real;

/// Computes `data.h` (nv × nv, symmetric, both triangles filled) at `q`. Runs kinematics.
pub fn crba(robot: &Robot, data: &mut Data, q: &[Real]) -> Result<()> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    forward_kinematics_unchecked(robot, data, q);
    crba_after_kinematics(robot, data);
    Ok(())
}

/// CRBA on the current kinematics of `data`.
pub(crate) fn crba_after_kinematics(robot: &Robot, data: &mut Data) {
    let nvb = robot.nv_base();
    let nb = robot.bodies.len();
    data.composite[..nb].copy_from_slice(&data.inertia_o[..nb]);
    for k in (1..nb).rev() {
        let child = data.composite[k];
        data.composite[robot.bodies[k].parent].add_assign(&child);
    }
    for k in 1..nb {
        let Some(j) = robot.bodies[k].dof else {
            continue;
        };
        let col = nvb + j;
        let f = data.composite[k].mul(&data.s[col]);
        for &i in &robot.support[k] {
            let value = data.s[nvb + i].dot(&f);
            data.h[(nvb + i, col)] = value;
            data.h[(col, nvb + i)] = value;
        }
        for b in 0..nvb {
            let value = data.s[b].dot(&f);
            data.h[(b, col)] = value;
            data.h[(col, b)] = value;
        }
    }
    // Entries between joints on different branches are zero; clear them once per call so a Data
    // can be reused (cheap: only pairs that are not ancestor/descendant).
    for k in 1..nb {
        let Some(j) = robot.bodies[k].dof else {
            continue;
        };
        for l in (k + 1)..nb {
            let Some(i) = robot.bodies[l].dof else {
                continue;
            };
            if !robot.support[l].contains(&j) {
                data.h[(nvb + i, nvb + j)] = 0.0;
                data.h[(nvb + j, nvb + i)] = 0.0;
            }
        }
    }
    let total = data.composite[0];
    for b in 0..nvb {
        let f = total.mul(&data.s[b]);
        for b2 in 0..=b {
            let value = data.s[b2].dot(&f);
            data.h[(b2, b)] = value;
            data.h[(b, b2)] = value;
        }
    }
}
