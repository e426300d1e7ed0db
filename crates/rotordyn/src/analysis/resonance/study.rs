//! The resonance study: a sweep's candidate peaks, the steady states recomputed at each and its
//! neighbours, the tones that grow, the labels, the merged resonances with their orbits, and the
//! candidates nothing explains. One call, [`study`], with its options and a typed result.

use super::identify::{explain, ModeBand, ToneEvidence};
use super::label::{character_of, hysteretic_character, Character, Kind, Label};
use super::options::{InvalidOption, ResonanceOptions};
use super::peaks::{find_candidates, hysteresis, mode_shift, peak_in, Candidate};
use super::tones::{project, tone_set, Tone, ToneSpectrum};
use crate::analysis::modes::Mode;
use crate::analysis::observe::{Flow, Observer, Progress};
use crate::analysis::orbit::{compute_from, OrbitData, OrbitOptions};
use crate::analysis::sweep::{Direction, SweepPoint};
use crate::model::system::RotorBearingSystem;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Settings of [`study`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct StudyOptions {
    /// The identification.
    pub resonance: ResonanceOptions,
    /// The orbits recomputed at the candidates and their neighbours.
    pub orbit: OrbitOptions,
    /// Threads for the recomputed steady states (≥ 1).
    pub threads: usize,
}

impl Default for StudyOptions {
    fn default() -> Self {
        StudyOptions {
            resonance: ResonanceOptions::default(),
            orbit: OrbitOptions::default(),
            threads: 1,
        }
    }
}

impl StudyOptions {
    /// Checks the ranges of all options.
    pub fn validate(&self) -> Result<(), InvalidOption> {
        self.resonance.validate()?;
        self.orbit.validate()?;
        if !(1..=1024).contains(&self.threads) {
            return Err(InvalidOption::new(
                "threads",
                format!("must be between 1 and 1024, got {}", self.threads),
            ));
        }
        Ok(())
    }
}

/// One identified (or unexplained) resonance.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Resonance {
    /// Peak frequency ω̄ (of the representative candidate).
    pub omega_bar: f64,
    /// Peak frequency in the up sweep, if the peak shows there.
    pub omega_bar_up: Option<f64>,
    /// Peak frequency in the down sweep, if the peak shows there.
    pub omega_bar_down: Option<f64>,
    /// Direction of the representative peak.
    pub direction: Direction,
    /// Coordinate (q index) of the representative peak.
    pub coordinate: usize,
    /// Every coordinate that peaks there (q indices).
    pub coordinates: Vec<usize>,
    /// Peak-to-peak value there (m).
    pub p2p_m: f64,
    /// Prominence ratio of the representative peak.
    pub prominence: f64,
    /// The label, when a growing tone fits a mode.
    pub label: Option<Label>,
    /// The growing tones at the peak, largest growth first.
    pub evidence: Vec<ToneEvidence>,
    /// Index in `evidence` of the tone that carries the label.
    pub resonant_tone: Option<usize>,
    /// Soft, hard or linear.
    pub character: Character,
    /// Largest relative difference between up and down sweeps near the peak.
    pub hysteresis: f64,
    /// Loops of the orbit of the journal that moves most, per period 2π/ω (winding about its
    /// centre), when the orbit was computed.
    pub loops: Option<usize>,
    /// Why the loops differ from the paper's rule (n loops at ω̄ₖ/n), or why there is no
    /// label or orbit.
    pub note: Option<String>,
}

impl Resonance {
    /// The evidence of the resonant tone.
    pub fn resonant(&self) -> Option<&ToneEvidence> {
        self.resonant_tone.and_then(|i| self.evidence.get(i))
    }
}

/// A resonance with the orbit at its peak.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Found {
    /// The resonance and its evidence.
    pub resonance: Resonance,
    /// The steady state at the peak, recorded (absent when it failed).
    pub orbit: Option<OrbitData>,
}

/// One recomputed steady state, as reported to the observer.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Probe {
    /// Its ω̄.
    pub omega_bar: f64,
    /// The sweep direction whose state it started from.
    pub direction: Direction,
    /// Whether the steady state and its record succeeded.
    pub ok: bool,
}

/// The result of [`study`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ResonanceStudy {
    /// The named resonances, in ascending ω̄.
    pub resonances: Vec<Found>,
    /// Candidates that no growing tone explains (or whose steady state failed), in ascending ω̄.
    pub unexplained: Vec<Found>,
    /// Candidate peaks examined.
    pub candidates: usize,
    /// Steady states recomputed.
    pub probes: usize,
    /// The observer stopped the study: candidates not reached are unexplained.
    pub stopped: bool,
}

