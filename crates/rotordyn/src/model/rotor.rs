//! Inertia of the rigid rotor: mass matrix `M` and gyroscopic matrix `G₁` (`G = Ω G₁`), derived
//! from the kinetic energies of the shaft and the disk (seed paper eqs. 1–3).
//!
//! # Conventions
//! - `q = [x1, y1, x2, y2, z]` (m): journal centres at ζ = 0 (bearing A) and ζ = l (bearing B)
//!   and the axial displacement; the centre line is `u(ζ) = q₁ (l − ζ)/l + q₂ ζ/l` (eq. 1).
//! - Small tilts of the shaft: `θx = (y1 − y2)/l` about +x and `θy = (x2 − x1)/l` about +y, so
//!   that a point at ζ > 0 moves by `u_x = θy ζ`, `u_y = −θx ζ` relative to journal A.
//! - Spin Ω about +z. With body angular velocity `(θ̇x, θ̇y, Ω + θ̇x θy)` the kinetic energy of a
//!   spinning body of polar inertia `Ip` has the term `Ip Ω θ̇x θy`, which is the seed's
//!   `I0 Ω (ẏ1 − ẏ2)(x2 − x1)/l²` for the disk; for the shaft (polar inertia `2ρI l`) the seed's
//!   `−(2ρIΩ/l)(ẋ2 − ẋ1)(y1 − y2)` differs from it by a total time derivative and gives the same
//!   equations. With `T₁ = Ω q̇ᵀ N q` Lagrange's equations give the force `Ω (N − Nᵀ) q̇`, so
//!   `G₁ = N − Nᵀ` (skew-symmetric), on the left-hand side of `M q̈ + (G + C) q̇ + K(q) = Q`.
//! - The seed's eq. (2) prints `ρSl/2 · z²`: it is the axial kinetic energy `ρSl/2 · ż²`.
//!
//! # References
//! - Seed paper, eqs. (1)–(3).
//! - G. Genta, *Dynamics of Rotating Systems*, Springer 2005, §4.2 (gyroscopic moments).

use super::error::{positive, Field, ModelError};
use super::limits;
use crate::numerics::linalg::{Mat5, ZERO5};

/// Geometry and inertia of the shaft and its disk (SI units).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct RotorGeometry {
    /// Distance between the bearings `l` (m).
    pub shaft_length_m: f64,
    /// Shaft diameter `d` (m).
    pub shaft_diameter_m: f64,
    /// Density of the shaft material `ρ` (kg/m³).
    pub shaft_density_kg_m3: f64,
    /// Axial position of the disk from bearing A, `ζ_D` (m), `0 ≤ ζ_D ≤ l`.
    pub disk_position_m: f64,
    /// Disk mass `m0` (kg).
    pub disk_mass_kg: f64,
    /// Diametral moment of inertia of the disk about its centre `I1` (kg·m²).
    pub disk_diametral_inertia_kg_m2: f64,
    /// Polar moment of inertia of the disk `I0` (kg·m²).
    pub disk_polar_inertia_kg_m2: f64,
}

impl RotorGeometry {
    /// The seed paper's rotor: l = 0.5 m, ζ_D = 0.125 m, d = 0.025 m, steel, m0 = 10 kg,
    /// I1 = 0.1 kg·m², I0 = 0.2 kg·m².
    pub fn paper() -> Self {
        RotorGeometry {
            shaft_length_m: 0.5,
            shaft_diameter_m: 0.025,
            shaft_density_kg_m3: 7800.0,
            disk_position_m: 0.125,
            disk_mass_kg: 10.0,
            disk_diametral_inertia_kg_m2: 0.1,
            disk_polar_inertia_kg_m2: 0.2,
        }
    }
}

/// The rigid rotor with its derived matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct Rotor {
    geometry: RotorGeometry,
    mass: Mat5,
    gyro: Mat5,
}

