//! The report's page `index.html`: one self-contained file, a section per stage, the figures
//! inlined from their SVG files.

use rotordyn::analysis::frc::Frc;
use rotordyn::analysis::modes::ModalResult;
use rotordyn::analysis::report::PaperOrbit;
use rotordyn::analysis::resonance::{PaperRow, ResonanceStudy};
use rotordyn::analysis::torus::{Quality, TorusCurve};
use rotordyn_io::artefacts::frc::coverage_lines;
use rotordyn_io::artefacts::resonances::cells;
use rotordyn_io::artefacts::COORDS;
use rotordyn_io::context::Context;
use std::path::Path;

/// What the page shows.
pub struct Page<'a> {
    /// The case.
    pub ctx: &'a Context,
    /// The folder of the page and its figures.
    pub out: &'a Path,
    /// The modes at the configured spin.
    pub modes: &'a ModalResult,
    /// The resonances.
    pub found: &'a ResonanceStudy,
    /// `(title, orbit svg, spectrum svg)` of each resonance.
    pub orbit_files: &'a [(String, String, String)],
    /// The paper's orbits.
    pub paper: &'a [PaperOrbit],
    /// The harmonic balance of the periodic part, when it ran.
    pub hbm: Option<&'a Frc>,
    /// `sweep.json`.
    pub sweep_meta: &'a serde_json::Value,
    /// The torus of the joint excitation, when it ran.
    pub qp: Option<&'a TorusCurve>,
    /// The paper's list beside this model's.
    pub paper_rows: &'a [PaperRow],
}

/// The whole page.
pub fn index_html(page: &Page<'_>) -> String {
    let z0 = page.ctx.system.reference_length_m();
    let mut h = head_html(page);
    h.push_str(&preload_html(page));
    h.push_str(&modes_html(page));
    h.push_str(&sweep_html(page));
    h.push_str(&hbm_html(page));
    h.push_str(&qp_html(page));
    h.push_str(&resonances_html(page));
    h.push_str(&unexplained_html(page.found, z0));
    h.push_str(&resonance_figures_html(page.out));
    h.push_str(&paper_table_html(page.paper_rows, z0));
    h.push_str(&orbits_html(page));
    h.push_str(&paper_orbits_html(page));
    h.push_str(NOTES);
    h
}

