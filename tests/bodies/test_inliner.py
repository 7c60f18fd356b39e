"""The source inliner (``bodies/inliner.py``) and the fused rates it generates.

The generated ``FusedRates.rates`` must give the results of the function it is written
from (``__wrapped__``: the same source, calling the kernels) to the bit, sign of zero
included, on every path: the attitude chart at ``theta = 0``, in its series range and
above it, ``theta`` parallel to ``omega``; principal and full tensors, a variable tensor
with its rate, an offset CG and force location, gravity constant or a model, a rail.
"""

from __future__ import annotations

import ast
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rigidmotion import ForceMomentSystem, Inertia, InertiaRate, InvalidValueError, RigidBodyState, Vector
from rigidmotion.bodies import equations as equations_module
from rigidmotion.bodies import kernels
from rigidmotion.bodies.constraints import LaunchRail
from rigidmotion.bodies.equations import FusedRates, SixDoFEquations
from rigidmotion.bodies.inliner import inline_calls, inlined_source

# ---------------------------------------------------------------------------------------------------------
# toy kernels (module level, so that their source is on disk)

LIMIT = 0.25


def clamp_sign(x, y):
    """Early returns in nested branches, a module-level number, statements after the ``if``."""
    s = x * y
    if s < LIMIT:
        if s < -LIMIT:
            return -1.0, s
        s = s + 1.0
    else:
        return 1.0, math.sqrt(s)
    r = s * 2.0
    return r, s


def square_plus(a, b):
    a = a * a  # assigns its parameter: the argument must not be substituted
    return a + b


def nested(p, q):
    u, v = clamp_sign(p, q)  # a kernel calling a kernel
    return square_plus(u, v)


def uses_kernel_in_test(p):
    if abs(clamp_sign(p, p)[0]) > 0.5:  # a call inside an expression: left as a call
        return p
    return -p


def caller(x, y, items):
    a, b = clamp_sign(x, y)
    c = square_plus(next(items), next(items))  # evaluated once each, in order
    d = nested(a + 1.0, y)
    e = uses_kernel_in_test(x)
    return a, b, c, d, e


NEGATIVE = -1.0


def signed_square(x):
    """A negative module-level number under a power: -1.0 ** 2 would be -(1.0 ** 2)."""
    return NEGATIVE**2 + x


def uses_signed_square(x):
    y = signed_square(x)
    return y


def looping(n):
    for i in range(n):
        if i > 2:
            return i
    return -1


def calls_looping(n):
    return looping(n)


def no_return(x):
    if x > 0.0:
        return x


def calls_no_return(x):
    y = no_return(x)
    return y


def countdown(n):
    if n <= 0.0:
        return 0.0
    m = countdown(n - 1.0)  # recursive: the inner call is left as a call
    return m + 1.0


def calls_countdown(n):
    return countdown(n)


def clashing(x):
    square_plus_1_a = x  # the name the inliner would give square_plus's local
    return square_plus(square_plus_1_a, 1.0)


KERNELS = [clamp_sign, square_plus, nested, uses_kernel_in_test]


def calls_of(source: str, names: set[str]) -> list[str]:
    """The names among ``names`` that ``source`` still calls."""
    return [
        node.func.id for node in ast.walk(ast.parse(source))
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id in names
    ]  # fmt: skip


