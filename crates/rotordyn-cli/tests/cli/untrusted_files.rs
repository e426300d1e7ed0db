//! Files the tool reads back, edited or damaged by hand: the shard files of `rotordyn merge`,
//! the `point.json` records of `rotordyn study --resume` and the checkpoint of
//! `rotordyn sweep --resume`. Each repro of issue 22 must exit with 2, name the file and the
//! field, print no panic and leave the folder exactly as it was.

use crate::support::{bin, ok, read_json, rotordyn, tempdir};
use serde_json::{json, Value};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// Runs `args` in `dir` on the folder `folder`, expecting a refusal: exit 2, every piece of
/// `names` in the message, no panic, the folder as it was. Returns the message.
fn refused(args: &[&str], dir: &Path, folder: &str, names: &[&str]) -> String {
    let before = snapshot(&dir.join(folder));
    let out = rotordyn(args, dir);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "rotordyn {args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for n in names {
        assert!(err.contains(n), "`{n}` is not named: {err}");
    }
    assert!(
        before == snapshot(&dir.join(folder)),
        "rotordyn {args:?} changed {folder}: {err}"
    );
    err
}

fn write_json(path: &Path, v: &Value) {
    std::fs::write(path, serde_json::to_string(v).unwrap()).unwrap();
}

/// SHA-256 of the canonical (compact, keys sorted) JSON of `v`: the tool's content hash, for
/// edits that keep the hash matching.
fn sha(v: &Value) -> String {
    format!(
        "{:x}",
        Sha256::digest(serde_json::to_string(v).unwrap().as_bytes())
    )
}

fn copy_dir(from: &Path, to: &Path) {
    for (p, bytes) in snapshot(from) {
        let dest = to.join(p.strip_prefix(from).unwrap());
        std::fs::create_dir_all(dest.parent().unwrap()).unwrap();
        std::fs::write(dest, bytes).unwrap();
    }
}

const MODES_STUDY: &str = r#"
[study]
analysis = "modes"
[study.vary]
"rotor.disk_mass_kg" = [8, 12]
"excitation.spin_bar" = { from = 0.0, to = 1.0, points = 3 }
"#;

/// A modes study cut into two shards in `p/pristine` (and run whole into `p/full`).
fn two_shards(p: &Path) {
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    for i in ["1/2", "2/2"] {
        ok(
            &[
                "study", "m.toml", "--out", "pristine", "--shard", i, "--quiet",
            ],
            p,
        );
    }
    ok(&["study", "m.toml", "--out", "full", "--quiet"], p);
}

const SHARD1: &str = "shard-0001-of-0002.json";

/// Merges a copy of the pristine shards in which shard 1 is edited by `edit`, expecting a
/// refusal naming the shard file and `field`.
fn merge_refuses(p: &Path, case: &str, edit: impl Fn(&mut Value), field: &str) -> String {
    let dir = p.join(case);
    copy_dir(&p.join("pristine"), &dir);
    let file = dir.join(SHARD1);
    let mut v = read_json(&file);
    edit(&mut v);
    write_json(&file, &v);
    refused(&["merge", case], p, case, &[SHARD1, field])
}

/// Recomputes a shard's `points_sha256` after an edit of its points.
fn rehash_points(v: &mut Value) {
    v["points_sha256"] = json!(sha(&v["points"]));
}

#[test]
fn merge_refuses_a_short_or_multibyte_hash() {
    let dir = tempdir();
    let p = dir.path();
    two_shards(p);
    let err = merge_refuses(p, "short", |v| v["hash"] = json!("abc"), "hash");
    assert!(err.contains("SHA-256"), "{err}");
    // 64 bytes with a character across byte 12, where the old message sliced the hash
    let multibyte = format!("a{}", "€".repeat(21));
    assert_eq!(multibyte.len(), 64);
    merge_refuses(p, "multibyte", |v| v["hash"] = json!(multibyte), "hash");
    merge_refuses(
        p,
        "plan_multibyte",
        |v| v["plan"]["hash"] = json!(multibyte),
        "plan.hash",
    );
    // and the shards still merge untouched
    copy_dir(&p.join("pristine"), &p.join("good"));
    ok(&["merge", "good", "--quiet"], p);
    assert_eq!(
        std::fs::read(p.join("good/study.csv")).unwrap(),
        std::fs::read(p.join("full/study.csv")).unwrap()
    );
}