impl Rotor {
    /// Validates the geometry and derives `M` and `G₁`.
    pub fn new(geometry: RotorGeometry) -> Result<Self, ModelError> {
        let l = positive(Field::ShaftLength, geometry.shaft_length_m)?;
        positive(Field::ShaftDiameter, geometry.shaft_diameter_m)?;
        positive(Field::ShaftDensity, geometry.shaft_density_kg_m3)?;
        positive(Field::DiskMass, geometry.disk_mass_kg)?;
        positive(
            Field::DiskDiametralInertia,
            geometry.disk_diametral_inertia_kg_m2,
        )?;
        positive(Field::DiskPolarInertia, geometry.disk_polar_inertia_kg_m2)?;
        check_physical(&geometry)?;
        let zd = geometry.disk_position_m;
        if !zd.is_finite() || !(0.0..=l).contains(&zd) {
            return Err(ModelError::invalid(
                Field::DiskPosition,
                format!("the disk must lie between the bearings, 0 ≤ ζ_D ≤ l = {l} m; got {zd} m"),
            ));
        }
        let (mass, gyro) = derive_matrices(&geometry);
        Ok(Rotor {
            geometry,
            mass,
            gyro,
        })
    }

    /// The geometry this rotor was built from.
    pub fn geometry(&self) -> &RotorGeometry {
        &self.geometry
    }

    /// Mass matrix `M` (kg), symmetric positive definite.
    pub fn mass_matrix(&self) -> &Mat5 {
        &self.mass
    }

    /// Gyroscopic matrix per unit spin `G₁` (kg), skew-symmetric; `G = Ω G₁`.
    pub fn gyroscopic_matrix(&self) -> &Mat5 {
        &self.gyro
    }

    /// Shaft cross-section area `S = πd²/4` (m²).
    pub fn shaft_area_m2(&self) -> f64 {
        std::f64::consts::PI * self.geometry.shaft_diameter_m.powi(2) / 4.0
    }

    /// Shaft second moment of area `I = πd⁴/64` (m⁴).
    pub fn shaft_second_moment_m4(&self) -> f64 {
        std::f64::consts::PI * self.geometry.shaft_diameter_m.powi(4) / 64.0
    }

    /// Shaft mass `ρ S l` (kg).
    pub fn shaft_mass_kg(&self) -> f64 {
        self.geometry.shaft_density_kg_m3 * self.shaft_area_m2() * self.geometry.shaft_length_m
    }

    /// Total mass, shaft plus disk (kg).
    pub fn total_mass_kg(&self) -> f64 {
        self.shaft_mass_kg() + self.geometry.disk_mass_kg
    }

    /// Axial position of the centre of mass from bearing A (m).
    pub fn centre_of_mass_m(&self) -> f64 {
        let g = &self.geometry;
        (self.shaft_mass_kg() * g.shaft_length_m / 2.0 + g.disk_mass_kg * g.disk_position_m)
            / self.total_mass_kg()
    }

    /// Total polar moment of inertia `2ρIl + I0` (kg·m²).
    pub fn polar_inertia_kg_m2(&self) -> f64 {
        let g = &self.geometry;
        2.0 * g.shaft_density_kg_m3 * self.shaft_second_moment_m4() * g.shaft_length_m
            + g.disk_polar_inertia_kg_m2
    }
}

/// The bounds of a real body on positive values: the shaft's density (kg/m³) within those of
/// solids ([`limits::SHAFT_DENSITY_KG_M3`]) and the disk's polar inertia at most twice its
/// diametral inertia (kg·m², perpendicular-axis theorem, within
/// [`limits::INERTIA_RATIO_TOLERANCE`]).
fn check_physical(g: &RotorGeometry) -> Result<(), ModelError> {
    let rho = g.shaft_density_kg_m3;
    let (lo, hi) = limits::SHAFT_DENSITY_KG_M3;
    if !(lo..=hi).contains(&rho) {
        return Err(ModelError::invalid(
            Field::ShaftDensity,
            format!(
                "must lie within the densities of solids, [{lo}, {hi}] kg/m³ (light woods to \
                 osmium, 22590 kg/m³), got {rho} kg/m³"
            ),
        ));
    }
    let (ip, id) = (g.disk_polar_inertia_kg_m2, g.disk_diametral_inertia_kg_m2);
    if ip > 2.0 * id * (1.0 + limits::INERTIA_RATIO_TOLERANCE) {
        return Err(ModelError::invalid(
            Field::DiskPolarInertia,
            format!(
                "a rigid disk has Ip ≤ 2·Id (perpendicular-axis theorem; a thin disk has \
                 Ip = 2·Id): got Ip = {ip} kg·m² > 2·Id = {} kg·m², with the diametral \
                 inertia Id = {id} kg·m²",
                2.0 * id
            ),
        ));
    }
    Ok(())
}

