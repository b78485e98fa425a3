//! The Python module `follower` (this crate, `follower-python`; `pip install .` at the
//! repository's root builds it with maturin from pyproject.toml). Each function calls the library function its CLI
//! subcommand calls and returns the same numbers as `follower SUBCOMMAND --json`:
//! `to_json()` on a result is that JSON text (without the final newline), `to_dict()`
//! its parsed form; the attributes give the same values as NumPy arrays where the
//! values are a list of numbers. Errors are raised with the CLI's message: `ValueError`
//! for bad input (the CLI's exit 2), `follower.NotConverged` for a computation that did
//! not succeed (exit 1). The interpreter lock is released while a computation runs.

use follower::accuracy::{self, Assessed};
use follower::budget::{Silent, TimeLimit};
use follower::claims::{self, CheckReport};
use follower::critical::{find_critical_for, CriticalPoints, ScanOptions};
use follower::methods::MethodKind;
use follower::problem::{fmt_number, Base, Error, Load, Problem};
use follower::viscoelastic::{BifurcationCurve, ViscousBranch};
use numpy::{Complex64, PyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyComplex, PyDict, PyList};
use serde::Serialize;

pyo3::create_exception!(
    follower,
    NotConverged,
    PyRuntimeError,
    "A computation that did not succeed (the CLI's exit status 1): a solver that did not converge, a \
     tolerance not met, an event that could not be polished. Where a result was computed all the same it \
     is the exception's `result` attribute (else None)."
);

/// The library's error as the Python exception of its exit code, with the CLI's message.
fn raise(e: Error) -> PyErr {
    if e.exit_code() == 2 {
        PyValueError::new_err(e.to_string())
    } else {
        // `result` is None where nothing was computed, as the class promises (it was
        // missing: an AttributeError).
        Python::attach(|py| with_result(py, e.to_string(), Ok(py.None())))
    }
}

/// `NotConverged(message)` carrying the result that missed (`err.result`).
fn not_converged<T: pyo3::PyClass + Into<pyo3::PyClassInitializer<T>>>(
    py: Python<'_>,
    message: String,
    result: T,
) -> PyErr {
    with_result(py, message, Py::new(py, result).map(Py::into_any))
}

/// `NotConverged(message)` with `result` set (or the error of making it).
fn with_result(py: Python<'_>, message: String, result: PyResult<Py<PyAny>>) -> PyErr {
    let err = NotConverged::new_err(message);
    match result.and_then(|r| err.value(py).setattr("result", r)) {
        Ok(()) => err,
        Err(e) => e,
    }
}

fn method_kind(method: &str) -> Result<MethodKind, Error> {
    method.parse().map_err(|reason| Error::InvalidText {
        name: "method",
        value: method.into(),
        reason,
    })
}

fn problem_of(base: &str, load: &str) -> Result<Problem, Error> {
    let base = <Base as clap::ValueEnum>::from_str(base, false).map_err(|_| Error::InvalidText {
        name: "base",
        value: base.into(),
        reason: "expected clamped or pinned".into(),
    })?;
    let load = <Load as clap::ValueEnum>::from_str(load, false).map_err(|_| Error::InvalidText {
        name: "load",
        value: load.into(),
        reason: "expected tip or distributed".into(),
    })?;
    Ok(Problem::new(base, load))
}

/// A Python int of any size, as a function argument: pyo3's own `i64` would raise an
/// `OverflowError` naming no argument for `10**30`, so the size is judged by
/// [`whole`], which names it (a non-int is still pyo3's `TypeError` naming the argument).
struct AnyInt {
    /// The value, `None` beyond `i64`.
    exact: Option<i64>,
    /// The value as a float, for the error message.
    approx: f64,
}

