//! The SVG charts of `STUDIES.md`, one function per study.

use super::scheme_name;
use crate::report::chart::{convergence_chart, line_chart, Axes, Chart, ReferenceSlope, Series, SeriesStyle};
use crate::simulate::scene::AmplitudeScaling;
use crate::simulate::studies::{
    amplitude_options, amplitude_options_finer, series, DsStudy, DtStudy, ExplicitStudy, KsStudy, SimulationStudies,
    DT_BASE, KS_NS,
};
use crate::simulate::{Scheme, SimulationOptions};
use crate::study::convergence::ConvergenceStudy;

/// The charts, each `(file name, chart)`.
pub fn charts(s: &SimulationStudies) -> Vec<(&'static str, Chart)> {
    let mut out = vec![("study_dt.svg", dt_chart(&s.dt))];
    out.extend(work_chart(&s.dt).map(|c| ("study_work.svg", c)));
    out.push(("study_ds.svg", ds_chart(&s.ds)));
    out.push(("study_ks.svg", ks_chart(&s.ks)));
    out.push(("study_explicit.svg", explicit_chart(&s.explicit)));
    out.push(("study_amplitude.svg", amplitude_chart(s)));
    out
}

/// `(n, error / value)` of a study's rows with an error.
fn relative_errors(s: &ConvergenceStudy) -> Vec<(f64, f64)> {
    s.rows
        .iter()
        .filter_map(|r| r.error.map(|e| (r.n as f64, e / r.value.abs())))
        .collect()
}

fn dt_chart(dt: &DtStudy) -> Chart {
    let mut dt_series = Vec::new();
    for l in &dt.schemes {
        let name = scheme_name(l.scheme);
        dt_series.push(Series::new(format!("{name} omega"), relative_errors(&l.omega)));
        dt_series.push(Series::new(
            format!("{name} tip amplitude"),
            relative_errors(&l.amplitude),
        ));
    }
    let mut c = convergence_chart(
        format!(
            "Settled beat, N_s = {}: relative error estimates against the time step",
            dt.ns
        ),
        Axes::LogLog,
        dt_series,
        vec![ReferenceSlope::new(1.0, "dt^1"), ReferenceSlope::new(2.0, "dt^2")],
    );
    c.x_label = format!("{DT_BASE:e}/dt");
    c.x_range = Some((0.8, 10.0));
    c.y_label = "|error| / value (Richardson estimate)".into();
    c
}

/// Work against precision: the frequency error (against BDF2's Richardson limit)
/// against the Newton updates spent, a machine-independent measure of work (a step's
/// cost is one factorisation plus the updates' residuals and solves, alike for both
/// schemes). `None` without BDF2's limit.
fn work_chart(dt: &DtStudy) -> Option<Chart> {
    let reference = dt
        .schemes
        .iter()
        .find(|l| l.scheme == Scheme::Bdf2)
        .and_then(|l| l.omega.richardson)?;
    let series: Vec<Series> = dt
        .schemes
        .iter()
        .map(|l| {
            let pts = l
                .runs
                .iter()
                .map(|(_, r)| {
                    (
                        r.newton_iterations as f64,
                        ((r.beat.omega - reference) / reference).abs(),
                    )
                })
                .filter(|p| p.1 > 0.0)
                .collect();
            Series::new(format!("{} omega", scheme_name(l.scheme)), pts)
        })
        .collect();
    let mut c = convergence_chart(
        format!(
            "Settled beat, N_s = {}: frequency error against work (dt ladder)",
            dt.ns
        ),
        Axes::LogLog,
        series,
        vec![ReferenceSlope::new(1.0, "work^-1"), ReferenceSlope::new(2.0, "work^-2")],
    );
    c.x_label = "Newton updates over the run".into();
    c.y_label = "|omega - omega(BDF2, dt -> 0)| / omega".into();
    Some(c)
}

