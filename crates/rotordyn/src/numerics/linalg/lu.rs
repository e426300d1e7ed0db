//! LU factorisation with partial pivoting of square row-major matrices, backed by faer, and the
//! inverse built from it.

use faer::linalg::solvers::Solve;
use faer::{Mat, MatRef};

/// An LU factorisation with partial pivoting of a square row-major matrix.
pub struct DenseLu {
    m: usize,
    lu: faer::linalg::solvers::PartialPivLu<f64>,
    det_sign: f64,
    min_pivot: f64,
    max_pivot: f64,
}

impl std::fmt::Debug for DenseLu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DenseLu")
            .field("m", &self.m)
            .field("det_sign", &self.det_sign)
            .field("min_pivot", &self.min_pivot)
            .finish_non_exhaustive()
    }
}

impl DenseLu {
    /// Factorises the `m × m` row-major matrix `a`.
    pub fn new(a: &[f64], m: usize) -> Self {
        assert_eq!(a.len(), m * m, "DenseLu: matrix must have m² entries");
        Self::from_mat(row_major(a, m).as_ref())
    }

    /// Factorises a faer matrix.
    pub fn from_mat(a: MatRef<'_, f64>) -> Self {
        let m = a.nrows();
        let lu = a.partial_piv_lu();
        let u = lu.U();
        let mut sign = permutation_sign(lu.P().arrays().0);
        let mut min_pivot = f64::INFINITY;
        let mut max_pivot: f64 = 0.0;
        for i in 0..m {
            let d = u[(i, i)];
            if d < 0.0 {
                sign = -sign;
            }
            min_pivot = min_pivot.min(d.abs());
            max_pivot = max_pivot.max(d.abs());
        }
        if min_pivot == 0.0 || !min_pivot.is_finite() {
            sign = 0.0;
        }
        Self {
            m,
            lu,
            det_sign: sign,
            min_pivot,
            max_pivot,
        }
    }

    /// Sign of the determinant (`+1`, `−1`, or `0` for an exactly singular factorisation).
    pub fn det_sign(&self) -> f64 {
        self.det_sign
    }

    /// Ratio of the smallest to the largest pivot magnitude: a cheap (rough) indicator of
    /// near-singularity.
    pub fn pivot_ratio(&self) -> f64 {
        if self.max_pivot > 0.0 {
            self.min_pivot / self.max_pivot
        } else {
            0.0
        }
    }

    /// Solves `A x = b` in place; returns `false` (leaving `b` unspecified) if the result is
    /// not finite, i.e. the matrix is numerically singular.
    pub fn solve_in_place(&self, b: &mut [f64]) -> bool {
        assert_eq!(b.len(), self.m);
        if self.det_sign == 0.0 {
            return false;
        }
        let mut rhs = Mat::<f64>::from_fn(self.m, 1, |i, _| b[i]);
        self.lu.solve_in_place(rhs.as_mut());
        for (i, v) in b.iter_mut().enumerate() {
            *v = rhs[(i, 0)];
        }
        b.iter().all(|v| v.is_finite())
    }
}

/// A faer matrix from a row-major slice.
pub fn row_major(a: &[f64], m: usize) -> Mat<f64> {
    Mat::from_fn(m, m, |i, j| a[i * m + j])
}

/// Sign of a permutation given as the forward index array.
fn permutation_sign(perm: &[usize]) -> f64 {
    let mut seen = vec![false; perm.len()];
    let mut sign = 1.0;
    for start in 0..perm.len() {
        if seen[start] {
            continue;
        }
        let mut len = 0;
        let mut i = start;
        while !seen[i] {
            seen[i] = true;
            i = perm[i];
            len += 1;
        }
        if len % 2 == 0 {
            sign = -sign;
        }
    }
    sign
}

/// The inverse of a row-major `n × n` matrix, column by column from its LU factors; `None` if
/// it is singular to working precision.
pub fn inverse(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let lu = DenseLu::new(a, n);
    let mut inv = vec![0.0; n * n];
    let mut e = vec![0.0; n];
    for c in 0..n {
        e.iter_mut().for_each(|v| *v = 0.0);
        e[c] = 1.0;
        if !lu.solve_in_place(&mut e) {
            return None;
        }
        for r in 0..n {
            inv[r * n + c] = e[r];
        }
    }
    Some(inv)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn determinant_sign_and_solve() {
        // det = 1·(4·6 − 5·0) − 2·(3·6 − 5·1) + 0 = 24 − 26 = −2 < 0 ; row swaps needed.
        let a = [1.0, 2.0, 0.0, 3.0, 4.0, 5.0, 1.0, 0.0, 6.0];
        let lu = DenseLu::new(&a, 3);
        assert_eq!(lu.det_sign(), -1.0);
        let mut b = [5.0, 26.0, 19.0]; // solution (1, 2, 3)
        assert!(lu.solve_in_place(&mut b));
        for (v, w) in b.iter().zip([1.0, 2.0, 3.0]) {
            assert!((v - w).abs() < 1e-12);
        }
        let p = [0.0, 1.0, 1.0, 0.0];
        assert_eq!(DenseLu::new(&p, 2).det_sign(), -1.0);
        let s = [1.0, 2.0, 2.0, 4.0];
        let lu = DenseLu::new(&s, 2);
        let mut b = [1.0, 1.0];
        assert!(lu.det_sign() == 0.0 || !lu.solve_in_place(&mut b) || lu.pivot_ratio() < 1e-12);
    }
}