impl AnyInt {
    /// A default value in a `#[pyo3(signature)]`.
    const fn of(value: i64) -> Self {
        AnyInt {
            exact: Some(value),
            approx: value as f64,
        }
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for AnyInt {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        reject_bool(&obj)?;
        // `operator.index`: an int or anything with `__index__` (NumPy's integers and
        // 0-d integer arrays, which a cast to `int` refused: "'int64' object is not an
        // instance of 'int'"); a float is still a TypeError.
        let index = obj.py().import("operator")?.call_method1("index", (obj,))?;
        let int = index.cast::<pyo3::types::PyInt>()?;
        Ok(AnyInt {
            exact: int.extract::<i64>().ok(),
            approx: int.extract::<f64>().unwrap_or(f64::INFINITY),
        })
    }
}

/// `True` and `False` are ints to Python, and were taken as 1 and 0 (`spectrum(True)`
/// ran at sigma = 1): a number argument refuses them.
fn reject_bool(obj: &Borrowed<'_, '_, PyAny>) -> PyResult<()> {
    if obj.is_instance_of::<pyo3::types::PyBool>() {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "expected a number, got the bool {}",
            obj.str().map(|s| s.to_string()).unwrap_or_default()
        )));
    }
    Ok(())
}

/// A real number argument: anything `float()` takes but a bool.
#[derive(Clone, Copy)]
struct Real(f64);

impl<'a, 'py> FromPyObject<'a, 'py> for Real {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        reject_bool(&obj)?;
        Ok(Real(obj.extract::<f64>()?))
    }
}

/// A count or resolution from a Python int (a negative or oversized one is bad input
/// naming the argument, not an `OverflowError`).
fn whole(name: &'static str, value: AnyInt) -> Result<usize, Error> {
    value
        .exact
        .and_then(|v| usize::try_from(v).ok())
        .ok_or_else(|| Error::InvalidParameter {
            name,
            value: value.approx,
            reason: "must be a non-negative integer that fits in 64 bits".into(),
        })
}

/// `array` made read-only: a result is frozen, and `s.eigenvalues[0] = 0` left it
/// disagreeing with its own `to_json()`.
fn read_only<'py, T: numpy::Element>(array: Bound<'py, PyArray1<T>>) -> PyResult<Bound<'py, PyArray1<T>>> {
    let flags = PyDict::new(array.py());
    flags.set_item("write", false)?;
    array.call_method("setflags", (), Some(&flags))?;
    Ok(array)
}

/// An optional resolution as Python writes it (`None`, not Rust's `Some(32)`).
fn optional(n: Option<usize>) -> String {
    n.map_or("None".into(), |n| n.to_string())
}

/// The CLI's `--json` text of `value` (pretty, as `follower ... --json` prints it).
fn json_text<T: Serialize>(value: &T) -> PyResult<String> {
    serde_json::to_string_pretty(value).map_err(|e| raise(Error::data("JSON output", e)))
}

/// A JSON value as the Python object `json.loads` would give.
fn to_python<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use serde_json::Value;
    Ok(match value {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => pyo3::types::PyBool::new(py, *b).to_owned().into_any(),
        Value::Number(x) => match (x.as_i64(), x.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any(),
            _ => x.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any(),
        Value::Array(items) => PyList::new(
            py,
            items.iter().map(|v| to_python(py, v)).collect::<PyResult<Vec<_>>>()?,
        )?
        .into_any(),
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

fn parse_json<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| raise(Error::data("JSON output", e)))?;
    to_python(py, &value)
}

/// `value` serialised as the CLI does, then as Python objects (dicts, lists, floats).
fn as_python<'py, T: Serialize>(py: Python<'py>, value: &T) -> PyResult<Bound<'py, PyAny>> {
    let value = serde_json::to_value(value).map_err(|e| raise(Error::data("JSON output", e)))?;
    to_python(py, &value)
}

/// A name as the JSON spells it (`clamped`, `tip`, `automatic`).
fn json_name<T: Serialize>(value: &T) -> String {
    serde_json::to_value(value)
        .ok()
        .and_then(|v| v.as_str().map(str::to_string))
        .unwrap_or_default()
}

/// Missing estimates (`null` in the JSON) as NaN in a float64 array.
fn with_nan(values: &[Option<f64>]) -> Vec<f64> {
    values.iter().map(|v| v.unwrap_or(f64::NAN)).collect()
}

