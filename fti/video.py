"""Write an episode video (MP4 through imageio-ffmpeg) from ``env.render()`` frames.

Headless rendering needs ``MUJOCO_GL=egl`` (set by the CLI when unset) and
Debian's libegl1, libegl-mesa0, libgl1.
"""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np


def write_video(frames: list[np.ndarray], path: str | Path, fps: int) -> Path:
    if not frames:
        from fti_env.validation import ConfigError

        raise ConfigError(f"{path}: the episode ended before its first video frame; no video written")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with imageio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=8) as writer:
        for frame in frames:
            writer.append_data(frame)
    return path


def record_episode(scenario, controller, path: str | Path, seed: int = 0, fps: int = 25,
                   width: int = 640, height: int = 480):
    """Run one episode with rendering every 1/fps s and write it to ``path``; returns the Trace."""
    import gymnasium as gym

    from fti.rollout import run_episode

    env = gym.make("FTI/ForceTracking-v0", scenario=scenario, render_mode="rgb_array", width=width, height=height)
    frames: list[np.ndarray] = []
    every = max(1, int(round(env.unwrapped.scenario.control_hz / fps)))
    trace = run_episode(env, controller, seed=seed, frame_every=every, frames=frames)
    env.close()
    write_video(frames, path, fps)
    return trace
