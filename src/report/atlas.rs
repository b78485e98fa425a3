//! The failure atlas as a person reads it: verification/atlas/ATLAS.md (every sentence
//! and number derived from the [`Atlas`]), one SVG heat map per method on one colour
//! scale, and atlas.json. Timings appear only in the JSON's `seconds` fields and in
//! the page's last section ("Run time"), so everything else regenerates byte for byte.

use crate::problem::{fmt_number, write_file, Result};
use crate::report::chart::{heat_map, ColorMap, HeatMap, RGBColor, Series, SeriesStyle, BLACK};
use crate::study::atlas::{Atlas, MethodAtlas, Miss, Note, Outcome, Point};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

/// The colour scale of every heat map: log10 of the relative error, from the rounding
/// level of double precision to order one (white at 1e-8, the page's "works" line).
pub const LOG10_RANGE: (f64, f64) = (-16.0, 0.0);

/// The heading of the page's only section with timings.
pub const RUN_TIME_HEADING: &str = "## Run time";

/// File name of a method's heat map.
pub fn svg_name(method: &str) -> String {
    format!("{method}.svg")
}

/// Writes atlas.json, ATLAS.md and one heat map per method into `dir`; returns the
/// file names written.
pub fn write(atlas: &Atlas, dir: &Path) -> Result<Vec<String>> {
    let mut files = Vec::new();
    let json = serde_json::to_string_pretty(atlas).map_err(|e| crate::Error::data("atlas JSON", e))?;
    write_file(dir.join("atlas.json"), json + "\n")?;
    files.push("atlas.json".to_string());
    for m in &atlas.methods {
        let name = svg_name(&m.method);
        write_file(dir.join(&name), chart_svg(atlas, m)?)?;
        files.push(name);
    }
    write_file(dir.join("ATLAS.md"), page(atlas))?;
    files.push("ATLAS.md".to_string());
    Ok(files)
}

/// The resolutions of a method's points, in ladder order (`None` for shooting).
fn resolutions(m: &MethodAtlas) -> Vec<Option<usize>> {
    let mut ns: Vec<Option<usize>> = Vec::new();
    for p in &m.points {
        if !ns.contains(&p.n) {
            ns.push(p.n);
        }
    }
    ns.sort();
    ns
}

fn n_label(n: Option<usize>) -> String {
    n.map_or("-".to_string(), |n| n.to_string())
}

fn sigma_label(s: f64) -> String {
    fmt_number(s)
}

/// The heat map of one method as SVG: sigma across (one column per grid point), N up,
/// log10 of the error in colour, markers for the points that are not a trustworthy answer.
pub fn chart_svg(atlas: &Atlas, m: &MethodAtlas) -> Result<String> {
    let ns = resolutions(m);
    let col = |s: f64| atlas.sigmas.iter().position(|&x| x == s).unwrap_or(0);
    let row = |n: Option<usize>| ns.iter().position(|&x| x == n).unwrap_or(0);
    let mut values = vec![vec![f64::NAN; atlas.sigmas.len()]; ns.len()];
    let mut marks: Vec<Vec<(f64, f64)>> = vec![Vec::new(); MARKS.len()];
    for p in &m.points {
        let (i, j) = (col(p.sigma), row(p.n));
        if let Some(e) = p.error {
            values[j][i] = e.max(1e-300).log10();
        }
        let centre = (i as f64 + 0.5, j as f64 + 0.5);
        for (k, mark) in MARKS.iter().enumerate() {
            if (mark.test)(p) {
                marks[k].push(centre);
            }
        }
    }
    let heat = HeatMap {
        x_range: (0.0, atlas.sigmas.len() as f64),
        y_range: (0.0, ns.len() as f64),
        values,
        value_label: "log10 error".into(),
        value_range: LOG10_RANGE,
        colors: ColorMap::Diverging,
    };
    let title = format!(
        "{}: relative error of the {} leading eigenvalues (grey: no answer)",
        m.method, atlas.count
    );
    let single = ns == [None];
    let y_label = if single { "no resolution" } else { "N" };
    let mut chart = heat_map(title, "sigma", y_label, heat);
    chart.size = (1000, 620);
    chart.x_categories = atlas.sigmas.iter().map(|&s| sigma_label(s)).collect();
    chart.y_categories = ns.iter().map(|&n| n_label(n)).collect();
    chart.series = MARKS
        .iter()
        .zip(marks)
        .map(|(mark, points)| {
            Series::new(mark.label, points)
                .with_style(SeriesStyle::Markers)
                .with_color(mark.color)
        })
        .collect();
    chart.to_svg()
}

