"""Inertia: full tensors, the parallel-axis theorem, principal axes and combination.

References are direct sums over point masses, ``J_p = sum m (|r - p|^2 I - (r - p)(r - p)^T)``,
computed here with NumPy independently of the library. Tensor round-off is measured
against the tensor's trace (the sum of m |r - p|^2 terms, times 2), which bounds every
entry: each term is computed with a few roundings, so entries agree to ~EPS * trace
times a small factor.
"""

from __future__ import annotations

import copy
import math
import pickle

import numpy as np
import pytest
from foundation_strategies import EPS, NAMESPACE, PROPERTY, max_abs
from hypothesis import assume, given
from hypothesis import strategies as st

from rigidmotion import (
    Inertia,
    InvalidTypeError,
    InvalidValueError,
    MassPropertiesError,
    NonFiniteError,
    Vector,
)

_position_coordinate = st.floats(min_value=-2.0, max_value=2.0)
positions = st.builds(Vector, _position_coordinate, _position_coordinate, _position_coordinate)
point_masses = st.floats(min_value=0.1, max_value=10.0)


@st.composite
def mass_groups(draw, min_size=4, max_size=6):
    """(masses, positions) of a rigid cluster that is not (nearly) collinear."""
    n = draw(st.integers(min_value=min_size, max_value=max_size))
    masses = draw(st.lists(point_masses, min_size=n, max_size=n))
    points = draw(st.lists(positions, min_size=n, max_size=n))
    eigenvalues = np.linalg.eigvalsh(_direct_tensor(masses, points, _direct_cg(masses, points)))
    assume(eigenvalues[0] > 1e-6 * eigenvalues[2])  # well away from a rod (singular)
    return masses, points


def _direct_cg(masses, points) -> np.ndarray:
    m = np.asarray(masses)
    return (m[:, None] * np.asarray(points)).sum(axis=0) / m.sum()


def _direct_tensor(masses, points, about) -> np.ndarray:
    tensor = np.zeros((3, 3))
    for m, r in zip(masses, points, strict=True):
        d = np.asarray(r) - np.asarray(about)
        tensor += m * (d.dot(d) * np.eye(3) - np.outer(d, d))
    return tensor


# ---------------------------------------------------------------------- construction
def test_principal_moments_form_is_a_diagonal_tensor():
    inertia = Inertia(2.0, Vector(0, 0, 1), (1.0, 2.0, 2.5))
    assert inertia.mass == 2.0
    assert inertia.cg == Vector(0.0, 0.0, 1.0)
    assert inertia.tensor.tolist() == [[1.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.5]]
    assert inertia.moments == Vector(1.0, 2.0, 2.5)
    assert inertia.is_diagonal()
    assert inertia.tensor_tuple == (1.0, 0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 2.5)
    assert type(inertia.mass) is float


def test_products_of_inertia_sign_convention():
    # Four unit masses in the plane x = y: Ixy = sum m x y = 2 (positive convention),
    # so the tensor entry J[0, 1] = -2; principal moments 2, 4, 6 (a planar body:
    # I1 + I2 = I3 exactly, the edge of the triangle inequality, which is allowed).
    points = [(1, 1, 0), (-1, -1, 0), (0, 0, 1), (0, 0, -1)]
    from_points = Inertia.from_point_masses([1, 1, 1, 1], points)
    from_products = Inertia.from_products(4.0, Vector(0, 0, 0), (4.0, 4.0, 4.0), (2.0, 0.0, 0.0))
    assert from_points.tensor.tolist() == [[4.0, -2.0, 0.0], [-2.0, 4.0, 0.0], [0.0, 0.0, 4.0]]
    assert from_points == from_products
    assert not from_points.is_diagonal()
    # Eigenvalues by LAPACK: backward stable, ~EPS * |J| each.
    assert from_points.principal_moments() == pytest.approx((2.0, 4.0, 6.0), abs=16 * EPS * 6.0)


@PROPERTY
@given(mass_groups())
def test_from_point_masses_matches_the_direct_sum(group):
    masses, points = group
    inertia = Inertia.from_point_masses(masses, points)
    cg = _direct_cg(masses, points)
    reference = _direct_tensor(masses, points, cg)
    assert inertia.mass == pytest.approx(sum(masses), rel=4 * EPS)
    # The CG is a mass-weighted mean of coordinates <= 2: a few EPS * 2 absolute.
    assert max_abs(inertia.cg, cg) <= 16 * EPS * 2.0
    assert max_abs(inertia.tensor, reference) <= 32 * EPS * np.trace(reference)