fn ds_chart(d: &DsStudy) -> Chart {
    let against = |v: &[(usize, f64)], limit: f64| -> Vec<(f64, f64)> {
        v.iter()
            .map(|&(n, x)| (n as f64, ((x - limit) / limit).abs()))
            .collect()
    };
    let omega = series(&d.runs, |r| r.beat.omega);
    let amplitude = series(&d.runs, |r| r.beat.amplitude);
    let (wl, al) = (d.omega_fit.limit(), d.amplitude_fit.limit());
    let row_values = |st: &ConvergenceStudy| -> Vec<(usize, f64)> { st.rows.iter().map(|r| (r.n, r.value)).collect() };
    let mut c = convergence_chart(
        "Settled beat, BDF2: distance from the least-squares ds -> 0 limit against N_s",
        Axes::LogLog,
        vec![
            Series::new("omega", against(&omega, wl)),
            Series::new("tip amplitude", against(&amplitude, al)),
            Series::new("omega, ds^2 removed", against(&row_values(&d.omega_ds2_removed), wl)),
            Series::new(
                "tip amplitude, ds^2 removed",
                against(&row_values(&d.amplitude_ds2_removed), al),
            ),
        ],
        vec![ReferenceSlope::new(1.0, "ds^1"), ReferenceSlope::new(2.0, "ds^2")],
    );
    c.x_label = "N_s (ds = 1/N_s)".into();
    c.y_label = "|v - v_fit(ds = 0)| / v_fit(ds = 0)".into();
    c
}

fn ks_chart(k: &KsStudy) -> Chart {
    let mut c = convergence_chart(
        format!("Settled beat, N_s = {KS_NS}: stretching against the penalty k_s"),
        Axes::LogLog,
        vec![
            Series::new(
                "max |l/ds - 1| over the beat",
                k.rungs.iter().map(|r| (r.ks, r.run.max_strain)).collect(),
            ),
            Series::new(
                "static sigma/(k_s + sigma)",
                k.rungs.iter().map(|r| (r.ks, r.static_strain)).collect(),
            )
            .with_style(SeriesStyle::Line),
        ],
        vec![ReferenceSlope::new(1.0, "1/k_s")],
    );
    c.x_label = "k_s".into();
    c.y_label = "strain".into();
    c
}

fn explicit_chart(x: &ExplicitStudy) -> Chart {
    let dense: Vec<f64> = (0..=40)
        .map(|k| 12.0 * (320.0f64 / 12.0).powf(k as f64 / 40.0))
        .collect();
    let bending = |n: f64| n.powi(-4) / 8.0;
    let penalty = |n: f64| x.r / (2.0 * x.ks * n * n);
    let mut c = line_chart(
        format!("Forward Euler: largest stable dt (k_s = {:e}, R = {})", x.ks, x.r),
        "N_s (ds = 1/N_s)",
        "largest stable dt",
        Axes::LogLog,
        vec![
            Series::new("bending ds^4/8", dense.iter().map(|&n| (n, bending(n))).collect())
                .with_style(SeriesStyle::Line),
            Series::new(
                "penalty R ds^2/(2 k_s)",
                dense.iter().map(|&n| (n, penalty(n))).collect(),
            )
            .with_style(SeriesStyle::Line),
            Series::new(
                "predicted min of the two",
                dense.iter().map(|&n| (n, bending(n).min(penalty(n)))).collect(),
            )
            .with_style(SeriesStyle::Line),
            Series::new(
                "measured (bisection)",
                x.limits.iter().map(|l| (l.ns as f64, l.measured)).collect(),
            )
            .with_style(SeriesStyle::Markers),
        ],
    );
    c.vlines = vec![(x.crossover_ns, format!("crossover N_s = {:.1}", x.crossover_ns))];
    c
}

fn amplitude_chart(s: &SimulationStudies) -> Chart {
    let a = &s.amplitude;
    let label = |o: SimulationOptions, x: &AmplitudeScaling| {
        format!("N_s = {}, dt = {:e}: exponent {:.4}", o.ns, o.dt, x.exponent)
    };
    let mut c = convergence_chart(
        "Settled tip amplitude near onset (viscous, BDF2)",
        Axes::LogLog,
        vec![
            Series::new(
                label(amplitude_options(), &a.claims),
                a.claims.runs.iter().map(|r| (r.0, r.1)).collect(),
            ),
            Series::new(
                label(amplitude_options_finer(), &a.finer),
                a.finer.runs.iter().map(|r| (r.0, r.1)).collect(),
            ),
        ],
        vec![ReferenceSlope::new(-0.5, "(sigma/sigma_c - 1)^(1/2)")],
    );
    c.x_label = "sigma/sigma_c - 1".into();
    c.y_label = "tip amplitude".into();
    // The data span less than a decade: tight fixed ranges instead of whole decades.
    c.x_range = Some((0.007, 0.12));
    c.y_range = Some((0.05, 1.0));
    c
}