/// The resonances of the sweep `points` of `system` (whose modes at the sweep's spin are
/// `modes`): see the module documentation of [`super`]. The observer sees every recomputed
/// steady state and may stop the study.
pub fn study(
    system: &RotorBearingSystem,
    points: &[SweepPoint],
    modes: &[Mode],
    opts: &StudyOptions,
    observer: &mut impl Observer<Probe>,
) -> Result<ResonanceStudy, InvalidOption> {
    opts.validate()?;
    let w1 = system.omega1();
    let ro = &opts.resonance;
    let candidates = find_candidates(points, w1, ro);
    let bands: Vec<ModeBand> = modes
        .iter()
        .map(|m| {
            let (shift, peak) = mode_shift(points, m, modes, w1, ro.max_shift);
            ModeBand::new(m, shift, peak)
        })
        .collect();

    // the points to recompute: every candidate and its neighbours
    let mut wanted: Vec<usize> = candidates
        .iter()
        .flat_map(|c| std::iter::once(Some(c.point)).chain(c.neighbours))
        .flatten()
        .collect();
    wanted.sort_unstable();
    wanted.dedup();
    let peaks: Vec<usize> = candidates.iter().map(|c| c.point).collect();
    let (mut results, stopped) = probe(system, points, &wanted, &peaks, opts, observer);

    let mut named: Vec<Found> = Vec::new();
    let mut unexplained: Vec<Found> = Vec::new();
    for c in &candidates {
        let found = name(system, points, c, &mut results, &bands, ro, stopped);
        if found.resonance.label.is_some() {
            named.push(found);
        } else {
            unexplained.push(found);
        }
    }
    let resonances = merge_same_labels(named, ro.cluster_width, &bands);
    note_the_resonance_around(&mut unexplained, &resonances, ro.cluster_width);
    Ok(ResonanceStudy {
        resonances,
        unexplained,
        candidates: candidates.len(),
        probes: wanted.len(),
        stopped,
    })
}

/// Recomputes the steady states at the sweep points `wanted` on `opts.threads` threads, each
/// from the sweep's own state there, and projects their tones; the orbits are kept at the
/// `peaks`. The observer sees every probe in the order they finish and may stop the rest:
/// the probes by point index, and whether it stopped.
fn probe(
    system: &RotorBearingSystem,
    points: &[SweepPoint],
    wanted: &[usize],
    peaks: &[usize],
    opts: &StudyOptions,
    observer: &mut impl Observer<Probe>,
) -> (BTreeMap<usize, Probed>, bool) {
    let w1 = system.omega1();
    let spin = system.spin();
    let tones = tone_set(opts.resonance.max_n, opts.resonance.max_m);
    let results: Mutex<BTreeMap<usize, Probed>> = Mutex::new(BTreeMap::new());
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let (tx, rx) = std::sync::mpsc::channel::<Probe>();
    let mut stopped = false;
    std::thread::scope(|scope| {
        for _ in 0..opts.threads.min(wanted.len()).max(1) {
            let tx = tx.clone();
            let (tones, results, next, stop) = (&tones, &results, &next, &stop);
            scope.spawn(move || loop {
                if stop.load(Ordering::Relaxed) {
                    break;
                }
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(&i) = wanted.get(k) else { break };
                let p = &points[i];
                let omega_bar = p.result.omega_rad_s / w1;
                let probed = compute_from(system, omega_bar, &p.result.end, &opts.orbit)
                    .ok()
                    .map(|o| {
                        let spectrum =
                            project(&o.orbit.t, &o.orbit.q, o.omega_bar * w1, spin, tones);
                        Probed {
                            spectrum,
                            orbit: peaks.contains(&i).then_some(o),
                        }
                    });
                let ok = probed.is_some();
                if let Some(pr) = probed {
                    results.lock().expect("no poisoned lock").insert(i, pr);
                }
                let _ = tx.send(Probe {
                    omega_bar,
                    direction: p.direction,
                    ok,
                });
            });
        }
        drop(tx);
        for (done, probe) in rx.iter().enumerate() {
            let progress = Progress {
                stage: "resonance spectra",
                done: done + 1,
                total: Some(wanted.len()),
            };
            if !stopped && observer.item(&probe, progress) == Flow::Stop {
                stopped = true;
                stop.store(true, Ordering::Relaxed);
            }
        }
    });
    (results.into_inner().expect("no poisoned lock"), stopped)
}

