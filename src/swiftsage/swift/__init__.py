"""Swift, the fast policy: training (Lightning), export, and batched beam-search inference."""

from swiftsage.swift.artifact import MissingArtifactError, SwiftMeta, read_meta, swift_dir
from swiftsage.swift.backbone import ModelLoadError, Pretrained, ScratchT5
from swiftsage.swift.context import ContextBuilder
from swiftsage.swift.datamodule import SwiftDataModule
from swiftsage.swift.module import SwiftModule
from swiftsage.swift.policy import SwiftPolicy, load_policy
from swiftsage.swift.training import MissingDatasetError, OutOfMemory, TrainResult, train_swift

__all__ = [
    "ContextBuilder",
    "MissingArtifactError",
    "MissingDatasetError",
    "ModelLoadError",
    "OutOfMemory",
    "Pretrained",
    "ScratchT5",
    "SwiftDataModule",
    "SwiftMeta",
    "SwiftModule",
    "SwiftPolicy",
    "TrainResult",
    "load_policy",
    "read_meta",
    "swift_dir",
    "train_swift",
]