# ---------------------------------------------------------------------- parallel axes
@PROPERTY
@given(mass_groups(), positions)
def test_parallel_axis_theorem_with_products_of_inertia(group, point):
    masses, points = group
    inertia = Inertia.from_point_masses(masses, points)
    reference = _direct_tensor(masses, points, np.asarray(point))
    # J_p = J_cg + m (|d|^2 I - d d^T): both sides are sums of terms bounded by the
    # trace about p; each carries a few roundings.
    assert max_abs(inertia.about(point), reference) <= 32 * EPS * np.trace(reference)


def test_about_the_cg_is_the_tensor_and_shifts_are_quadratic():
    inertia = Inertia.from_products(3.0, Vector(1, 2, 3), (2.0, 3.0, 4.0), (0.1, -0.2, 0.3))
    assert inertia.about(Vector(1, 2, 3)).tolist() == inertia.tensor.tolist()
    shifted = inertia.about(Vector(1, 2, 5))  # d = (0, 0, 2): adds 3 * (4, 4, 0) on the diagonal
    assert shifted.diagonal().tolist() == [14.0, 15.0, 4.0]
    assert shifted[0, 1] == inertia.tensor[0, 1]  # no change: d_x d_y = 0


def _previous_shift_terms(m: float, dx: float, dy: float, dz: float) -> list[float]:
    """The row-major parallel-axis term as Inertia computed it before the theorem had one
    definition (the same float operations in the same order): the reference of bit-identity."""
    return [m * (dy * dy + dz * dz), -m * dx * dy, -m * dx * dz,
            -m * dx * dy, m * (dx * dx + dz * dz), -m * dy * dz,
            -m * dx * dz, -m * dy * dz, m * (dx * dx + dy * dy)]  # fmt: skip


def test_the_parallel_axis_theorem_has_one_definition_and_its_results_did_not_change():
    from rigidmotion import parallel_axis as theorem
    from rigidmotion.forcemodels import formulas

    assert formulas.parallel_axis is theorem.parallel_axis  # the force models' name for the same function
    assert formulas.parallel_axis_rate is theorem.parallel_axis_rate
    rng = np.random.default_rng(12)
    for _ in range(200):
        mass = float(rng.uniform(0.1, 50.0))
        cg, point = (Vector(*map(float, rng.normal(0.0, 2.0, 3))) for _ in range(2))
        inertia = Inertia.from_products(mass, cg, (2.0, 3.0, 4.0), (0.1, -0.2, 0.3))
        d = point - cg
        shift = _previous_shift_terms(mass, *d)
        expected = [a + b for a, b in zip(inertia.tensor.ravel().tolist(), shift, strict=True)]
        assert inertia.about(point).ravel().tolist() == expected  # bit for bit
        masses = [float(m) for m in rng.uniform(0.1, 5.0, 4)]
        points = [Vector(*map(float, rng.normal(0.0, 1.0, 3))) for _ in range(4)]
        combined = Inertia.from_point_masses(masses, points)
        terms = [_previous_shift_terms(m, *(p - combined.cg)) for m, p in zip(masses, points, strict=True)]
        assert combined.tensor.ravel().tolist() == [math.fsum(column) for column in zip(*terms, strict=True)]


# ---------------------------------------------------------------------- principal axes
@PROPERTY
@given(mass_groups())
def test_principal_axes_diagonalize_the_tensor(group):
    inertia = Inertia.from_point_masses(*group)
    axes = inertia.principal_axes()
    moments = inertia.principal_moments()
    tensor = inertia.tensor
    largest = moments[2]
    # LAPACK's symmetric eigensolver is backward stable: R^T J R is diagonal to
    # ~EPS |J| times a small dimension factor.
    assert max_abs(axes.T @ tensor @ axes, np.diag(moments)) <= 64 * EPS * largest
    assert max_abs(axes.T @ axes, np.eye(3)) <= 16 * EPS
    assert np.linalg.det(axes) == pytest.approx(1.0, abs=16 * EPS)  # a proper rotation
    assert list(moments) == sorted(moments)
    assert sum(moments) == pytest.approx(np.trace(tensor), rel=16 * EPS)


