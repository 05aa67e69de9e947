"""semex: semantic visual exploration that builds image-based hybrid maps.

A thin layer over the C++ library (docs/python.md):

* worlds: ``load_world``, ``builtin_worlds``, ``generate_world``, ``World.render``;
* exploration: ``explore`` and the ``frontier`` baseline on the simulated robot;
* the hybrid map: ``load_map``, ``HybridMap`` (nodes, poses, covariances, constructs,
  TRs, edges, images, the pose graph), ``HybridMap.save``;
* perception: ``default_model``, ``load_model``, ``train_model``, ``classify``,
  ``detect_gaps``;
* slam: ``PoseGraph``, ``read_g2o``, ``optimize``;
* localization: ``localize``.

Bad input raises ``semex.Error`` (a ``ValueError``) with the message the ``semex`` command
prints after ``semex: error:``.
"""

from ._semex import (
    Construct,
    Edge,
    Error,
    ExploreResult,
    HybridMap,
    Model,
    Node,
    NodeView,
    PoseGraph,
    TransitionRegion,
    World,
    builtin_worlds,
    classify,
    config_yaml,
    default_model,
    detect_gaps,
    explore,
    frontier,
    generate_world,
    generate_world_yaml,
    load_map,
    load_model,
    load_world,
    localize,
    optimize,
    read_g2o,
    train_model,
)

__version__ = "0.1.0"

__all__ = [
    "Construct",
    "Edge",
    "Error",
    "ExploreResult",
    "HybridMap",
    "Model",
    "Node",
    "NodeView",
    "PoseGraph",
    "TransitionRegion",
    "World",
    "builtin_worlds",
    "classify",
    "config_yaml",
    "default_model",
    "detect_gaps",
    "explore",
    "frontier",
    "generate_world",
    "generate_world_yaml",
    "load_map",
    "load_model",
    "load_world",
    "localize",
    "optimize",
    "read_g2o",
    "train_model",
]