def same_bits(a, b) -> bool:
    """Equal to the bit, sign of zero included (``0.0 == -0.0`` is not enough)."""
    if isinstance(a, tuple | list):
        return len(a) == len(b) and all(same_bits(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float):
        return type(b) is float and a.hex() == b.hex()
    return a == b


finite = st.floats(-4.0, 4.0, allow_nan=False)


FAST_CALLER = inline_calls(caller, KERNELS)


@settings(max_examples=300, deadline=None)
@given(finite, finite, st.lists(finite, min_size=2, max_size=2))
def test_inlined_toy_caller_equals_the_original(x, y, pair):
    assert same_bits(FAST_CALLER(x, y, iter(pair)), caller(x, y, iter(pair)))


def test_inlined_toy_source_calls_no_kernel_at_statement_level():
    source = inlined_source(inline_calls(caller, KERNELS))
    assert calls_of(source, {"clamp_sign", "square_plus", "nested", "uses_kernel_in_test"}) == []
    assert calls_of(source, {"_inline_clamp_sign"}) == ["_inline_clamp_sign"]  # the one inside an expression
    assert "0.25" in source  # LIMIT written as its value


def test_inlined_function_keeps_its_identity():
    fast = inline_calls(caller, KERNELS)
    assert fast.__wrapped__ is caller
    assert (fast.__name__, fast.__qualname__) == (caller.__name__, caller.__qualname__)
    assert fast.__doc__ == caller.__doc__


def test_inliner_refuses_what_it_cannot_inline():
    with pytest.raises(InvalidValueError, match="looping: a return inside a For"):
        inline_calls(calls_looping, [looping])
    with pytest.raises(InvalidValueError, match="no_return: a path of it ends without return"):
        inline_calls(calls_no_return, [no_return])
    z = 1.0

    def closure(x):
        return clamp_sign(x, z)

    with pytest.raises(InvalidValueError, match="free variables"):
        inline_calls(closure, KERNELS)
    with pytest.raises(InvalidValueError, match=r"the caller has names \['square_plus_1_a'\]"):
        inline_calls(clashing, KERNELS)


def test_a_recursive_kernel_is_inlined_once_and_calls_itself():
    fast = inline_calls(calls_countdown, [countdown])
    assert calls_of(inlined_source(fast), {"_inline_countdown"}) == ["_inline_countdown"]
    assert [fast(float(n)) for n in range(4)] == [0.0, 1.0, 2.0, 3.0]


def test_without_source_the_original_is_used():
    namespace: dict = {}
    exec("def f(x):\n    return x + 1.0\n", namespace)  # no file, no linecache entry: no source
    assert inline_calls(namespace["f"], KERNELS) is namespace["f"]


# ---------------------------------------------------------------------------------------------------------
# the generated FusedRates.rates

RATE_KERNELS = {"chart_attitude", "chart_rate", "rotate", "principal_angular_acceleration", "holding_moment",
                "angular_acceleration"}  # fmt: skip


def test_fused_rates_are_generated_without_kernel_calls():
    source = inlined_source(FusedRates.rates)
    assert source is not None
    assert calls_of(source, RATE_KERNELS) == []
    for name in RATE_KERNELS:  # the kernels themselves (the compiled engine's) are untouched functions
        assert inlined_source(getattr(kernels, name)) is None
        assert getattr(kernels, name).__module__ == "rigidmotion.bodies.kernels"


unit = st.floats(-1.0, 1.0, allow_nan=False)
moderate = st.floats(-50.0, 50.0, allow_nan=False)
vec3 = st.tuples(moderate, moderate, moderate)


@st.composite
def thetas(draw, w):
    """theta at 0, in the series range (|theta|^2 < 4e-3), above it, or parallel to omega."""
    kind = draw(st.sampled_from(["zero", "series", "closed", "parallel"]))
    if kind == "zero":
        return (0.0, 0.0, 0.0)
    if kind == "parallel":
        s = draw(st.floats(-1.5, 1.5, allow_nan=False))
        return (s * w[0], s * w[1], s * w[2])
    scale = 0.03 if kind == "series" else 2.5
    return tuple(scale * draw(unit) for _ in range(3))


@st.composite
def cases(draw):
    w = draw(st.tuples(*[st.floats(-5.0, 5.0, allow_nan=False)] * 3))
    y = (*draw(vec3), *draw(vec3), *draw(thetas(w)), *w)
    q = [draw(unit) for _ in range(4)]
    norm = math.sqrt(sum(c * c for c in q)) or 1.0
    centre = [c / norm for c in q] if norm > 0.1 else [1.0, 0.0, 0.0, 0.0]
    # moments in [2, 3] and products within 0.1: the eigenvalues stay in [1.8, 3.2] (Gershgorin),
    # so every two sum to more than the third (a physical tensor)
    diagonal = [draw(st.floats(2.0, 3.0)) for _ in range(3)]
    off = [draw(st.floats(-0.1, 0.1)) for _ in range(3)] if draw(st.booleans()) else [0.0, 0.0, 0.0]
    tensor = ((diagonal[0], off[0], off[1]), (off[0], diagonal[1], off[2]), (off[1], off[2], diagonal[2]))
    cg = Vector(*draw(st.tuples(unit, unit, unit))) if draw(st.booleans()) else Vector(0.0, 0.0, 0.0)
    inertia = Inertia(draw(st.floats(0.5, 20.0)), cg, tensor)
    if draw(st.booleans()):  # a variable tensor with its rate (the J' w term)
        constant = inertia
        rate = InertiaRate(-0.1, Vector(0.0, 0.0, -0.01), [[-0.05 * c for c in row] for row in tensor])

        def inertia(t, state):
            return constant, rate

    force, moment = draw(vec3), draw(vec3)
    location = cg if draw(st.booleans()) else Vector(*draw(st.tuples(unit, unit, unit)))
    gravity = draw(st.sampled_from([None, "constant", "model"]))
    if gravity == "constant":
        gravity = Vector(0.0, 0.1, -9.81)
    elif gravity == "model":
        gravity = lambda r: Vector(0.0, 0.0, -9.81 * (1.0 - 1e-7 * r.z))  # noqa: E731
    rail = LaunchRail(Vector(0.1, 0.0, 1.0), 5.0) if draw(st.booleans()) else None
    return y, centre, inertia, force, location, moment, gravity, rail, draw(st.floats(0.0, 10.0))


@settings(max_examples=300, deadline=None)
@given(cases())
def test_generated_fused_rates_equal_the_original_to_the_bit(case):
    y, centre, inertia, force, location, moment, gravity, rail, t = case
    seen = []

    def forces(t, state):  # depends on the state, so that a wrong state shows in the rates
        seen.append(state)
        f = Vector(force[0] + 0.01 * state.velocity.x, force[1], force[2])
        return ForceMomentSystem(
            f, location, Vector(moment[0], moment[1] - 0.1 * state.angular_velocity.y, moment[2])
        )

    equations = SixDoFEquations(forces, inertia, gravity, rail)
    fused = FusedRates(equations, centre)
    original = FusedRates.rates.__wrapped__
    expected = original(fused, t, y)
    assert same_bits(fused.rates(t, y), expected)  # the chart array (12)
    assert same_bits(fused.specialized(t, y), expected)  # the variant of this case's options
    assert all(same_bits(tuple(seen[0]), tuple(other)) for other in seen[1:])
    s = (*y[0:6], *centre, *y[9:12])
    state = tuple.__new__(RigidBodyState, s)  # as the bodies build the callbacks' states
    expected = original(fused, t, s, state)
    assert same_bits(fused.rates(t, s, state), expected)  # the physical state (13)
    assert same_bits(fused.specialized(t, s, state), expected)
    OPTIONS_SEEN.add((fused.constant, fused.short, fused.gravity_model, fused.rail))


OPTIONS_SEEN: set = set()  # the options of the variants the test above compared


def test_every_variant_is_compared_and_leaves_out_the_tests_of_its_options():
    # every combination (short needs constant mass properties and no rail): 4 x 2 x 2 - 4 x 1 = 12
    combinations = {(c, s, g, r) for c in (False, True) for s in (False, True) for g in (False, True)
                    for r in (False, True) if not (s and (not c or r))}  # fmt: skip
    # 300 drawn cases; the rarest combination (constant, principal, no rail, a gravity model) is drawn
    # with probability 1/2 * 1/2 * 1/2 * 1/3 = 1/24 a case: missed by all 300 with probability 3e-6
    test_generated_fused_rates_equal_the_original_to_the_bit()
    assert combinations == OPTIONS_SEEN
    for options in combinations:
        source = inlined_source(equations_module._rates_for(options))
        for name in ("self.constant", "self.short", "self.gravity_model", "self.rail"):
            assert name not in source
        assert calls_of(source, RATE_KERNELS) == []
        general = "angular_acceleration_" in source.replace("principal_angular_acceleration_", "")
        assert general != options[1]  # the short form leaves out the general angular acceleration
        assert ("self.mass_properties(" in source) != options[0]
        assert ("self.gravity_at(" in source) == options[2]
        assert ("self.constraint.acceleration(" in source) == options[3]


def folded(flag, other):
    if flag.on:
        x = 1.0 if other.mode == "a" else 2.0
        return x + (3.0 if other.mode is None else 4.0)
    y = flag.value  # not known: left as it is
    if not flag.on:
        return y
    return -y  # dead after the if above


def test_known_attributes_fold_the_tests_they_decide():
    class Flags:
        def __init__(self, on, mode, value=5.0):
            self.on, self.mode, self.value = on, mode, value

    on = inline_calls(folded, [], {"flag.on": True, "other.mode": "a"})
    assert "flag.on" not in inlined_source(on) and "other.mode" not in inlined_source(on)
    assert on(Flags(True, "a"), Flags(True, "a")) == folded(Flags(True, "a"), Flags(True, "a")) == 5.0
    off = inline_calls(folded, [], {"flag.on": False})
    assert "-y" not in inlined_source(off) and "flag.value" in inlined_source(off)
    assert off(Flags(False, None), None) == 5.0
    with pytest.raises(InvalidValueError, match="parameter's attribute"):
        inline_calls(folded, [], {"nobody.on": True})
    with pytest.raises(InvalidValueError, match="parameter's attribute"):
        inline_calls(folded, [], {"flag.on": 1.5})


def spin_and_drag(t, state):
    v, w = state.velocity, state.angular_velocity
    return ForceMomentSystem(Vector(-0.1 * v.x, 2.0 - 0.2 * v.y, 30.0 - 0.3 * v.z), Vector(0.3, -0.1, 0.2),
                             Vector(0.2 - 0.05 * w.x, -0.1 * w.y, 0.05 * math.sin(t)))  # fmt: skip


@pytest.mark.parametrize("method", ["RK4", "RK45"])
def test_a_body_steps_to_the_bit_as_with_the_original_functions(method, monkeypatch):
    from rigidmotion import AngularVelocity, Quaternion, RigidBody
    from rigidmotion.bodies.body import _ChartBody

    tensor = ((2.0, 0.05, 0.0), (0.05, 2.5, -0.1), (0.0, -0.1, 3.0))

    def run():  # rates fast enough (|w| h > 0.063) that the chart leaves its series range
        start = RigidBodyState(Vector(0, 0, 10), Vector(20, 1, 5), Quaternion.from_euler(0.2, -0.4, 1.0),
                               AngularVelocity(3.0, -8.0, 20.0))  # fmt: skip
        inertia = Inertia(5.0, Vector(0.1, 0.0, -0.2), tensor)
        body = RigidBody(start, spin_and_drag, inertia, method=method, gravity=Vector(0, 0, -9.81))
        return [tuple(body.state) for _ in range(40) if body.step(0.01)]

    inlined_run = run()
    original = FusedRates.rates.__wrapped__
    monkeypatch.setattr(FusedRates, "rates", original)
    monkeypatch.setattr(equations_module, "_rates_for", lambda options: original)  # every variant
    monkeypatch.setattr(_ChartBody, "_recentre", _ChartBody._recentre.__wrapped__)
    assert same_bits(inlined_run, run())


def test_a_source_file_edited_since_import_is_not_used(tmp_path):
    import importlib.util

    path = tmp_path / "edited_kernels.py"
    text = "def twice(x):\n    return 2.0 * x\n\n\ndef caller(x):\n    y = twice(x)\n    return y\n"
    path.write_text(text)
    spec = importlib.util.spec_from_file_location("edited_kernels", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    fresh = inline_calls(module.caller, [module.twice])
    assert fresh is not module.caller and fresh(1.5) == 3.0  # the file is the running code: inlined
    path.write_text(text.replace("return y\n", "return y + 0.0\n"))
    assert inline_calls(module.caller, [module.twice]) is module.caller  # the caller's file changed
    path.write_text(text.replace("2.0 * x", "30.0 * x"))  # the same bytecode, another constant
    assert inline_calls(module.caller, [module.twice]) is module.caller  # the kernel's file changed


def test_a_negative_module_number_keeps_its_sign_under_a_power():
    # Written as a value, -1.0 would unparse as `-1.0 ** 2` (= -1.0); it must stay what it is.
    fast = inline_calls(uses_signed_square, [signed_square])
    assert calls_of(inlined_source(fast), {"signed_square"}) == []
    assert fast(0.5) == uses_signed_square(0.5) == 1.5


def test_a_decorated_method_is_generated_once_for_threads_looking_it_up_together():
    # 16 threads released together read the attribute of a class whose method is generated on first
    # look-up: one generation, and every thread gets that one function.
    import threading

    from rigidmotion.bodies.inliner import inlined

    class Toy:
        @inlined(clamp_sign, square_plus, nested, uses_kernel_in_test)
        def run(self, x, y, items):
            a, b = clamp_sign(x, y)
            c = square_plus(next(items), next(items))
            return a, b, c

    barrier = threading.Barrier(16)
    seen = []

    def look_up():
        barrier.wait()
        seen.append(Toy().run.__func__)

    threads = [threading.Thread(target=look_up) for _ in range(16)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(seen) == 16 and len({id(f) for f in seen}) == 1
    assert seen[0] is Toy.__dict__["run"] and inlined_source(seen[0]) is not None  # the generated one
    assert Toy().run(0.5, 0.25, iter([2.0, 3.0])) == (*clamp_sign(0.5, 0.25), square_plus(2.0, 3.0))
