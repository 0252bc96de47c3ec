import os
import sys

# The goldens' CPU kernels (trajmicro_train/goldens.py): set before any test imports torch.
os.environ.setdefault("ATEN_CPU_CAPABILITY", "avx2")
os.environ.setdefault("DNNL_MAX_CPU_ISA", "AVX2")

HERE = os.path.dirname(os.path.abspath(__file__))
TRAINING = os.path.dirname(HERE)
PROJECT = os.path.dirname(TRAINING)
sys.path.insert(0, TRAINING)

SHARED = os.environ.get("TRAJMICRO_SHARED_DIR", os.path.join(PROJECT, "..", "shared"))
DATA = os.path.join(SHARED, "data")
OFFICIAL_SDD = os.path.join(SHARED, "checkpoints", "multiclass-sgcn-sdd", "val_best.pth")
SYNTHETIC = os.path.join(PROJECT, "tests", "data", "synthetic")
CLI = os.environ.get("TRAJMICRO_CLI", os.path.join(PROJECT, "build", "release", "tools", "trajmicro", "trajmicro"))
