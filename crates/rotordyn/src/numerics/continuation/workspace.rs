//! Allocation-free dense LU factorisation with partial pivoting, in place on a row-major
//! buffer that is reused from step to step (the corrector's bordered Jacobian).
//!
//! Doolittle elimination by rows (`row_i ← row_i − l_ik row_k`), so the inner loop runs over
//! contiguous memory. For the sizes of the continuation (`m + 1 ≤ a few hundred`) this is
//! within a small factor of a blocked factorisation and allocates nothing after
//! construction.
//!
//! # References
//!
//! * G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., Johns Hopkins 2013,
//!   ch. 3.4 (Gaussian elimination with partial pivoting).

/// An `m × m` row-major matrix factorised in place: `P A = L U` with `L` unit lower.
#[derive(Debug, Clone)]
pub struct LuInPlace {
    m: usize,
    a: Vec<f64>,
    pivots: Vec<usize>,
    det_sign: f64,
    factored: bool,
}

impl LuInPlace {
    /// A workspace for `m × m` matrices.
    pub fn new(m: usize) -> Self {
        Self {
            m,
            a: vec![0.0; m * m],
            pivots: vec![0; m],
            det_sign: 0.0,
            factored: false,
        }
    }

    /// Order `m`.
    pub fn order(&self) -> usize {
        self.m
    }

    /// The matrix buffer (row-major `m²`) to fill before [`factor`](Self::factor).
    pub fn matrix_mut(&mut self) -> &mut [f64] {
        self.factored = false;
        &mut self.a
    }

    /// Factorises the buffer in place. Returns `false` if a pivot is zero or not finite
    /// (the matrix is numerically singular); the determinant sign is then 0.
    pub fn factor(&mut self) -> bool {
        let m = self.m;
        let mut sign = 1.0;
        for k in 0..m {
            let (mut p, mut best) = (k, self.a[k * m + k].abs());
            for i in k + 1..m {
                let v = self.a[i * m + k].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            self.pivots[k] = p;
            if !(best > 0.0 && best.is_finite()) {
                self.det_sign = 0.0;
                self.factored = false;
                return false;
            }
            if p != k {
                sign = -sign;
                let (top, bottom) = self.a.split_at_mut(p * m);
                top[k * m..(k + 1) * m].swap_with_slice(&mut bottom[..m]);
            }
            let pivot = self.a[k * m + k];
            if pivot < 0.0 {
                sign = -sign;
            }
            let inv = 1.0 / pivot;
            let (upper, lower) = self.a.split_at_mut((k + 1) * m);
            let row_k = &upper[k * m + k + 1..(k + 1) * m];
            for row in lower.chunks_exact_mut(m) {
                let l = row[k] * inv;
                row[k] = l;
                if l != 0.0 {
                    for (x, u) in row[k + 1..].iter_mut().zip(row_k) {
                        *x -= l * u;
                    }
                }
            }
        }
        self.det_sign = sign;
        self.factored = true;
        true
    }

    /// Sign of the determinant of the factorised matrix (0 if singular or not factorised).
    pub fn det_sign(&self) -> f64 {
        if self.factored {
            self.det_sign
        } else {
            0.0
        }
    }

    /// Solves `A x = b` in place with the factorisation. Returns `false` if the matrix is
    /// not factorised or the result is not finite.
    pub fn solve(&self, b: &mut [f64]) -> bool {
        let m = self.m;
        assert_eq!(b.len(), m, "LuInPlace::solve: b must have m entries");
        if !self.factored {
            return false;
        }
        for k in 0..m {
            b.swap(k, self.pivots[k]);
        }
        for i in 1..m {
            let row = &self.a[i * m..i * m + i];
            let s: f64 = row.iter().zip(&b[..i]).map(|(l, x)| l * x).sum();
            b[i] -= s;
        }
        for i in (0..m).rev() {
            let row = &self.a[i * m..(i + 1) * m];
            let s: f64 = row[i + 1..].iter().zip(&b[i + 1..]).map(|(u, x)| u * x).sum();
            b[i] = (b[i] - s) / row[i];
        }
        b.iter().all(|v| v.is_finite())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_and_reconstructs_with_the_determinant_sign() {
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        for m in [1usize, 2, 3, 7, 31] {
            let a: Vec<f64> = (0..m * m).map(|_| next()).collect();
            let x: Vec<f64> = (0..m).map(|_| next()).collect();
            let b: Vec<f64> = (0..m)
                .map(|i| (0..m).map(|j| a[i * m + j] * x[j]).sum())
                .collect();
            let mut lu = LuInPlace::new(m);
            lu.matrix_mut().copy_from_slice(&a);
            assert!(lu.factor());
            let mut y = b.clone();
            assert!(lu.solve(&mut y));
            for (u, v) in y.iter().zip(&x) {
                assert!((u - v).abs() < 1e-9, "m = {m}: {u} vs {v}");
            }
            let reference = crate::numerics::linalg::DenseLu::new(&a, m).det_sign();
            assert_eq!(lu.det_sign(), reference, "m = {m}");
        }
        let mut lu = LuInPlace::new(2);
        lu.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert!(!lu.factor());
        assert_eq!(lu.det_sign(), 0.0);
    }
}