/// The head, the style and the introduction.
fn head_html(page: &Page<'_>) -> String {
    let mut h = String::new();
    let s = &page.ctx.system;
    let w1 = s.omega1();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>rotordyn report</title>\n<style>\nbody{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;max-width:1180px;margin:2em auto;padding:0 1em;color:#222;line-height:1.45}\nh1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}\ntable{border-collapse:collapse;margin:1em 0;font-size:.92em}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right}th{background:#f3f3f3}td.l,th.l{text-align:left}\nfigure{margin:1em 0}figure svg{max-width:100%;height:auto}\n.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:1em}.grid figure svg{width:100%}\n.note{color:#555;font-size:.92em}\n</style></head><body>\n");
    h.push_str("<h1>rotordyn report</h1>\n");
    h.push_str(&format!(
        "<p>Rigid rotor with one disk on two axially preloaded angular-contact ball bearings, excited by disk unbalance (spin Ω̄ = Ω/ω₁ = {:.4}) and by vibration of the supports (frequency ω, swept). Configuration: <code>{}</code>. Every figure links to its SVG; the data are in the CSV files beside this page.</p>\n",
        s.spin() / w1,
        esc(&page.ctx.loaded.source)
    ));

    h
}

/// Preload, contact and stiffness.
fn preload_html(page: &Page<'_>) -> String {
    let mut h = String::new();
    let s = &page.ctx.system;
    let w1 = s.omega1();
    h.push_str("<h2>Preload and stiffness</h2>\n<table>");
    let row = |k: &str, v: String| format!("<tr><th class=\"l\">{k}</th><td>{v}</td></tr>");
    if let (Some(b), Some(p)) = (s.ball_bearing(), s.preload()) {
        h.push_str(&row(
            "free contact angle α<sub>f</sub>",
            format!("{:.4}°", b.free_contact_angle_rad().to_degrees()),
        ));
        h.push_str(&row(
            "contact angle under preload α<sub>0</sub>",
            format!("{:.4}°", p.contact_angle_rad.to_degrees()),
        ));
        h.push_str(&row(
            "axial force F<sub>a0</sub>",
            format!("{:.2} N", p.force_n),
        ));
        h.push_str(&row(
            "axial approach z<sub>0</sub> (the unit of all displacements)",
            format!("{:.4} µm", p.axial_approach_m * 1e6),
        ));
        h.push_str(&row(
            "ball load Q<sub>0</sub>",
            format!("{:.2} N", p.ball_load_n),
        ));
        h.push_str(&row(
            "Hertz constant K<sub>n</sub>",
            format!("{:.4e} N/m<sup>1.5</sup>", b.kn()),
        ));
        h.push_str(&row(
            "interpretation of the paper's α = 15°",
            esc(rotordyn_io::summary::interpretation_text(s)),
        ));
    }
    let k = &s.statics().stiffness_n_m;
    h.push_str(&row(
        "radial stiffness K<sub>x1x1</sub>",
        format!("{:.4e} N/m", k[0][0]),
    ));
    h.push_str(&row(
        "axial stiffness K<sub>zz</sub>",
        format!("{:.4e} N/m", k[4][4]),
    ));
    h.push_str(&row(
        "reference frequency ω₁ (lowest, at rest)",
        format!(
            "{:.3} rad/s = {:.3} Hz",
            w1,
            w1 / (2.0 * std::f64::consts::PI)
        ),
    ));
    h.push_str("</table>\n");

    h
}

/// The modes and the Campbell diagram.
fn modes_html(page: &Page<'_>) -> String {
    let mut h = String::new();
    let out = page.out;
    h.push_str("<h2>Natural frequencies and modes</h2>\n<p>The system linearised about the preloaded equilibrium at the configured spin. Shape: axial motion, or the journals on one side of the bearing axis (cylindrical) or on opposite sides (conical); whirl relative to the spin.</p>\n<table><tr><th>mode</th><th>ω̄ = ω/ω₁</th><th>f (Hz)</th><th>damping ratio</th><th class=\"l\">shape</th><th class=\"l\">whirl</th></tr>");
    for m in &page.modes.modes {
        h.push_str(&format!(
            "<tr><td>{}</td><td>{:.4}</td><td>{:.2}</td><td>{:.4}</td><td class=\"l\">{}</td><td class=\"l\">{}</td></tr>",
            m.index, m.omega_bar, m.freq_hz, m.damping_ratio, m.shape.as_str(), m.whirl.as_str()
        ));
    }
    h.push_str("</table>\n");
    h.push_str("<h3>Campbell diagram</h3>\n<p>Natural frequencies against spin, each branch followed by its mode shape; the dashed line is ω = Ω, where unbalance meets a mode (critical speeds, dots).</p>\n");
    h.push_str(&inline_svg(out, "campbell.svg"));

    h
}

/// The frequency response of the sweep.
fn sweep_html(page: &Page<'_>) -> String {
    let mut h = String::new();
    let out = page.out;
    h.push_str("<h2>Frequency response</h2>\n<p>Peak-to-peak displacement against ω̄ = ω/ω₁ by time integration (the paper's method, its Fig. 2): at every ω̄ the steady response is computed from the state the previous point ended in, sweeping up (solid) and down (dashed), so jumps and hysteresis show. Vertical lines mark the linear natural frequencies ω̄ₖ (labelled) and their fractions ω̄ₖ/n, n = 2…5 (labelled k/n), where super-resonances can appear.</p>\n");
    h.push_str(&sweep_accuracy_note(page.sweep_meta));
    h.push_str(&inline_svg(out, "sweep_yB.svg"));
    h.push_str("<div class=\"grid\">");
    for c in ["xA", "yA", "xB", "zA"] {
        h.push_str(&inline_svg(out, &format!("sweep_{c}.svg")));
    }
    h.push_str("</div>\n");

    h
}

/// The periodic response by harmonic balance.
fn hbm_html(page: &Page<'_>) -> String {
    let mut h = String::new();
    let out = page.out;
    h.push_str("<h3>Periodic response by harmonic balance</h3>\n");
    match page.hbm {
        Some(f) => {
            // only what is computed from this curve: its branches, how each started and
            // ended, what they cover, and the stability found on them
            let unstable = f.points.iter().filter(|p| p.stable == Some(false)).count();
            let range = f.coverage.requested;
            let mut kinds: Vec<(&str, usize)> = Vec::new();
            for p in f.points.iter().filter_map(|p| p.bifurcation) {
                let name = rotordyn::analysis::frc::bifurcation_name(p);
                match kinds.iter_mut().find(|(k, _)| *k == name) {
                    Some((_, c)) => *c += 1,
                    None => kinds.push((name, 1)),
                }
            }
            let kinds = if kinds.is_empty() {
                "no bifurcations".to_string()
            } else {
                format!(
                    "bifurcations: {}",
                    kinds
                        .iter()
                        .map(|(k, c)| format!("{} {c}", k.replace('_', " ")))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            h.push_str(&format!(
                "<p>With the unbalance switched off the support vibration alone is periodic, and its response is continued by harmonic balance (H = {}, pseudo-arclength continuation through the folds), with stability from the Floquet multipliers: stable branches solid, unstable dashed, bifurcations marked. {} points on {} branch(es), {} unstable; {}. {:.1} % of ω̄ {:.3}–{:.3} is covered{}.</p>\n<ul class=\"note\">",
                f.points.first().map_or(0, |p| p.harmonics),
                f.points.len(),
                f.branches.len(),
                unstable,
                kinds,
                100.0 * f.coverage.fraction(),
                range.0,
                range.1,
                if f.coverage.complete() { "" } else { " (see the gaps below)" }
            ));
            for line in coverage_lines(f, range, "ω̄") {
                h.push_str(&format!("<li>{}</li>", esc(&line)));
            }
            h.push_str("</ul>\n");
            h.push_str(&inline_svg(out, "frc_yB.svg"));
        }
        None => h.push_str("<p class=\"note\">Harmonic balance was not run (no support vibration, or the continuation failed: see the console).</p>\n"),
    }
    h
}

/// The table of the named resonances.
fn resonances_html(page: &Page<'_>) -> String {
    let mut h = String::new();
    let s = &page.ctx.system;
    let z0 = s.reference_length_m();
    h.push_str("<h2>Resonances</h2>\n<p>Every local peak of any coordinate's p2p at least 3 % above its surroundings, on either sweep direction, is a candidate. At each candidate and its two neighbours the steady state is recomputed from the sweep's own state (the branch that carries the peak) and every tone (n/q)ω + mΩ is projected out; the peak is named by the tone that grows there most when it lies within a mode's band (its damping width, plus the nonlinear shift of the mode's main resonance seen on the sweep, scaled by the tone's amplitude) and its growing part has the mode's shape: ω̄ₖ (main, tone ω), ω̄ₖ/n (super, nω), n·ω̄ₖ (sub, ω/n) or (ω̄ₖ − mΩ̄)/n (combination, nω + mΩ). Tone: the resonant tone; share: its part of the growth at the peak; corr.: the correlation of its growing part with the mode shapes in band; prominence: the peak over its higher surrounding valley. Soft or hard from the up/down hysteresis and the lean of the peak; loops of the journal orbit per period 2π/ω, about its centre (or by its tangent where the orbit is flat).</p>\n<table><tr><th>ω̄</th><th class=\"l\">label</th><th class=\"l\">kind</th><th>mode</th><th class=\"l\">shape</th><th class=\"l\">whirl</th><th class=\"l\">character</th><th>loops</th><th class=\"l\">largest in</th><th>p2p / z0</th><th class=\"l\">tone</th><th>share</th><th>corr.</th><th>prominence</th></tr>");
    for f in &page.found.resonances {
        let c = cells(f, z0);
        let left = [
            false, true, true, false, true, true, true, false, true, false, true, false, false,
            false,
        ];
        h.push_str("<tr>");
        for (text, l) in c.iter().zip(left) {
            h.push_str(&format!(
                "<td{}>{}</td>",
                if l { " class=\"l\"" } else { "" },
                esc(text)
            ));
        }
        h.push_str("</tr>");
    }
    h.push_str("</table>\n");
    if page.found.resonances.is_empty() {
        h.push_str("<p class=\"note\">No candidate peak was named.</p>\n");
    }
    h
}

/// The orbits and spectra at the resonances.
fn orbits_html(page: &Page<'_>) -> String {
    let mut h = String::new();
    let out = page.out;
    h.push_str("<h3>Orbits and spectra at the resonances</h3>\n<p>Each orbit is the steady motion of the journal that moves most, over four periods of the support vibration: the steady state recomputed at the peak from the sweep's own state there; beside it the spectra of all coordinates with their lines named as combinations mΩ + nω. The title says where the loops differ from the paper's rule (n loops at ω̄ₖ/n) and why.</p>\n");
    for (title, orbit, spectrum) in page.orbit_files {
        h.push_str(&format!(
            "<h4>{}</h4><div class=\"grid\">{}{}</div>\n",
            esc(title),
            inline_svg(out, orbit),
            inline_svg(out, spectrum)
        ));
    }

    h
}

/// The paper's orbits (Figs. 3–6).
fn paper_orbits_html(page: &Page<'_>) -> String {
    let mut h = String::new();
    let out = page.out;
    h.push_str("<h2>The paper's orbits (Figs. 3–6)</h2>\n<p>The seed paper shows spindle orbits at ω̄ = 0.9858 (main resonance of its mode 3), 0.5619 and 0.3746 (its super-resonances ω̄₃/2 and ω̄₃/3, with two and three loops), and 0.5098 (a superposition of modes 3 and 5). The paper's own frequency ratios do not follow from its data (see the note below), so at these ω̄ this model is generally not at the same resonances; the orbits are shown to set beside the figures.</p>\n");
    for p in page.paper {
        let (wb, j, fig) = (p.omega_bar, p.journal, p.figure);
        let stem = format!("orbit_{wb:.4}");
        let loops = p
            .orbit
            .as_ref()
            .map_or("-".to_string(), |o| o.loops[j].to_string());
        h.push_str(&format!(
            "<h4>ω̄ = {wb} (paper's {fig}, journal {}): {loops} loop(s) per period</h4><div class=\"grid\">{}{}</div>\n",
            ["A", "B"][j],
            inline_svg(out, &format!("{stem}.svg")),
            inline_svg(out, &format!("{stem}_spectrum.svg"))
        ));
    }
    h
}

/// The torus of the joint excitation beside the sweep.
fn qp_html(page: &Page<'_>) -> String {
    let Some(curve) = page.qp else {
        return String::new();
    };
    let (s, out) = (&page.ctx.system, page.out);
    let w1 = s.omega1();
    let count = |q: Quality| curve.points.iter().filter(|p| p.quality == q).count();
    let flagged = curve.points.len() - count(Quality::Ok);
    let mut h = String::new();
    h.push_str(&format!(
        "<h3>The joint excitation as a torus (quasi-periodic harmonic balance)</h3>\n<p>With the unbalance at Ω and the support vibration at ω together the steady response is quasi-periodic: it lives on a 2-torus in the phases (Ωt, ωt). Here the torus itself is continued in ω̄ at Ω̄ = {:.3} ({}, {} harmonics, AFT grid {}×{}), straight through the rational ratios ω/Ω, so its peak-to-peak value is the envelope over the torus — defined at every ω̄ and independent of record length and relative phase — with stability by Lyapunov exponents of the map strobed at 2π/Ω (solid stable, dashed unstable). The dots are the time-domain sweep above. {} points, coverage of the range {:.1} %{}; {} points are flagged (the outer harmonics carry more than 1 %, or the residual on a grid twice as fine exceeds 0.1 % of the load): around the axial resonance the balls lose contact and the harmonic set is too small there, so the curve is shown but not trusted in that band.</p>\n",
        s.spin() / w1,
        curve.truncation,
        curve.points.first().map_or(0, |p| p.harmonics),
        curve.grid.0,
        curve.grid.1,
        curve.points.len(),
        100.0 * curve.coverage,
        if curve.gaps.is_empty() {
            String::new()
        } else {
            format!(
                " (not continued: {})",
                curve
                    .gaps
                    .iter()
                    .map(|(a, b)| format!("ω̄ {a:.3}…{b:.3}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        },
        flagged
    ));
    if !curve.stability_changes.is_empty() {
        h.push_str(&format!(
            "<p>Changes of stability: {}.</p>\n",
            curve
                .stability_changes
                .iter()
                .map(|(w, e)| format!("{} at ω̄ ≈ {w:.4}", e.name().replace('_', " ")))
                .collect::<Vec<_>>()
                .join("; ")
        ));
    }
    h.push_str(&inline_svg(out, "frc_qp_sweep_yB.svg"));
    h.push_str(&inline_svg(out, "frc_qp_sweep_zA.svg"));
    h
}

/// The notes at the end of the page.
const NOTES: &str = "<h2>Notes</h2>\n<ul class=\"note\"><li>The paper's race data fix the free contact angle at about 11.2°, so its α = 15° is taken as the contact angle under preload (interpretation A); preload, damping, unbalance, support amplitudes and spin are not in the paper and are the documented defaults of the configuration.</li><li>The paper's mode-3 super-resonances at ω̄ = 0.5619 and 0.3746 imply ω̄₃ ≈ 1.12, which its data do not give with any realistic preload: this report reproduces the paper's phenomena (soft main resonances, super-resonances at ω̄ₖ/n with n loops, superposed modes), not its numbers.</li><li>Files: <code>modes.csv</code>, <code>campbell.csv</code>, <code>sweep.csv</code>, <code>resonances.csv</code>, <code>orbit_*.csv</code>, <code>*_spectrum.csv</code>, <code>summary.json</code>.</li></ul>\n</body></html>\n";

fn inline_svg(out: &Path, file: &str) -> String {
    match std::fs::read_to_string(out.join(file)) {
        Ok(svg) => {
            let start = svg.find("<svg").unwrap_or(0);
            format!("<figure><a href=\"{file}\">{}</a></figure>", &svg[start..])
        }
        Err(_) => format!("<p class=\"missing\">({file} was not produced)</p>"),
    }
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The candidates nothing explains, with their evidence.
fn unexplained_html(found: &ResonanceStudy, z0: f64) -> String {
    if found.unexplained.is_empty() {
        return String::new();
    }
    let mut h = format!(
        "<h3>Unexplained candidates</h3>\n<p class=\"note\">{} of {} candidate peaks fit no mode: their growing tone lies outside every mode's band or lacks the mode's shape. They are listed, not forced into a label.</p>\n<table><tr><th>ω̄</th><th class=\"l\">in</th><th>p2p / z0</th><th>prominence</th><th class=\"l\">why</th></tr>",
        found.unexplained.len(),
        found.candidates
    );
    for f in &found.unexplained {
        let r = &f.resonance;
        h.push_str(&format!(
            "<tr><td>{:.4}</td><td class=\"l\">{}</td><td>{:.4}</td><td>{:.3}</td><td class=\"l\">{}</td></tr>",
            r.omega_bar,
            COORDS[r.coordinate],
            r.p2p_m / z0,
            r.prominence,
            esc(r.note.as_deref().unwrap_or(""))
        ));
    }
    h.push_str("</table>\n");
    h
}

/// The Fig. 2-like figures: y_B (log and linear) and the other coordinates.
fn resonance_figures_html(out: &Path) -> String {
    let mut h = String::from("<h3>The resonances at their peaks (as the paper's Fig. 2)</h3>\n<p>The frequency response of y<sub>B</sub> with every named resonance labelled at its peak, on a logarithmic and a linear scale; below, every other coordinate with the resonances that peak in it (files <code>resonances_&lt;coordinate&gt;[_linear].svg/png</code>).</p>\n");
    h.push_str(&inline_svg(out, "resonances_yB.svg"));
    h.push_str(&inline_svg(out, "resonances_yB_linear.svg"));
    h.push_str("<div class=\"grid\">");
    for c in ["xA", "yA", "xB", "zA"] {
        h.push_str(&inline_svg(out, &format!("resonances_{c}.svg")));
    }
    h.push_str("</div>\n");
    h
}

/// The paper's list beside this model's.
fn paper_table_html(rows: &[PaperRow], z0: f64) -> String {
    let mut h = String::from("<h3>The paper's resonances beside this model's</h3>\n<p>The seed paper lists resonances at ω̄₃, ω̄₃/2, ω̄₃/3, ω̄₃/4, ω̄₃/5, ω̄₄, ω̄₅, ω̄₅/2, ω̄₅/3 and small peaks at other fractions of ω̄₄ and ω̄₅. Each is reproduced here when a peak is named with the same mode (or its whirl partner, indistinguishable by frequency) and order; otherwise the reason is given. Frequencies are this model's (its ω̄₃ ≈ 2.26, not the paper's ≈ 1.12).</p>\n<table><tr><th class=\"l\">paper</th><th>ω̄ (linear)</th><th class=\"l\">reproduced</th><th class=\"l\">where</th><th>prominence</th><th>p2p / z0</th><th class=\"l\">remark / why not</th></tr>");
    for p in rows {
        let lin = if p.linear_omega_bar.is_finite() {
            format!("{:.4}", p.linear_omega_bar)
        } else {
            String::new()
        };
        let wher = p
            .found
            .iter()
            .map(|(w, l)| format!("{l} at {w:.3}"))
            .collect::<Vec<_>>()
            .join(", ");
        let (prom, p2p) = p.strength.map_or((String::new(), String::new()), |s| {
            (
                format!("{:.3}", s.0),
                format!("{:.4} ({})", s.1 / z0, COORDS[s.2]),
            )
        });
        h.push_str(&format!(
            "<tr><td class=\"l\">{}</td><td>{lin}</td><td class=\"l\">{}</td><td class=\"l\">{}</td><td>{prom}</td><td>{p2p}</td><td class=\"l\">{}</td></tr>",
            esc(&p.paper),
            if p.reproduced { "yes" } else { "no" },
            esc(&wher),
            esc(&p.reason)
        ));
    }
    h.push_str("</table>\n");
    h
}

/// A sentence on how the sweep's points were obtained and how accurate they are, from the
/// sweep's own counts.
fn sweep_accuracy_note(meta: &serde_json::Value) -> String {
    let n = |k: &str| meta["methods"][k].as_u64().unwrap_or(0);
    let mut text = format!(
        "<p class=\"note\">Of the points, {} are periodic orbits solved by shooting (Newton on the period map, stability from their Floquet multipliers), {} torus envelopes of the joint (quasi-periodic) response marched with windows covering the relative phase of the two excitations (coarsest gap {:.1}°), and {} marched periodic responses; {} are steady, {} not steady, {} failed. The largest estimated error of a steady point is {:.1e} of its reference p2p (tolerance {:.0e}).",
        n("shooting"),
        n("torus"),
        meta["coarsest_torus_phase_resolution_deg"].as_f64().unwrap_or(0.0),
        n("transient"),
        meta["steady"].as_u64().unwrap_or(0),
        meta["not_steady"].as_u64().unwrap_or(0),
        meta["failed"].as_u64().unwrap_or(0),
        meta["largest_error_estimate_steady"].as_f64().unwrap_or(f64::NAN),
        meta["steady_test"]["tolerance"].as_f64().unwrap_or(f64::NAN),
    );
    if let Some(s) = meta["largest_phase_spread"].as_object() {
        text.push_str(&format!(
            " At the locked ratios ω/Ω = p/q the response depends on the relative phase of the excitations: the curves show the envelope over the phases, and the largest spread between phases is {:.0} % (at ω̄ = {:.3}, {} sweep).",
            100.0 * s["phase_spread"].as_f64().unwrap_or(0.0),
            s["omega_bar"].as_f64().unwrap_or(f64::NAN),
            s["direction"].as_str().unwrap_or("")
        ));
    }
    text.push_str("</p>\n");
    text
}
