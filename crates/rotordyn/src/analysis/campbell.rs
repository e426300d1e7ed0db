//! Campbell diagram: natural frequencies against spin, with modes tracked by shape.
//!
//! Modes are followed from one spin to the next by the modal assurance criterion
//! `MAC(a, b) = |aᴴb|² / (aᴴa · bᴴb)` of their displacement vectors (greedy assignment of the
//! best pairs), not by their rank, so that crossing branches keep their identity. Each track is
//! labelled by the shape and whirl it has at the first spin of the range. Synchronous critical
//! speeds are the spins where a track crosses `ω = Ω` (linear interpolation between points).

use super::modes::{modal_analysis, ModalError, Mode, ModeShape, Whirl};
use crate::model::system::RotorBearingSystem;
use faer::c64;

/// One tracked branch of the diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    /// 1-based track number (rank by frequency at the first spin).
    pub id: usize,
    /// Shape at the first spin.
    pub shape: ModeShape,
    /// Whirl at the first spin.
    pub whirl: Whirl,
    /// The mode of this track at each spin of the diagram.
    pub modes: Vec<Mode>,
}

/// A crossing of a track with the synchronous line `ω = Ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CriticalSpeed {
    /// Track number.
    pub track: usize,
    /// Spin at the crossing (rad/s).
    pub spin_rad_s: f64,
    /// `Ω / ω₁` at the crossing.
    pub spin_bar: f64,
}

/// The Campbell diagram.
#[derive(Debug, Clone, PartialEq)]
pub struct Campbell {
    /// Reference frequency ω₁ (rad/s).
    pub omega1_rad_s: f64,
    /// Spins of the diagram (rad/s).
    pub spins_rad_s: Vec<f64>,
    /// The tracked branches.
    pub tracks: Vec<Track>,
    /// Synchronous critical speeds.
    pub critical_speeds: Vec<CriticalSpeed>,
}

fn mac(a: &[c64; 5], b: &[c64; 5]) -> f64 {
    let mut ab = c64::new(0.0, 0.0);
    let (mut aa, mut bb) = (0.0, 0.0);
    for i in 0..5 {
        ab += a[i].conj() * b[i];
        aa += a[i].norm_sqr();
        bb += b[i].norm_sqr();
    }
    ab.norm_sqr() / (aa * bb)
}

/// Computes the diagram at the given spins (rad/s, in the order given).
pub fn campbell(system: &RotorBearingSystem, spins_rad_s: &[f64]) -> Result<Campbell, ModalError> {
    let mut tracks: Vec<Track> = Vec::new();
    for (step, &spin) in spins_rad_s.iter().enumerate() {
        let modes = modal_analysis(system, spin, None)?.modes;
        if step == 0 {
            tracks = modes
                .into_iter()
                .enumerate()
                .map(|(i, m)| Track {
                    id: i + 1,
                    shape: m.shape,
                    whirl: m.whirl,
                    modes: vec![m],
                })
                .collect();
            continue;
        }
        let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
        for (ti, t) in tracks.iter().enumerate() {
            let prev = t.modes.last().expect("track has a mode");
            for (mi, m) in modes.iter().enumerate() {
                let same_class = prev.shape == m.shape && prev.whirl == m.whirl;
                pairs.push((
                    mac(&prev.shape_vector, &m.shape_vector) + if same_class { 1.0 } else { 0.0 },
                    ti,
                    mi,
                ));
            }
        }
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut track_done = vec![false; tracks.len()];
        let mut mode_done = vec![false; modes.len()];
        let mut assignment = vec![None; tracks.len()];
        for (_, ti, mi) in pairs {
            if !track_done[ti] && !mode_done[mi] {
                track_done[ti] = true;
                mode_done[mi] = true;
                assignment[ti] = Some(mi);
            }
        }
        for (ti, a) in assignment.into_iter().enumerate() {
            // a branch that vanished (overdamped) repeats its last mode to keep columns aligned
            let m = match a {
                Some(mi) => modes[mi].clone(),
                None => tracks[ti].modes.last().expect("track has a mode").clone(),
            };
            tracks[ti].modes.push(m);
        }
    }
    let omega1 = system.omega1();
    let mut critical_speeds = Vec::new();
    for t in &tracks {
        for i in 1..spins_rad_s.len() {
            let (s0, s1) = (spins_rad_s[i - 1], spins_rad_s[i]);
            let (g0, g1) = (t.modes[i - 1].omega_rad_s - s0, t.modes[i].omega_rad_s - s1);
            if g0 == 0.0 || g0 * g1 < 0.0 {
                let spin = s0 + (s1 - s0) * g0 / (g0 - g1);
                critical_speeds.push(CriticalSpeed {
                    track: t.id,
                    spin_rad_s: spin,
                    spin_bar: spin / omega1,
                });
            }
        }
    }
    critical_speeds.sort_by(|a, b| a.spin_rad_s.total_cmp(&b.spin_rad_s));
    Ok(Campbell {
        omega1_rad_s: omega1,
        spins_rad_s: spins_rad_s.to_vec(),
        tracks,
        critical_speeds,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::system::SystemSpec;

    #[test]
    fn tracks_keep_their_class_and_split_with_spin() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let w1 = s.omega1();
        let spins: Vec<f64> = (0..=20).map(|i| i as f64 * 0.25 * w1).collect();
        let c = campbell(&s, &spins).unwrap();
        assert_eq!(c.tracks.len(), 5);
        for t in &c.tracks {
            assert_eq!(t.modes.len(), spins.len());
            for m in &t.modes[1..] {
                assert_eq!(
                    (m.shape, m.whirl),
                    (t.shape, t.whirl),
                    "track {} changed class",
                    t.id
                );
            }
        }
        // forward branches rise, backward branches fall with spin; axial is unaffected
        for t in &c.tracks {
            let (first, last) = (t.modes[0].omega_rad_s, t.modes.last().unwrap().omega_rad_s);
            match t.whirl {
                Whirl::Forward => assert!(last > first),
                Whirl::Backward => assert!(last < first),
                Whirl::None => assert!((last - first).abs() < 1e-9 * first),
            }
        }
    }

    #[test]
    fn synchronous_crossing_is_a_fixed_point_of_the_forward_branch() {
        let s = RotorBearingSystem::new(&SystemSpec::paper_default()).unwrap();
        let w1 = s.omega1();
        let spins: Vec<f64> = (0..=60).map(|i| i as f64 * 0.1 * w1).collect();
        let c = campbell(&s, &spins).unwrap();
        assert!(!c.critical_speeds.is_empty());
        for cs in &c.critical_speeds {
            // at the critical speed the tracked frequency equals the spin (to interpolation error)
            let m = modal_analysis(&s, cs.spin_rad_s, None).unwrap();
            let t = &c.tracks[cs.track - 1];
            let near = m
                .modes
                .iter()
                .filter(|x| x.shape == t.shape && x.whirl == t.whirl)
                .map(|x| (x.omega_rad_s - cs.spin_rad_s).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(near < 0.01 * cs.spin_rad_s, "track {}: {near}", cs.track);
        }
    }
}
