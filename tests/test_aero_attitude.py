"""The panel method at any attitude: at zero sideslip it is the pitch-plane panel method,
and on a body of revolution a sideslip is an angle of attack turned by 90 deg about x."""

from __future__ import annotations

import numpy as np
import pytest

from trailblazer.aero import attitude, panel
from trailblazer.aero.pressure_laws import LawSet
from trailblazer.geometry.mesh import revolve
from trailblazer.geometry.pieces import PieceBody

# a blunted cone with a protruding nozzle: concave, so the shadow is ray cast
BODY = PieceBody((("sphere_nose", {"radius": 0.3, "tangent_half_angle_deg": 12.0}),
                  ("cone", {"half_angle_deg": 12.0, "end_radius": 0.8}),
                  ("nozzle", {"root_radius": 0.3, "length": 0.5, "exit_radius": 0.4})))
MESH = panel.face_geometry(revolve(BODY, 72, 36))
ALPHA = np.array([0.0, 10.0, 47.0, 90.0, 133.0, 170.0, 180.0])
REFERENCE = (1.0, np.pi * 0.64, 1.6)


@pytest.mark.parametrize("preset", ["note", "base_pressure"])
def test_zero_sideslip_is_the_pitch_plane_panel_method(preset):
    laws = LawSet.preset(preset, 8.0, 1.4)
    ours = attitude.coefficients(MESH, ALPHA, 0.0, laws, (REFERENCE[0], 0.0, 0.0),
                                 *REFERENCE[1:])
    ref = panel.coefficients(MESH, ALPHA, None, *REFERENCE, laws=laws)
    for key in ("CN", "CA", "Cm"):
        np.testing.assert_allclose(ours[key], ref[key], rtol=1e-9, atol=1e-12)
    # The revolved mesh is mirror-symmetric in its vertices but not in its triangles' diagonals,
    # so where a shadow edge cuts faces the lateral coefficients are of the order of the
    # facet error, not zero: up to about 1e-5 here, below the 1e-3 discretisation error of
    # this mesh's CN, CA, Cm (the capsule and flared-cone tests).
    for key in ("CY", "Cl", "Cn"):
        np.testing.assert_allclose(ours[key], 0.0, atol=1e-4)


def test_sideslip_is_angle_of_attack_turned_about_the_axis():
    """Turning the flow (cos b, 0, sin b) by 90 deg about x gives (cos b, -sin b, 0): the
    normal force becomes -CY and the pitching moment -Cn (the mesh has 72 = 4 x 18 rings
    of vertices, so the turn maps it onto itself)."""
    laws = LawSet.preset("note", 8.0, 1.4)
    beta = np.array([0.0, 10.0, 47.0, 80.0])
    side = attitude.coefficients(MESH, 0.0, beta, laws, (REFERENCE[0], 0.0, 0.0),
                                 *REFERENCE[1:])
    pitch = panel.coefficients(MESH, beta, None, *REFERENCE, laws=laws)
    np.testing.assert_allclose(side["CY"], -pitch["CN"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(side["Cn"], -pitch["Cm"], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(side["CA"], pitch["CA"], rtol=1e-9, atol=1e-12)
    # zero up to the triangles' mirror asymmetry (see the test above)
    np.testing.assert_allclose(side["CN"], 0.0, atol=1e-4)
    np.testing.assert_allclose(side["Cl"], 0.0, atol=1e-4)


def test_out_of_range_sideslip_is_refused():
    with pytest.raises(ValueError, match="beta_deg"):
        attitude.flow_direction(10.0, 95.0)