/// Notes on each unexplained candidate within `cluster_width` of a named resonance which one.
fn note_the_resonance_around(unexplained: &mut [Found], resonances: &[Found], cluster_width: f64) {
    for u in unexplained {
        let r = &mut u.resonance;
        if let Some(n) = resonances
            .iter()
            .map(|f| &f.resonance)
            .find(|n| (n.omega_bar - r.omega_bar).abs() <= cluster_width * n.omega_bar)
        {
            let inside = format!(
                "within {:.0} % of the resonance {} at ω̄ = {:.3}",
                100.0 * cluster_width,
                n.label.map(|l| l.text()).unwrap_or_default(),
                n.omega_bar
            );
            append_note(&mut r.note, inside);
        }
    }
}

/// Adds `text` to a resonance's note, after what it says already.
fn append_note(note: &mut Option<String>, text: String) {
    *note = Some(match note.take() {
        Some(n) => format!("{n}; {text}"),
        None => text,
    });
}

struct Probed {
    spectrum: ToneSpectrum,
    orbit: Option<OrbitData>,
}

/// The grid step in ω̄ around a candidate.
fn grid_step(points: &[SweepPoint], c: &Candidate, w1: f64) -> f64 {
    let x = |i: usize| points[i].result.omega_rad_s / w1;
    match c.neighbours {
        [Some(a), Some(b)] => 0.5 * (x(b) - x(a)),
        [Some(a), None] => c.omega_bar - x(a),
        [None, Some(b)] => x(b) - c.omega_bar,
        [None, None] => 0.0,
    }
}

fn name(
    system: &RotorBearingSystem,
    points: &[SweepPoint],
    c: &Candidate,
    results: &mut BTreeMap<usize, Probed>,
    bands: &[ModeBand],
    ro: &ResonanceOptions,
    stopped: bool,
) -> Found {
    let w1 = system.omega1();
    let spin_bar = system.spin() / w1;
    let (hyst, lean) = hysteresis(points, c.coordinate, c.omega_bar, w1);
    let (lo, hi) = (0.97 * c.omega_bar, 1.03 * c.omega_bar);
    let mut r = Resonance {
        omega_bar: c.omega_bar,
        omega_bar_up: peak_in(points, Direction::Up, c.coordinate, lo, hi, w1),
        omega_bar_down: peak_in(points, Direction::Down, c.coordinate, lo, hi, w1),
        direction: c.direction,
        coordinate: c.coordinate,
        coordinates: c.coordinates.iter().map(|x| x.0).collect(),
        p2p_m: c.p2p_m,
        prominence: c.prominence,
        label: None,
        evidence: Vec::new(),
        resonant_tone: None,
        character: hysteretic_character(hyst, lean).unwrap_or(Character::Linear),
        hysteresis: hyst,
        loops: None,
        note: None,
    };
    let orbit = results.get_mut(&c.point).and_then(|p| p.orbit.take());
    let Some(peak) = results.get(&c.point) else {
        r.note = Some(if stopped {
            "not examined: the study was stopped".into()
        } else {
            "the steady state at the peak could not be recomputed".into()
        });
        return Found {
            resonance: r,
            orbit: None,
        };
    };
    let side = |i: Option<usize>| i.and_then(|i| results.get(&i)).map(|p| &p.spectrum);
    let ex = explain(
        &peak.spectrum,
        side(c.neighbours[0]),
        side(c.neighbours[1]),
        c.coordinate,
        bands,
        spin_bar,
        w1,
        grid_step(points, c, w1),
        ro,
    );
    r.evidence = ex.tones;
    if let Some((label, i)) = ex.label {
        r.label = Some(label);
        r.resonant_tone = Some(i);
        r.character = character_of(hyst, lean, c.omega_bar, Some(&label));
    } else {
        r.note = Some(match r.evidence.first() {
            None => "no tone grows at the peak".into(),
            Some(e) => format!(
                "the tone growing most, {} ({:.0} % of the growth), lies {:+.1} % from mode {} (band ±{:.1} %) with shape correlation {:.2} (MAC {:.2} with that mode alone)",
                e.tone.text(),
                100.0 * e.share,
                100.0 * e.detuning,
                e.mode.unwrap_or(0),
                100.0 * e.band,
                e.shape_correlation,
                e.mode_correlation
            ),
        });
    }
    if let (Some(o), Some(label)) = (&orbit, r.label) {
        let j = o.dominant_journal();
        r.loops = Some(o.loops[j]);
        r.note = loops_note(o, j, &label, &peak.spectrum);
    }
    if let Some(e) = r.resonant().filter(|e| !e.aliases.is_empty()) {
        let also = format!(
            "at this ratio ω/Ω the tone {} coincides with {}",
            e.tone.text(),
            e.aliases
                .iter()
                .map(|t| t.text())
                .collect::<Vec<_>>()
                .join(", ")
        );
        append_note(&mut r.note, also);
    }
    Found {
        resonance: r,
        orbit,
    }
}