/// A kind of marked point: its legend label, colour and membership (the marker shape
/// is the chart's by series index: circle, square, triangle, diamond).
struct Mark {
    label: &'static str,
    color: RGBColor,
    test: fn(&Point) -> bool,
}

const MARKS: [Mark; 4] = [
    Mark {
        label: "refused",
        color: BLACK,
        test: |p| p.outcome == Outcome::Refused,
    },
    Mark {
        label: "failed",
        color: RGBColor(0xff, 0x7f, 0x0e),
        test: |p| p.outcome == Outcome::Failed,
    },
    Mark {
        label: "spurious",
        color: BLACK,
        test: |p| p.outcome == Outcome::Spurious,
    },
    Mark {
        label: "ok, estimate < error",
        color: RGBColor(0x2c, 0xa0, 0x2c),
        test: |p| p.outcome == Outcome::Ok && uncovered(p),
    },
];

/// The worst estimate is below the worst error (or missing where there is an error).
fn uncovered(p: &Point) -> bool {
    match (p.error, p.estimate) {
        (Some(e), Some(s)) => s < e,
        (Some(_), None) => true,
        _ => false,
    }
}

fn sci(x: f64) -> String {
    format!("{x:.1e}")
}

fn opt_sci(x: Option<f64>) -> String {
    x.map_or("-".into(), sci)
}

/// Ladder positions `idx` (sorted) of `ns` as ranges of consecutive rungs: `8-16, 64`.
/// A method without resolution (`[None]`) reads `yes` where it has the point.
fn rung_ranges(ns: &[Option<usize>], idx: &[usize]) -> String {
    if ns == [None] {
        return if idx.is_empty() { "-".into() } else { "yes".into() };
    }
    let mut parts = Vec::new();
    let mut k = 0;
    while k < idx.len() {
        let mut e = k;
        while e + 1 < idx.len() && idx[e + 1] == idx[e] + 1 {
            e += 1;
        }
        parts.push(if e == k {
            n_label(ns[idx[k]])
        } else {
            format!("{}-{}", n_label(ns[idx[k]]), n_label(ns[idx[e]]))
        });
        k = e + 1;
    }
    if parts.is_empty() {
        "-".into()
    } else {
        parts.join(", ")
    }
}

/// The page: definitions, a summary, one section per method, the estimate's coverage,
/// the reference, and the run time last.
pub fn page(atlas: &Atlas) -> String {
    let mut s = String::new();
    intro(&mut s, atlas);
    summary(&mut s, atlas);
    for m in &atlas.methods {
        method_section(&mut s, atlas, m);
    }
    coverage_section(&mut s, atlas);
    reference_section(&mut s, atlas);
    run_time_section(&mut s, atlas);
    s
}

