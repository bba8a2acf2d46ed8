"""The subtype table (robot/p2os/subtypes.py) against the factors of docs/p2os.md sect. 9."""
import math

import pytest

from robot.p2os.subtypes import subtype_params


# sect. 9, typed from the reference: subtype -> (DistConvFactor, AngleConvFactor, VelConvFactor,
# DiffConvFactor, Vel2Divisor, MaxVelocity, MaxRVelocity)
REFERENCE_SUBTYPES = {
    "p3dx-sh": (1.0, 0.001534, 1.0, 0.0056, 20, 2200, 500),
    "p3dx": (0.485, 0.001534, 1.0, 0.0056, 20, 2200, 500),
}


@pytest.mark.parametrize("name", sorted(REFERENCE_SUBTYPES))
def test_subtype_table_holds_the_references_factors(name):
    p = subtype_params(name.upper())              # ARIA lower-cases the SYNC2 subtype
    assert (p.dist_mm, p.angle_rad, p.vel_mm_s, p.diff_conv, p.vel2_divisor, p.trans_vel_top,
            p.rot_vel_top) == REFERENCE_SUBTYPES[name]
    assert p.angle_rad == pytest.approx(2 * math.pi / 4096, rel=1e-3)


def test_unknown_subtype_names_the_known_ones():
    with pytest.raises(KeyError, match="p3dx-sh, p3dx"):
        subtype_params("p3at-sh")
