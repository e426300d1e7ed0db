//! Symmetric eigenproblems of the model's small matrices: cyclic Jacobi and the generalised
//! pencil `K φ = λ M φ` by Cholesky reduction.

use super::mat5::{flatten_into, transpose, Mat5, ZERO5};

/// Eigenvalues and eigenvectors of a real symmetric matrix by cyclic Jacobi rotations
/// (Golub & Van Loan, *Matrix Computations*, §8.5). `a` is row-major `n × n`; returns the
/// eigenvalues in ascending order and the eigenvectors as the columns of a row-major matrix.
/// Meant for the tiny matrices of the model (n ≤ 10); an independent cross-check of the
/// general eigensolver.
pub fn symmetric_eigen(a: &[f64], n: usize) -> (Vec<f64>, Vec<f64>) {
    assert_eq!(a.len(), n * n, "symmetric_eigen: matrix is not {n}×{n}");
    let mut m = a.to_vec();
    let mut v = vec![0.0; n * n];
    for i in 0..n {
        v[i * n + i] = 1.0;
    }
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| m[i * n + j] * m[i * n + j])
            .sum();
        let diag: f64 = (0..n).map(|i| m[i * n + i] * m[i * n + i]).sum();
        if off <= 1e-30 * diag || off == 0.0 {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                let apq = m[p * n + q];
                if apq == 0.0 {
                    continue;
                }
                let theta = (m[q * n + q] - m[p * n + p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let (akp, akq) = (m[k * n + p], m[k * n + q]);
                    m[k * n + p] = c * akp - s * akq;
                    m[k * n + q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let (apk, aqk) = (m[p * n + k], m[q * n + k]);
                    m[p * n + k] = c * apk - s * aqk;
                    m[q * n + k] = s * apk + c * aqk;
                }
                for k in 0..n {
                    let (vkp, vkq) = (v[k * n + p], v[k * n + q]);
                    v[k * n + p] = c * vkp - s * vkq;
                    v[k * n + q] = s * vkp + c * vkq;
                }
            }
        }
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| m[i * n + i].total_cmp(&m[j * n + j]));
    let values = order.iter().map(|&i| m[i * n + i]).collect();
    let mut vectors = vec![0.0; n * n];
    for (new, &old) in order.iter().enumerate() {
        for k in 0..n {
            vectors[k * n + new] = v[k * n + old];
        }
    }
    (values, vectors)
}

/// Undamped natural frequencies² of `K φ = λ M φ` for symmetric `K` and s.p.d. `M` (5×5), by
/// Cholesky `M = L Lᵀ` and Jacobi on `L⁻¹ K L⁻ᵀ`; ascending. `None` if `M` is not positive
/// definite.
pub fn generalized_symmetric_eigenvalues(k: &Mat5, m: &Mat5) -> Option<Vec<f64>> {
    let mut l = ZERO5;
    for i in 0..5 {
        for j in 0..=i {
            let s: f64 = (0..j).map(|p| l[i][p] * l[j][p]).sum();
            if i == j {
                let d = m[i][i] - s;
                if d <= 0.0 {
                    return None;
                }
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (m[i][j] - s) / l[j][j];
            }
        }
    }
    // X = L⁻¹ K (forward substitution on each column), then C = X L⁻ᵀ = (L⁻¹ Xᵀ)ᵀ.
    let forward = |b: &Mat5| -> Mat5 {
        let mut x = ZERO5;
        for col in 0..5 {
            for i in 0..5 {
                let s: f64 = (0..i).map(|p| l[i][p] * x[p][col]).sum();
                x[i][col] = (b[i][col] - s) / l[i][i];
            }
        }
        x
    };
    let x = forward(k);
    let c = transpose(&forward(&transpose(&x)));
    let mut flat = [0.0; 25];
    flatten_into(&c, &mut flat);
    // symmetrise round-off
    for i in 0..5 {
        for j in 0..i {
            let avg = 0.5 * (flat[i * 5 + j] + flat[j * 5 + i]);
            flat[i * 5 + j] = avg;
            flat[j * 5 + i] = avg;
        }
    }
    Some(symmetric_eigen(&flat, 5).0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_reconstructs_a_v_equals_v_lambda() {
        let n = 4;
        let a = [
            4.0, 1.0, -2.0, 2.0, 1.0, 2.0, 0.0, 1.0, -2.0, 0.0, 3.0, -2.0, 2.0, 1.0, -2.0, -1.0,
        ];
        let (w, v) = symmetric_eigen(&a, n);
        for k in 0..n {
            for i in 0..n {
                let av: f64 = (0..n).map(|j| a[i * n + j] * v[j * n + k]).sum();
                assert!((av - w[k] * v[i * n + k]).abs() < 1e-12);
            }
        }
        assert!(w.windows(2).all(|p| p[0] <= p[1]));
    }

    #[test]
    fn generalized_eigenvalues_of_diagonal_pencil() {
        let mut k = ZERO5;
        let mut m = ZERO5;
        for i in 0..5 {
            k[i][i] = (i + 1) as f64 * 10.0;
            m[i][i] = 2.0;
        }
        let w = generalized_symmetric_eigenvalues(&k, &m).unwrap();
        for (i, wi) in w.iter().enumerate() {
            assert!((wi - 5.0 * (i + 1) as f64).abs() < 1e-12);
        }
    }
}