/// The leading eigenvalues of `L = -d^4/ds^4 - sigma d^2/ds^2` at one `sigma`, with an
/// error estimate each (`follower.spectrum`; `follower spectrum --json`).
#[pyclass(frozen, module = "follower")]
pub struct Spectrum {
    /// Follower force sigma (dimensionless: force L^2/B).
    #[pyo3(get)]
    sigma: f64,
    /// `clamped` or `pinned`.
    #[pyo3(get)]
    base: String,
    /// `tip` or `distributed`.
    #[pyo3(get)]
    load: String,
    /// The discretisation (`cheb`, `fd2`, `fd4`, `shoot`, `textbook`).
    #[pyo3(get)]
    method: String,
    /// The resolution used (None for `shoot`).
    #[pyo3(get)]
    n: Option<usize>,
    /// complex128, the crate's ordering: largest real part first, each complex pair as
    /// upper (`Im > 0`) then lower; time dependence `e^{eta t}`, units B/(zeta L^4).
    #[pyo3(get)]
    eigenvalues: Py<PyArray1<Complex64>>,
    /// float64 absolute error estimate per eigenvalue (NaN where none can be had).
    #[pyo3(get)]
    errors: Py<PyArray1<f64>>,
    /// float64 eigenvalue condition number per eigenvalue in L2(0, 1) (NaN where none).
    #[pyo3(get)]
    condition: Py<PyArray1<f64>>,
    /// bool per eigenvalue: estimate at most 1e-3 relative and apart from its neighbours.
    #[pyo3(get)]
    resolved: Py<PyArray1<bool>>,
    /// How the error estimates were obtained.
    #[pyo3(get)]
    error_method: String,
    /// The requested relative tolerance, if any.
    #[pyo3(get)]
    tolerance: Option<f64>,
    /// Whether every estimate met the tolerance (None without one).
    #[pyo3(get)]
    tolerance_met: Option<bool>,
    /// `fixed` (n given, or shoot) or `automatic`.
    #[pyo3(get)]
    resolution_choice: String,
    /// Why the automatic choice stopped (`tolerance`, `floor`, `ladder`), None when fixed.
    #[pyo3(get)]
    stopped: Option<String>,
    /// Resolutions tried by the automatic choice, in order (`n` is the one that met the
    /// tolerance, or the best where the estimates stopped falling; rungs past it may follow).
    #[pyo3(get)]
    tried: Vec<usize>,
    json: String,
}

impl Spectrum {
    fn new(py: Python<'_>, a: &Assessed) -> PyResult<Spectrum> {
        Ok(Spectrum {
            sigma: a.spectrum.sigma,
            base: json_name(&a.spectrum.problem.base),
            load: json_name(&a.spectrum.problem.load),
            method: a.spectrum.method.clone(),
            n: a.spectrum.n,
            eigenvalues: read_only(PyArray1::from_slice(py, &a.spectrum.eigenvalues))?.unbind(),
            errors: read_only(PyArray1::from_vec(py, with_nan(&a.errors)))?.unbind(),
            condition: read_only(PyArray1::from_vec(py, with_nan(&a.condition)))?.unbind(),
            resolved: read_only(PyArray1::from_slice(py, &a.resolved))?.unbind(),
            error_method: a.error_method.clone(),
            tolerance: a.tolerance,
            tolerance_met: a.tolerance_met,
            resolution_choice: json_name(&a.resolution_choice),
            stopped: a.stopped.as_ref().map(json_name),
            tried: a.tried.clone(),
            json: json_text(a)?,
        })
    }
}

#[pymethods]
impl Spectrum {
    /// The result as `follower spectrum --json` prints it.
    fn to_json(&self) -> String {
        self.json.clone()
    }

    /// The parsed `to_json()`: eigenvalues as `[re, im]` pairs, missing estimates as None.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        parse_json(py, &self.json)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let values = self
            .eigenvalues
            .bind(py)
            .repr()
            .map(|r| r.to_string())
            .unwrap_or_default();
        format!(
            "follower.Spectrum(sigma={}, method={:?}, n={}, eigenvalues={values})",
            fmt_number(self.sigma),
            self.method,
            optional(self.n)
        )
    }
}

