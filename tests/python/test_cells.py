"""Cells: presets, random cells against the C++ ones, check_cell and its errors."""
import numpy as np
import pytest

import bubbles
from conftest import same_bits


@pytest.mark.parametrize("kind", ["convex", "concave", "thin", "twisted"])
@pytest.mark.parametrize("seed", [1, 7, 12345])
def test_random_cell_is_the_cpp_cell(reference, kind, seed):
    cell = bubbles.random_cell(kind, seed)
    assert cell.shape == (8, 3) and cell.dtype == np.float64
    assert same_bits(cell, reference("cell", kind, seed)["cell"])


def test_cell_kinds_lists_the_library_kinds():
    assert bubbles.CELL_KINDS[:4] == ("convex", "concave", "thin", "twisted")
    for kind in bubbles.CELL_KINDS:
        assert bubbles.check_cell(bubbles.random_cell(kind, 3)).ok, kind


def test_unit_cube_and_presets():
    cube = bubbles.unit_cube()
    assert np.array_equal(cube[6], [1, 1, 1]) and np.array_equal(cube[0], [0, 0, 0])
    check = bubbles.check_cell(cube)
    assert check.ok and check.defect == bubbles.CellDefect.none and check.volume == pytest.approx(1)
    assert bubbles.bounding_volume(cube) == pytest.approx(1, abs=1e-15)
    for name in bubbles.PRESETS:
        assert bubbles.preset_cell(name).shape == (8, 3)
    assert np.array_equal(bubbles.trilinear(cube, 0.25, 0.5, 0.75), [0.25, 0.5, 0.75])


def test_check_cell_defects_and_require_valid_cell():
    cube = bubbles.unit_cube()
    inverted = cube[[1, 0, 3, 2, 5, 4, 7, 6]]  # mirrored in u: negative orientation
    check = bubbles.check_cell(inverted)
    assert check.defect == bubbles.CellDefect.inverted and not check
    assert check.volume == pytest.approx(-1)
    with pytest.raises(bubbles.InvalidCell) as e:
        bubbles.require_valid_cell(inverted)
    assert str(e.value) == check.message
    flat = cube.copy()
    flat[:, 2] = 0
    assert bubbles.check_cell(flat).defect == bubbles.CellDefect.degenerate


def test_parse_cell_and_its_error():
    cube = bubbles.unit_cube()
    text = " ".join(str(x) for x in cube.ravel())
    assert np.array_equal(bubbles.parse_cell(text), cube)
    with pytest.raises(bubbles.InvalidInput, match="mycell"):
        bubbles.parse_cell("0 0 zero", "mycell")


def test_errors_are_mapped_with_the_library_message(reference):
    with pytest.raises(bubbles.InvalidInput) as e:
        bubbles.random_cell("bogus", 1)
    assert isinstance(e.value, ValueError) and isinstance(e.value, bubbles.Error)
    assert str(e.value) == reference.error("cell", "bogus", 1)


def test_bad_cell_shapes_are_clear_errors():
    with pytest.raises(bubbles.InvalidInput, match=r"cell: expected an array of shape \(8, 3\)"):
        bubbles.check_cell(np.zeros((7, 3)))
    with pytest.raises(bubbles.InvalidInput, match=r"got shape \(24,\)"):
        bubbles.bounding_volume(np.zeros(24))
    with pytest.raises(TypeError):
        bubbles.check_cell("not a cell")


@pytest.mark.parametrize("kind,seed", [("concave", 5), ("twisted", 2), ("thin", 4)])
def test_cell_helpers_are_bit_identical_to_cpp(reference, kind, seed):
    cell = bubbles.random_cell(kind, seed)
    ref = reference("extras", kind, seed)
    check = bubbles.check_cell(cell)
    assert same_bits([check.volume, int(check.defect)], ref["check"])
    assert same_bits(bubbles.refined_control_positions(cell, 2), ref["control"])
    roles = bubbles.vertex_roles(cell)
    assert roles.dtype == np.uint8 and np.array_equal(roles, ref["roles"])
    assert same_bits(bubbles.spline_bubble(cell, 2)[0], ref["spline"])
    assert same_bits(bubbles.trilinear(cell, 0.25, 0.5, 0.75), ref["trilinear"])
    assert same_bits(bubbles.seed_box(cell[0], (0.3, 0.2, 0.1)), ref["box"])
