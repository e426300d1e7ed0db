//! Allocation-free LU factorisation with partial pivoting of the corrector's bordered
//! Jacobian, reused from step to step. The matrix is filled row-major into a buffer; then
//!
//! * if it is mostly zeros (at most a fifth of the entries, e.g. the block-diagonal
//!   harmonic-balance Jacobian of a linear system, bordered by a dense row and column), it
//!   is factorised in place there by row elimination over the nonzero columns of each pivot
//!   row, with threshold partial pivoting (the diagonal candidate is kept unless it is
//!   below a tenth of the largest in its column) so that the zeros stay zeros;
//! * otherwise it is copied into a preallocated column-major faer matrix and factorised by
//!   faer's blocked kernel (`lu_in_place`) with preallocated permutations and scratch.
//!
//! # References
//!
//! * G. H. Golub, C. F. Van Loan, *Matrix Computations*, 4th ed., Johns Hopkins 2013,
//!   ch. 3.4 (Gaussian elimination with partial pivoting).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::perm::PermRef;
use faer::{Conj, Mat, Par};

/// An `m × m` matrix factorised in place: `P A = L U` with `L` unit lower.
pub struct LuInPlace {
    m: usize,
    fill: Vec<f64>,
    sparse: bool,
    pivots: Vec<usize>,
    columns: Vec<usize>,
    /// Per row, a lower bound of the column of its first nonzero (sparse path).
    first: Vec<usize>,
    /// Rows with a nonzero in the pivot column (sparse path).
    rows: Vec<usize>,
    a: Mat<f64>,
    rhs: Mat<f64>,
    forward: Vec<usize>,
    inverse: Vec<usize>,
    stack: MemBuffer,
    det_sign: f64,
    factored: bool,
}

impl std::fmt::Debug for LuInPlace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LuInPlace")
            .field("m", &self.m)
            .field("det_sign", &self.det_sign)
            .finish_non_exhaustive()
    }
}

impl Clone for LuInPlace {
    fn clone(&self) -> Self {
        let mut c = Self::new(self.m);
        c.fill.copy_from_slice(&self.fill);
        c
    }
}

