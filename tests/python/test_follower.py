"""The Python module against the Rust CLI's JSON for the same inputs (both call the
same library functions, so the numbers must agree to the bit), the error mapping
(ValueError for the CLI's exit 2 with its message, NotConverged for exit 1), and
the dtypes and shapes of the NumPy arrays.

Run by tests/python/run, which builds the module into a venv under target/; the CLI
is target/release/follower (or $FOLLOWER_CLI).
"""

import json
import math
import os
import pathlib
import subprocess
import threading
import time

import numpy as np
import pytest

import follower

ROOT = pathlib.Path(__file__).resolve().parents[2]
CLI = os.environ.get("FOLLOWER_CLI", str(ROOT / "target" / "release" / "follower"))


def cli(*args, expect=0):
    """Runs the CLI; returns (stdout, stderr) after checking its exit status."""
    done = subprocess.run([CLI, *args], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == expect, (args, done.returncode, done.stderr)
    return done.stdout, done.stderr


def cli_json(*args, expect=0):
    out, _ = cli(*args, "--json", expect=expect)
    return out


def cli_error(*args, expect=2):
    """The CLI's message for a failing call, without its `error: ` prefix."""
    _, err = cli(*args, expect=expect)
    line = err.strip().splitlines()[-1]
    assert line.startswith("error: "), err
    return line[len("error: "):]


def complex_of(pairs):
    return np.array([complex(re, im) for re, im in pairs], dtype=np.complex128)


def floats_of(values):
    """JSON numbers with null as NaN, as the module gives them."""
    return np.array([math.nan if v is None else v for v in values], dtype=np.float64)


# ---------------------------------------------------------------- spectrum


@pytest.mark.parametrize(
    "kwargs, flags",
    [
        ({}, []),
        ({"method": "shoot", "count": 4}, ["--method", "shoot", "--count", "4"]),
        ({"method": "fd4", "n": 200, "count": 4}, ["--method", "fd4", "--n", "200", "--count", "4"]),
        ({"base": "pinned", "load": "distributed"}, ["--base", "pinned", "--load", "distributed"]),
    ],
)
def test_spectrum_matches_the_cli(kwargs, flags):
    s = follower.spectrum(40.0, **kwargs)
    text = cli_json("spectrum", "--sigma", "40", *flags)
    expected = json.loads(text)
    assert s.to_json() == text.rstrip("\n")
    assert s.to_dict() == expected
    np.testing.assert_array_equal(s.eigenvalues, complex_of(expected["eigenvalues"]))
    np.testing.assert_array_equal(s.errors, floats_of(expected["errors"]))
    np.testing.assert_array_equal(s.condition, floats_of(expected["condition"]))
    np.testing.assert_array_equal(s.resolved, np.array(expected["resolved"]))
    assert (s.method, s.n, s.sigma) == (expected["method"], expected["n"], expected["sigma"])
    assert (s.base, s.load) == (expected["problem"]["base"], expected["problem"]["load"])
    assert s.error_method == expected["error_method"]
    assert s.resolution_choice == expected["resolution_choice"]
    assert s.stopped == expected["stopped"]
    assert s.tried == expected["tried"]


def test_spectrum_arrays_have_numpy_dtypes_and_one_entry_per_eigenvalue():
    s = follower.spectrum(37.7, count=5)
    assert s.eigenvalues.dtype == np.complex128 and s.eigenvalues.shape == (5,)
    assert s.errors.dtype == np.float64 and s.errors.shape == (5,)
    assert s.condition.dtype == np.float64 and s.condition.shape == (5,)
    assert s.resolved.dtype == np.bool_ and s.resolved.shape == (5,)
    # At the paper's Hopf point sigma0 ~ 37.7 the leading pair is eta ~ ±191 i
    # (Sec. 3.2, printed to three digits): nearly imaginary, upper first.
    lead = s.eigenvalues[0]
    assert round(lead.imag) == 191 and abs(lead.real) < 0.01 * lead.imag
    assert s.eigenvalues[1] == np.conj(lead)


# ---------------------------------------------------------------- errors


@pytest.mark.parametrize(
    "call, flags",
    [
        (lambda: follower.spectrum(40.0, method="cheb", n=3), ["spectrum", "--sigma", "40", "--n", "3"]),
        (lambda: follower.spectrum(40.0, tol=1.0), ["spectrum", "--sigma", "40", "--tol", "1"]),
        (lambda: follower.spectrum(40.0, count=0), ["spectrum", "--sigma", "40", "--count", "0"]),
        (
            lambda: follower.spectrum(40.0, n=16, count=40),
            ["spectrum", "--sigma", "40", "--n", "16", "--count", "40"],
        ),
        (lambda: follower.bifurcation(1.0), ["bifurcation", "--beta", "1"]),
        (lambda: follower.bifurcation(2.0), ["bifurcation", "--beta", "2"]),
        (lambda: follower.bifurcation(0.5, lam_w0_max=1e-4), ["bifurcation", "--beta", "0.5", "--lam-w0-max", "1e-4"]),
        (
            lambda: follower.critical(sigma_min=50.0, sigma_max=40.0),
            ["critical", "--method", "cheb", "--sigma-min", "50", "--sigma-max", "40"],
        ),
        (lambda: follower.check(only=["no_such_claim"]), ["check", "--only", "no_such_claim"]),
    ],
)
def test_bad_input_is_a_value_error_with_the_clis_message(call, flags):
    with pytest.raises(ValueError) as raised:
        call()
    assert str(raised.value) == cli_error(*flags)


@pytest.mark.parametrize(
    "call, flag",
    [
        (lambda: follower.spectrum(-1.0), "--sigma"),
        (lambda: follower.spectrum(math.nan), "--sigma"),
        (lambda: follower.spectrum(40.0, method="fd3"), "--method"),
        (lambda: follower.spectrum(40.0, base="hinged"), "--base"),
        (lambda: follower.spectrum(40.0, load="everywhere"), "--load"),
        (lambda: follower.spectrum(40.0, count=-1), "--count"),
        # Once "invalid --sigma inf": the range's ends are named as the CLI's flags.
        (lambda: follower.critical(sigma_min=math.inf), "--sigma-min"),
        (lambda: follower.critical(sigma_max=1e5), "--sigma-max"),
        # Once an empty report with no failure: nothing was checked.
        (lambda: follower.check(only=[]), "--only"),
        # Once pyo3's OverflowError ("Python int too large to convert to C long"),
        # which named no argument (issue 13's fourth note).
        (lambda: follower.spectrum(40.0, count=10**30), "--count"),
        (lambda: follower.spectrum(40.0, n=10**30), "--n"),
        (lambda: follower.critical(n=2**64), "--n"),
        (lambda: follower.bifurcation(0.5, points=10**30), "--points"),
        (lambda: follower.bifurcation(0.5, points=-5), "--points"),
        (lambda: follower.bifurcation(0.5, points=3), "--points"),
        # Once only the CLI's parser bounded it: Python took 1e13 (issue 14's note).
        (lambda: follower.bifurcation(0.5, lam_w0_max=1e13), "--lam-w0-max"),
    ],
)
def test_values_the_cli_refuses_at_its_flag_are_value_errors_naming_it(call, flag):
    # The CLI's flag parsers word these themselves (clap); the library names the flag.
    with pytest.raises(ValueError, match=f"invalid {flag} "):
        call()


def test_a_missed_tolerance_is_not_converged_with_the_clis_message_and_the_result():
    flags = ["spectrum", "--sigma", "40", "--method", "fd2", "--n", "100", "--tol", "1e-10"]
    with pytest.raises(follower.NotConverged) as raised:
        follower.spectrum(40.0, method="fd2", n=100, tol=1e-10)
    assert str(raised.value) == cli_error(*flags, expect=1)
    assert isinstance(raised.value, RuntimeError)
    result = raised.value.result
    assert isinstance(result, follower.Spectrum) and result.tolerance_met is False
    assert result.to_json() == cli_json(*flags, expect=1).rstrip("\n")


# ---------------------------------------------------------------- critical


@pytest.mark.parametrize("method", ["shoot", "cheb"])
def test_critical_matches_the_cli(method):
    c = follower.critical(method=method)
    text = cli_json("critical", "--method", method)
    expected = json.loads(text)
    assert c.to_json() == text.rstrip("\n")
    assert c.to_dict() == expected
    assert len(c.hopf) == len(expected["hopf"]) == 2
    for got, want in zip(c.hopf, expected["hopf"]):
        assert got["sigma"] == want["sigma"] and got["omega"] == want["omega"]
        assert got["deta_dsigma"] == complex(*want["deta_dsigma"])
        assert isinstance(got["deta_dsigma"], complex)
        assert got["sigma_error"] == want["sigma_error"]
    assert [e["sigma"] for e in c.exceptional] == [e["sigma"] for e in expected["exceptional"]]
    assert c.real_crossings == expected["real_crossings"]
    assert c.count == expected["count"] and c.scan_step == expected["scan_step"]
    # The paper's Hopf point sigma0 ~ 37.7, omega0 ~ 191 (Sec. 3.2, printed digits).
    assert round(c.hopf[0]["sigma"], 1) == 37.7 and round(c.hopf[0]["omega"]) == 191


def test_critical_on_a_pinned_base_lists_real_crossings_as_dicts():
    c = follower.critical(method="shoot", base="pinned", sigma_max=60.0)
    expected = json.loads(cli_json("critical", "--method", "shoot", "--base", "pinned", "--sigma-max", "60"))
    assert c.to_dict() == expected
    assert all(isinstance(r, dict) for r in c.real_crossings)
    assert c.real_crossings == expected["real_crossings"]


# ---------------------------------------------------------------- bifurcation


def test_bifurcation_matches_the_cli_as_numpy_arrays_per_branch():
    b = follower.bifurcation(0.5, lam_w0_max=10.0, points=64)
    text = cli_json("bifurcation", "--beta", "0.5", "--lam-w0-max", "10", "--points", "64")
    expected = json.loads(text)
    assert b.to_json() == text.rstrip("\n")
    assert len(b.branches) == len(expected["branches"]) >= 1
    for got, want in zip(b.branches, expected["branches"]):
        for key in ["lam", "lam_w0", "sigma", "sigma_over_sigma0", "omega", "omega_over_omega0", "de"]:
            column = got[key]
            assert column.dtype == np.float64 and column.shape == (len(want),)
            np.testing.assert_array_equal(column, [p[key] for p in want])
    assert b.peak == expected["peak"]
    assert b.folds == expected["folds"]
    assert (b.beta, b.tail, b.viscous) == (expected["beta"], expected["tail"], expected["viscous"])


# ---------------------------------------------------------------- check


def test_check_returns_the_claims_as_the_cli_does():
    ids = ["sigma0", "omega0"]
    r = follower.check(only=ids)
    text = cli_json("check", "--only", ",".join(ids))
    expected = json.loads(text)
    assert r.to_json() == text.rstrip("\n")
    assert r.claims == expected["claims"]
    assert [c["id"] for c in r.claims] == ids
    assert all(isinstance(c, dict) for c in r.claims)
    assert r.summary == expected["summary"]
    assert r.literature == expected["literature"]
    assert r.not_reproduced == []


# ---------------------------------------------------------------- the interpreter lock


def count_for(seconds):
    """How far this thread counts in `seconds` of wall time."""
    counted, end = 0, time.perf_counter() + seconds
    while time.perf_counter() < end:
        counted += 1
    return counted


def test_the_interpreter_lock_is_released_while_computing():
    # A call that held the lock would stop this thread's counting until it returned,
    # leaving at most a few switch intervals (5 ms each) of counting before it began.
    rate = count_for(0.2) / 0.2
    done, failed = threading.Event(), []

    def work():
        try:
            # ~1.2-1.9 s (fd4's scan and polish at N = 1400; issue 13's target for it is
            # 0.5 s, still past the 0.2 s this test needs); cheb's 2000 spectra at
            # step 0.1 took 0.18 s once it was made faster, too short to tell.
            follower.critical(method="fd4")
        except Exception as e:  # reported below, after the counting stops
            failed.append(e)
        finally:
            done.set()

    worker = threading.Thread(target=work)
    counted = 0
    started = time.perf_counter()
    worker.start()
    while not done.is_set() and time.perf_counter() - started < 300:
        counted += 1
    worker.join()
    assert not failed, failed
    elapsed = time.perf_counter() - started
    assert elapsed > 0.2, f"the computation took only {elapsed:.3f} s: too short to tell"
    # Released: counting goes on at a good fraction of its rate (the machine is shared);
    # held: at most ~0.02 s worth.
    assert counted > 0.1 * rate, (counted, rate, elapsed)


def test_stubs_and_marker_are_installed_beside_the_module():
    package = pathlib.Path(follower.__file__).parent
    assert (package / "py.typed").exists()
    stub = (package / "follower.pyi").read_text()
    for name in follower.__all__:
        if not name.startswith("__"):
            assert name in stub, name


def test_a_count_that_is_not_an_int_is_a_type_error_naming_the_argument():
    # pyo3's own message for a wrong type, kept when counts became ints of any size.
    with pytest.raises(TypeError, match="count"):
        follower.spectrum(40.0, count="6")
    with pytest.raises(TypeError, match="count"):
        follower.spectrum(40.0, count=6.0)


def test_signatures_show_the_integer_defaults():
    # The counts are taken as ints of any size; their defaults still read as ints.
    assert "count=6," in follower.spectrum.__text_signature__
    assert "points=200," in follower.bifurcation.__text_signature__


def test_critical_chooses_its_resolution_where_the_default_is_too_coarse():
    # cheb's default N = 24 cannot list the scan's eigenvalues near sigma = 400.
    chosen = follower.critical(method="cheb", sigma_min=390.0, sigma_max=410.0)
    assert chosen.n > 24 and chosen.resolution_choice.startswith("chosen")
    assert follower.critical(method="cheb", sigma_max=60.0).resolution_choice is None
    # d eta / d sigma says how it was obtained.
    assert chosen.hopf[0]["deta_source"] in ("rayleigh_quotient", "eigenvalue_differences")


def test_numpy_integers_are_counts_and_bools_are_not_numbers():
    # NumPy's integers were refused ("'int64' object is not an instance of 'int'").
    a = follower.spectrum(40.0, count=np.int64(3), n=np.int32(20))
    b = follower.spectrum(40.0, count=3, n=20)
    assert a.to_json() == b.to_json()
    assert follower.bifurcation(0.5, points=np.int64(16)).to_json() == follower.bifurcation(0.5, points=16).to_json()
    # Bools were taken as 1 and 0 (spectrum(True) ran at sigma = 1).
    for call in (
        lambda: follower.spectrum(True),
        lambda: follower.spectrum(40.0, count=True),
        lambda: follower.critical(sigma_min=True, sigma_max=40.0),
        lambda: follower.bifurcation(True),
    ):
        with pytest.raises(TypeError, match="bool"):
            call()


def test_not_converged_always_has_a_result_attribute():
    # The class promises `result` (None where nothing was computed); an error raised
    # from the library's exit-1 errors had none (AttributeError).
    # Shooting certifies only 8-11 values of the distributed load at sigma = 3000.
    with pytest.raises(follower.NotConverged, match="certified") as caught:
        follower.spectrum(3000.0, method="shoot", load="distributed", count=12)
    assert caught.value.result is None


def test_reprs_read_as_python():
    # They showed Rust's `n=Some(32)` and every digit of sigma_max = 5e-324.
    s = follower.spectrum(40.0, method="cheb", n=32)
    assert "n=32" in repr(s) and "Some" not in repr(s)
    assert "n=None" in repr(follower.spectrum(40.0, method="shoot"))
    c = follower.critical(method="shoot", sigma_max=5e-324)
    assert "Some" not in repr(c) and len(repr(c)) < 200


def test_result_arrays_are_read_only():
    # A frozen result whose arrays could be written disagreed with its to_json().
    s = follower.spectrum(40.0, method="shoot", count=2)
    with pytest.raises(ValueError, match="read-only"):
        s.eigenvalues[0] = 0
    branch = follower.bifurcation(0.5, points=16).branches[0]
    with pytest.raises(ValueError, match="read-only"):
        branch["lam_w0"][0] = 0.0


def test_critical_defaults_to_the_clis_method():
    # Python's default was cheb, the CLI's shoot: the same call gave different numbers.
    assert follower.critical().to_json() == cli_json("critical").rstrip("\n")
    assert "method='shoot'" in follower.critical.__text_signature__
