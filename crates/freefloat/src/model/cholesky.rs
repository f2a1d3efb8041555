//! In-place Cholesky factorization and solves on preallocated matrices (no allocation), used for
//! H_b (the base reaction map, J*) and H (forward dynamics). The matrices are small (nv ≤ ~20),
//! where a plain loop beats any blocked routine.

use crate::error::{Error, Result};
use crate::math::{DMatrix, DVector};

/// Overwrites the lower triangle of the leading `n × n` block of `m` with L such that
/// `m = L Lᵀ` (the upper triangle is left as is). `field` names the matrix in the error.
pub fn factor_in_place(m: &mut DMatrix, n: usize, field: &str) -> Result<()> {
    for j in 0..n {
        let mut d = m[(j, j)];
        for k in 0..j {
            d -= m[(j, k)] * m[(j, k)];
        }
        // NaN fails `d > 0.0` too.
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return Err(Error::NotPositiveDefinite {
                field: field.to_string(),
                pivot: j,
                value: d,
            });
        }
        let d = d.sqrt();
        m[(j, j)] = d;
        for i in (j + 1)..n {
            let mut s = m[(i, j)];
            for k in 0..j {
                s -= m[(i, k)] * m[(j, k)];
            }
            m[(i, j)] = s / d;
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = b` in place for one right-hand side (first `n` entries of `b`).
pub fn solve_vector_in_place(l: &DMatrix, n: usize, b: &mut DVector) {
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in (i + 1)..n {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Solves `L Lᵀ X = B` in place for every column of `b` (`n` rows).
pub fn solve_matrix_in_place(l: &DMatrix, n: usize, b: &mut DMatrix) {
    for c in 0..b.ncols() {
        for i in 0..n {
            let mut s = b[(i, c)];
            for k in 0..i {
                s -= l[(i, k)] * b[(k, c)];
            }
            b[(i, c)] = s / l[(i, i)];
        }
        for i in (0..n).rev() {
            let mut s = b[(i, c)];
            for k in (i + 1)..n {
                s -= l[(k, i)] * b[(k, c)];
            }
            b[(i, c)] = s / l[(i, i)];
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_known_system() {
        // A = [[4, 2], [2, 3]], b = [2, 1] → x = [0.5, 0].
        let a = DMatrix::from_row_slice(2, 2, &[4.0, 2.0, 2.0, 3.0]);
        let mut l = a.clone();
        factor_in_place(&mut l, 2, "A").unwrap();
        let mut b = DVector::from_vec(vec![2.0, 1.0]);
        solve_vector_in_place(&l, 2, &mut b);
        assert!((b[0] - 0.5).abs() < 1e-15 && b[1].abs() < 1e-15);
    }

    #[test]
    fn rejects_indefinite() {
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        let err = factor_in_place(&mut a, 2, "H").unwrap_err();
        assert!(matches!(err, Error::NotPositiveDefinite { pivot: 1, .. }));
    }
}
