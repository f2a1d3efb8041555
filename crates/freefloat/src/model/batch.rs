//! Batches: one algorithm over many states, in parallel (rayon), one [`Data`] per worker.
//! Inputs and outputs are row-major slices (row i = state i), so callers (the Python bindings)
//! pass numpy buffers straight through.

use super::data::Data;
use super::robot::Robot;
use crate::error::{Error, Result};
use crate::math::Real;
use rayon::prelude::*;

/// Rows handled by one rayon task: large enough that the per-task `Data` costs nothing.
const ROWS_PER_TASK: usize = 512;

/// Runs `f(data, row, out_row)` for every row `0..rows`, where `out` holds `rows` rows of
/// `out_stride` values. Errors name the row (`q` becomes `q[row 17]`); the first error is returned.
pub fn for_each_row<F>(
    robot: &Robot,
    rows: usize,
    out: &mut [Real],
    out_stride: usize,
    f: F,
) -> Result<()>
where
    F: Fn(&mut Data, usize, &mut [Real]) -> Result<()> + Sync,
{
    crate::error::ensure_len("batch output", rows * out_stride, out.len())?;
    if rows == 0 {
        return Ok(());
    }
    if out_stride == 0 {
        let mut data = Data::new(robot);
        return (0..rows).try_for_each(|r| f(&mut data, r, &mut []).map_err(|e| with_row(e, r)));
    }
    let block = |(chunk, block): (usize, &mut [Real])| {
        let mut data = Data::new(robot);
        for (i, row) in block.chunks_mut(out_stride).enumerate() {
            let r = chunk * ROWS_PER_TASK + i;
            f(&mut data, r, row).map_err(|e| with_row(e, r))?;
        }
        Ok(())
    };
    // One task's worth of rows, or a process forked after the thread pool started (its workers
    // do not exist in the child: `freefloat plan --out` draws figures in forked processes): in
    // the calling thread. The rows are computed by the same function either way.
    if rows <= ROWS_PER_TASK || !pool_usable() {
        return out
            .chunks_mut(out_stride * ROWS_PER_TASK)
            .enumerate()
            .try_for_each(block);
    }
    out.par_chunks_mut(out_stride * ROWS_PER_TASK)
        .enumerate()
        .try_for_each(block)
}

/// True when rayon's global pool was started by this process (or not yet at all): the process
/// id of its first use is recorded, and a forked child sees its parent's.
fn pool_usable() -> bool {
    static POOL_PROCESS: std::sync::OnceLock<u32> = std::sync::OnceLock::new();
    let me = std::process::id();
    *POOL_PROCESS.get_or_init(|| me) == me
}

/// Adds the batch row to the field an error names.
pub fn with_row(err: Error, row: usize) -> Error {
    err.map_field(|field| format!("{field}[row {row}]"))
}