/// Why the loops of journal `j` differ from the paper's rule (n loops at ω̄ₖ/n), or `None` when
/// they follow it.
fn loops_note(o: &OrbitData, j: usize, label: &Label, s: &ToneSpectrum) -> Option<String> {
    let w = &o.winding[j];
    let loops = o.loops[j];
    let journal = ["A", "B"][j];
    let how = if w.about_centre() {
        String::new()
    } else {
        format!(
            " (journal {journal}'s orbit is flat or passes through its centre — closest {:.0} % of its RMS radius, winding {:.2} per period — so its loops are the turns of its tangent)",
            100.0 * w.clearance,
            w.per_period.abs()
        )
    };
    match label.kind() {
        Kind::Main | Kind::Super if loops == label.n => (!how.is_empty())
            .then(|| format!("{loops} loop(s) per period, as the paper's rule{how}")),
        Kind::Main | Kind::Super => {
            let amp = |n: usize| {
                s.get(&Tone { n, q: 1, m: 0 })
                    .map_or(0.0, |t| t.z[2 * j].norm().hypot(t.z[2 * j + 1].norm()))
            };
            let tangent = w.tangent_per_period.round() as usize;
            Some(format!(
                "{loops} loop(s) per period, not {} (paper's rule){how}: on journal {journal} the tone ω has amplitude {:.3e} m against {:.3e} m of the resonant tone {}ω{}",
                label.n,
                amp(1),
                amp(label.n),
                label.n,
                if tangent == label.n && label.n > 1 && w.about_centre() {
                    format!("; its tangent turns {tangent} times per period (the smaller loops do not enclose the centre)")
                } else {
                    String::new()
                }
            ))
        }
        Kind::Sub => Some(format!(
            "subharmonic: the orbit closes after {} periods 2π/ω; {loops} loop(s) per period{how}",
            label.q
        )),
        Kind::Combination => Some(format!(
            "combination tone {}: the orbit is quasi-periodic, the paper's loop rule does not apply ({loops} loop(s) per period{how})",
            label.tone().text()
        )),
    }
}

/// Merges neighbouring resonances (in ω̄ order) that carry the same label within `width`
/// (relative) into one, represented by the most prominent (with its orbit). Modes of one pair
/// (the same shape, natural frequencies within each other's band: the backward and forward
/// whirl of a nearly isotropic rotor, driven together by a planar excitation) count as one.
pub fn merge_same_labels(list: Vec<Found>, width: f64, bands: &[ModeBand]) -> Vec<Found> {
    let pair_of = |k: usize| {
        let Some(m) = bands.iter().find(|b| b.index == k) else {
            return k;
        };
        bands
            .iter()
            .filter(|b| {
                b.shape == m.shape
                    && (b.omega_bar - m.omega_bar).abs()
                        <= (3.0 * b.damping_ratio.max(m.damping_ratio) + 0.02) * m.omega_bar
            })
            .map(|b| b.index)
            .min()
            .unwrap_or(k)
    };
    let key = |r: &Resonance| r.label.map(|l| (pair_of(l.mode), l.n, l.q, l.m));
    let mut out: Vec<Found> = Vec::new();
    for f in list {
        let fold = out.iter_mut().rev().find(|prev| {
            key(&prev.resonance) == key(&f.resonance)
                && (f.resonance.omega_bar - prev.resonance.omega_bar).abs()
                    <= width * prev.resonance.omega_bar.max(f.resonance.omega_bar)
        });
        match fold {
            Some(prev) => {
                let (a, b) = (&prev.resonance, &f.resonance);
                let hysteresis = a.hysteresis.max(b.hysteresis);
                let up = a.omega_bar_up.or(b.omega_bar_up);
                let down = a.omega_bar_down.or(b.omega_bar_down);
                let mut coords = a.coordinates.clone();
                coords.extend(b.coordinates.iter().filter(|c| !a.coordinates.contains(c)));
                let character = match (a.character, b.character) {
                    (x, _) if x != Character::Linear => x,
                    (_, y) => y,
                };
                if b.prominence > a.prominence {
                    *prev = f;
                }
                let r = &mut prev.resonance;
                r.hysteresis = hysteresis;
                r.omega_bar_up = r.omega_bar_up.or(up);
                r.omega_bar_down = r.omega_bar_down.or(down);
                r.coordinates = coords;
                if r.character == Character::Linear {
                    r.character = character;
                }
            }
            None => out.push(f),
        }
    }
    out
}
