"""The carried rates stay float64 by default; `single_precision_rates=True` rounds them to float32
values of `rate_bits` significant bits (16 unless given): checked against an independent NumPy
rounding, and the option's contract."""

from __future__ import annotations

import numpy as np
import pytest

import edacsph
from edacsph import cases


def _nearest_with_bits(v: np.ndarray, bits: int) -> np.ndarray:
    """Reference: the nearest value with `bits` significant bits (ties away from zero), by frexp
    arithmetic in float64 on the value itself, then as a float32 (exact); 24 bits is NumPy's own
    float32 conversion (ties to even), as the core keeps it."""
    if bits >= 24:
        return v.astype(np.float32).astype(np.float64)
    mant, exp = np.frexp(v)  # v = mant 2^exp, 0.5 <= |mant| < 1
    scaled = mant * 2.0**bits
    r = np.sign(scaled) * np.floor(np.abs(scaled) + 0.5)
    return np.ldexp(r / 2.0**bits, exp).astype(np.float32).astype(np.float64)


def _system_with_rates(values: np.ndarray):
    scene = cases.get("taylor_green").make(nx=int(np.sqrt(len(values))))
    sim = edacsph.Simulation(scene, "edac", tf=0.0)
    scene.fluid["au"] = values
    return sim, scene


@pytest.mark.parametrize("bits", [24, 16, 12, 5])
def test_round_rates_is_nearest_value_with_that_many_bits(bits):
    rng = np.random.default_rng(3)
    n = 400
    values = rng.standard_normal(n) * 10.0 ** rng.uniform(-6, 6, n)
    values[:4] = [0.0, -0.0, 1.0 - 2.0**-20, -(2.0 - 2.0**-18)]  # mantissa overflow into exponent
    # just under a 16-bit rounding midpoint: rounding to float32 first would land on it
    values[4] = 1.0 + 2.0**-16 - 2.0**-40
    sim, scene = _system_with_rates(values)
    sim.system.round_rates(["au"], bits)
    got = scene.fluid["au"]
    np.testing.assert_array_equal(got, _nearest_with_bits(values, bits))
    np.testing.assert_array_equal(got, got.astype(np.float32))  # exactly a float32
    if bits < 24:
        assert not np.any(got.astype(np.float32).view(np.uint32) & ((1 << (24 - bits)) - 1))
    assert np.all(np.abs(got - values) <= np.abs(values) * 2.0**-bits * (1 + 1e-7))
    if bits == 16:
        assert got[4] == 1.0  # the nearest 16-bit value, not 1 + 2^-15


def test_round_rates_keeps_non_finite_values_and_checks_its_input():
    sim, scene = _system_with_rates(np.ones(144))
    scene.fluid["au"][1:4] = [np.nan, np.inf, -np.inf]  # in place: the setter refuses them
    sim.system.round_rates(["au"], 16)
    assert np.isnan(scene.fluid["au"][1]) and scene.fluid["au"][2] == np.inf
    assert scene.fluid["au"][3] == -np.inf
    with pytest.raises(ValueError, match="bits must be in"):
        sim.system.round_rates(["au"], 25)
    with pytest.raises(ValueError, match="no property 'nope'"):
        sim.system.round_rates(["nope"], 16)


def test_rate_bits_option(tmp_path):
    scene = cases.get("taylor_green").make(nx=8)
    with pytest.raises(ValueError, match="rate_bits must be an integer"):
        edacsph.Simulation(scene, "edac-tv", tf=0.0, rate_bits=30)
    with pytest.raises(ValueError, match="rate_bits must be an integer"):
        edacsph.Simulation(scene, "edac-tv", tf=0.0, rate_bits=True)
    assert edacsph.Simulation(scene, "edac-tv", tf=0.0, rate_bits=np.int64(12)).rate_bits == 12
    sim = edacsph.Simulation(
        cases.get("taylor_green").make(nx=8),
        "edac-tv",
        tf=1e3,
        max_steps=3,
        single_precision_rates=True,
        rate_bits=24,
    )
    sim.run()
    assert sim.params["rate_bits"] == 24
    au = sim.scene.fluid["au"]
    np.testing.assert_array_equal(au, au.astype(np.float32))
    # plain float32 rounding leaves the low byte in use
    assert np.any(au.astype(np.float32).view(np.uint32) & 0xFF)