#[test]
fn merge_refuses_an_emptied_value_list_and_absurd_counts() {
    let dir = tempdir();
    let p = dir.path();
    two_shards(p);
    merge_refuses(
        p,
        "empty",
        |v| v["plan"]["vary"][0]["values"] = json!([]),
        "plan.vary[0].values",
    );
    for (case, n) in [
        ("tera", json!(1_000_000_000_000u64)),
        ("max", json!(u64::MAX)),
    ] {
        let err = merge_refuses(p, case, |v| v["plan"]["points"] = n.clone(), "plan.points");
        assert!(err.contains("the varied keys give 6"), "{err}");
    }
    merge_refuses(
        p,
        "negative",
        |v| v["plan"]["points"] = json!(-6),
        "plan.points",
    );
    merge_refuses(p, "shards", |v| v["shards"] = json!(u64::MAX), "shards");
    merge_refuses(p, "shard0", |v| v["shard"] = json!(0), "shard");
    merge_refuses(p, "first", |v| v["end"] = json!(u64::MAX), "first");
    merge_refuses(p, "type", |v| v["shard"] = json!("one"), "shard");
}

#[test]
fn merge_refuses_a_grid_of_two_to_the_64_points() {
    let dir = tempdir();
    let p = dir.path();
    two_shards(p);
    // four keys of 65536 values: 2^64 points, which wrapped to 0 before
    let err = merge_refuses(
        p,
        "wrap",
        |v| {
            let values: Vec<f64> = (0..65536).map(|i| 8.0 + i as f64 * 1e-4).collect();
            let keys: Vec<Value> = (0..4)
                .map(|k| json!({"key": format!("k{k}"), "values": values, "integer": false}))
                .collect();
            v["plan"]["vary"] = json!(keys);
            v["plan"]["points"] = json!(0);
        },
        "plan.vary",
    );
    assert!(err.contains("1000000"), "{err}");
}

#[test]
fn merge_refuses_edited_rows_and_out_of_grid_indices() {
    let dir = tempdir();
    let p = dir.path();
    two_shards(p);
    // an edited row: the points no longer match their content hash
    merge_refuses(
        p,
        "row",
        |v| v["points"][0]["rows"][0][1] = json!("123.0"),
        "points_sha256",
    );
    // edits that keep the hash matching are still checked field by field
    merge_refuses(
        p,
        "index",
        |v| {
            v["points"][0]["study_index"] = json!(1_000_000);
            rehash_points(v);
        },
        "points[0].study_index",
    );
    merge_refuses(
        p,
        "width",
        |v| {
            v["points"][1]["rows"][0].as_array_mut().unwrap().pop();
            rehash_points(v);
        },
        "points[1].rows[0]",
    );
    merge_refuses(
        p,
        "values",
        |v| {
            v["points"][0]["values"] = json!([8.0, 0.75]);
            rehash_points(v);
        },
        "points[0].values",
    );
    merge_refuses(
        p,
        "outcome",
        |v| {
            v["points"][0]["exit_code"] = json!(1);
            rehash_points(v);
        },
        "points[0].exit_code",
    );
    // an edited plan no longer matches its own hash
    let err = merge_refuses(
        p,
        "plan",
        |v| v["plan"]["vary"][0]["values"][0] = json!(9.0),
        "plan",
    );
    assert!(err.contains("does not match its hash"), "{err}");
}

/// A modes study run whole into `p/o`, for `--resume`.
fn finished_study(p: &Path) -> Vec<u8> {
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    ok(&["study", "m.toml", "--out", "o", "--quiet"], p);
    std::fs::read(p.join("o/study.csv")).unwrap()
}

const RESUME: &[&str] = &["study", "m.toml", "--out", "o", "--quiet", "--resume"];
const RECORD: &str = "o/points/000001/point.json";

