"""A non-editable install: the wheel puts only `bt_arbrain` into site-packages, carries
its tree files and data, and `arbrain` runs from it in a fresh virtual environment.

The fresh environment gets its third-party dependencies (pybullet, pinocchio, ...) from
the test's own environment through a .pth path entry, so the test needs no network; what
it checks is the package itself: what the wheel contains and that it runs from there."""
from __future__ import annotations

import json
import subprocess
import sys
import sysconfig
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
                    "-w", str(out), str(ROOT)], check=True, capture_output=True, timeout=300)
    return next(out.glob("bt_arbrain-*.whl"))


def test_the_wheel_holds_one_package_with_its_data(wheel: Path):
    names = zipfile.ZipFile(wheel).namelist()
    sources = [p for folder in ("bt_arbrain", "sim", "skills") for p in (ROOT / folder).rglob("*.py")]
    for path in sources:  # every module of the repository is in the wheel, under bt_arbrain/
        rel = path.relative_to(ROOT).as_posix()
        assert (rel if rel.startswith("bt_arbrain/") else f"bt_arbrain/{rel}") in names, rel
    top = {n.split("/")[0] for n in names}
    assert {t for t in top if not t.endswith(".dist-info")} == {"bt_arbrain"}
    for needed in ("bt_arbrain/trees/root.yaml", "bt_arbrain/trees/pyramid.yaml", "bt_arbrain/sim/scenes/pyramid.py",
                   "bt_arbrain/skills/move.py", "bt_arbrain/perception/concepts.yaml", "bt_arbrain/cli.py"):
        assert needed in names, needed
    assert not any(n.startswith(("tests/", "examples/", "docs/")) for n in names)


def test_arbrain_runs_from_a_fresh_environment(wheel: Path, tmp_path: Path):
    env_dir = tmp_path / "venv"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    python = env_dir / "bin" / "python"
    site = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               capture_output=True, text=True, check=True).stdout.strip())
    deps = Path(sysconfig.get_paths()["purelib"])
    # The dependencies' directory first ("_" sorts before letters), then its own .pth hooks
    # (pinocchio's cmeel prefix), but not the editable install of this repository.
    (site / "_deps.pth").write_text(f"{deps}\n")
    for hook in deps.glob("*.pth"):
        if not hook.name.startswith("__editable__"):
            (site / hook.name).write_text(hook.read_text())
    subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--quiet", "--no-deps",
                    "--no-index", str(wheel)], check=True, capture_output=True, timeout=300)
    installed = subprocess.run([str(python), "-c", "import bt_arbrain, bt_arbrain.bt; print(bt_arbrain.__file__); "
                                                   "print(bt_arbrain.bt.trees_dir())"],
                               capture_output=True, text=True, check=True, cwd=tmp_path).stdout.split()
    assert all(path.startswith(str(site)) for path in installed), installed
    arbrain = env_dir / "bin" / "arbrain"
    help_ = subprocess.run([str(arbrain), "run", "--help"], capture_output=True, text=True, cwd=tmp_path)
    assert help_.returncode == 0 and "--scene" in help_.stdout
    run = subprocess.run([str(arbrain), "run", "put the red block in the bowl", "--scene", "pick-place",
                          "--scene-opt", "blocks=1", "--json"], capture_output=True, text=True, cwd=tmp_path,
                         timeout=300)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout.strip().splitlines()[-1])["success"] is True
