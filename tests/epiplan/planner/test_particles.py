"""Particles: the rendezvous pull after tau, the GAP readings."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from epiplan.contract import Message
from epiplan.geometry.occupancy import log_odds
from epiplan.planner import TeamConfig
from epiplan.planner.contact import Contact
from epiplan.planner.particles import (
    ParticleCache,
    advance,
    predicted_frontier,
    rendezvous_weights,
    reset,
)

CONFIG = TeamConfig()


def contact_at(positions, config: TeamConfig = CONFIG, free_rows=slice(0, 60)) -> Contact:
    """A contact on the 50 m map with the lower rows known free and the rest unknown: a long
    frontier along y = 30 m pulls every particle north."""
    grid = np.zeros((100, 100))
    grid[free_rows] = log_odds(0.12)
    hits = np.zeros((100, 100), dtype=bool)
    messages = [Message(j + 1, 0.0, np.array([*p, 0.0]), 2.0, 1, None, False, grid, hits, (),
                        frozenset()) for j, p in enumerate(positions)]
    return Contact.from_messages(config, 0.0, messages)


def run_apart(contact: Contact, seconds: float, config: TeamConfig = CONFIG, anchor: int = 1,
              start: float = 0.0, until=None):
    """The particles after each step of ``seconds`` apart, from t_r = ``start``; with ``until``,
    only up to the first step whose particles it holds for."""
    particles = reset(contact, 3)
    speeds = np.array([config.behaviour_speeds] * len(contact.poses))
    history = []
    for tick in range(round(seconds / config.time_step)):
        particles = advance(particles, anchor=anchor, time=start + (tick + 1) * config.time_step,
                            tick=tick, speeds=speeds, connected=False, config=config)
        history.append(particles)
        if until is not None and until(particles):
            break
    return history


def test_the_weights_repel_before_tau_and_ramp_to_rendezvous_after():
    assert rendezvous_weights(0.0, CONFIG) == (3.0, -1.0)
    frontier, teammates = rendezvous_weights(CONFIG.rendezvous_threshold + 1.0, CONFIG)
    assert teammates == CONFIG.rendezvous_weight_max and frontier < 3.0


def test_the_schedule_of_phi_i_before_at_and_after_tau():
    tau = CONFIG.rendezvous_threshold
    # before tau: (beta_1, -|beta_2|), the configured weights, whatever t_r
    for t_r in (0.0, tau / 2, tau - 1e-9):
        assert rendezvous_weights(t_r, CONFIG) == (CONFIG.frontier_weight,
                                                   -CONFIG.teammate_weight)
    other = dataclasses.replace(CONFIG, frontier_weight=2.0, teammate_weight=0.5)
    assert rendezvous_weights(1.0, other) == (2.0, -0.5)
    # at tau: neutral (k = 0), the frontier still at full weight
    assert rendezvous_weights(tau, CONFIG) == (3.0, 0.0)
    # after it, by hand: k = (t_r - tau) / 0.1 s, beta_2 = k 1.01^k, beta_1 = 3 x 0.99^k
    frontier, teammates = rendezvous_weights(tau + 0.3, CONFIG)
    assert teammates == pytest.approx(3 * 1.01**3) and frontier == pytest.approx(3 * 0.99**3)
    assert rendezvous_weights(tau + 0.1, CONFIG)[1] == pytest.approx(1.01)


def test_the_rendezvous_weight_grows_to_its_cap_as_the_frontier_weight_decays():
    tau = CONFIG.rendezvous_threshold
    times = tau + np.r_[0.0, np.geomspace(0.01, 1e6, 200)]
    weights = np.array([rendezvous_weights(t, CONFIG) for t in times])
    assert np.all(np.isfinite(weights))
    assert np.all(np.diff(weights[:, 1]) >= 0) and np.all(weights[:, 1] > -1e-12)
    assert np.all(weights[:, 1] <= CONFIG.rendezvous_weight_max)
    assert weights[-1, 1] == CONFIG.rendezvous_weight_max  # the cap, reached and held
    assert np.all(np.diff(weights[:, 0]) <= 0) and np.all(weights[:, 0] >= 0)
    assert rendezvous_weights(tau + 20.0, CONFIG)[0] == pytest.approx(3 * 0.99**200)
    capped = dataclasses.replace(CONFIG, rendezvous_weight_max=2.0)
    assert rendezvous_weights(tau + 1.0, capped)[1] == 2.0
    uncapped = dataclasses.replace(CONFIG, rendezvous_weight_max=20.0)
    assert rendezvous_weights(tau + 1.0, uncapped)[1] == pytest.approx(10 * 1.01**10)


def test_anchor_particles_40_m_apart_meet_soon_after_tau_against_the_frontier_pull():
    """Acceptance: after t_r passes tau, two anchor particles 40 m apart come within
    communication range within 40 / v_min + 10 s, though the frontier still pulls them."""
    contact = contact_at([(5.0, 10.0), (45.0, 10.0)])
    slowest = CONFIG.particle_speed_factor * min(CONFIG.behaviour_speeds)
    budget = 40.0 / slowest + 10.0
    for anchor in (1, 3):

        def gap(particles, anchor=anchor) -> float:
            return np.linalg.norm(particles.position(1, anchor) - particles.position(2, anchor))

        history = run_apart(contact, budget, anchor=anchor, start=CONFIG.rendezvous_threshold,
                            until=lambda particles: gap(particles) <= CONFIG.communication_range)
        assert min(gap(particles) for particles in history) <= CONFIG.communication_range, anchor


@pytest.mark.parametrize("pull", ["geodesic", "straight"])
def test_four_particles_in_two_pairs_meet(pull):
    """Two pairs of anchor particles 35 m apart: after tau the geodesic pull to the centroid
    brings all four within the meeting distance; the straight inverse-square pull is ruled by
    the nearest teammate, so each pair stays a cluster of its own."""
    config = dataclasses.replace(CONFIG, robots=4, rendezvous_pull=pull)
    contact = contact_at([(5.0, 10.0), (6.0, 10.0), (40.0, 10.0), (41.0, 10.0)], config)

    def spread(particles) -> float:
        positions = particles.positions[:, 0]
        return np.linalg.norm(positions[:, None] - positions[None], axis=2).max()

    history = run_apart(contact, 60.0, config, start=config.rendezvous_threshold,
                        until=lambda particles: spread(particles) <= config.meeting_distance)
    assert (min(map(spread, history)) <= config.meeting_distance) == (pull == "geodesic")


def test_particles_sweep_the_frontier_they_are_pulled_to():
    contact = contact_at([(20.0, 10.0), (30.0, 10.0)])
    history = run_apart(contact, 10.0)
    assert history[-1].seen.sum() > contact.known.sum()
    assert history[-1].position(1, 1)[1] > 10.0  # pulled north, toward the frontier


@pytest.mark.parametrize("reading", ["paper", "behaviour"])
def test_both_gap_readings_agree_on_the_anchor_particles(reading):
    contact = contact_at([(20.0, 10.0), (30.0, 10.0)])
    config = dataclasses.replace(CONFIG, gap_reading=reading)
    first = run_apart(contact, 1.0, config)[-1]
    paper = run_apart(contact, 1.0, CONFIG)[-1]
    assert np.allclose(first.positions[:, 0], paper.positions[:, 0])


def test_a_cache_returns_the_same_particles():
    contact = contact_at([(20.0, 10.0), (30.0, 10.0)])
    particles = reset(contact, 3)
    speeds = np.array([CONFIG.behaviour_speeds] * 2)
    cache = ParticleCache()
    step = {"anchor": 1, "time": 0.25, "tick": 0, "speeds": speeds, "connected": False,
            "config": CONFIG}
    cached = advance(particles, cache=cache, **step)
    assert advance(particles, cache=cache, **step) is cached
    assert np.array_equal(advance(particles, **step).positions, cached.positions)


def test_no_frontier_inside_a_known_outline_even_where_particles_predict_seen():
    """The outline of an obstacle is known and its inside unseen (unknown, so reachable): a
    particle's predicted scan sweeps the inside, which then holds frontier cells no path
    reaches. They must be no particle's goal (map 10 of the paper sweep: a particle pulled
    straight through the outline waited inside for the rest of the mission)."""
    grid = np.full((100, 100), log_odds(0.12))  # all seen free ...
    grid[40:60, 40:60] = log_odds(0.97)  # ... round an occupied square outline ...
    grid[43:57, 43:57] = 0.0  # ... 1.5 m thick, with an unseen inside
    hits = np.zeros((100, 100), dtype=bool)
    messages = [Message(j + 1, 0.0, np.array([x, 5.0, 0.0]), 2.0, 1, None, False, grid, hits,
                        (), frozenset()) for j, x in enumerate((5.0, 45.0))]
    contact = Contact.from_messages(CONFIG, 0.0, messages)
    inside = np.zeros((100, 100), dtype=bool)
    inside[43:57, 43:57] = True
    assert contact.reachable[inside].any()  # unknown counts as reachable ...
    assert not contact.explorable[inside].any()  # ... but is cut off from what was seen
    swept = contact.known.copy()
    swept[45:55, 45:55] = True  # a particle passing by predicts part of the inside seen
    assert not predicted_frontier(contact, swept)[inside].any()
    assert predicted_frontier(contact, contact.known).sum() == 0  # nothing else unknown


@pytest.mark.parametrize("anchor", [1, 2])
def test_held_particles_of_the_anchor_stand_still_and_the_others_move(anchor):
    """``hold`` (a meeting in its grace): the anchor behaviour's particles of every robot stay
    where they are, every other particle moves as it would, and the step is a different one
    for caches (its digest differs from the step without hold)."""
    contact = contact_at([(20.0, 10.0), (30.0, 10.0)])
    particles = run_apart(contact, 1.0)[-1]
    speeds = np.array([CONFIG.behaviour_speeds] * 2)
    step = {"anchor": anchor, "time": 1.25, "tick": 4, "speeds": speeds, "connected": False,
            "config": CONFIG}
    free = advance(particles, **step)
    held = advance(particles, hold=True, **step)
    a = anchor - 1
    assert np.array_equal(held.positions[:, a], particles.positions[:, a])
    assert not np.array_equal(free.positions[:, a], particles.positions[:, a])
    others = [b for b in range(3) if b != a]
    assert np.array_equal(held.positions[:, others], free.positions[:, others])
    assert held.digest != free.digest