#[test]
fn resume_refuses_damaged_point_records() {
    let dir = tempdir();
    let p = dir.path();
    let csv = finished_study(p);
    let record = p.join(RECORD);
    let pristine = std::fs::read_to_string(&record).unwrap();
    let v: Value = serde_json::from_str(&pristine).unwrap();
    assert!(v["sha256"].is_string() && v["result"]["rows"].is_array());

    // cut short
    std::fs::write(&record, &pristine[..pristine.len() / 2]).unwrap();
    refused(RESUME, p, "o", &[RECORD, "not a point record"]);
    // an edited row
    let mut e = v.clone();
    e["result"]["rows"][0][1] = json!("1.5");
    write_json(&record, &e);
    refused(RESUME, p, "o", &[RECORD, "sha256"]);
    // another point's index, the hash recomputed
    let mut e = v.clone();
    e["result"]["study_index"] = json!(4);
    e["sha256"] = json!(sha(&e["result"]));
    write_json(&record, &e);
    refused(RESUME, p, "o", &[RECORD, "result.study_index"]);
    // wrong types and huge numbers
    let mut e = v.clone();
    e["result"]["study_index"] = json!("one");
    write_json(&record, &e);
    refused(RESUME, p, "o", &[RECORD, "result.study_index"]);
    let mut e = v.clone();
    e["result"]["exit_code"] = json!(1u64 << 40);
    write_json(&record, &e);
    refused(RESUME, p, "o", &[RECORD, "result.exit_code"]);
    // the bare result of an earlier version, without its content hash
    write_json(&record, &v["result"]);
    refused(RESUME, p, "o", &[RECORD, "not a point record"]);

    // a record of another study is not kept but run again
    let mut e = v.clone();
    e["result"]["hash"] = json!("0".repeat(64));
    e["sha256"] = json!(sha(&e["result"]));
    write_json(&record, &e);
    let out = ok(RESUME, p);
    assert!(out.contains("6 done (5 kept"), "{out}");
    assert_eq!(std::fs::read(p.join("o/study.csv")).unwrap(), csv);
    assert_eq!(read_json(&record)["result"]["hash"], v["result"]["hash"]);
}