fn derive_matrices(g: &RotorGeometry) -> (Mat5, Mat5) {
    let l = g.shaft_length_m;
    let area = std::f64::consts::PI * g.shaft_diameter_m.powi(2) / 4.0;
    let second = std::f64::consts::PI * g.shaft_diameter_m.powi(4) / 64.0;
    let rho = g.shaft_density_kg_m3;
    let shaft_mass = rho * area * l;
    // Diametral inertia of all cross-sections (ρ I per unit length) plus the disk's.
    let diametral = rho * second * l + g.disk_diametral_inertia_kg_m2;
    let polar = 2.0 * rho * second * l + g.disk_polar_inertia_kg_m2;
    let s = g.disk_position_m / l;

    let mut m = ZERO5;
    // Radial: each plane (x: indices 0, 2; y: indices 1, 3) gets the same 2×2 block.
    for (i1, i2) in [(0usize, 2usize), (1, 3)] {
        // Shaft translation: ρSl/6 (a² + ab + b²).
        let (t11, t12) = (shaft_mass / 3.0, shaft_mass / 6.0);
        // Disk translation at ζ_D: m0 [(1−s) a + s b]².
        let (d11, d12, d22) = (
            g.disk_mass_kg * (1.0 - s) * (1.0 - s),
            g.disk_mass_kg * (1.0 - s) * s,
            g.disk_mass_kg * s * s,
        );
        // Rotation: (I_d / l²)(b − a)².
        let r = diametral / (l * l);
        m[i1][i1] = t11 + d11 + r;
        m[i2][i2] = t11 + d22 + r;
        m[i1][i2] = t12 + d12 - r;
        m[i2][i1] = m[i1][i2];
    }
    m[4][4] = shaft_mass + g.disk_mass_kg;

    // T₁ = Ω Ip θ̇x θy with θ̇x = a·q̇, θy = b·q: N = Ip a bᵀ, G₁ = N − Nᵀ.
    let a = [0.0, 1.0 / l, 0.0, -1.0 / l, 0.0];
    let b = [-1.0 / l, 0.0, 1.0 / l, 0.0, 0.0];
    let mut gyro = ZERO5;
    for i in 0..5 {
        for j in 0..5 {
            gyro[i][j] = polar * (a[i] * b[j] - b[i] * a[j]);
        }
    }
    (m, gyro)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rotor() -> Rotor {
        Rotor::new(RotorGeometry::paper()).unwrap()
    }

    fn quad(m: &Mat5, v: &[f64; 5]) -> f64 {
        let mut s = 0.0;
        for i in 0..5 {
            for j in 0..5 {
                s += v[i] * m[i][j] * v[j];
            }
        }
        s
    }

    #[test]
    fn mass_is_symmetric_positive_definite() {
        let r = rotor();
        let m = r.mass_matrix();
        for i in 0..5 {
            for j in 0..5 {
                assert_eq!(m[i][j], m[j][i]);
            }
        }
        // Positive leading principal minors of each radial block and the axial term.
        for (i1, i2) in [(0, 2), (1, 3)] {
            assert!(m[i1][i1] > 0.0);
            assert!(m[i1][i1] * m[i2][i2] - m[i1][i2] * m[i2][i1] > 0.0);
        }
        assert!(m[4][4] > 0.0);
    }

    #[test]
    fn gyroscopic_is_skew_and_couples_tilts() {
        let r = rotor();
        let g = r.gyroscopic_matrix();
        for i in 0..5 {
            for j in 0..5 {
                assert_eq!(g[i][j], -g[j][i]);
            }
        }
        // A pure translation (x1 = x2, y1 = y2) feels no gyroscopic force.
        for v in [[1.0, 0.0, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, 1.0, 0.0]] {
            for row in g {
                let f: f64 = row.iter().zip(&v).map(|(a, b)| a * b).sum();
                assert!(f.abs() < 1e-15);
            }
        }
    }

    #[test]
    fn rigid_translation_carries_total_mass() {
        let r = rotor();
        let mt = r.total_mass_kg();
        let expected = 7800.0 * std::f64::consts::PI * 0.025f64.powi(2) / 4.0 * 0.5 + 10.0;
        assert!((mt - expected).abs() < 1e-12);
        for v in [
            [1.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 0.0, 1.0],
        ] {
            assert!((quad(r.mass_matrix(), &v) - mt).abs() < 1e-12 * mt);
        }
    }

    #[test]
    fn rotation_about_centre_of_mass_carries_its_moment_of_inertia() {
        // Independent: parallel-axis theorem for a uniform rod plus a disk.
        let r = rotor();
        let g = r.geometry();
        let zc = r.centre_of_mass_m();
        let ms = r.shaft_mass_kg();
        let l = g.shaft_length_m;
        let j = ms * (l * l / 12.0 + (l / 2.0 - zc).powi(2))
            + g.shaft_density_kg_m3 * r.shaft_second_moment_m4() * l
            + g.disk_diametral_inertia_kg_m2
            + g.disk_mass_kg * (g.disk_position_m - zc).powi(2);
        // Unit rotation about the CoM: x1 = −ζc, x2 = l − ζc (and likewise in y).
        for v in [[-zc, 0.0, l - zc, 0.0, 0.0], [0.0, -zc, 0.0, l - zc, 0.0]] {
            let t = quad(r.mass_matrix(), &v);
            assert!((t - j).abs() < 1e-12 * j, "{t} vs {j}");
        }
        // Rotation about the CoM does not couple to translation (no cross term).
        let rot = [-zc, 0.0, l - zc, 0.0, 0.0];
        let tr = [1.0, 0.0, 1.0, 0.0, 0.0];
        let m = r.mass_matrix();
        let cross: f64 = (0..5)
            .map(|i| (0..5).map(|k| rot[i] * m[i][k] * tr[k]).sum::<f64>())
            .sum();
        assert!(cross.abs() < 1e-12);
    }

    #[test]
    fn gyroscopic_moment_matches_polar_inertia() {
        // A tilt rate θ̇y (x2 − x1 = l θy) produces the moment Ip Ω θ̇y about x:
        // in coordinates, the force vector G₁ q̇ has the virtual work of Ip θ̇y on δθx.
        let r = rotor();
        let l = r.geometry().shaft_length_m;
        let qdot = [-0.5 * l, 0.0, 0.5 * l, 0.0, 0.0]; // θ̇y = 1 rad/s
        let dtheta_x = [0.0, 0.5 * l, 0.0, -0.5 * l, 0.0]; // δθx = 1 rad
        let g = r.gyroscopic_matrix();
        let work: f64 = (0..5)
            .map(|i| dtheta_x[i] * (0..5).map(|k| g[i][k] * qdot[k]).sum::<f64>())
            .sum();
        // Genta: Id θ̈x + Ip Ω θ̇y = Mx, i.e. the left-hand side carries +Ip θ̇y.
        assert!((work - r.polar_inertia_kg_m2()).abs() < 1e-12);
    }

    #[test]
    fn disk_outside_span_is_rejected() {
        let mut g = RotorGeometry::paper();
        g.disk_position_m = 0.6;
        let err = Rotor::new(g).unwrap_err();
        assert_eq!(err.field(), Some(Field::DiskPosition), "{err}");
        let mut g = RotorGeometry::paper();
        g.disk_mass_kg = -1.0;
        assert_eq!(Rotor::new(g).unwrap_err().field(), Some(Field::DiskMass));
    }
}
