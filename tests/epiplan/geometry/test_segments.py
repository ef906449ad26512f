"""Point-to-segment distances against dense sampling of the segments."""


import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from epiplan.geometry.segments import segment_distances

coordinates = arrays(float, (3, 2), elements=st.floats(-5.0, 5.0)).map(lambda a: a.round(1))




@given(coordinates, coordinates, arrays(float, (4, 2), elements=st.floats(-6.0, 6.0)))
def test_distances_equal_the_nearest_sample_of_each_segment(starts, ends, points):
    # rounded coordinates make zero-length and collinear segments likely
    distances = segment_distances(starts, ends, points)
    fractions = np.linspace(0.0, 1.0, 2001)
    samples = starts[:, None, :] + fractions[None, :, None] * (ends - starts)[:, None, :]
    nearest = np.linalg.norm(samples[:, :, None, :] - points[None, None], axis=3).min(axis=1)
    assert np.all(distances <= nearest + 1e-12)
    length = np.linalg.norm(ends - starts, axis=1)[:, None]
    assert np.all(nearest - distances <= length / 2000 + 1e-9)  # within half a sample step