/// The leading eigenvalues of `L = -d^4/ds^4 - sigma d^2/ds^2` (clamped base, tip load:
/// `y(0) = y'(0) = y''(1) = y'''(1) = 0`) at one follower force, as
/// `follower spectrum --json` computes them.
///
/// sigma: follower force (dimensionless, compressive), in [0, 10000].
/// method: "cheb" (Chebyshev), "fd2", "fd4" (finite differences), "shoot" (exact
///     characteristic function) or "textbook" (assembled collocation, the foil).
/// n: resolution (grid intervals for fd2/fd4, polynomial degree for cheb and
///     textbook; none for shoot). None: the method climbs its ladder of resolutions
///     until every estimate meets `tol`, and reports the n it used.
/// count: number of leading eigenvalues (largest real part first), at least 1.
/// base: "clamped" (y = y' = 0, the paper's) or "pinned" (y = y'' = 0).
/// load: "tip" (a point force, the paper's) or "distributed" (uniform density).
/// tol: relative tolerance on each estimate, in [1e-16, 0.1] (default near the
///     method's floor); raises NotConverged (with `.result`) if it is not met.
/// no_time_limit: run fd2/fd4 spectra estimated to take more than a few minutes.
///
/// Returns a Spectrum: `eigenvalues` (complex128; eta in y e^{eta t}, units
/// B/(zeta L^4)), `errors` (float64, absolute, NaN where none), `condition`, `method`, `n`.
/// Raises ValueError on bad input, NotConverged when a solve does not converge.
#[pyfunction]
#[pyo3(
    signature = (sigma, method="cheb", n=None, count=AnyInt::of(6), base="clamped", load="tip", tol=None, no_time_limit=false),
    text_signature = "(sigma, method='cheb', n=None, count=6, base='clamped', load='tip', tol=None, no_time_limit=False)"
)]
#[allow(clippy::too_many_arguments)]
fn spectrum(
    py: Python<'_>,
    sigma: Real,
    method: &str,
    n: Option<AnyInt>,
    count: AnyInt,
    base: &str,
    load: &str,
    tol: Option<Real>,
    no_time_limit: bool,
) -> PyResult<Spectrum> {
    let (sigma, tol) = (sigma.0, tol.map(|t| t.0));
    let kind = method_kind(method).map_err(raise)?;
    let problem = problem_of(base, load).map_err(raise)?;
    let n = n.map(|n| whole("n", n)).transpose().map_err(raise)?;
    let count = whole("count", count).map_err(raise)?;
    let limit = TimeLimit::unless(no_time_limit);
    let assessed = py
        .detach(|| accuracy::spectrum_for(kind, problem, sigma, n, count, tol, limit))
        .map_err(raise)?;
    let result = Spectrum::new(py, &assessed)?;
    match follower::report::table::tolerance_not_met(&assessed) {
        Some(message) => Err(not_converged(py, message, result)),
        None => Ok(result),
    }
}

