"""Visual cortex: perception and state inference, S_t = Phi(O_t, q_t).

Pure functions of an RGB-D frame (plus the robot state and the previous scene): no
simulator, no pybullet. Entry point: `perceive`. See docs/perception.md.
"""
from .concepts import ConceptModel, PerceptionConfig, load_config
from .errors import PerceptionError
from .pipeline import perceive
from .segmentation import ColorDepthSegmenter, GroundTruthSegmenter, Segment, Segmenter

__all__ = ["perceive", "PerceptionError", "Segment", "Segmenter", "ColorDepthSegmenter", "GroundTruthSegmenter",
           "ConceptModel", "PerceptionConfig", "load_config"]