/// A sweep interrupted after a point or two in `p/cut`, and its uninterrupted CSV.
pub fn interrupted_sweep(p: &Path, args: &[&str]) -> String {
    let whole: Vec<&str> = ["--quiet", "--out", "whole"]
        .iter()
        .chain(args)
        .copied()
        .collect();
    ok(&whole, p);
    let reference = std::fs::read_to_string(p.join("whole/sweep.csv")).unwrap();
    let cut: Vec<&str> = ["--quiet", "--out", "cut"]
        .iter()
        .chain(args)
        .copied()
        .collect();
    for _attempt in 0..10 {
        let _ = std::fs::remove_dir_all(p.join("cut"));
        let mut child = bin()
            .args(&cut)
            .current_dir(p)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let state = p.join("cut/sweep.state.jsonl");
        let t0 = std::time::Instant::now();
        while std::fs::read_to_string(&state).map_or(0, |s| s.lines().count()) < 2
            && t0.elapsed().as_secs() < 60
        {
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        let sent = Command::new("kill")
            .args(["-INT", &child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let code = child.wait().unwrap().code();
        if code == Some(130) && state.is_file() {
            return reference;
        }
    }
    panic!("the sweep could not be interrupted midway");
}

/// The sweep of the checkpoint tests: five ω̄ up, a fraction of a second.
pub const SWEEP: &[&str] = &[
    "sweep",
    "--omega-bars",
    "2.0,2.3,2.6,2.9,3.1",
    "--direction",
    "up",
];

#[test]
fn sweep_resume_refuses_a_damaged_checkpoint() {
    let dir = tempdir();
    let p = dir.path();
    let reference = interrupted_sweep(p, SWEEP);
    let state = p.join("cut/sweep.state.jsonl");
    let pristine = std::fs::read_to_string(&state).unwrap();
    let lines: Vec<&str> = pristine.lines().collect();
    let point: Value = serde_json::from_str(lines[1]).unwrap();
    assert!(point["sha256"].is_string());
    let resume: Vec<&str> = ["--quiet", "--out", "cut"]
        .iter()
        .chain(SWEEP)
        .chain(&["--resume"])
        .copied()
        .collect();
    let with_point = |edit: &dyn Fn(&mut Value), rehash: bool| {
        let mut v = point.clone();
        edit(&mut v);
        if rehash {
            v.as_object_mut().unwrap().remove("sha256");
            v["sha256"] = json!(sha(&v));
        }
        let mut text = format!("{}\n{}\n", lines[0], serde_json::to_string(&v).unwrap());
        for l in &lines[2..] {
            text.push_str(l);
            text.push('\n');
        }
        std::fs::write(&state, text).unwrap();
    };
    let file = "sweep.state.jsonl";
    // an edited row
    with_point(&|v| v["row"][2] = json!("9.9"), false);
    refused(&resume, p, "cut", &[file, "line 2", "sha256"]);
    // out of the grid, negative, of the wrong type, huge: the hash recomputed
    with_point(&|v| v["index"] = json!(5), true);
    refused(&resume, p, "cut", &[file, "line 2", "index"]);
    with_point(&|v| v["index"] = json!(-1), true);
    refused(&resume, p, "cut", &[file, "line 2", "index"]);
    with_point(&|v| v["index"] = json!(u64::MAX), true);
    refused(&resume, p, "cut", &[file, "line 2", "index"]);
    with_point(&|v| v["result"] = json!("steady"), true);
    refused(&resume, p, "cut", &[file, "line 2", "result"]);
    with_point(&|v| v["result"]["p2p_m"][1] = json!("zz"), true);
    refused(&resume, p, "cut", &[file, "line 2", "result.p2p_m[1]"]);
    with_point(&|v| v["row"] = json!(["é", "é", "é"]), true);
    refused(&resume, p, "cut", &[file, "line 2", "row"]);
    with_point(&|v| v["direction"] = json!("down"), true);
    refused(&resume, p, "cut", &[file, "line 2", "direction"]);

    // a last line cut short by a kill is left out, and the sweep ends as an uninterrupted one
    let cut_at = pristine.len() - 5;
    std::fs::write(&state, &pristine[..cut_at]).unwrap();
    ok(&resume, p);
    assert_eq!(
        std::fs::read_to_string(p.join("cut/sweep.csv")).unwrap(),
        reference
    );
}

// ---------------------------------------------------------------------------------------------
// Fuzzing: files mutated at random from a fixed seed (the same cases on every run). The
// property: never a panic; exit 0 only with a valid result (the files of the undamaged run),
// otherwise exit 2 with a message naming the file and the folder as it was. A mutation whose
// content hash is recomputed reaches the field checks behind the hash; such a file is
// consistent with its hash, so exit 0 is then only required to leave no panic behind.

/// xorshift64*: a small deterministic generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Every place in `v`: the path of keys and indices to it.
fn places(v: &Value, at: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    out.push(at.clone());
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                at.push(json!(k));
                places(x, at, out);
                at.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(json!(i));
                places(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

fn at_path<'a>(v: &'a mut Value, path: &[Value]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match k {
        Value::String(s) => &mut v[s.as_str()],
        k => &mut v[k.as_u64().unwrap() as usize],
    })
}

/// A hostile replacement for `old`: a huge or negative number, another type, a multibyte
/// string, an index far out of range.
fn hostile(rng: &mut Rng, old: &Value) -> Value {
    match rng.below(7) {
        0 => rng
            .pick(&[
                json!(u64::MAX),
                json!(1_000_000_000_000u64),
                json!(1e308),
                json!(9_007_199_254_740_993u64),
            ])
            .clone(),
        1 => match old.as_f64() {
            Some(x) if x != 0.0 => json!(-x),
            _ => json!(-1),
        },
        2 => rng
            .pick(&[
                json!("x"),
                json!([]),
                json!({}),
                json!(null),
                json!(true),
                json!(0.5),
            ])
            .clone(),
        3 => json!(rng
            .pick(&["é", "a€😀", "\u{0}\u{ffff}", "ééééééééééééé"])
            .repeat(1 + rng.below(30))),
        4 => json!(old
            .as_u64()
            .map_or(1_000_000, |n| n + 1 + rng.below(3) as u64)),
        5 => match old {
            Value::Array(a) if !a.is_empty() => {
                let mut a = a.clone();
                a.truncate(rng.below(a.len()));
                Value::Array(a)
            }
            Value::String(s) => json!(format!("{s}{s}")),
            _ => json!(0),
        },
        _ => json!(old.as_u64().map_or(0, |n| n.saturating_sub(1))),
    }
}

/// One mutation of the JSON text `text`: bytes cut or flipped, or a value replaced (then
/// `rehash` may recompute the content hash). Returns the new text and whether it was rehashed.
fn mutate(rng: &mut Rng, text: &str, rehash: &dyn Fn(&mut Value)) -> (Vec<u8>, bool) {
    match rng.below(2) {
        0 => (mutate_bytes(rng, text), false),
        _ => {
            let mut v: Value = serde_json::from_str(text).unwrap();
            let mut all = Vec::new();
            places(&v, &mut Vec::new(), &mut all);
            let path = rng.pick(&all[1..]).clone();
            let slot = at_path(&mut v, &path);
            *slot = hostile(rng, slot);
            let again = rng.below(2) == 0;
            if again {
                rehash(&mut v);
            }
            (serde_json::to_vec(&v).unwrap(), again)
        }
    }
}

/// The bytes of `text` cut short, or with a few bits flipped.
fn mutate_bytes(rng: &mut Rng, text: &str) -> Vec<u8> {
    let mut bytes = text.as_bytes().to_vec();
    if rng.below(2) == 0 {
        bytes.truncate(rng.below(bytes.len()));
    } else {
        for _ in 0..1 + rng.below(3) {
            let i = rng.below(bytes.len());
            bytes[i] ^= 1 << rng.below(8);
        }
    }
    bytes
}

/// Runs `args` on a damaged `folder` and checks the property; `valid` says whether the result
/// of a run that exited 0 is that of the undamaged files.
fn property(
    args: &[&str],
    p: &Path,
    folder: &str,
    file: &str,
    rehashed: bool,
    valid: &dyn Fn() -> bool,
) -> i32 {
    let before = snapshot(&p.join(folder));
    let out = rotordyn(args, p);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    let code = out.status.code().unwrap_or(-1);
    assert!(!err.contains("panicked") && code != 101, "{args:?}: {err}");
    match code {
        0 => assert!(rehashed || valid(), "{args:?}: exit 0 with another result"),
        2 => {
            assert!(
                err.contains(file),
                "{args:?}: the message does not name {file}: {err}"
            );
            assert!(before == snapshot(&p.join(folder)), "{args:?} wrote: {err}");
        }
        c => panic!("{args:?}: exit {c}: {err}"),
    }
    code
}

#[test]
fn fuzzed_shard_files_are_merged_or_refused_by_name() {
    let dir = tempdir();
    let p = dir.path();
    two_shards(p);
    let reference = std::fs::read(p.join("full/study.csv")).unwrap();
    let names = [SHARD1, "shard-0002-of-0002.json"];
    let mut rng = Rng(0x5eed_0022);
    let mut codes = [0; 3];
    for case in 0..120 {
        let name = *rng.pick(&names);
        let folder = format!("f{case}");
        copy_dir(&p.join("pristine"), &p.join(&folder));
        let file = p.join(&folder).join(name);
        let text = std::fs::read_to_string(&file).unwrap();
        let (bytes, rehashed) = mutate(&mut rng, &text, &rehash_points);
        std::fs::write(&file, bytes).unwrap();
        let merged = p.join(&folder).join("study.csv");
        let valid = || std::fs::read(&merged).ok().as_ref() == Some(&reference);
        let code = property(
            &["merge", &folder, "--quiet"],
            p,
            &folder,
            name,
            rehashed,
            &valid,
        );
        codes[usize::from(code == 2) + usize::from(rehashed && code == 2)] += 1;
        std::fs::remove_dir_all(p.join(&folder)).unwrap();
    }
    // the cases reach both sides of the checks
    assert!(codes[1] > 20 && codes[2] > 10, "{codes:?}");
}

#[test]
fn fuzzed_point_records_are_kept_rerun_or_refused_by_name() {
    let dir = tempdir();
    let p = dir.path();
    let reference = finished_study(p);
    std::fs::rename(p.join("o"), p.join("pristine")).unwrap();
    let rehash = |v: &mut Value| v["sha256"] = json!(sha(&v["result"]));
    let mut rng = Rng(0x0022_5eed);
    let mut refusals = 0;
    for _case in 0..60 {
        let _ = std::fs::remove_dir_all(p.join("o"));
        copy_dir(&p.join("pristine"), &p.join("o"));
        let name = format!("o/points/00000{}/point.json", rng.below(6));
        let file = p.join(&name);
        let text = std::fs::read_to_string(&file).unwrap();
        let (bytes, rehashed) = mutate(&mut rng, &text, &rehash);
        std::fs::write(&file, bytes).unwrap();
        let csv = p.join("o/study.csv");
        let valid = || std::fs::read(&csv).ok().as_ref() == Some(&reference);
        refusals += usize::from(property(RESUME, p, "o", &name, rehashed, &valid) == 2);
    }
    assert!(refusals > 30, "{refusals} refusals");
}

#[test]
fn fuzzed_checkpoints_resume_or_are_refused_by_name() {
    let dir = tempdir();
    let p = dir.path();
    let reference = interrupted_sweep(p, SWEEP);
    std::fs::rename(p.join("cut"), p.join("pristine")).unwrap();
    let resume: Vec<&str> = ["--quiet", "--out", "cut"]
        .iter()
        .chain(SWEEP)
        .chain(&["--resume"])
        .copied()
        .collect();
    let rehash = |v: &mut Value| {
        if let Some(o) = v.as_object_mut() {
            o.remove("sha256");
        }
        let s = sha(v);
        if v.is_object() {
            v["sha256"] = json!(s);
        }
    };
    let mut rng = Rng(0x22_0022);
    let mut refusals = 0;
    for _case in 0..40 {
        let _ = std::fs::remove_dir_all(p.join("cut"));
        copy_dir(&p.join("pristine"), &p.join("cut"));
        let file = p.join("cut/sweep.state.jsonl");
        let text = std::fs::read_to_string(&file).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        // a whole-file cut or flip, or a value of a point's line replaced (the first line
        // rehashed would be the checkpoint of a sweep with other settings, refused as such)
        let k = 1 + rng.below(lines.len() - 1);
        let (bytes, rehashed) = if rng.below(3) == 0 {
            (mutate_bytes(&mut rng, &text), false)
        } else {
            let (line, rehashed) = mutate(&mut rng, lines[k], &rehash);
            let mut out = Vec::new();
            for (i, l) in lines.iter().enumerate() {
                out.extend_from_slice(if i == k { &line } else { l.as_bytes() });
                out.push(b'\n');
            }
            (out, rehashed)
        };
        std::fs::write(&file, bytes).unwrap();
        let csv = p.join("cut/sweep.csv");
        let valid = || std::fs::read_to_string(&csv).ok().as_ref() == Some(&reference);
        let code = property(&resume, p, "cut", "sweep.state.jsonl", rehashed, &valid);
        refusals += usize::from(code == 2);
    }
    assert!(refusals > 15, "{refusals} refusals");
}

#[test]
fn merge_of_one_shard_of_100000_lists_twenty_missing_ones() {
    let dir = tempdir();
    let p = dir.path();
    std::fs::write(p.join("m.toml"), MODES_STUDY).unwrap();
    ok(
        &[
            "study", "m.toml", "--out", "sh", "--shard", "1/100000", "--quiet",
        ],
        p,
    );
    let err = refused(&["merge", "sh"], p, "sh", &["missing shard(s) of 100000"]);
    assert!(
        err.contains("21 (shard-0021-of-100000.json), … (99979 more)"),
        "{err}"
    );
    assert!(err.len() < 2000, "{} bytes of message", err.len());
}

#[test]
fn text_after_a_record_or_a_shard_is_refused() {
    let dir = tempdir();
    let p = dir.path();
    two_shards(p);
    copy_dir(&p.join("pristine"), &p.join("tail"));
    let file = p.join("tail").join(SHARD1);
    let mut text = std::fs::read_to_string(&file).unwrap();
    text.push_str("{\"kind\":1}");
    std::fs::write(&file, text).unwrap();
    refused(&["merge", "tail"], p, "tail", &[SHARD1, "text after it"]);
    std::fs::remove_dir_all(p.join("o")).ok();
    finished_study(p);
    let record = p.join(RECORD);
    let mut text = std::fs::read_to_string(&record).unwrap();
    text.push_str(" x");
    std::fs::write(&record, text).unwrap();
    refused(RESUME, p, "o", &[RECORD, "text after the record"]);
}