/// The Hopf points, exceptional points and real crossings of a sigma range
/// (`follower.critical`; `follower critical --json`).
#[pyclass(frozen, module = "follower")]
pub struct Critical {
    /// `clamped` or `pinned`.
    #[pyo3(get)]
    base: String,
    /// `tip` or `distributed`.
    #[pyo3(get)]
    load: String,
    #[pyo3(get)]
    method: String,
    /// The resolution used (None for `shoot`).
    #[pyo3(get)]
    n: Option<usize>,
    /// One dict per Hopf point: `sigma`, `omega` (eta = ±i omega there), `deta_dsigma`
    /// (a Python complex `a + b i`, paper eq. linearization_etaV), `sigma_error`,
    /// `omega_error` (None where no estimate).
    #[pyo3(get)]
    hopf: Py<PyList>,
    /// One dict per exceptional point: `sigma`, `eta` (the double real eigenvalue),
    /// `merge` (`real_to_complex` or `complex_to_real`), `sigma_error`, `eta_error`.
    #[pyo3(get)]
    exceptional: Py<PyList>,
    /// One dict per real crossing (a real eigenvalue through 0): `sigma`,
    /// `deta_dsigma` (float), `sigma_error`.
    #[pyo3(get)]
    real_crossings: Py<PyList>,
    /// Events seen but not polished: `kind`, `sigma_bracket`, `reason` (then the call
    /// raises NotConverged with this object as `.result`).
    #[pyo3(get)]
    unpolished: Py<PyList>,
    #[pyo3(get)]
    sigma_min: f64,
    #[pyo3(get)]
    sigma_max: f64,
    #[pyo3(get)]
    scan_step: f64,
    /// Eigenvalues followed at each grid point.
    #[pyo3(get)]
    count: usize,
    /// How the error estimates were obtained.
    #[pyo3(get)]
    error_estimate: String,
    /// How `n` was chosen where the method's default was too coarse for the range
    /// (`None`: the default or the `n` given).
    #[pyo3(get)]
    resolution_choice: Option<String>,
    json: String,
}

/// The list `key` of a serialised result, each `deta_dsigma` pair `[a, b]` made a
/// Python complex (`a + b i`).
fn list_of_dicts<'py>(py: Python<'py>, value: &serde_json::Value, key: &str, complex: bool) -> PyResult<Py<PyList>> {
    let list = to_python(py, &value[key])?.cast_into::<PyList>()?;
    if complex {
        for item in list.iter() {
            let dict = item.cast_into::<PyDict>()?;
            if let Some(pair) = dict.get_item("deta_dsigma")? {
                if let [a, b] = pair.extract::<Vec<f64>>()?[..] {
                    dict.set_item("deta_dsigma", PyComplex::from_doubles(py, a, b))?;
                }
            }
        }
    }
    Ok(list.unbind())
}

impl Critical {
    fn new(py: Python<'_>, points: &CriticalPoints) -> PyResult<Critical> {
        let value = serde_json::to_value(points).map_err(|e| raise(Error::data("JSON output", e)))?;
        Ok(Critical {
            base: json_name(&points.problem.base),
            load: json_name(&points.problem.load),
            method: points.method.clone(),
            n: points.n,
            hopf: list_of_dicts(py, &value, "hopf", true)?,
            exceptional: list_of_dicts(py, &value, "exceptional", false)?,
            real_crossings: list_of_dicts(py, &value, "real_crossings", false)?,
            unpolished: list_of_dicts(py, &value, "unpolished", false)?,
            sigma_min: points.sigma_min,
            sigma_max: points.sigma_max,
            scan_step: points.scan_step,
            count: points.count,
            error_estimate: points.error_estimate.clone(),
            resolution_choice: points.resolution_choice.clone(),
            json: json_text(points)?,
        })
    }
}

#[pymethods]
impl Critical {
    /// The result as `follower critical --json` prints it.
    fn to_json(&self) -> String {
        self.json.clone()
    }

    /// The parsed `to_json()` (`deta_dsigma` of a Hopf point as `[a, b]`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        parse_json(py, &self.json)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let count = |l: &Py<PyList>| l.bind(py).len();
        format!(
            "follower.Critical(method={:?}, n={}, sigma in [{}, {}]: {} Hopf, {} exceptional, {} real crossings)",
            self.method,
            optional(self.n),
            fmt_number(self.sigma_min),
            fmt_number(self.sigma_max),
            count(&self.hopf),
            count(&self.exceptional),
            count(&self.real_crossings)
        )
    }
}

