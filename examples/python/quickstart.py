"""A notebook-style session with wavanim from Python (docs/pipeline.md#python).

    PYTHONPATH=build/release/python /usr/bin/python3 examples/python/quickstart.py [OUT_DIR]

Generates the demo walk with the tool, reads it as arrays, bakes it, samples
the baked asset with the runtime and measures it, then poses the character
with a prior trained on it."""
import os
import subprocess
import sys

import numpy as np

import wavanim

out = sys.argv[1] if len(sys.argv) > 1 else "build/python_quickstart"
os.makedirs(out, exist_ok=True)
tool = os.environ.get("WAVANIM_TOOL", "build/release/bake/wavanim")
subprocess.run([tool, "demo", "--export-only", "--frames", "240", "--output-dir", out], check=True, stdout=subprocess.DEVNULL)
walk = os.path.join(out, "walk.bvh")

# In: a clip as arrays.
clip = wavanim.load_clip(walk)
positions = clip.joint_positions()
print(f"{walk}: {len(clip.joint_names)} joints, {clip.frame_count} frames at {clip.sample_rate:g} Hz;"
      f" the hips travel {np.linalg.norm(positions[-1, 0] - positions[0, 0]):.2f} m")

# Bake, then sample the asset as a game would.
report = wavanim.bake(walk, os.path.join(out, "walk.wclip"), max_error=0.05)
asset = wavanim.Wclip(os.path.join(out, "walk.wclip"))
poses = asset.sample(np.linspace(0.0, asset.duration, 5))
print(f"baked: {os.path.getsize(os.path.join(out, 'walk.wclip'))} bytes; sampled {poses.shape[0]} poses of shape {poses.shape[1:]}")
metrics = wavanim.evaluate(walk, os.path.join(out, "walk.wclip"))
print(f"max virtual-vertex error {metrics['max_vv_error_cm']:.3f} cm")

# Pose: from frame 0, the left hand to where it is at frame 30, the right
# foot pinned, under a prior of this one walk (60 poses: so narrow that a
# light weight, 0.01, lets the hand reach; a prior of many people takes 0.5).
wavanim.train_prior([walk], os.path.join(out, "walk.wprior"), components=3, factors=2)
hand = positions[30, clip.joint_names.index("LeftHand")] - positions[30, 0] + positions[0, 0]
solution = wavanim.pose(walk, {"constraints": [{"type": "point", "joint": "LeftHand", "target": hand.tolist()},
                                               {"type": "fixed", "joint": "RightFoot"}]},
                        prior=os.path.join(out, "walk.wprior"), prior_weight=0.01)
print(f"posed: hand within {solution['max_point_residual_mm']:.3f} mm of its target")
