//! verification/atlas/ is what `follower atlas` writes now, apart from its timings. A
//! staleness guard: a failure means "regenerate and commit" (`cargo run --release --
//! atlas`), e.g. after a method joins `MethodKind::ALL` or an error estimate changes.
//!
//! The full atlas takes 46 s on the project's 2-core machine when idle (42 s of CPU;
//! 100-300 s of wall time while five builds share it), too long for every `cargo
//! test`, so the default tests are the cheap
//! equivalent, and the full regeneration is `#[ignore]`d
//! (`cargo test --release --test atlas_page -- --ignored`):
//! - the committed atlas.json, rendered again, gives the committed ATLAS.md and heat
//!   maps byte for byte (the page's timings come from the JSON) and re-serialises to
//!   itself, so page and charts are the data's;
//! - its grid, ladders and methods are today's (a fifth method makes it stale);
//! - the points of two columns (sigma = 20.05, next to the first exceptional point,
//!   and sigma = 1e4, the largest force) at N <= 2048, recomputed now with their
//!   reference column, equal the committed ones bit for bit (all but the seconds).

use follower::methods::MethodKind;
use follower::problem::SIGMA_MAX;
use follower::reference::ReferenceOptions;
use follower::report::atlas::{self as page, RUN_TIME_HEADING};
use follower::study::atlas::{self, Atlas, Point, COUNT, EXTRA};
use std::path::{Path, PathBuf};

fn committed_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/atlas")
}

fn committed() -> Atlas {
    let text = std::fs::read_to_string(committed_dir().join("atlas.json")).unwrap();
    serde_json::from_str(&text).expect("atlas.json parses as an Atlas")
}

/// A fresh, empty folder under the system's temporary directory.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("follower-atlas-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn file_names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The page with the digits of its run-time section (the only timings) masked.
fn mask_page(text: &str) -> String {
    let (head, tail) = text.split_at(text.find(RUN_TIME_HEADING).expect("a run-time section"));
    let tail: String = tail.chars().map(|c| if c.is_ascii_digit() { '#' } else { c }).collect();
    format!("{head}{tail}")
}

/// The JSON with every `seconds` field set to 0.
fn mask_json(text: &str) -> serde_json::Value {
    fn zero(v: &mut serde_json::Value) {
        match v {
            serde_json::Value::Object(map) => {
                for (k, x) in map.iter_mut() {
                    if k == "seconds" {
                        *x = serde_json::Value::from(0.0);
                    } else {
                        zero(x);
                    }
                }
            }
            serde_json::Value::Array(items) => items.iter_mut().for_each(zero),
            _ => {}
        }
    }
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    zero(&mut v);
    v
}

#[test]
fn the_committed_json_renders_to_the_committed_page_and_heat_maps() {
    let atlas = committed();
    let dir = temp_dir("render");
    let files = page::write(&atlas, &dir).unwrap();
    let mut expected = file_names(&committed_dir());
    expected.retain(|f| !f.starts_with('.'));
    let mut written = files.clone();
    written.sort();
    assert_eq!(
        written, expected,
        "verification/atlas holds other files than the atlas writes"
    );
    for f in &files {
        assert!(
            read(&dir.join(f)) == read(&committed_dir().join(f)),
            "verification/atlas/{f} is not what its atlas.json renders to (regenerate and commit)"
        );
    }
    // No timing in a chart: the heat maps compare byte for byte across runs.
    for m in &atlas.methods {
        let svg = read(&dir.join(page::svg_name(&m.method)));
        assert!(!svg.contains(" s<") && !svg.contains("seconds"), "{}", m.method);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_committed_grid_ladders_and_methods_are_todays() {
    let atlas = committed();
    assert_eq!(atlas.sigmas, atlas::sigmas(SIGMA_MAX).unwrap());
    assert_eq!(atlas.count, COUNT);
    let names: Vec<&str> = MethodKind::ALL.iter().map(|k| k.name()).collect();
    let committed: Vec<&str> = atlas.methods.iter().map(|m| m.method.as_str()).collect();
    assert_eq!(committed, names, "the methods changed: regenerate the atlas");
    for (kind, m) in MethodKind::ALL.iter().zip(&atlas.methods) {
        let ladder = atlas::ladder(*kind);
        let expected: Vec<(f64, Option<usize>)> = atlas
            .sigmas
            .iter()
            .flat_map(|&s| ladder.iter().map(move |&n| (s, n)))
            .collect();
        let got: Vec<(f64, Option<usize>)> = m.points.iter().map(|p| (p.sigma, p.n)).collect();
        assert_eq!(got, expected, "{kind}: the points are not the grid times the ladder");
    }
}

fn without_time(p: &Point) -> Point {
    Point {
        seconds: 0.0,
        ..p.clone()
    }
}

#[test]
fn two_columns_recomputed_now_equal_the_committed_points() {
    let atlas = committed();
    let opts = ReferenceOptions::default();
    for sigma in [20.05, SIGMA_MAX] {
        let column = atlas::reference_column(sigma, COUNT + EXTRA, &opts).unwrap();
        let stored = atlas
            .references
            .iter()
            .find(|r| r.sigma == sigma)
            .expect("a committed column");
        assert_eq!(&column, stored, "reference at sigma = {sigma}");
        for (kind, m) in MethodKind::ALL.iter().zip(&atlas.methods) {
            for p in m
                .points
                .iter()
                .filter(|p| p.sigma == sigma && p.n.is_none_or(|n| n <= 2048))
            {
                let fresh = atlas::judge(*kind, p.n, &column).unwrap();
                let at = format!("{kind} at sigma = {sigma}, N = {:?}", p.n);
                assert_eq!(without_time(&fresh.point), without_time(p), "{at}");
                let note = atlas
                    .notes
                    .iter()
                    .find(|n| n.method == m.method && n.sigma == sigma && n.n == p.n);
                assert_eq!(fresh.note.as_ref(), note, "{at}: note");
                let misses: Vec<_> = atlas
                    .misses
                    .iter()
                    .filter(|x| x.method == m.method && x.sigma == sigma && x.n == p.n)
                    .cloned()
                    .collect();
                assert_eq!(fresh.misses, misses, "{at}: misses");
            }
        }
    }
}

/// The whole atlas, regenerated into a temporary folder: every file equals the
/// committed one, the JSON with its `seconds` zeroed, the page with the digits of its
/// run-time section masked, the heat maps byte for byte.
#[test]
#[ignore = "the full atlas: ~45 s of CPU; run with --ignored"]
fn the_full_atlas_regenerates_as_committed() {
    let dir = temp_dir("full");
    let atlas = atlas::run(SIGMA_MAX, |_, _| {}).unwrap();
    let files = page::write(&atlas, &dir).unwrap();
    for f in &files {
        let (fresh, old) = (read(&dir.join(f)), read(&committed_dir().join(f)));
        if f.ends_with(".json") {
            assert!(mask_json(&fresh) == mask_json(&old), "{f} differs beyond its timings");
        } else if f.ends_with(".md") {
            assert!(mask_page(&fresh) == mask_page(&old), "{f} differs beyond its timings");
        } else {
            assert!(fresh == old, "{f} differs");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
