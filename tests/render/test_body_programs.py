"""Bodies are drawn with one program per surface (a software rasteriser runs every branch of one
shared program for every pixel): each body keeps its own surface's look, and where two bodies
meet at the same depth the one listed first stays in front, as when one draw held them all."""

from __future__ import annotations

import numpy as np
import pytest

from domepilot.engine.render import FrameView, RenderSettings
from domepilot.engine.render.bodies import surface_variant
from domepilot.engine.render.view import BodyView

from .conftest import CAMERA_POSITION, CAMERA_ROTATION, world_direction

SETTINGS = RenderSettings(size_px=128)
WHERE = CAMERA_POSITION + 5e7 * world_direction((0.2, 0.3, -1.0))


def _frame(renderer_for, *bodies: BodyView) -> np.ndarray:
    view = FrameView(CAMERA_POSITION, CAMERA_ROTATION, bodies=bodies, stars=False)
    return renderer_for(SETTINGS).render(view).copy()


@pytest.mark.parametrize(("first", "second"), [("rocky", "gas"), ("earth", "ice"), ("gas", "earth")])
def test_the_body_listed_first_wins_a_tie_across_surfaces(renderer_for, first, second):
    a = BodyView("A", WHERE, 1.5e7, (0.8, 0.4, 0.2), first)
    b = BodyView("B", WHERE, 1.5e7, (0.3, 0.5, 0.9), second)
    alone_a, alone_b = _frame(renderer_for, a), _frame(renderer_for, b)
    drawn = alone_a.max(axis=-1) > 0
    assert drawn.sum() > 200                                  # a disc, not a dot
    assert np.abs(alone_a.astype(int) - alone_b).max() > 40   # two different surfaces
    assert np.array_equal(_frame(renderer_for, a, b), alone_a)
    assert np.array_equal(_frame(renderer_for, b, a), alone_b)


def test_draw_order_is_the_list_order_not_grouped_by_surface(renderer_for):
    # rocky, gas, rocky: the gas body is in front where it ties with the second rocky one.
    elsewhere = BodyView("X", CAMERA_POSITION + 5e7 * world_direction((-0.3, 0.1, -1.0)), 1e7,
                         (0.6, 0.6, 0.6), "rocky")
    gas = BodyView("G", WHERE, 1.5e7, (0.3, 0.5, 0.9), "gas")
    rocky = BodyView("R", WHERE, 1.5e7, (0.8, 0.4, 0.2), "rocky")
    assert not np.array_equal(_frame(renderer_for, elsewhere, rocky), _frame(renderer_for, elsewhere, gas))
    assert np.array_equal(_frame(renderer_for, elsewhere, gas, rocky), _frame(renderer_for, elsewhere, gas))


def test_every_surface_has_its_program_and_an_unknown_one_is_rocky():
    from domepilot.engine.render.bodies import SURFACE_CODES

    assert {s: surface_variant(c) for s, c in SURFACE_CODES.items()} == {
        "sun": "SURFACE_EMISSIVE", "star": "SURFACE_EMISSIVE", "earth": "SURFACE_EARTH",
        "gas": "SURFACE_GAS", "ice": "SURFACE_ICE", "rocky": "SURFACE_ROCKY"}
    assert surface_variant(9.0) == "SURFACE_ROCKY"
