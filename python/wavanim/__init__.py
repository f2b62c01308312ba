"""wavanim from Python: clips as NumPy arrays, baked .wclip assets sampled by
the runtime, and the tool's commands (bake, retarget, train-prior, pose, ...)
run in-process, with the CLI's bytes and errors (docs/pipeline.md#python)."""

from ._wavanim import (  # noqa: F401
    Clip,
    ImportError,
    Wclip,
    bake,
    eval_prior,
    evaluate,
    inspect,
    load_clip,
    pose,
    retarget,
    run,
    train_prior,
)

__all__ = ["Clip", "ImportError", "Wclip", "bake", "eval_prior", "evaluate", "inspect", "load_clip", "pose", "retarget", "run",
           "train_prior"]