fn intro(s: &mut String, atlas: &Atlas) {
    let sigmas: Vec<String> = atlas.sigmas.iter().map(|&x| sigma_label(x)).collect();
    let _ = writeln!(
        s,
        "# Failure atlas\n\n\
         Generated by `follower atlas` (`follower::study::atlas`, `follower::report::atlas`); \
         every number below is read from the computed atlas ([atlas.json](atlas.json)).\n\n\
         Every method is asked, at each follower force sigma of the grid and each resolution N of \
         its ladder, for its {count} leading eigenvalues with their error estimates \
         (`follower::accuracy::assess`). Each listed eigenvalue eta_k is matched to the nearest \
         reference eigenvalue eta*_k (nearest pairs first, each reference eigenvalue at most once), \
         and per point\n\n\
         - **error** = max_k |eta_k - eta*_k| / max(|eta*_k|, 1), the true relative error of the \
         worst of the {count};\n\
         - **estimate** = max_k e_k / max(|eta_k|, 1), with e_k the method's own absolute error \
         estimate (missing if any e_k is);\n\
         - **outcome**: `ok` (an answer), `refused` (bad input at this point: a resolution outside \
         the method's range, or more eigenvalues asked than it resolves), `failed` (the solve did \
         not converge, linear algebra, overflow) or `spurious` (an answer with an eigenvalue \
         farther than {spur} of its modulus from its reference eigenvalue, or a leading mode missing \
         from the list).\n\n\
         The reference at each sigma: shooting's {refs} leading eigenvalues polished by Newton at \
         {bits} bits (`follower::reference::eigenvalue`, at higher precision where 256 bits do not \
         converge), computed once per sigma. A method **works** at a point when the outcome is `ok` \
         and the error is below {works}. Each ladder runs from the method's smallest accepted N \
         upward (`follower::study::atlas::ladder` gives each and why it ends where it does); the \
         heat maps share one colour scale, log10 of the error, white at {works}.\n\n\
         Grid: sigma = {}.\n",
        sigmas.join(", "),
        count = atlas.count,
        spur = fmt_number(atlas.spurious_threshold),
        refs = atlas.references.first().map_or(0, |r| r.eigenvalues.len()),
        bits = atlas.reference_precision_bits,
        works = sci(atlas.works_below),
    );
}

fn count_of(m: &MethodAtlas, o: Outcome) -> usize {
    m.points.iter().filter(|p| p.outcome == o).count()
}

fn works(atlas: &Atlas, p: &Point) -> bool {
    p.outcome == Outcome::Ok && p.error.is_some_and(|e| e < atlas.works_below)
}

fn summary(s: &mut String, atlas: &Atlas) {
    let _ = writeln!(
        s,
        "## Summary\n\n\
         | method | N | points | ok | refused | failed | spurious | works | estimate < error |\n\
         |---|---|---:|---:|---:|---:|---:|---:|---:|"
    );
    for m in &atlas.methods {
        let ns = resolutions(m);
        let ladder = rung_ranges(&ns, &(0..ns.len()).collect::<Vec<_>>());
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            m.method,
            if ns.len() > 2 {
                format!("{} ({} rungs)", ladder.replace('-', " to "), ns.len())
            } else {
                ladder
            },
            m.points.len(),
            count_of(m, Outcome::Ok),
            count_of(m, Outcome::Refused),
            count_of(m, Outcome::Failed),
            count_of(m, Outcome::Spurious),
            m.points.iter().filter(|p| works(atlas, p)).count(),
            m.points.iter().filter(|p| uncovered(p)).count(),
        );
    }
    let _ = writeln!(s);
}

/// One row of a method's table: what happened at one sigma over its ladder.
struct Column {
    sigma: f64,
    /// Ladder positions where the method works, answers `ok`, refuses, fails, is spurious.
    works: Vec<usize>,
    refused: Vec<usize>,
    failed: Vec<usize>,
    spurious: Vec<usize>,
    /// Best error of an `ok` answer and its ladder position.
    best: Option<(f64, usize)>,
}

fn columns(atlas: &Atlas, m: &MethodAtlas) -> Vec<Column> {
    let ns = resolutions(m);
    atlas
        .sigmas
        .iter()
        .map(|&sigma| {
            let mut c = Column {
                sigma,
                works: Vec::new(),
                refused: Vec::new(),
                failed: Vec::new(),
                spurious: Vec::new(),
                best: None,
            };
            for p in m.points.iter().filter(|p| p.sigma == sigma) {
                let j = ns.iter().position(|&n| n == p.n).unwrap_or(0);
                match p.outcome {
                    Outcome::Refused => c.refused.push(j),
                    Outcome::Failed => c.failed.push(j),
                    Outcome::Spurious => c.spurious.push(j),
                    Outcome::Ok => {
                        if works(atlas, p) {
                            c.works.push(j);
                        }
                        let e = p.error.unwrap_or(f64::INFINITY);
                        if c.best.is_none_or(|(b, _)| e < b) {
                            c.best = Some((e, j));
                        }
                    }
                }
            }
            c
        })
        .collect()
}

