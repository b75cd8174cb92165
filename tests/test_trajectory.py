"""The exciting trajectory's design is made once per process: the cached design must give exactly the trajectory
a fresh design gives, on any grid, and a different model or argument must not share it."""

import numpy as np

from armguard.runtime.model import load_model
from armguard.runtime.scenarios import trajectory as T


def test_cached_design_equals_a_fresh_one():
    m = load_model("arm3")
    t = np.arange(0, 6.0, 1e-3)
    args = dict(period=6.0, harmonics=5, amplitude=0.8, center=None, seed=4, candidates=8, model=m,
                torque_margin=0.6)
    T._BEST.clear()
    T._SHRUNK.clear()
    fresh = T.exciting(m.spec, t, **args)
    assert T._BEST and T._SHRUNK                         # the design was stored
    again = T.exciting(m.spec, t[::5], **args)           # another grid (the scenario check's), from the cache
    T._BEST.clear()
    T._SHRUNK.clear()
    ref = T.exciting(m.spec, t[::5], **args)
    for a, b in ((again.q, ref.q), (again.qd, ref.qd), (again.qdd, ref.qdd)):
        assert np.array_equal(a, b)
    assert np.array_equal(fresh.q[::5], ref.q)
    other = T.exciting(m.spec, t[::5], **{**args, "seed": 5})       # another seed: its own design
    assert not np.array_equal(other.q, ref.q)
    p = load_model("panda")
    tp = T.exciting(p.spec, t[::5], **{**args, "model": p})         # another robot: its own key
    assert tp.q.shape[1] == 7
