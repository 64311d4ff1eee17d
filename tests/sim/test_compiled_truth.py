"""The compiled loop's truth probe (``sim/compiled/truth.py``) tells a gather from a mean.

A mean of neighbouring elements' markers is the middle element's marker (the markers are
evenly spaced), so a probe by markers alone read the six-DOF modal tip, the mean of five
consecutive bodies' positions, as the third body's: its tips were off by 0.25 mm within
3 s while every sensor reading was bitwise the Python loop's.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from wbc_mujoco.sim.compiled import unavailable
from wbc_mujoco.sim.compiled.truth import probe_truth

pytestmark = pytest.mark.skipif(unavailable() is not None, reason=str(unavailable()))

CHAIN = "".join(f'<body pos="{i + 1} 0 0"><joint type="slide" axis="0 0 1"/><geom size="0.1"/>' for i in range(5))
XML = f"<mujoco><worldbody>{CHAIN}{'</body>' * 5}</worldbody></mujoco>"


@pytest.mark.parametrize("count", [2, 3, 5])
def test_a_mean_of_neighbours_is_probed_as_a_mean_not_as_the_middle_one(count: int) -> None:
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    ids = np.arange(1, 1 + count)
    xpos = data.xpos[None, ...]
    channels = {
        "mean": lambda: xpos[:, ids].mean(axis=1),
        "one": lambda: xpos[:, 2],  # a gather stays a gather
    }
    gather = probe_truth(data, channels)
    rng = np.random.default_rng(1)
    data.xpos[...] = rng.normal(size=data.xpos.shape)
    terms = [
        sum(gather.weight[t] * data.xpos.reshape(-1)[gather.index[t]] for t in range(a, b))
        for a, b in zip(gather.start[:-1], gather.start[1:], strict=True)
    ]
    got = gather.split(np.array([terms]))
    # the weights are 1 / count, the sum of count terms within count eps of the mean
    np.testing.assert_allclose(got["mean"][0], channels["mean"](), rtol=0, atol=8 * count * np.finfo(float).eps)
    assert np.array_equal(got["one"][0], channels["one"]())
    assert gather.start[3] - gather.start[0] == 3 * count  # every body in every coordinate