fn method_section(s: &mut String, atlas: &Atlas, m: &MethodAtlas) {
    let ns = resolutions(m);
    let cols = columns(atlas, m);
    let _ = writeln!(s, "## {}\n\n![{}]({})\n", m.method, m.method, svg_name(&m.method));
    let _ = writeln!(s, "{}\n", headline(atlas, m, &ns, &cols));
    let _ = writeln!(
        s,
        "| sigma | works at N | best error (at N) | refused at N | failed at N | spurious at N |\n\
         |---:|---|---|---|---|---|"
    );
    for c in &cols {
        let best = c
            .best
            .map_or("-".into(), |(e, j)| format!("{} ({})", sci(e), n_label(ns[j])));
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            sigma_label(c.sigma),
            rung_ranges(&ns, &c.works),
            best,
            rung_ranges(&ns, &c.refused),
            rung_ranges(&ns, &c.failed),
            rung_ranges(&ns, &c.spurious)
        );
    }
    let _ = writeln!(s);
    reasons(s, atlas, m);
}

/// The measured range in one paragraph: where it works, from which N, how well, where not.
fn headline(atlas: &Atlas, m: &MethodAtlas, ns: &[Option<usize>], cols: &[Column]) -> String {
    let works_at: Vec<&Column> = cols.iter().filter(|c| !c.works.is_empty()).collect();
    let below = sci(atlas.works_below);
    let mut text = format!("**{}** works (ok, error below {below}) ", m.method);
    if works_at.is_empty() {
        text.push_str("nowhere on the grid.");
        let best = cols
            .iter()
            .filter_map(|c| c.best.map(|(e, j)| (e, j, c.sigma)))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        if let Some((e, j, sigma)) = best {
            let _ = write!(
                text,
                " Its best error is {} (sigma = {}, N = {}).",
                sci(e),
                sigma_label(sigma),
                n_label(ns[j])
            );
        }
    } else {
        let bests: Vec<f64> = works_at.iter().filter_map(|c| c.best).map(|b| b.0).collect();
        let _ = write!(
            text,
            "at {} of {} sigma, up to sigma = {}; its best error there is {} to {} depending on sigma.",
            works_at.len(),
            cols.len(),
            sigma_label(works_at[works_at.len() - 1].sigma),
            sci(bests.iter().copied().fold(f64::INFINITY, f64::min)),
            sci(bests.iter().copied().fold(0.0, f64::max)),
        );
        if ns != [None] {
            text.push(' ');
            text.push_str(&common_resolutions(ns, &works_at));
        }
        let nowhere: Vec<String> = cols
            .iter()
            .filter(|c| c.works.is_empty())
            .map(|c| sigma_label(c.sigma))
            .collect();
        if !nowhere.is_empty() {
            let _ = write!(text, " It works at no N at sigma = {}.", nowhere.join(", "));
        }
    }
    let counts: Vec<String> = [Outcome::Refused, Outcome::Failed, Outcome::Spurious]
        .iter()
        .map(|&o| (o, count_of(m, o)))
        .filter(|&(_, k)| k > 0)
        .map(|(o, k)| format!("{} {k}", o.name()))
        .collect();
    if !counts.is_empty() {
        let _ = write!(
            text,
            " Of its {} points: {} (why: below).",
            m.points.len(),
            counts.join(", ")
        );
    }
    text
}

/// The resolutions that work at every sigma in `works_at`, or the spread of the
/// smallest working N when no single one does.
fn common_resolutions(ns: &[Option<usize>], works_at: &[&Column]) -> String {
    let common: Vec<usize> = (0..ns.len())
        .filter(|j| works_at.iter().all(|c| c.works.contains(j)))
        .collect();
    if !common.is_empty() {
        return format!("N = {} works at every one of these sigma.", rung_ranges(ns, &common));
    }
    let first = |c: &&&Column| c.works[0];
    let lo = works_at.iter().min_by_key(first).expect("non-empty");
    let hi = works_at.iter().max_by_key(first).expect("non-empty");
    format!(
        "No single N works at all of them: the smallest working N ranges from {} (sigma = {}) to {} \
         (sigma = {}).",
        n_label(ns[lo.works[0]]),
        sigma_label(lo.sigma),
        n_label(ns[hi.works[0]]),
        sigma_label(hi.sigma)
    )
}