# ---------------------------------------------------------------------- combination
@PROPERTY
@given(st.lists(mass_groups(min_size=4, max_size=5), min_size=1, max_size=4))
def test_combine_equals_the_point_masses_taken_together(groups):
    parts = [Inertia.from_point_masses(*group) for group in groups]
    all_masses = [m for masses, _ in groups for m in masses]
    all_points = [p for _, points in groups for p in points]
    combined = Inertia.combine(parts)
    cg = _direct_cg(all_masses, all_points)
    reference = _direct_tensor(all_masses, all_points, cg)
    assert combined.mass == pytest.approx(sum(all_masses), rel=4 * EPS)
    # Positions up to 2: CG to a few EPS * 2; tensors to ~EPS * trace per term, with a
    # parallel-axis shift per part on top: 64 EPS * trace.
    assert max_abs(combined.cg, cg) <= 16 * EPS * 2.0
    assert max_abs(combined.tensor, reference) <= 64 * EPS * np.trace(reference)
    if len(parts) == 2:
        assert parts[0] + parts[1] == Inertia.combine(parts)


@PROPERTY
@given(mass_groups(), mass_groups(), mass_groups())
def test_combination_is_associative_and_commutative(a, b, c):
    ia, ib, ic = (Inertia.from_point_masses(*g) for g in (a, b, c))
    left = (ia + ib) + ic
    right = ia + (ib + ic)
    scale = np.trace(left.tensor)
    # Different shift orders: each a few roundings of size EPS * trace.
    assert max_abs(left.tensor, right.tensor) <= 64 * EPS * scale
    assert max_abs(left.cg, right.cg) <= 16 * EPS * 2.0
    assert max_abs((ib + ia).tensor, (ia + ib).tensor) <= 64 * EPS * scale


def test_equal_operands_all_count_and_inputs_are_not_mutated():
    a = Inertia(1.0, Vector(0, 0, 0), (1.0, 1.0, 1.0))
    twice = a + a
    assert twice.mass == 2.0
    assert twice.tensor.tolist() == (2.0 * a.tensor).tolist()
    parts = [a, a, a]
    thrice = Inertia.combine(parts)
    assert thrice.mass == 3.0
    assert parts == [a, a, a] and len(parts) == 3
    assert a == Inertia(1.0, Vector(0, 0, 0), (1.0, 1.0, 1.0))
    assert Inertia.combine(iter([a, a])).mass == 2.0  # any iterable


def test_combination_of_offset_bodies():
    # Two 2 kg bodies at z = +-1 with (1, 1, 0.5) about their own CGs: combined CG at 0,
    # Ixx = Iyy = 2 * (1 + 2 * 1^2) = 6, Izz = 2 * 0.5 = 1.
    a = Inertia(2.0, Vector(0, 0, 1), (1.0, 1.0, 0.5))
    b = Inertia(2.0, Vector(0, 0, -1), (1.0, 1.0, 0.5))
    total = a + b
    assert total.mass == 4.0 and total.cg == Vector(0.0, 0.0, 0.0)
    assert total.tensor.tolist() == [[6.0, 0.0, 0.0], [0.0, 6.0, 0.0], [0.0, 0.0, 1.0]]


def test_combine_rejects_bad_input():
    with pytest.raises(InvalidValueError, match="needs at least one Inertia"):
        Inertia.combine([])
    with pytest.raises(InvalidTypeError, match=r"needs Inertia objects, got 3\.0"):
        Inertia.combine([Inertia(1.0), 3.0])
    with pytest.raises(TypeError):
        Inertia(1.0) + 1.0


