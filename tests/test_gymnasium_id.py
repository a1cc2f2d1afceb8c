"""`hri/RPSMatch-v0` from a fresh interpreter, with no import of ours first.

Gymnasium 1.x reads no entry points; its module-qualified id (`module:env-id`) imports
the registering module itself, which is what an RL library given an id string can use.
"""

from __future__ import annotations

import subprocess
import sys

MAKE = """
import sys
import gymnasium
env = gymnasium.make("scenarios.rps_match.env:hri/RPSMatch-v0", opponent="cycling", rounds=3)
obs, _ = env.reset(seed=0)
steps = 0
truncated = False
while not truncated:
    obs, reward, terminated, truncated, info = env.step(0)
    steps += 1
print(steps, "scenarios" in sys.modules)
"""


def test_the_module_qualified_id_makes_the_env_without_a_prior_import():
    out = subprocess.run([sys.executable, "-c", MAKE], capture_output=True, text=True,
                         check=True)
    assert out.stdout.split() == ["3", "True"]
