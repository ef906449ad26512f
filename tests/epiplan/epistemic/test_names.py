"""Names of robots, particles and atoms: the paper's forms, built with del_core's classes."""

from __future__ import annotations

import pytest

from del_core import parse
from epiplan.epistemic.names import TeamShape
from epiplan.errors import EpiplanError


def test_atoms_parse_back_to_themselves():
    shape = TeamShape(3)
    for atom in (shape.track(2, 3, owner=1), shape.anchor(3, 2), shape.particles_meet(1, 3, 1),
                 shape.in_range_of_particle(1, 3, 1), shape.connected(2, 1)):
        assert parse(str(atom)) == atom


def test_particle_names_separate_indices_from_ten_robots_on():
    assert TeamShape(9).particle(1, 9, 2) == "p19_2"
    big = TeamShape(12)
    assert big.particle(1, 12, 2) == "p1_12_2"
    assert big.particle(11, 2, 2) == "p11_2_2"
    assert len({big.particle(i, j, 1) for i in big.robots for j in big.robots}) == 144


def test_the_common_belief_set_and_the_anchor_name_the_same_particles():
    shape = TeamShape(3)
    assert shape.common_belief_set(2, 1) == ("p21_1", "p22_1", "p23_1")
    assert shape.anchor(2, 1).args == ("A2", "p21_1", "p22_1", "p23_1")


def test_every_copy_of_a_track_atom_is_listed():
    assert TeamShape(2).track_keys(2, 1) == ("track(A2,p12_1)", "track(A2,p22_1)")


@pytest.mark.parametrize(("robots", "behaviours", "message"), [
    (1, 3, "at least 2 robots, not 1"),
    (True, 3, "at least 2 robots, not True"),
    (2, 1, "at least 2 behaviours per robot, not 1"),
])
def test_bad_shapes_are_refused(robots, behaviours, message):
    with pytest.raises(EpiplanError, match=message):
        TeamShape(robots, behaviours)


def test_unknown_robots_and_behaviours_name_the_range():
    shape = TeamShape(2)
    with pytest.raises(EpiplanError, match=r"failure: no robot 3 in a team of 2 \(robots are "
                                           r"numbered 1 to 2\)"):
        shape.check_robot(3, "failure")
    with pytest.raises(EpiplanError, match="no behaviour 0"):
        shape.check_behaviour(0)