/// Every Hopf point, exceptional point and real crossing of the viscous spectrum in
/// [sigma_min, sigma_max], polished with the method's own equations, with error
/// estimates, as `follower critical --json` finds them.
///
/// method: "shoot" (the default, as the CLI's: the exact characteristic function,
///     rounding-level estimates, the whole force range), "cheb" (to sigma ~ 3000),
///     "fd2", "fd4", "textbook". (It was "cheb", unlike the CLI, and
///     `critical(sigma_max=1e4)` failed where `follower critical --sigma-max 1e4` did not.)
/// sigma_min, sigma_max: the range of follower forces, in [0, 10000], min < max.
/// base: "clamped" or "pinned"; load: "tip" or "distributed".
/// n: resolution (default per method; where that default cannot list the scan's
///     eigenvalues in the range, chosen as `spectrum` chooses it at sigma_max, and
///     `resolution_choice` says so); step: scan step in sigma, > 0 (events closer
///     than this may be missed; a range narrower than the step is one interval).
/// no_time_limit: run scans estimated to take more than a few minutes.
///
/// Returns a Critical: `hopf`, `exceptional`, `real_crossings` as lists of dicts
/// (sigma dimensionless; omega and eta in units B/(zeta L^4)).
/// Raises ValueError on bad input, NotConverged when an event could not be polished
/// (the points found are its `.result`).
#[pyfunction]
#[pyo3(
    signature = (method="shoot", sigma_min=Real(0.0), sigma_max=Real(200.0), base="clamped", load="tip", n=None, step=Real(1.0), no_time_limit=false),
    text_signature = "(method='shoot', sigma_min=0.0, sigma_max=200.0, base='clamped', load='tip', n=None, step=1.0, no_time_limit=False)"
)]
#[allow(clippy::too_many_arguments)]
fn critical(
    py: Python<'_>,
    method: &str,
    sigma_min: Real,
    sigma_max: Real,
    base: &str,
    load: &str,
    n: Option<AnyInt>,
    step: Real,
    no_time_limit: bool,
) -> PyResult<Critical> {
    let (sigma_min, sigma_max, step) = (sigma_min.0, sigma_max.0, step.0);
    let kind = method_kind(method).map_err(raise)?;
    let problem = problem_of(base, load).map_err(raise)?;
    let n = n.map(|n| whole("n", n)).transpose().map_err(raise)?;
    let options = ScanOptions::default()
        .with_range(sigma_min, sigma_max)
        .with_step(step)
        .with_time_limit(TimeLimit::unless(no_time_limit));
    let points = py
        .detach(|| find_critical_for(kind, problem, n, &options, &Silent))
        .map_err(raise)?;
    let result = Critical::new(py, &points)?;
    if points.unpolished.is_empty() {
        return Ok(result);
    }
    let message = points
        .unpolished
        .iter()
        .map(|u| u.to_string())
        .collect::<Vec<_>>()
        .join("; ");
    Err(not_converged(py, message, result))
}

/// The viscoelastic bifurcation curve sigma_c(lambda) for one beta
/// (`follower.bifurcation`; `follower bifurcation --json`).
#[pyclass(frozen, module = "follower")]
pub struct Bifurcation {
    /// Viscosity ratio beta = mu_s/(mu_s + mu_p).
    #[pyo3(get)]
    beta: f64,
    #[pyo3(get)]
    base: String,
    #[pyo3(get)]
    load: String,
    /// One dict per branch (monotone in lambda), each key a float64 array over the
    /// branch's points: `lam_w0` (lambda omega0), `sigma_over_sigma0`,
    /// `omega_over_omega0`, `de` (Deborah number lambda omega), `lam`, `sigma`, `omega`.
    #[pyo3(get)]
    branches: Py<PyList>,
    /// The point of largest sigma (a dict of floats, the same keys).
    #[pyo3(get)]
    peak: Py<PyAny>,
    /// The folds (turning points in lambda), a list of dicts of floats.
    #[pyo3(get)]
    folds: Py<PyAny>,
    /// How the viscous eigenvalue was obtained.
    #[pyo3(get)]
    viscous: String,
    /// Tail of the Chebyshev interpolant of the viscous branch (its error estimate).
    #[pyo3(get)]
    tail: f64,
    json: String,
}

/// The columns of a bifurcation branch, in the JSON's names.
const BRANCH_COLUMNS: [&str; 7] = [
    "lam",
    "lam_w0",
    "sigma",
    "sigma_over_sigma0",
    "omega",
    "omega_over_omega0",
    "de",
];