/// Why the points that are not `ok` are what they are: one example message per kind.
fn reasons(s: &mut String, atlas: &Atlas, m: &MethodAtlas) {
    let mut kinds: BTreeMap<&str, Vec<&Note>> = BTreeMap::new();
    for n in atlas.notes.iter().filter(|n| n.method == m.method) {
        kinds.entry(n.kind.as_str()).or_default().push(n);
    }
    if kinds.is_empty() {
        let _ = writeln!(s, "Every point answered without a spurious eigenvalue.\n");
        return;
    }
    let _ = writeln!(
        s,
        "| why | points | sigma range | first example | last example |\n|---|---:|---|---|---|"
    );
    for (kind, notes) in kinds {
        let lo = notes.iter().map(|n| n.sigma).fold(f64::INFINITY, f64::min);
        let hi = notes.iter().map(|n| n.sigma).fold(f64::NEG_INFINITY, f64::max);
        let example = |e: &Note| {
            format!(
                "sigma = {}, N = {}: {}",
                sigma_label(e.sigma),
                n_label(e.n),
                e.message.replace('|', "/")
            )
        };
        let last = if notes.len() > 1 {
            example(notes[notes.len() - 1])
        } else {
            "-".into()
        };
        let _ = writeln!(
            s,
            "| {kind} | {} | {} to {} | {} | {last} |",
            notes.len(),
            sigma_label(lo),
            sigma_label(hi),
            example(notes[0])
        );
    }
    let _ = writeln!(s);
}

fn coverage_section(s: &mut String, atlas: &Atlas) {
    let _ = writeln!(s, "## The estimate against the true error\n");
    let points: Vec<(&str, &Point)> = atlas
        .methods
        .iter()
        .flat_map(|m| m.points.iter().map(move |p| (m.method.as_str(), p)))
        .filter(|(_, p)| uncovered(p))
        .collect();
    let answered = atlas
        .methods
        .iter()
        .flat_map(|m| &m.points)
        .filter(|p| p.error.is_some())
        .count();
    let _ = writeln!(
        s,
        "Of the {answered} answered points (ok or spurious), the worst estimate is below the worst \
         error (or missing) at {}{}",
        points.len(),
        if points.is_empty() { ".\n" } else { ":\n" }
    );
    if !points.is_empty() {
        let _ = writeln!(
            s,
            "| method | sigma | N | outcome | error | estimate | error / estimate |\n|---|---:|---:|---|---:|---:|---:|"
        );
        for (method, p) in &points {
            let ratio = match (p.error, p.estimate) {
                (Some(e), Some(est)) if est > 0.0 => format!("{:.1}", e / est),
                _ => "-".into(),
            };
            let _ = writeln!(
                s,
                "| {method} | {} | {} | {} | {} | {} | {ratio} |",
                sigma_label(p.sigma),
                n_label(p.n),
                p.outcome.name(),
                opt_sci(p.error),
                opt_sci(p.estimate)
            );
        }
        let _ = writeln!(s);
    }
    eigenvalue_misses(s, atlas);
}

/// The stricter test, eigenvalue by eigenvalue (absolute estimate against absolute error).
fn eigenvalue_misses(s: &mut String, atlas: &Atlas) {
    let total: usize = atlas
        .methods
        .iter()
        .flat_map(|m| &m.points)
        .filter(|p| p.error.is_some())
        .count()
        * atlas.count;
    let _ = writeln!(
        s,
        "Eigenvalue by eigenvalue (each e_k against |eta_k - eta*_k|, about {total} eigenvalues), the \
         estimate is below the error (or missing) for {}{}",
        atlas.misses.len(),
        if atlas.misses.is_empty() { ".\n" } else { ":\n" }
    );
    if atlas.misses.is_empty() {
        return;
    }
    let broken: Vec<&Miss> = atlas.misses.iter().filter(|m| m.resolved).collect();
    let _ = writeln!(
        s,
        "Of these, {} were reported resolved by the method (estimate below 1e-3 relative and \
         separating the eigenvalue from its neighbours); the others were marked NOT RESOLVED, \
         where the estimate is only a lower bound.{}\n",
        broken.len(),
        if broken.is_empty() {
            String::new()
        } else {
            format!(
                " The resolved ones: {}.",
                broken
                    .iter()
                    .map(|m| format!(
                        "{} sigma = {} N = {} k = {} ({} / {})",
                        m.method,
                        sigma_label(m.sigma),
                        n_label(m.n),
                        m.index + 1,
                        sci(m.error),
                        opt_sci(m.estimate)
                    ))
                    .collect::<Vec<_>>()
                    .join("; ")
            )
        }
    );
    let mut by_point: BTreeMap<(usize, usize, Option<usize>), Vec<&Miss>> = BTreeMap::new();
    let method_index = |name: &str| atlas.methods.iter().position(|m| m.method == name).unwrap_or(0);
    let sigma_index = |x: f64| atlas.sigmas.iter().position(|&y| y == x).unwrap_or(0);
    for miss in &atlas.misses {
        let key = (method_index(&miss.method), sigma_index(miss.sigma), miss.n);
        by_point.entry(key).or_default().push(miss);
    }
    let _ = writeln!(
        s,
        "| method | sigma | N | eigenvalues (k: error / estimate) |\n|---|---:|---:|---|"
    );
    for ((mi, si, n), misses) in by_point {
        let list: Vec<String> = misses
            .iter()
            .map(|m| format!("{}: {} / {}", m.index + 1, sci(m.error), opt_sci(m.estimate)))
            .collect();
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            atlas.methods[mi].method,
            sigma_label(atlas.sigmas[si]),
            n_label(n),
            list.join("; ")
        );
    }
    let _ = writeln!(s);
}