# ---------------------------------------------------------------------- validation
@pytest.mark.parametrize(
    ("kwargs", "error", "message"),
    [
        ({"mass": 0.0}, MassPropertiesError, r"mass must be > 0, got 0.0"),
        ({"mass": -2}, MassPropertiesError, r"mass must be > 0, got -2.0"),
        ({"mass": math.nan}, NonFiniteError, r"mass must be finite, got nan"),
        ({"mass": "1"}, InvalidTypeError, r"mass must be a real number, got '1' \(str\)"),
        ({"mass": True}, InvalidTypeError, r"mass must be a real number, got True \(bool\)"),
        (
            {"tensor": (1.0, 1.0, -1.0)},
            MassPropertiesError,
            r"positive definite, got eigenvalues \(-1, 1, 1\)",
        ),
        ({"tensor": (1.0, 1.0, 0.0)}, MassPropertiesError, r"positive definite, got eigenvalues \(0, 1, 1\)"),
        (
            {"tensor": [[1, 1.5, 0], [1.5, 1, 0], [0, 0, 1]]},
            MassPropertiesError,
            r"positive definite, got eigenvalues \(-0.5, 1, 2.5\)",
        ),
        (
            {"tensor": (1.0, 1.0, 3.0)},
            MassPropertiesError,
            r"triangle inequality I1 \+ I2 >= I3: \(1, 1, 3\)",
        ),
        (
            {"tensor": [[2, 0.1, 0], [0, 2, 0], [0, 0, 2]]},
            MassPropertiesError,
            r"must be symmetric, got \[\[2.0, 0.1, 0.0\], \[0.0, 2.0, 0.0\], \[0.0, 0.0, 2.0\]\]",
        ),
        ({"tensor": (1.0, math.inf, 1.0)}, NonFiniteError, r"tensor must be finite, got .*inf"),
        ({"tensor": (1.0, 2.0)}, InvalidValueError, r"3x3 matrix or 3 principal moments, got shape \(2,\)"),
        ({"tensor": "diag"}, InvalidTypeError, r"3x3 matrix or 3 principal moments, got 'diag'"),
        ({"tensor": [[1, 0], [0, 1, 2]]}, InvalidTypeError, r"3x3 matrix or 3 principal moments"),
        ({"cg": "0 0 0"}, InvalidTypeError, r"cg must be a Vector, got the string '0 0 0'"),
        ({"cg": (0, math.nan, 0)}, NonFiniteError, r"Vector.y must be finite, got nan"),
    ],
)
def test_non_physical_mass_properties_are_rejected(kwargs, error, message):
    arguments = {"mass": 1.0, "cg": Vector(0, 0, 0), "tensor": (1.0, 1.0, 1.0)} | kwargs
    with pytest.raises(error, match=message):
        Inertia(**arguments)


def test_point_mass_input_is_validated():
    with pytest.raises(MassPropertiesError, match=r"point mass must be > 0, got 0\.0"):
        Inertia.from_point_masses([1.0, 0.0, 1.0], [(1, 0, 0), (0, 1, 0), (0, 0, 1)])
    with pytest.raises(InvalidValueError, match="got 2 masses but 3 positions"):
        Inertia.from_point_masses([1.0, 1.0], [(1, 0, 0), (0, 1, 0), (0, 0, 1)])
    with pytest.raises(InvalidValueError, match="at least one point mass"):
        Inertia.from_point_masses([], [])
    # Collinear masses (a rod) have a zero principal moment: not positive definite.
    with pytest.raises(MassPropertiesError, match="positive definite"):
        Inertia.from_point_masses([1.0, 1.0], [(0, 0, 1), (0, 0, -1)])


def test_realizability_tolerance_accepts_round_off_only():
    # A planar body rotated arbitrarily satisfies I1 + I2 = I3 only to round-off;
    # relative violations of 1e-12 of the trace are accepted, 1e-9 are not.
    # A rotation with rational entries (3-4-5 triangles), orthonormal to round-off.
    rotation = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])
    diag = np.diag([1.0, 2.0, 3.0])
    plate = rotation @ diag @ rotation.T
    Inertia(1.0, Vector(0, 0, 0), plate)
    with pytest.raises(MassPropertiesError, match="triangle inequality"):
        Inertia(1.0, Vector(0, 0, 0), rotation @ np.diag([1.0, 2.0, 3.0 + 1e-9]) @ rotation.T)


# ---------------------------------------------------------------------- protocol
def test_immutable_and_tensor_is_a_copy():
    inertia = Inertia(1.0, Vector(0, 0, 0), (1.0, 2.0, 2.0))
    with pytest.raises(AttributeError, match="immutable"):
        inertia.mass = 2.0
    with pytest.raises(AttributeError, match="immutable"):
        del inertia._mass
    assert not hasattr(inertia, "__dict__")
    tensor = inertia.tensor
    tensor[0, 0] = 99.0
    assert inertia.tensor[0, 0] == 1.0


@pytest.mark.parametrize(
    "inertia",
    [
        Inertia(2.0, Vector(0, 0, 1), (1.0, 1.0, 0.5)),
        Inertia.from_products(3.0, Vector(1, -2, 0.5), (2.0, 3.0, 4.0), (0.1, -0.2, 0.3)),
    ],
)
def test_repr_eval_pickle_copy_hash(inertia):
    assert eval(repr(inertia), NAMESPACE) == inertia
    assert pickle.loads(pickle.dumps(inertia)) == inertia
    assert copy.copy(inertia) == inertia
    assert copy.deepcopy(inertia) == inertia
    assert hash(eval(repr(inertia), NAMESPACE)) == hash(inertia)
    assert {inertia: 1}[pickle.loads(pickle.dumps(inertia))] == 1
    assert inertia != 3.0
    assert (inertia == None) is False  # noqa: E711