impl Bifurcation {
    fn new(py: Python<'_>, curve: &BifurcationCurve) -> PyResult<Bifurcation> {
        let branches = PyList::empty(py);
        for branch in &curve.branches {
            let columns: [Vec<f64>; 7] = [
                branch.iter().map(|p| p.lam).collect(),
                branch.iter().map(|p| p.lam_w0).collect(),
                branch.iter().map(|p| p.sigma).collect(),
                branch.iter().map(|p| p.sigma_over_sigma0).collect(),
                branch.iter().map(|p| p.omega).collect(),
                branch.iter().map(|p| p.omega_over_omega0).collect(),
                branch.iter().map(|p| p.de).collect(),
            ];
            let dict = PyDict::new(py);
            for (name, column) in BRANCH_COLUMNS.iter().zip(columns) {
                dict.set_item(name, read_only(PyArray1::from_vec(py, column))?)?;
            }
            branches.append(dict)?;
        }
        Ok(Bifurcation {
            beta: curve.beta,
            base: json_name(&curve.problem.base),
            load: json_name(&curve.problem.load),
            branches: branches.unbind(),
            peak: as_python(py, &curve.peak)?.unbind(),
            folds: as_python(py, &curve.folds)?.unbind(),
            viscous: curve.viscous.clone(),
            tail: curve.tail,
            json: json_text(curve)?,
        })
    }
}

#[pymethods]
impl Bifurcation {
    /// The result as `follower bifurcation --json` prints it.
    fn to_json(&self) -> String {
        self.json.clone()
    }

    /// The parsed `to_json()` (branches as lists of point dicts).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        parse_json(py, &self.json)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "follower.Bifurcation(beta={}, {} branches, peak sigma/sigma0 = {})",
            fmt_number(self.beta),
            self.branches.bind(py).len(),
            self.peak
                .bind(py)
                .get_item("sigma_over_sigma0")
                .map(|v| v.to_string())
                .unwrap_or_default()
        )
    }
}

/// The viscoelastic bifurcation curve sigma_c(lambda) for one viscosity ratio, with its
/// peak and folds, as `follower bifurcation --json` computes it: the Hopf condition
/// of eq. ve_eig_val over the viscous leading pair (Chebyshev-interpolated from sigma0
/// to the second crossing), sampled on a log grid in the Deborah number.
///
/// beta: viscosity ratio mu_s/(mu_s + mu_p), in (0, 1) (beta = 1, a Newtonian fluid, has no
///     curve: the bifurcation stays at sigma0).
/// lam_w0_max: largest lambda omega0 (relaxation time in units of 1/omega0), in [1e-3, 1e12].
/// points: samples of the log grid in De spanning the curve up to lam_w0_max, in
///     [8, 100000] (those past it are dropped; the peak and folds are added).
/// base: "clamped" or "pinned"; load: "tip" or "distributed".
///
/// Returns a Bifurcation: `branches` (per branch a dict of float64 arrays `lam_w0`,
/// `sigma_over_sigma0`, `omega_over_omega0`, `de`, ...), `peak` (the maximum over all
/// lambda, De = 1/sqrt(beta), also where it lies past lam_w0_max), `folds`.
/// Raises ValueError on bad input, NotConverged when a solve does not converge.
#[pyfunction]
#[pyo3(
    signature = (beta, lam_w0_max=Real(10.0), points=AnyInt::of(200), base="clamped", load="tip"),
    text_signature = "(beta, lam_w0_max=10.0, points=200, base='clamped', load='tip')"
)]
fn bifurcation(
    py: Python<'_>,
    beta: Real,
    lam_w0_max: Real,
    points: AnyInt,
    base: &str,
    load: &str,
) -> PyResult<Bifurcation> {
    let (beta, lam_w0_max) = (beta.0, lam_w0_max.0);
    let problem = problem_of(base, load).map_err(raise)?;
    let points = whole("points", points).map_err(raise)?;
    let curve = py
        .detach(|| ViscousBranch::default_branch_for(problem)?.curve(beta, lam_w0_max, points))
        .map_err(raise)?;
    Bifurcation::new(py, &curve)
}

