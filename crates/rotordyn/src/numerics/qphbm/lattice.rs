//! The truncation set of a quasi-periodic Fourier series and its coefficient layout.
//!
//! # Conventions
//!
//! A function on the 2-torus is truncated to the harmonics `k = (k₁, k₂)` of a set `K` taken
//! in one half-plane (`k₁ > 0`, or `k₁ = 0` and `k₂ > 0`), so that every real harmonic
//! appears once:
//!
//! ```text
//! q(θ₁, θ₂) = Q0 + Σ_{k∈K} ( Qc_k cos(k₁θ₁ + k₂θ₂) + Qs_k sin(k₁θ₁ + k₂θ₂) ).
//! ```
//!
//! One coordinate has `2|K| + 1` real coefficients `[Q0, Qc_1, Qs_1, …]` in the order of
//! [`HarmonicSet::harmonics`] (by increasing order `|k₁| + |k₂|`): coefficient `0` is the mean,
//! `2j + 1` the cosine and `2j + 2` the sine of harmonic `j`. For `n` coordinates the vector
//! is block-wise, entry `b·n + i` is coefficient `b` of coordinate `i` (as in the periodic
//! [`crate::numerics::hbm::aft`]).

/// The shape of the truncation set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Truncation {
    /// `|k₁| + |k₂| ≤ h`.
    Diamond {
        /// Largest order `|k₁| + |k₂|`.
        h: usize,
    },
    /// `|k₁| ≤ h1`, `|k₂| ≤ h2`.
    Box {
        /// Largest harmonic of the first frequency.
        h1: usize,
        /// Largest harmonic of the second frequency.
        h2: usize,
    },
}

impl Truncation {
    /// Whether `k` lies in the (full-plane) set.
    pub fn contains(self, k: [i32; 2]) -> bool {
        match self {
            Truncation::Diamond { h } => (k[0].unsigned_abs() + k[1].unsigned_abs()) as usize <= h,
            Truncation::Box { h1, h2 } => {
                k[0].unsigned_abs() as usize <= h1 && k[1].unsigned_abs() as usize <= h2
            }
        }
    }

    /// Largest `|k₁|` and `|k₂|` in the set.
    pub fn extent(self) -> [usize; 2] {
        match self {
            Truncation::Diamond { h } => [h, h],
            Truncation::Box { h1, h2 } => [h1, h2],
        }
    }

    /// Whether `k` lies on the outer shell of the set (the highest harmonics kept), the
    /// convergence monitor's harmonics.
    pub fn on_shell(self, k: [i32; 2]) -> bool {
        match self {
            Truncation::Diamond { h } => (k[0].unsigned_abs() + k[1].unsigned_abs()) as usize == h,
            Truncation::Box { h1, h2 } => {
                (h1 > 0 && k[0].unsigned_abs() as usize == h1)
                    || (h2 > 0 && k[1].unsigned_abs() as usize == h2)
            }
        }
    }

    /// The same shape enlarged by `by` in every direction.
    pub fn enlarged(self, by: usize) -> Self {
        match self {
            Truncation::Diamond { h } => Truncation::Diamond { h: h + by },
            Truncation::Box { h1, h2 } => Truncation::Box {
                h1: if h1 > 0 { h1 + by } else { 0 },
                h2: if h2 > 0 { h2 + by } else { 0 },
            },
        }
    }
}

impl std::fmt::Display for Truncation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Truncation::Diamond { h } => write!(f, "diamond |k1|+|k2| <= {h}"),
            Truncation::Box { h1, h2 } => write!(f, "box |k1| <= {h1}, |k2| <= {h2}"),
        }
    }
}

/// The harmonics of a [`Truncation`] in one half-plane, without duplicates, the mean
/// excluded, ordered by `|k₁| + |k₂|`, then `k₁`, then `k₂`.
#[derive(Debug, Clone, PartialEq)]
pub struct HarmonicSet {
    truncation: Truncation,
    harmonics: Vec<[i32; 2]>,
}

impl HarmonicSet {
    /// The half-plane harmonics of `truncation`.
    pub fn new(truncation: Truncation) -> Self {
        let [e1, e2] = truncation.extent();
        let (e1, e2) = (e1 as i32, e2 as i32);
        let mut harmonics = Vec::new();
        for k1 in 0..=e1 {
            for k2 in -e2..=e2 {
                let k = [k1, k2];
                let upper = k1 > 0 || k2 > 0;
                if upper && truncation.contains(k) {
                    harmonics.push(k);
                }
            }
        }
        harmonics.sort_by_key(|k| (k[0].abs() + k[1].abs(), k[0], k[1]));
        Self {
            truncation,
            harmonics,
        }
    }

    /// The truncation.
    pub fn truncation(&self) -> Truncation {
        self.truncation
    }

    /// The harmonics (mean excluded).
    pub fn harmonics(&self) -> &[[i32; 2]] {
        &self.harmonics
    }

    /// Number of harmonics `|K|` (mean excluded).
    pub fn len(&self) -> usize {
        self.harmonics.len()
    }

    /// Whether only the mean is kept.
    pub fn is_empty(&self) -> bool {
        self.harmonics.is_empty()
    }

    /// Real coefficients per coordinate, `2|K| + 1`.
    pub fn coefficients(&self) -> usize {
        2 * self.harmonics.len() + 1
    }

    /// The harmonic of coefficient index `b` (`[0, 0]` for the mean).
    pub fn harmonic_of(&self, b: usize) -> [i32; 2] {
        if b == 0 {
            [0, 0]
        } else {
            self.harmonics[(b - 1) / 2]
        }
    }

    /// Index of harmonic `k` (either sign) in the set, and `+1` if `k` itself is stored or
    /// `−1` if `−k` is.
    pub fn find(&self, k: [i32; 2]) -> Option<(usize, i32)> {
        if let Some(j) = self.harmonics.iter().position(|h| *h == k) {
            return Some((j, 1));
        }
        let m = [-k[0], -k[1]];
        self.harmonics.iter().position(|h| *h == m).map(|j| (j, -1))
    }
}

/// Index of the cosine coefficient of harmonic `j` (0-based in [`HarmonicSet::harmonics`]).
pub const fn cos_index(j: usize) -> usize {
    2 * j + 1
}

/// Index of the sine coefficient of harmonic `j`.
pub const fn sin_index(j: usize) -> usize {
    2 * j + 2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diamond_and_box_counts_and_half_plane() {
        for h in 0..7usize {
            let s = HarmonicSet::new(Truncation::Diamond { h });
            // the full diamond has 2h² + 2h + 1 points: half of them without the origin
            assert_eq!(s.len(), h * h + h);
            for k in s.harmonics() {
                assert!(k[0] > 0 || (k[0] == 0 && k[1] > 0));
                assert!(s.find([-k[0], -k[1]]).unwrap().1 == -1);
            }
        }
        let b = HarmonicSet::new(Truncation::Box { h1: 2, h2: 3 });
        assert_eq!(b.len(), (5 * 7 - 1) / 2);
        let mut seen = std::collections::HashSet::new();
        for k in b.harmonics() {
            assert!(seen.insert(*k) && !seen.contains(&[-k[0], -k[1]]));
        }
        assert!(b.truncation().on_shell([2, -1]) && b.truncation().on_shell([0, 3]));
        assert!(!b.truncation().on_shell([1, 2]));
    }
}