impl LuInPlace {
    /// A workspace for `m × m` matrices.
    pub fn new(m: usize) -> Self {
        let req = factor::lu_in_place_scratch::<usize, f64>(m, m, Par::Seq, Default::default())
            .or(solve::solve_in_place_scratch::<usize, f64>(m, 1, Par::Seq));
        Self {
            m,
            fill: vec![0.0; m * m],
            sparse: false,
            pivots: vec![0; m],
            columns: Vec::with_capacity(m),
            first: vec![0; m],
            rows: Vec::with_capacity(m),
            a: Mat::zeros(m, m),
            rhs: Mat::zeros(m, 1),
            forward: vec![0; m],
            inverse: vec![0; m],
            stack: MemBuffer::new(req),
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
        &mut self.fill
    }

    /// Factorises the buffer. Returns `false` if a pivot is zero or not finite (the matrix
    /// is numerically singular); the determinant sign is then 0.
    pub fn factor(&mut self) -> bool {
        let m = self.m;
        let mut nonzeros = 0;
        for (i, row) in self.fill.chunks_exact(m).enumerate() {
            self.first[i] = row.iter().position(|v| *v != 0.0).unwrap_or(m);
            nonzeros += row.iter().filter(|v| **v != 0.0).count();
        }
        self.sparse = nonzeros * 5 <= m * m;
        if self.sparse {
            return self.factor_sparse();
        }
        for j in 0..m {
            let col = self
                .a
                .col_mut(j)
                .try_as_col_major_mut()
                .expect("contiguous column");
            let col = col.as_slice_mut();
            for (i, v) in col.iter_mut().enumerate() {
                *v = self.fill[i * m + j];
            }
        }
        let (info, _) = factor::lu_in_place(
            self.a.as_mut(),
            &mut self.forward,
            &mut self.inverse,
            Par::Seq,
            MemStack::new(&mut self.stack),
            Default::default(),
        );
        let mut sign = if info.transposition_count % 2 == 0 {
            1.0
        } else {
            -1.0
        };
        for i in 0..m {
            let d = self.a[(i, i)];
            if !(d != 0.0 && d.is_finite()) {
                self.det_sign = 0.0;
                self.factored = false;
                return false;
            }
            if d < 0.0 {
                sign = -sign;
            }
        }
        self.det_sign = sign;
        self.factored = true;
        true
    }

    /// Row elimination in the row-major buffer over the nonzero columns of each pivot row;
    /// only the rows that can have a nonzero in the pivot column (their first nonzero at or
    /// left of it) are visited.
    fn factor_sparse(&mut self) -> bool {
        let m = self.m;
        let a = &mut self.fill;
        let mut sign = 1.0;
        for k in 0..m {
            self.rows.clear();
            let mut best = 0.0f64;
            let mut p = k;
            for i in k..m {
                if self.first[i] > k {
                    continue;
                }
                let v = a[i * m + k].abs();
                if v != 0.0 {
                    self.rows.push(i);
                }
                if v > best {
                    best = v;
                    p = i;
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                self.factored = false;
                return false;
            }
            if a[k * m + k].abs() >= 0.1 * best {
                p = k;
            }
            self.pivots[k] = p;
            if p != k {
                sign = -sign;
                let (top, bottom) = a.split_at_mut(p * m);
                top[k * m..(k + 1) * m].swap_with_slice(&mut bottom[..m]);
                self.first.swap(k, p);
                // the row list named the rows by their old positions
                for r in self.rows.iter_mut() {
                    if *r == p {
                        *r = k;
                    } else if *r == k {
                        *r = p;
                    }
                }
            }
            let pivot = a[k * m + k];
            if pivot < 0.0 {
                sign = -sign;
            }
            self.columns.clear();
            for j in k + 1..m {
                if a[k * m + j] != 0.0 {
                    self.columns.push(j);
                }
            }
            let inv = 1.0 / pivot;
            for &i in &self.rows {
                if i == k {
                    continue;
                }
                let l = a[i * m + k] * inv;
                a[i * m + k] = l;
                for &j in &self.columns {
                    a[i * m + j] -= l * a[k * m + j];
                }
                self.first[i] = k + 1;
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
    pub fn solve(&mut self, b: &mut [f64]) -> bool {
        let m = self.m;
        assert_eq!(b.len(), m, "LuInPlace::solve: b must have m entries");
        if !self.factored {
            return false;
        }
        if self.sparse {
            let a = &self.fill;
            for k in 0..m {
                b.swap(k, self.pivots[k]);
            }
            for i in 1..m {
                let s: f64 = a[i * m..i * m + i]
                    .iter()
                    .zip(&b[..i])
                    .map(|(l, x)| l * x)
                    .sum();
                b[i] -= s;
            }
            for i in (0..m).rev() {
                let row = &a[i * m..(i + 1) * m];
                let s: f64 = row[i + 1..]
                    .iter()
                    .zip(&b[i + 1..])
                    .map(|(u, x)| u * x)
                    .sum();
                b[i] = (b[i] - s) / row[i];
            }
            return b.iter().all(|v| v.is_finite());
        }
        for (i, v) in b.iter().enumerate() {
            self.rhs[(i, 0)] = *v;
        }
        let perm = PermRef::new_checked(&self.forward, &self.inverse, m);
        solve::solve_in_place_with_conj(
            self.a.as_ref(),
            self.a.as_ref(),
            perm,
            Conj::No,
            self.rhs.as_mut(),
            Par::Seq,
            MemStack::new(&mut self.stack),
        );
        for (i, v) in b.iter_mut().enumerate() {
            *v = self.rhs[(i, 0)];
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
        for m in [1usize, 2, 3, 7, 31, 157] {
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
        // block diagonal (blocks of 3) bordered by a dense row and column: the sparse path
        let m = 31;
        let mut a = vec![0.0; m * m];
        for i in 0..m - 1 {
            for j in (i / 3) * 3..((i / 3) * 3 + 3).min(m - 1) {
                a[i * m + j] = next();
            }
            a[i * m + m - 1] = next();
            a[(m - 1) * m + i] = next();
        }
        a[m * m - 1] = next();
        let x: Vec<f64> = (0..m).map(|_| next()).collect();
        let b: Vec<f64> = (0..m)
            .map(|i| (0..m).map(|j| a[i * m + j] * x[j]).sum())
            .collect();
        let mut lu = LuInPlace::new(m);
        lu.matrix_mut().copy_from_slice(&a);
        assert!(lu.factor());
        assert!(
            lu.sparse,
            "the bordered block-diagonal matrix takes the sparse path"
        );
        let mut y = b;
        assert!(lu.solve(&mut y));
        for (u, v) in y.iter().zip(&x) {
            assert!((u - v).abs() < 1e-8, "sparse: {u} vs {v}");
        }
        let reference = crate::numerics::linalg::DenseLu::new(&a, m).det_sign();
        assert_eq!(lu.det_sign(), reference);
        let mut lu = LuInPlace::new(2);
        lu.matrix_mut().copy_from_slice(&[1.0, 2.0, 2.0, 4.0]);
        assert!(!lu.factor());
        assert_eq!(lu.det_sign(), 0.0);
    }
}