/// The paper's claims checked by every method (`follower.check`; `follower check --json`).
#[pyclass(frozen, module = "follower")]
pub struct Check {
    /// The paper's claims, one dict per claim (its id, printed value, the computed
    /// values and the verdict), in paper_checks/claims.toml's order.
    #[pyo3(get)]
    claims: Py<PyAny>,
    /// Counts of the paper's verdicts.
    #[pyo3(get)]
    summary: Py<PyAny>,
    /// The literature's claims (paper_checks/literature.toml): `claims` and `summary`.
    #[pyo3(get)]
    literature: Py<PyAny>,
    /// Ids of the claims not reproduced (paper then literature; the CLI exits 1 on any).
    #[pyo3(get)]
    not_reproduced: Vec<String>,
    json: String,
}

#[pymethods]
impl Check {
    /// The result as `follower check --json` prints it.
    fn to_json(&self) -> String {
        self.json.clone()
    }

    /// The parsed `to_json()`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        parse_json(py, &self.json)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "follower.Check({} claims, {} literature claims, not reproduced: {:?})",
            self.claims.bind(py).len().unwrap_or_default(),
            self.literature
                .bind(py)
                .get_item("claims")
                .and_then(|c| c.len())
                .unwrap_or_default(),
            self.not_reproduced
        )
    }
}

impl Check {
    fn new(py: Python<'_>, report: &CheckReport) -> PyResult<Check> {
        Ok(Check {
            claims: as_python(py, &report.claims)?.unbind(),
            summary: as_python(py, &report.summary)?.unbind(),
            literature: as_python(py, &report.literature)?.unbind(),
            not_reproduced: report.all_not_reproduced_ids().into_iter().map(String::from).collect(),
            json: json_text(report)?,
        })
    }
}

/// Checks the paper's published claims (paper_checks/claims.toml) and the
/// literature's (literature.toml) with every method, as `follower check --json` does.
///
/// only: claim ids to check (default all; the ids are in paper_checks/claims.toml).
///
/// Returns a Check: `claims` (a list of dicts, one per claim, with its verdict),
/// `summary`, `literature`, `not_reproduced` (ids). A claim not reproduced is a
/// verdict in the result, not an exception. Raises ValueError for an unknown id.
#[pyfunction]
#[pyo3(signature = (only=None))]
fn check(py: Python<'_>, only: Option<Vec<String>>) -> PyResult<Check> {
    let report = py.detach(|| claims::check(only.as_deref())).map_err(raise)?;
    Check::new(py, &report)
}

/// follower: the numerics of an elastic filament under a follower force sigma, the
/// spectrum of L = -d^4/ds^4 - sigma d^2/ds^2 with y(0) = y'(0) = y''(1) = y'''(1) = 0
/// (Hopf point sigma0 ~ 37.7, omega0 ~ 191), from the Rust crate of the same name.
/// Functions: spectrum, critical, bifurcation, check; exceptions: ValueError (bad
/// input), NotConverged.
#[pymodule]
#[pyo3(name = "follower")]
fn follower_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // One thread in faer, as the CLI: the same inputs give the same bits.
    faer::set_global_parallelism(faer::Par::Seq);
    // NumPy's C API loaded at import: loaded lazily by the first array a result makes,
    // a Ctrl-C pending then (during the first computation) made the load fail and
    // panic ("Failed to access NumPy array API capsule: KeyboardInterrupt").
    PyArray1::<f64>::zeros(m.py(), 0, false);
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("NotConverged", m.py().get_type::<NotConverged>())?;
    m.add_class::<Spectrum>()?;
    m.add_class::<Critical>()?;
    m.add_class::<Bifurcation>()?;
    m.add_class::<Check>()?;
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    m.add_function(wrap_pyfunction!(critical, m)?)?;
    m.add_function(wrap_pyfunction!(bifurcation, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    Ok(())
}