fn reference_section(s: &mut String, atlas: &Atlas) {
    let worst = atlas.references.iter().map(|r| r.worst_estimate).fold(0.0, f64::max);
    let _ = writeln!(
        s,
        "## Reference\n\n\
         {} eigenvalues per sigma at {} bits; the largest relative error estimate of any of them \
         (difference to the re-solve at higher precision, or the last Newton step) is {}, far below \
         every error above.\n",
        atlas.references.first().map_or(0, |r| r.eigenvalues.len()),
        atlas.reference_precision_bits,
        sci(worst)
    );
}

fn seconds(x: f64) -> String {
    format!("{x:.2} s")
}

/// The only part of the page that changes from run to run.
fn run_time_section(s: &mut String, atlas: &Atlas) {
    let _ = writeln!(
        s,
        "{RUN_TIME_HEADING}\n\n\
         The whole atlas, references included: {} on this machine. Per method (each point's time \
         is its spectrum with the error estimates):\n\n\
         | method | total | slowest point |\n|---|---:|---:|",
        seconds(atlas.seconds)
    );
    for m in &atlas.methods {
        let total: f64 = m.points.iter().map(|p| p.seconds).sum();
        let slowest = m.points.iter().map(|p| p.seconds).fold(0.0, f64::max);
        let _ = writeln!(s, "| {} | {} | {} |", m.method, seconds(total), seconds(slowest));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rungs_group_into_consecutive_ranges() {
        let ns: Vec<Option<usize>> = [8, 12, 16, 24, 32].into_iter().map(Some).collect();
        assert_eq!(rung_ranges(&ns, &[0, 1, 2, 4]), "8-16, 32");
        assert_eq!(rung_ranges(&ns, &[]), "-");
        assert_eq!(rung_ranges(&[None], &[0]), "yes");
        assert_eq!(rung_ranges(&[None], &[]), "-");
    }

    #[test]
    fn categorical_axes_label_every_cell() {
        use crate::report::chart::heat_map;
        let heat = HeatMap {
            x_range: (0.0, 3.0),
            y_range: (0.0, 2.0),
            values: vec![vec![-12.0, -3.0, f64::NAN], vec![-8.0, -1.0, -15.0]],
            value_label: "log10 error".into(),
            value_range: LOG10_RANGE,
            colors: ColorMap::Diverging,
        };
        let mut chart = heat_map("cats", "sigma", "N", heat);
        chart.x_categories = vec!["0".into(), "20.05".into(), "10000".into()];
        chart.y_categories = vec!["8".into(), "1000".into()];
        let svg = chart.to_svg().unwrap();
        for label in [">0<", ">20.05<", ">10000<", ">8<", ">1000<"] {
            assert!(svg.contains(label), "{label}");
        }
        // No numeric ticks of a linear axis over [0, 3].
        assert!(!svg.contains(">0.5<") && !svg.contains(">2.5<"));
    }
}
