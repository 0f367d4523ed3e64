"""SteerByWire.fmu driven call by call through fmpy's low-level FMI 2.0 classes, as an
importer does: FMU states and their serialization, reset, refused arguments, the logger.

fmpy raises ``FMICallException`` whenever a call returns fmi2Discard or worse; the tests
check the status is exactly fmi2Error (3), that the log explains it, and that the instance
then goes on as if the refused call had never been made (bit-identical to a clean run).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
import sbw_reference as ref
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime
from fmpy.model_description import ModelDescription

from sbw4ws_sim.fmu.importer import UNROUTED, Importer, Instance

FMI2_ERROR = 3
H = 1e-3
OUTPUTS = ("theta1", "omega1", "theta2", "omega2", "i1", "i2", "delta_f", "T_m1", "T_m2")
#: inputs that excite every state of the SteerByWire architecture
DRIVE = {"T_hum": 2.0, "u1": 0.5, "u2": -0.3, "T_ext": 1.0}


@pytest.fixture
def importer(sbw_unzipped: Path, sbw_md: ModelDescription) -> Iterator[Importer]:
    imp = Importer(sbw_unzipped, sbw_md)
    yield imp
    imp.close()
    assert not UNROUTED, f"log records with an unknown componentEnvironment: {UNROUTED}"


def refused(call: Callable[[], object]) -> FMICallException:
    """Runs ``call`` and returns the FMICallException it must raise with fmi2Error."""
    with pytest.raises(FMICallException) as info:
        call()
    assert info.value.status == FMI2_ERROR, f"expected fmi2Error, got {info.value}"
    return info.value


def clean_run(importer: Importer, steps: int, **open_kwargs: object) -> np.ndarray:
    """Outputs of a fresh CS instance driven by DRIVE for ``steps`` steps."""
    inst = importer.open(**open_kwargs)  # type: ignore[arg-type]
    inst.set(**DRIVE)
    out = inst.run(steps, H, OUTPUTS)
    importer.free(inst)
    return out


def assert_bit_identical(a: np.ndarray, b: np.ndarray, what: str) -> None:
    assert a.shape == b.shape, f"{what}: shapes {a.shape} != {b.shape}"
    assert a.tobytes() == b.tobytes(), (
        f"{what}: not bit-identical, max |diff| = {np.max(np.abs(a - b)):.3e}"
    )


# ---------------------------------------------------------------------------------------
# FMU state: get/set, serialize/deserialize


def test_get_set_fmu_state_round_trip(importer: Importer) -> None:
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(20, H, OUTPUTS)
    t_saved = inst.time
    state = inst.fmu.getFMUstate()
    first = inst.run(50, H, OUTPUTS)
    # Disturb everything the state must hold: inputs, a tunable parameter, time.
    inst.set(T_hum=-7.0, u1=3.0, J1=0.08)
    inst.run(5, H, OUTPUTS)
    inst.fmu.setFMUstate(state)
    inst.time = t_saved  # the FMU's time is back at t_saved: doStep(t_saved, h) must be accepted
    assert inst.get("T_hum", "u1", "J1") == [DRIVE["T_hum"], DRIVE["u1"], 0.04]
    second = inst.run(50, H, OUTPUTS)
    assert_bit_identical(first, second, "after fmi2SetFMUstate")
    assert np.all(np.abs(first[-1]) > 0), "the run must move every output, or the test is void"
    inst.fmu.freeFMUstate(state)


def test_serialize_deserialize_round_trip(importer: Importer) -> None:
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(20, H, OUTPUTS)
    t_saved = inst.time
    state = inst.fmu.getFMUstate()
    blob = inst.fmu.serializeFMUstate(state)
    inst.fmu.freeFMUstate(state)
    assert len(blob) > 0
    first = inst.run(50, H, OUTPUTS)

    # the same instance
    restored = inst.fmu.deSerializeFMUstate(blob)
    inst.fmu.setFMUstate(restored)
    inst.time = t_saved
    again = inst.run(50, H, OUTPUTS)
    assert_bit_identical(first, again, "after deserializing into the same instance")
    # re-serializing the restored state gives the same bytes
    assert inst.fmu.serializeFMUstate(restored) == blob
    inst.fmu.freeFMUstate(restored)

    # a second, fresh instance of the same FMU (the portable use of serialization)
    other = importer.open()
    restored = other.fmu.deSerializeFMUstate(blob)
    other.fmu.setFMUstate(restored)
    other.time = t_saved
    elsewhere = other.run(50, H, OUTPUTS)
    assert_bit_identical(first, elsewhere, "after deserializing into another instance")
    other.fmu.freeFMUstate(restored)


@pytest.mark.parametrize(
    "corrupt",
    [
        lambda b: b[:-1],
        lambda b: b[: len(b) // 2],
        lambda b: b"",
        lambda b: b[:-5] + bytes([b[-5] ^ 0x01]) + b[-4:],
        lambda b: bytes([b[0] ^ 0xFF]) + b[1:],
        lambda b: b"\x00" * len(b),
        lambda b: b + b"\x00",
    ],
    ids=["truncated-1", "half", "empty", "bit-flip", "bad-magic", "zeros", "trailing-byte"],
)
def test_bad_serialized_state_refused(importer: Importer, corrupt: Callable[[bytes], bytes]) -> None:
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(5, H, OUTPUTS)
    state = inst.fmu.getFMUstate()
    blob = inst.fmu.serializeFMUstate(state)
    inst.fmu.freeFMUstate(state)
    refused(lambda: inst.fmu.deSerializeFMUstate(corrupt(blob)))
    assert any("DeSerialize" in m for m in inst.errors()), inst.errors()
    after = inst.run(10, H, OUTPUTS)
    assert_bit_identical(after, clean_run(importer, 15)[5:], "stepping after a refused deserialize")


def test_model_exchange_fmu_state_round_trip(importer: Importer, sbw_md: ModelDescription) -> None:
    inst = importer.open("ModelExchange")
    x = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    inst.fmu.setTime(0.25)
    inst.set_states(x)
    inst.set(**DRIVE)
    dx = inst.derivatives()
    state = inst.fmu.getFMUstate()
    inst.fmu.setTime(0.5)
    inst.set_states(-2 * x)
    inst.set(T_hum=-1.0)
    assert inst.derivatives().tobytes() != dx.tobytes()
    inst.fmu.setFMUstate(state)
    assert inst.states().tobytes() == x.tobytes()
    assert inst.derivatives().tobytes() == dx.tobytes()
    blob = inst.fmu.serializeFMUstate(state)
    inst.fmu.freeFMUstate(state)
    inst.set_states(np.zeros(6))
    inst.fmu.setFMUstate(inst.fmu.deSerializeFMUstate(blob))
    assert inst.states().tobytes() == x.tobytes()


# ---------------------------------------------------------------------------------------
# Reset


def test_reset_returns_to_start_values(importer: Importer, sbw_md: ModelDescription) -> None:
    starts = ref.start_values(sbw_md)
    inst = importer.open(parameters={"architecture": ref.MECHANICAL, "K2": 9.0, "solver_step": 5e-4})
    inst.set(**DRIVE, J1=0.08, B2=0.3)
    inst.run(100, H, OUTPUTS)
    inst.fmu.terminate()
    inst.fmu.reset()
    inst.time = 0.0

    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    reals = [v for v in sbw_md.modelVariables if v.type == "Real" and v.start is not None]
    values = inst.get(*(v.name for v in reals))
    mismatched = {v.name: (got, starts[v.name]) for v, got in zip(reals, values) if got != starts[v.name]}
    assert not mismatched, f"(value, XML start) after fmi2Reset: {mismatched}"
    assert inst.get_integer("architecture") == [int(starts["architecture"])]
    inst.fmu.exitInitializationMode()

    inst.set(**DRIVE)
    after_reset = inst.run(100, H, OUTPUTS)
    assert_bit_identical(after_reset, clean_run(importer, 100), "run after fmi2Reset vs fresh instance")


def test_reset_from_step_mode_without_terminate(importer: Importer) -> None:
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(10, H, OUTPUTS)
    inst.fmu.reset()
    inst.time = 0.0
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    assert inst.get(*OUTPUTS[:6]) == [0.0] * 6
    inst.fmu.exitInitializationMode()
    inst.set(**DRIVE)
    assert_bit_identical(inst.run(10, H, OUTPUTS), clean_run(importer, 10), "after fmi2Reset")


# ---------------------------------------------------------------------------------------
# Refused values


PHYSICAL_RANGE = [
    ("J1", 0.0),
    ("J1", -0.04),
    ("J1", math.nan),
    ("J1", math.inf),
    ("J2", 0.0),
    ("L1", 0.0),
    ("R2", 0.0),
    ("n", 0.0),
    ("Q", 0.0),
    ("u_max", 0.0),
    ("K2", -1.0),
    ("B_col", -0.1),
    ("Kt1", math.nan),
]


@pytest.mark.parametrize(("name", "value"), PHYSICAL_RANGE, ids=[f"{n}={v}" for n, v in PHYSICAL_RANGE])
@pytest.mark.parametrize("phase", ["initialization", "stepping"])
def test_parameter_out_of_range_refused(importer: Importer, name: str, value: float, phase: str) -> None:
    inst = importer.instantiate()
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    if phase == "stepping":
        inst.fmu.exitInitializationMode()
        inst.set(**DRIVE)
        inst.run(5, H, OUTPUTS)
    before = inst.get(name)
    refused(lambda: inst.set(**{name: value}))
    errors = inst.errors()
    assert errors, "fmi2Error without a log line"
    assert name in errors[-1], f"log line does not name {name}: {errors[-1]!r}"
    assert inst.get(name) == before, "the refused value was stored"
    if phase == "initialization":
        inst.fmu.exitInitializationMode()
        inst.set(**DRIVE)
        after = inst.run(10, H, OUTPUTS)
        expected = clean_run(importer, 10)
    else:
        after = inst.run(10, H, OUTPUTS)
        expected = clean_run(importer, 15)[5:]
    assert_bit_identical(after, expected, f"stepping after refusing {name} = {value}")


def test_j1_zero_refused_with_log_line(importer: Importer) -> None:
    """A zero inertia, spelled out: J1 = 0 -> FMICallException, a log line naming J1."""
    inst = importer.instantiate()
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    error = refused(lambda: inst.set(J1=0.0))
    assert error.function == "fmi2SetReal"
    lines = [r for r in inst.log if r.status == FMI2_ERROR and "J1" in r.message]
    assert lines, f"no error line naming J1 in {inst.log}"
    assert lines[-1].category == "logStatusError"
    assert inst.get("J1") == [0.04]


def test_atomic_set_refuses_the_whole_call(importer: Importer) -> None:
    """A call with one bad value stores none of them (previous valid values kept)."""
    inst = importer.open()
    inst.set(T_hum=1.5, u1=0.2)
    refused(lambda: inst.set(T_hum=9.0, u1=math.nan))
    assert inst.get("T_hum", "u1") == [1.5, 0.2]
    refused(lambda: inst.set(J1=0.05, J2=0.0))
    assert inst.get("J1", "J2") == [0.04, 0.002048]


@pytest.mark.parametrize("name", ["T_hum", "u1", "u2", "T_ext"])
@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf], ids=["nan", "inf", "-inf"])
def test_non_finite_input_refused(importer: Importer, name: str, bad: float) -> None:
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(5, H, OUTPUTS)
    refused(lambda: inst.set(**{name: bad}))
    assert inst.get(name) == [DRIVE[name]], "previous input value not kept"
    assert name in inst.errors()[-1]
    after = inst.run(10, H, OUTPUTS)
    assert np.all(np.isfinite(after))
    assert_bit_identical(after, clean_run(importer, 15)[5:], f"stepping after {name} = {bad}")


# ---------------------------------------------------------------------------------------
# Co-Simulation stepping


@pytest.mark.parametrize(
    ("offset", "h"),
    [
        (0.5, H),  # far ahead
        (-0.005, H),  # in the past
        (H, H),  # one step ahead (skipping a step)
        (-H, H),  # repeating the last step
        (0.0, 0.0),  # zero step
        (0.0, -H),  # negative step
        (0.0, math.nan),
        (0.0, math.inf),
        (math.nan, H),
    ],
    ids=["ahead", "past", "skip", "repeat", "h=0", "h<0", "h=nan", "h=inf", "t=nan"],
)
def test_do_step_bad_arguments_refused(importer: Importer, offset: float, h: float) -> None:
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(10, H, OUTPUTS)
    refused(lambda: inst.fmu.doStep(inst.time + offset, h))
    assert inst.errors(), "fmi2Error without a log line"
    assert "fmi2DoStep" in inst.errors()[-1]
    after = inst.run(10, H, OUTPUTS)
    assert_bit_identical(after, clean_run(importer, 20)[10:], "stepping after a refused fmi2DoStep")
    assert inst.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(inst.time, abs=1e-12)


def test_do_step_accepts_rounding_of_communication_point(importer: Importer) -> None:
    """A master that computes t = k h instead of accumulating t += h differs by rounding
    only; that must be accepted."""
    inst = importer.open()
    inst.set(**DRIVE)
    for k in range(100):
        inst.fmu.doStep(k * 0.001, 0.001)  # k * 0.001 != 0.001 + ... + 0.001 in binary
    assert inst.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(0.1, abs=1e-12)


def test_variable_communication_step_size(importer: Importer, sbw_md: ModelDescription) -> None:
    """canHandleVariableCommunicationStepSize: steps of 10.5 ms (sub-stepped by the FMU at
    <= solver_step) then 0.25 ms land on the analytic solution of the SBW step."""
    p = ref.parameters(sbw_md, architecture=ref.STEER_BY_WIRE, K1=50.0, B1=1.0)
    inst = importer.open(parameters={"K1": 50.0, "B1": 1.0})
    inst.set(**DRIVE)
    for h in [0.0105] * 20 + [0.00025] * 40:
        inst.step(h)
    assert inst.time == pytest.approx(0.22)
    actual = np.array(inst.get(*ref.STATES))
    u = np.array([DRIVE[n] for n in ref.INPUTS])
    exact = ref.step_response(p, u, np.array([inst.time]), 0.0)[0]
    # RK4 with sub-steps <= 1 ms: same bound as the 1 ms runs of test_steer_by_wire
    np.testing.assert_allclose(actual, exact, rtol=5e-4, atol=1e-9)


# ---------------------------------------------------------------------------------------
# Model Exchange derivatives


@pytest.mark.parametrize("architecture", [ref.MECHANICAL, ref.STEER_BY_WIRE], ids=["Mechanical", "SteerByWire"])
@pytest.mark.parametrize("u", [(1.0, 0.3, -0.7, 2.0), (-2.0, 20.0, -30.0, -4.0)], ids=["linear", "clipped"])
def test_model_exchange_derivatives(
    importer: Importer, sbw_md: ModelDescription, architecture: int, u: tuple[float, ...]
) -> None:
    overrides = {"architecture": architecture, "K1": 3.0, "B1": 0.2}
    p = ref.parameters(sbw_md, **overrides)
    inst = importer.open("ModelExchange", parameters=overrides)
    rng = np.random.default_rng(architecture)
    for _ in range(5):
        x = rng.normal(size=6)
        inst.set_states(x)
        inst.set(**dict(zip(ref.INPUTS, u)))
        expected = ref.derivatives(p, x, np.array(u))
        np.testing.assert_allclose(inst.derivatives(), expected, rtol=1e-12, atol=1e-12)
        # the der(...) variables show the same numbers
        der = inst.get(*(f"der({s})" for s in ref.STATES))
        assert np.array(der).tobytes() == inst.derivatives().tobytes()
        # outputs follow the states
        delta_f, T_m1, T_m2 = inst.get("delta_f", "T_m1", "T_m2")
        assert delta_f == pytest.approx(x[2] / p["n"], rel=1e-14)
        if architecture == ref.STEER_BY_WIRE:
            assert (T_m1, T_m2) == pytest.approx((p["Kt1"] * x[4], p["Kt2"] * x[5]), rel=1e-14)
        else:
            assert (T_m1, T_m2) == (0.0, 0.0)


def test_model_exchange_wrong_sizes_refused(importer: Importer) -> None:
    inst = importer.open("ModelExchange")
    from fmpy.fmi2 import fmi2Real

    for n in (5, 7):
        buf = (fmi2Real * 7)()
        refused(lambda: inst.fmu.getDerivatives(buf, n))
        refused(lambda: inst.fmu.setContinuousStates(buf, n))
        refused(lambda: inst.fmu.getContinuousStates(buf, n))
    refused(lambda: inst.fmu.setTime(math.nan))
    inst.set_states(np.ones(6))
    assert np.all(np.isfinite(inst.derivatives()))


# ---------------------------------------------------------------------------------------
# Logger and instance name


def test_instance_name_with_percent_signs_verbatim(importer: Importer) -> None:
    """The logger is called with format "%s": '%' in the instance name or in a message is
    never read as a conversion. (If it were, fmpy's proxy would substitute garbage for %d
    and %s, or crash.)"""
    name = "%d %s %%"
    inst = importer.instantiate(name=name, logging_on=True)
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    refused(lambda: inst.set(J1=0.0))
    category = "%d%%x%s"
    refused(lambda: inst.fmu.setDebugLogging(True, [category]))
    assert inst.log, "logging_on=True but no message at all"
    names = {r.instance_name for r in inst.log}
    assert names == {name.encode()}, f"instanceName not verbatim: {names}"
    assert all(r.environment == inst.environment for r in inst.log)
    assert any(category in m for m in inst.errors()), f"message with % mangled: {inst.errors()}"
    inst.fmu.exitInitializationMode()
    inst.run(3, H, OUTPUTS)  # still steps


def test_logging_off_still_reports_errors_but_no_debug(importer: Importer) -> None:
    inst = importer.open(logging_on=False)
    inst.run(3, H, OUTPUTS)
    assert all(r.status != 0 for r in inst.log), f"debug messages with loggingOn=false: {inst.log}"
    refused(lambda: inst.set(J2=-1.0))
    assert any("J2" in m for m in inst.errors())


def test_debug_logging_categories(importer: Importer, sbw_md: ModelDescription) -> None:
    inst = importer.open(logging_on=False)
    categories = [c.name for c in sbw_md.logCategories]
    assert "logCalls" in categories
    inst.fmu.setDebugLogging(True, ["logCalls"])
    n = len(inst.log)
    inst.run(2, H, OUTPUTS)
    new = inst.log[n:]
    assert new and {r.category for r in new} == {"logCalls"}
    assert any("fmi2DoStep" in r.message for r in new)
    inst.fmu.setDebugLogging(False, [])
    n = len(inst.log)
    inst.run(2, H, OUTPUTS)
    assert inst.log[n:] == []


# ---------------------------------------------------------------------------------------
# Illegal calls: the instance keeps stepping as if nothing happened


def _refusals() -> list[tuple[str, Callable[[Instance], object]]]:
    from fmpy.fmi2 import fmi2Real, fmi2ValueReference

    def unknown_vr(inst: Instance) -> object:
        return inst.fmu.setReal([9999], [1.0])

    def null_values(inst: Instance) -> object:
        vr = (fmi2ValueReference * 1)(inst.vr["T_hum"])
        return inst.fmu.fmi2SetReal(inst.fmu.component, vr, 1, None)

    def null_vr(inst: Instance) -> object:
        value = (fmi2Real * 1)(1.0)
        return inst.fmu.fmi2GetReal(inst.fmu.component, None, 1, value)

    return [
        ("set output", lambda i: i.set(theta1=1.0)),
        ("set fixed parameter after init", lambda i: i.set_integer(architecture=1)),
        ("set solver_step after init", lambda i: i.set(solver_step=1e-4)),
        ("bad enumeration", lambda i: i.fmu.setInteger([i.vr["architecture"]], [7])),
        ("real setter on enumeration", lambda i: i.fmu.setReal([i.vr["architecture"]], [1.0])),
        ("unknown value reference", unknown_vr),
        ("get unknown value reference", lambda i: i.fmu.getReal([9999])),
        ("NULL value array", null_values),
        ("NULL vr array", null_vr),
        ("unknown log category", lambda i: i.fmu.setDebugLogging(True, ["noSuchCategory"])),
        ("enter initialization again", lambda i: i.fmu.enterInitializationMode()),
        ("exit initialization again", lambda i: i.fmu.exitInitializationMode()),
        ("setupExperiment after init", lambda i: i.fmu.setupExperiment(startTime=0.0)),
        ("garbage FMU state", lambda i: i.fmu.deSerializeFMUstate(b"garbage" * 20)),
        ("negative J1", lambda i: i.set(J1=-1.0)),
        ("NaN T_hum", lambda i: i.set(T_hum=math.nan)),
        ("doStep wrong time", lambda i: i.fmu.doStep(i.time + 0.3, H)),
    ]


REFUSALS = _refusals()


@pytest.mark.parametrize("call", [c for _, c in REFUSALS], ids=[n for n, _ in REFUSALS])
def test_refused_call_leaves_instance_stepping(importer: Importer, call: Callable[[Instance], object]) -> None:
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(10, H, OUTPUTS)
    refused(lambda: call(inst))
    assert inst.errors(), "fmi2Error without a log line"
    after = inst.run(10, H, OUTPUTS)
    assert_bit_identical(after, clean_run(importer, 20)[10:], "stepping after a refused call")


def test_all_refusals_in_one_instance(importer: Importer) -> None:
    """Every refused call of the list, one after the other between steps, on one instance."""
    inst = importer.open()
    inst.set(**DRIVE)
    rows = []
    for _, call in REFUSALS:
        refused(lambda: call(inst))
        rows.append(inst.run(1, H, OUTPUTS)[0])
    assert_bit_identical(np.array(rows), clean_run(importer, len(REFUSALS)), "after many refusals")
    assert len(inst.errors()) >= len(REFUSALS)


# ---------------------------------------------------------------------------------------
# Failures, unsupported functions, NULL pointers, threads


def test_non_finite_state_gives_discard_and_last_successful_time(importer: Importer) -> None:
    """A state overflowing to inf is fmi2Discard (not fmi2OK with inf outputs), with
    fmi2LastSuccessfulTime at the start of the failed step; fmi2Reset recovers."""
    inst = importer.open(parameters={"J1": 1e-6})
    inst.run(3, H, OUTPUTS)
    inst.set(T_hum=200.0, K1=1e308)  # overflows inside the first sub-step; inputs are bounded
    with pytest.raises(FMICallException) as info:
        inst.fmu.doStep(inst.time, H)
    assert info.value.status == 2, f"expected fmi2Discard, got {info.value}"
    assert inst.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(inst.time, abs=1e-15)
    assert any(r.status == 2 for r in inst.log), "no log line for the discard"
    assert np.all(np.isfinite(inst.get(*OUTPUTS)))
    refused(lambda: inst.fmu.doStep(inst.time, H))  # StepFailed: the master must reset or terminate
    inst.fmu.reset()
    inst.time = 0.0
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    inst.set(**DRIVE)
    assert_bit_identical(inst.run(5, H, OUTPUTS), clean_run(importer, 5), "after reset from StepFailed")


def test_model_exchange_tunable_parameter_only_in_event_mode(importer: Importer) -> None:
    inst = importer.open("ModelExchange")
    refused(lambda: inst.set(J1=0.05))  # continuous-time mode: FMI 2.0 table 3.2.3
    assert inst.get("J1") == [0.04]
    inst.set(T_hum=1.0)  # inputs are fine
    inst.fmu.enterEventMode()
    inst.set(J1=0.05)
    assert inst.get("J1") == [0.05]
    inst.fmu.newDiscreteStates()
    inst.fmu.enterContinuousTimeMode()


def test_model_exchange_non_finite_states_refused(importer: Importer) -> None:
    inst = importer.open("ModelExchange")
    x = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6])
    inst.set_states(x)
    bad = x.copy()
    bad[3] = math.nan
    refused(lambda: inst.set_states(bad))
    assert "omega2" in inst.errors()[-1] or "x[3]" in inst.errors()[-1]
    assert inst.states().tobytes() == x.tobytes()


def test_unknown_guid_is_refused(sbw_unzipped: Path, sbw_md: ModelDescription) -> None:
    from fmpy.fmi2 import FMU2Slave

    from sbw4ws_sim.fmu.importer import _ROUTES, make_callbacks

    fmu = FMU2Slave(
        guid="{00000000-0000-0000-0000-000000000000}",
        modelIdentifier=sbw_md.coSimulation.modelIdentifier,
        unzipDirectory=str(sbw_unzipped),
        instanceName="foreign",
    )
    log: list = []
    _ROUTES[7] = log
    try:
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(callbacks=make_callbacks(7), loggingOn=False)
        assert any("GUID" in r.message for r in log), log
    finally:
        _ROUTES.pop(7, None)
        fmu.freeLibrary()


def test_null_instance_is_refused(importer: Importer) -> None:
    inst = importer.open()
    f = inst.fmu
    from fmpy.fmi2 import fmi2Real, fmi2ValueReference

    vr = (fmi2ValueReference * 1)(inst.vr["theta1"])
    value = (fmi2Real * 1)()
    for call in (
        lambda: f.fmi2DoStep(None, 0.0, H, 1),
        lambda: f.fmi2GetReal(None, vr, 1, value),
        lambda: f.fmi2SetReal(None, vr, 1, value),
        lambda: f.fmi2Reset(None),
        lambda: f.fmi2Terminate(None),
    ):
        refused(call)
    f.fmi2FreeInstance(None)  # ignored
    inst.run(3, H, OUTPUTS)


@pytest.mark.parametrize(
    "call",
    [
        lambda i: i.fmu.setRealInputDerivatives([i.vr["T_hum"]], [1], [1.0]),
        lambda i: i.fmu.getRealOutputDerivatives([i.vr["theta1"]], [1]),
        lambda i: i.fmu.fmi2CancelStep(i.fmu.component),
    ],
    ids=["setRealInputDerivatives", "getRealOutputDerivatives", "cancelStep"],
)
def test_unsupported_cs_functions_refused(importer: Importer, call: Callable[[Instance], object]) -> None:
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(2, H, OUTPUTS)
    refused(lambda: call(inst))
    assert inst.errors()
    assert_bit_identical(inst.run(3, H, OUTPUTS), clean_run(importer, 5)[2:], "after unsupported call")


def test_directional_derivatives_through_fmpy(importer: Importer) -> None:
    """fmpy's getDirectionalDerivative gets the exact entries of A and B; a parameter as a
    known is refused with a log line, and the instance goes on."""
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(2, H, OUTPUTS)
    vr = inst.vr
    (j1,) = inst.fmu.getReal([vr["J1"]])
    (kt1,) = inst.fmu.getReal([vr["Kt1"]])
    d = inst.fmu.getDirectionalDerivative([vr["der(omega1)"]], [vr["T_hum"], vr["i1"]], [1.0, 2.0])
    assert d == pytest.approx([1.0 / j1 + 2.0 * kt1 / j1], rel=1e-14)
    refused(lambda: inst.fmu.getDirectionalDerivative([vr["der(omega1)"]], [vr["J1"]], [1.0]))
    assert "fmi2GetDirectionalDerivative" in inst.errors()[-1] and "J1" in inst.errors()[-1]
    assert_bit_identical(inst.run(3, H, OUTPUTS), clean_run(importer, 5)[2:], "after directional derivatives")


def test_instances_step_in_parallel_threads(importer: Importer) -> None:
    """No global mutable state: two instances stepped at once on two threads give the same
    numbers as one instance alone (ctypes releases the GIL during the calls)."""
    import threading

    expected = clean_run(importer, 400)
    results: dict[int, np.ndarray] = {}
    insts = [importer.open() for _ in range(2)]
    for inst in insts:
        inst.set(**DRIVE)

    def work(k: int) -> None:
        results[k] = insts[k].run(400, H, OUTPUTS)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=30)
    for k in range(2):
        assert k in results, f"thread {k} failed"
        assert_bit_identical(results[k], expected, f"thread {k}")


# ---------------------------------------------------------------------------------------
# The CS solver is the documented one: RK4 in equal sub-steps no longer than solver_step


def rk4_reference(p: dict[str, float], x: np.ndarray, u: np.ndarray, h: float, solver_step: float) -> np.ndarray:
    """One communication step of classical RK4 in n = ceil(h / solver_step) equal
    sub-steps, inputs held (the documented CS algorithm), in Python."""
    A, B = ref.linear_system(p)
    b = B @ ref.clip_inputs(p, u)
    n = max(1, math.ceil(h / solver_step - 1e-9))
    dt = h / n
    for _ in range(n):
        k1 = A @ x + b
        k2 = A @ (x + dt / 2 * k1) + b
        k3 = A @ (x + dt / 2 * k2) + b
        k4 = A @ (x + dt * k3) + b
        x = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return x


@pytest.mark.parametrize(
    ("h", "solver_step"),
    [(1e-3, 1e-3), (0.0105, 1e-3), (2.5e-3, 1e-3), (1e-3, 2.5e-4), (7e-4, 1e-3)],
    ids=["1-substep", "11-substeps", "3-substeps", "4-substeps", "short-step"],
)
@pytest.mark.parametrize("architecture", [ref.MECHANICAL, ref.STEER_BY_WIRE], ids=["Mechanical", "SteerByWire"])
def test_cs_step_is_rk4_with_equal_substeps(
    importer: Importer, sbw_md: ModelDescription, h: float, solver_step: float, architecture: int
) -> None:
    """The FMU's CS trajectory equals a Python RK4 with the documented sub-step rule to
    rounding (1e-10 relative): a different sub-step count or method differs by far more
    (the mechanical column's fast mode has h lambda ~ -1.2 at 1 ms)."""
    overrides = {"architecture": architecture, "solver_step": solver_step}
    p = ref.parameters(sbw_md, **overrides)
    inst = importer.open(parameters=overrides)
    u = np.array([1.0, 20.0, -0.4, 0.5])  # u1 beyond u_max: the clip is part of it
    inst.set(**dict(zip(ref.INPUTS, u)))
    x = np.zeros(6)
    for k in range(30):
        inst.step(h)
        x = rk4_reference(p, x, u, h, solver_step)
        actual = np.array(inst.get(*ref.STATES))
        scale = np.maximum(np.abs(x), 1e-12)
        assert np.all(np.abs(actual - x) <= 1e-10 * scale + 1e-15), (
            f"step {k}: FMU {actual} vs RK4 {x}"
        )


def test_start_time_is_honoured(importer: Importer) -> None:
    inst = importer.instantiate()
    inst.fmu.setupExperiment(startTime=1.5)
    inst.fmu.enterInitializationMode()
    inst.fmu.exitInitializationMode()
    refused(lambda: inst.fmu.doStep(0.0, H))
    inst.time = 1.5
    inst.set(**DRIVE)
    out = inst.run(10, H, OUTPUTS)
    assert inst.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(1.51)
    # time-invariant model: the same trajectory as from t = 0 (to rounding: the sub-step
    # is computed from times near 1.5, not near 0)
    np.testing.assert_allclose(out, clean_run(importer, 10), rtol=1e-9, atol=1e-15)


def test_initial_states_from_start_values(importer: Importer, sbw_md: ModelDescription) -> None:
    """States are initial="exact": values set in initialization mode are the initial state,
    and delta_f (calculated) follows at once."""
    inst = importer.instantiate()
    inst.fmu.setupExperiment(startTime=0.0)
    inst.fmu.enterInitializationMode()
    x0 = {"theta1": 0.3, "omega1": -1.0, "theta2": 0.4, "omega2": 0.5, "i1": 2.0, "i2": -3.0}
    inst.set(**x0)
    assert inst.get("delta_f") == [pytest.approx(0.4 / 20.0, rel=1e-15)]
    inst.fmu.exitInitializationMode()
    assert inst.get(*ref.STATES) == list(x0.values())
    p = ref.parameters(sbw_md)
    x = rk4_reference(p, np.array(list(x0.values())), np.zeros(4), H, p["solver_step"])
    inst.step(H)
    np.testing.assert_allclose(inst.get(*ref.STATES), x, rtol=1e-10, atol=1e-15)


def test_zero_length_value_arrays_accepted(importer: Importer) -> None:
    """nvr = 0 with NULL arrays is a valid call (nothing to do)."""
    inst = importer.open()
    f = inst.fmu
    assert f.fmi2GetReal(f.component, None, 0, None) == 0
    assert f.fmi2SetReal(f.component, None, 0, None) == 0
    assert f.fmi2GetInteger(f.component, None, 0, None) == 0


def test_rollback_after_discard_with_fmu_state(importer: Importer) -> None:
    """The master's usual recovery from fmi2Discard: restore the state taken before the
    failed step (fmi2SetFMUstate is allowed in StepFailed) and go on."""
    inst = importer.open()
    inst.set(**DRIVE)
    inst.run(3, H, OUTPUTS)
    state = inst.fmu.getFMUstate()
    inst.set(J1=1e-6, K1=1e308)
    with pytest.raises(FMICallException) as info:
        inst.fmu.doStep(inst.time, H)
    assert info.value.status == 2
    inst.fmu.setFMUstate(state)
    assert inst.get("J1", "K1", "T_hum") == [0.04, 0.0, DRIVE["T_hum"]]
    after = inst.run(5, H, OUTPUTS)
    assert_bit_identical(after, clean_run(importer, 8)[3:], "after rollback from StepFailed")
    inst.fmu.freeFMUstate(state)
