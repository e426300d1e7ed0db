//! Fixed-size dense helpers for the 5×5 matrices of the rotor model (row-major `[[f64; N]; N]`).
//!
//! The model's matrices are tiny and live on the stack; these helpers keep the hot loops free of
//! allocation. Larger or general problems use the faer-backed [`super::DenseLu`].

/// A 5×5 row-major matrix.
pub type Mat5 = [[f64; 5]; 5];
/// A 5-vector.
pub type Vec5 = [f64; 5];

/// The 5×5 zero matrix.
pub const ZERO5: Mat5 = [[0.0; 5]; 5];

/// `A · x`.
pub fn mat_vec(a: &Mat5, x: &Vec5) -> Vec5 {
    let mut y = [0.0; 5];
    for (yi, row) in y.iter_mut().zip(a) {
        *yi = row.iter().zip(x).map(|(r, v)| r * v).sum();
    }
    y
}

/// `Aᵀ`.
pub fn transpose(a: &Mat5) -> Mat5 {
    let mut t = ZERO5;
    for (i, row) in a.iter().enumerate() {
        for (j, v) in row.iter().enumerate() {
            t[j][i] = *v;
        }
    }
    t
}

/// The largest absolute entry of `A − B`.
pub fn max_abs_diff(a: &Mat5, b: &Mat5) -> f64 {
    a.iter()
        .flatten()
        .zip(b.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The largest absolute entry of `A`.
pub fn max_abs(a: &Mat5) -> f64 {
    a.iter().flatten().map(|x| x.abs()).fold(0.0, f64::max)
}

/// Row-major flat copy of a 5×5 matrix into `out` (length 25).
pub fn flatten_into(a: &Mat5, out: &mut [f64]) {
    assert_eq!(out.len(), 25, "flatten_into needs a slice of 25");
    for (i, row) in a.iter().enumerate() {
        out[5 * i..5 * i + 5].copy_from_slice(row);
    }
}

/// Solves `A x = b` by Gaussian elimination with partial pivoting; `None` if `A` is singular
/// to working precision.
pub fn solve5(a: &Mat5, b: &Vec5) -> Option<Vec5> {
    let mut m = *a;
    let mut x = *b;
    let scale = max_abs(a);
    if scale == 0.0 || !scale.is_finite() {
        return None;
    }
    for col in 0..5 {
        let piv = (col..5)
            .max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))
            .unwrap_or(col);
        if m[piv][col].abs() <= 1e-14 * scale {
            return None;
        }
        m.swap(col, piv);
        x.swap(col, piv);
        for row in col + 1..5 {
            let factor = m[row][col] / m[col][col];
            for k in col..5 {
                m[row][k] -= factor * m[col][k];
            }
            x[row] -= factor * x[col];
        }
    }
    for row in (0..5).rev() {
        let s: f64 = (row + 1..5).map(|k| m[row][k] * x[k]).sum();
        x[row] = (x[row] - s) / m[row][row];
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solve5_reconstructs() {
        let a = [
            [4.0, 1.0, 0.0, 0.5, 0.0],
            [1.0, 3.0, 0.2, 0.0, 0.0],
            [0.0, 0.2, 5.0, 1.0, 0.3],
            [0.5, 0.0, 1.0, 2.0, 0.0],
            [0.0, 0.0, 0.3, 0.0, 1.0],
        ];
        let b = [1.0, -2.0, 0.5, 3.0, 0.1];
        let x = solve5(&a, &b).unwrap();
        let r = mat_vec(&a, &x);
        for i in 0..5 {
            assert!((r[i] - b[i]).abs() < 1e-14);
        }
        assert!(solve5(&ZERO5, &b).is_none());
    }
}
