//! The committed simulation scenes (verification/simulation/*.json, read by
//! `follower check`) are what this code computes: one run of each is repeated at the
//! committed resolution. This is a staleness guard, not a verification: the
//! verification of the simulation is in tests/simulation.rs and
//! tests/simulation_convergence.rs, and of the claims in src/claims/simulation.rs.

use follower::claims::{SHAPES_JSON, VCC_JSON};
use follower::simulate::scene::run;
use follower::simulate::{Scheme, SimulationOptions};
use follower::viscoelastic::{Fluid, ViscousCritical};
use serde_json::Value;

fn options(scene: &Value) -> SimulationOptions {
    let o = &scene["options"];
    let scheme = match o["scheme"].as_str().unwrap() {
        "bdf2" => Scheme::Bdf2,
        "be" => Scheme::BackwardEuler,
        other => panic!("unknown scheme '{other}' in the committed scene"),
    };
    SimulationOptions::default()
        .with_ns(o["ns"].as_u64().unwrap() as usize)
        .with_dt(o["dt"].as_f64().unwrap())
        .with_ks(o["ks"].as_f64().unwrap())
        .with_scheme(scheme)
}

fn same(committed: &Value, key: &str, now: Option<f64>) {
    let c = committed[key].as_f64().unwrap();
    let n = now.unwrap();
    assert!((c - n).abs() <= 1e-8 * c.abs(), "{key}: committed {c}, recomputed {n}");
}

#[test]
fn committed_shapes_scene_is_current() {
    let scene: Value = serde_json::from_str(SHAPES_JSON).unwrap();
    let c = ViscousCritical::from_references().unwrap();
    // the lambda omega0 = 3.5 run of the sweep (cheap: far from onset)
    let point = scene["sweep"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["x"] == 3.5)
        .unwrap();
    let committed = &point["simulation"];
    let fluid = Fluid::new(0.5, 3.5 / c.omega0).unwrap();
    let periods = scene["periods"].as_u64().unwrap() as usize;
    let now = run(1.3 * c.sigma0, fluid, options(&scene), false, periods)
        .unwrap()
        .summary;
    for (key, v) in [
        ("frequency", now.frequency),
        ("tip_amplitude", now.tip_amplitude),
        ("max_curvature", now.max_curvature),
    ] {
        same(committed, key, v);
    }
}

#[test]
fn committed_vcc_scene_is_current() {
    let scene: Value = serde_json::from_str(VCC_JSON).unwrap();
    let c = ViscousCritical::from_references().unwrap();
    let point = scene["points"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["run"]["x"] == 20.0)
        .unwrap();
    let run_v = &point["run"];
    let fluid = Fluid::new(run_v["beta"].as_f64().unwrap(), run_v["lam"].as_f64().unwrap()).unwrap();
    let periods = scene["periods"].as_u64().unwrap() as usize;
    let now = run(1.5 * c.sigma0, fluid, options(&scene), false, periods)
        .unwrap()
        .summary;
    same(&run_v["simulation"], "frequency", now.frequency);
}

/// The pages and charts `follower sweep-sim` writes beside the JSON (fig_shapes.md,
/// fig_vcc.md and their SVGs) are what the report code writes now from the committed
/// JSON, byte for byte (and the JSON itself round-trips). A staleness guard on the
/// report code, at no simulation cost: regenerate with `follower sweep-sim shapes` and
/// `follower sweep-sim vcc`.
#[test]
fn committed_sweep_pages_are_what_the_report_writes_from_the_committed_json() {
    use follower::report::beat::{write_shapes_scene, write_vcc_scene};
    use follower::simulate::sweeps::{ShapesScene, VccScene};
    let dir = std::env::temp_dir().join(format!("follower-sweep-pages-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let shapes: ShapesScene = serde_json::from_str(SHAPES_JSON).unwrap();
    let vcc: VccScene = serde_json::from_str(VCC_JSON).unwrap();
    let mut files = write_shapes_scene(&shapes, &dir).unwrap();
    files.extend(write_vcc_scene(&vcc, &dir).unwrap());
    assert!(files.len() > 4, "{files:?}");
    let committed = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("verification/simulation");
    for f in &files {
        let now = std::fs::read_to_string(dir.join(f)).unwrap();
        let then = std::fs::read_to_string(committed.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(
            now == then,
            "verification/simulation/{f} is stale: regenerate with follower sweep-sim"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