def test_integrator_refuses_scalars_that_share_columns():
    """The step's loops share one parallel region: a scalar whose value, rate or saved copy is
    another evolved column is refused before any loop runs."""
    sim = edacsph.Simulation(cases.get("taylor_green").make(nx=12), "edac-tv", tf=0.0)
    before = sim.scene.fluid["p"].copy()
    for bad in ([("p", "ap", "p")], [("p", "ap", "p0"), ("p", "ap", "x0")], [("p", "u", "p0")]):
        with pytest.raises(ValueError, match="shares a column"):
            sim.system.pec_predict(1e-4, bad)
    np.testing.assert_array_equal(sim.scene.fluid["p"], before)


@pytest.mark.parametrize("scheme", ["edac", "edac-tv", "tvf", "wcsph"])
def test_carried_rates_are_float64_by_default(tmp_path, scheme):
    """A run's carried rates are not rounded unless asked: some are not float32 values, and its
    checkpoint stores them in float64; with rounding asked, all are 16-bit float32 values."""
    sim = edacsph.Simulation(
        cases.get("taylor_green").make(nx=10), scheme, tf=1e3, max_steps=3, output_dir=tmp_path
    )
    assert sim.single_precision_rates is False and sim.params["single_precision_rates"] is False
    sim.run()
    import h5py

    with h5py.File(sim.info.checkpoints[-1]) as f:
        for prop in sim.scheme.rounded_rates(2):
            v = sim.scene.fluid[prop]
            assert not np.array_equal(v, v.astype(np.float32)), prop
            assert f["fluid"][prop].dtype == np.float64, prop
    rounded = edacsph.Simulation(
        cases.get("taylor_green").make(nx=10),
        scheme,
        tf=1e3,
        max_steps=3,
        single_precision_rates=True,
    )
    rounded.run()
    for prop in rounded.scheme.rounded_rates(2):
        v = rounded.scene.fluid[prop]
        np.testing.assert_array_equal(v, _nearest_with_bits(v, 16), err_msg=prop)


def test_cli_rate_bits_and_float64_output(tmp_path, capsys):
    """--rate-bits N rounds the carried rates (the checkpoint records and holds them so); a
    restart accepts the same value and refuses another; --no-float32 writes float64 output
    snapshots, still not restartable."""
    import h5py

    from edacsph import cli
    from edacsph.io import list_checkpoints, list_snapshots, read_snapshot

    d = tmp_path / "r"
    argv = ["run", "couette", "--nx", "8", "--pfreq", "2", "--no-plots", "-q"]
    assert cli.main([*argv, "--max-steps", "4", "--rate-bits", "12", "-d", str(d)]) == 0
    chk = list_checkpoints(d)[-1]
    snap = read_snapshot(chk)
    assert snap["numerics"]["single_precision_rates"] is True
    assert snap["numerics"]["rate_bits"] == 12
    au = snap["arrays"]["fluid"]["au"]
    assert au.dtype == np.float32 and np.array_equal(au, _nearest_with_bits(au, 12))
    again = [*argv, "--max-steps", "6", "--restart-file", str(chk), "-d", str(d)]
    assert cli.main([*again, "--rate-bits", "12"]) == 0
    capsys.readouterr()
    assert cli.main([*again, "--rate-bits", "16"]) == cli.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "--rate-bits cannot change on restart" in err and "12-bit rates" in err
    assert err.count("\n") == 1
    d2 = tmp_path / "f64"
    assert cli.main([*argv, "--max-steps", "2", "--no-float32", "-d", str(d2)]) == 0
    with h5py.File(list_snapshots(d2)[-1]) as f:
        assert f["fluid/u"].dtype == np.float64 and f.attrs["restartable"] == 0
