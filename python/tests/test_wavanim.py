"""The wavanim Python module against the CLI, on clips the tool generates
(no data files needed): shapes and dtypes, the same bake bytes as `wavanim
bake`, the same errors, and the runtime's sampling of a baked asset."""
import json
import os
import subprocess

import numpy as np
import pytest

import wavanim

TOOL = os.environ.get("WAVANIM_TOOL", "build/release/bake/wavanim")


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    folder = tmp_path_factory.mktemp("demo")
    subprocess.run([TOOL, "demo", "--export-only", "--frames", "120", "--output-dir", str(folder)], check=True,
                   stdout=subprocess.DEVNULL)
    return folder / "walk.bvh"


def test_a_clip_comes_in_as_arrays(walk):
    clip = wavanim.load_clip(str(walk))
    joints = len(clip.joint_names)
    assert joints == 31
    assert clip.parents.dtype == np.int32 and clip.parents.shape == (joints,)
    assert clip.parents[0] == -1 and all(0 <= p < j for j, p in enumerate(clip.parents) if j > 0)
    assert clip.rest_translations.shape == (joints, 3) and clip.rest_rotations.shape == (joints, 4)
    assert clip.channels.dtype == np.float32
    assert clip.channels.shape == (clip.frame_count, len(clip.channel_names))
    assert clip.frame_count == 120 and clip.format == "bvh"
    positions = clip.joint_positions()
    assert positions.shape == (120, joints, 3) and positions.dtype == np.float64
    # The same positions as the tool's own summary would give: the root moves forward along the walk.
    assert np.linalg.norm(positions[-1, 0] - positions[0, 0]) > 0.5
    np.testing.assert_allclose(clip.joint_positions([5])[0], positions[5])


def test_wrong_shapes_and_files_raise_clear_errors(walk, tmp_path):
    clip = wavanim.load_clip(str(walk))
    with pytest.raises(ValueError, match=r"expected an array of shape \(frames >= 1, %d\)" % len(clip.channel_names)):
        clip.channels = np.zeros((10, 3), dtype=np.float32)
    with pytest.raises(ValueError, match="not finite"):
        bad = clip.channels
        bad[0, 0] = np.nan
        clip.channels = bad
    with pytest.raises(ValueError, match="frame 500 is not in the clip"):
        clip.joint_positions([500])
    broken = tmp_path / "broken.bvh"
    broken.write_text("HIERARCHY\nROOT Hips\n{\n")
    with pytest.raises(wavanim.ImportError, match="broken.bvh"):
        wavanim.load_clip(str(broken))
    assert issubclass(wavanim.ImportError, ValueError)


def test_channels_edited_in_numpy_are_written_back(walk, tmp_path):
    clip = wavanim.load_clip(str(walk))
    values = clip.channels
    values[:, clip.channel_names.index("Hips.tx")] += 1.0  # the whole walk 1 m to the side
    clip.channels = values
    out = tmp_path / "moved.bvh"
    clip.save(str(out))
    moved = wavanim.load_clip(str(out))
    shift = moved.joint_positions([0])[0, 0] - wavanim.load_clip(str(walk)).joint_positions([0])[0, 0]
    np.testing.assert_allclose(shift, [1.0, 0.0, 0.0], atol=1e-4)


def test_bake_writes_the_bytes_the_cli_writes(walk, tmp_path):
    report = wavanim.bake(str(walk), str(tmp_path / "py.wclip"), max_error=0.1)
    subprocess.run([TOOL, "bake", str(walk), "-o", str(tmp_path / "cli.wclip"), "--max-error", "0.1", "--quiet"], check=True)
    assert (tmp_path / "py.wclip").read_bytes() == (tmp_path / "cli.wclip").read_bytes()
    assert report["target_met"] and report["max_vv_error_cm"] <= 0.1
    assert report["compressed_bytes"] == (tmp_path / "py.wclip").stat().st_size
    with pytest.raises(ValueError, match="bake"):
        wavanim.bake(str(walk), str(tmp_path / "x.wclip"), no_such_option=1)
    metrics = wavanim.evaluate(str(walk), str(tmp_path / "py.wclip"))
    assert abs(metrics["max_vv_error_cm"] - report["max_vv_error_cm"]) < 1e-6


def test_a_baked_clip_samples_like_the_decoder(walk, tmp_path):
    wavanim.bake(str(walk), str(tmp_path / "walk.wclip"), max_error=0.1)
    asset = wavanim.Wclip(str(tmp_path / "walk.wclip"))
    times = np.arange(asset.frame_count) / asset.sample_rate
    poses = asset.sample(times)
    assert poses.shape == (asset.frame_count, len(asset.joint_names), 10) and poses.dtype == np.float32
    assert asset.sample(0.25).shape == (1, len(asset.joint_names), 10)
    decoded = wavanim.load_clip(str(tmp_path / "walk.wclip"))  # the offline decoder
    # Root translation at every frame: the runtime's samples and the decoder's frames agree.
    root = [decoded.channel_names.index(n) for n in ("Hips.tx", "Hips.ty", "Hips.tz")]
    np.testing.assert_allclose(poses[:, 0, :3], decoded.channels[:, root], atol=1e-4)
    with pytest.raises(ValueError, match="1-D array"):
        asset.sample(np.zeros((2, 2)))


def test_train_a_prior_and_pose_with_it(walk, tmp_path):
    report = wavanim.train_prior([str(walk)], str(tmp_path / "walk.wprior"), components=2, factors=2)
    assert report["components"] == 2 and report["training_poses"] > 0
    scores = wavanim.eval_prior(str(tmp_path / "walk.wprior"), [str(walk)])
    assert "mfa_log_likelihood" in scores
    hand = wavanim.load_clip(str(walk)).joint_positions([0])[0, wavanim.load_clip(str(walk)).joint_names.index("LeftHand")]
    target = (hand + [0.0, 0.1, 0.0]).tolist()
    constraints = {"constraints": [{"type": "point", "joint": "LeftHand", "target": target}, {"type": "fixed", "joint": "RightFoot"}]}
    # Plain IK reaches the hand's target.
    assert wavanim.pose(str(walk), constraints, prior="none")["max_point_residual_mm"] < 1.0
    # With the prior: the solution the CLI gives for the same file and options.
    solution = wavanim.pose(str(walk), constraints, prior=str(tmp_path / "walk.wprior"))
    (tmp_path / "c.json").write_text(json.dumps(constraints))
    subprocess.run([TOOL, "pose", "--skeleton", str(walk), "--constraints", str(tmp_path / "c.json"), "--prior", str(tmp_path / "walk.wprior"),
                    "-o", str(tmp_path / "cli.json")], check=True, stderr=subprocess.DEVNULL)
    assert solution == json.loads((tmp_path / "cli.json").read_text())
    with pytest.raises(wavanim.ImportError, match="unknown joint"):
        wavanim.pose(str(walk), {"constraints": [{"type": "point", "joint": "Nobody", "target": [0, 0, 0]}]}, prior="none")


def test_run_gives_the_cli_exit_codes(walk):
    code, out, error = wavanim.run("inspect", [str(walk)])
    assert code == 0 and json.loads(out)["joints"] == 31 and error == ""
    assert wavanim.inspect(str(walk))["frames"] == 120
    code, _, error = wavanim.run("inspect", ["/nonexistent.bvh"])
    assert code == 1 and "nonexistent.bvh" in error
    assert wavanim.run("bake", ["--no-such-flag"])[0] == 2
