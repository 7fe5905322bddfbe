"""The add-on's packages as an artist gets them (bin/package-addon, `make addon`): every ELF file
in them needs only glibc, libgcc_s and its own files; and the zip installs and works in a Blender
that cannot see the system's libsvm, OpenMesh and METIS (hidden by bind mounts in a private mount
namespace; Debian's Blender itself links OpenBLAS, libgomp, libgfortran and libstdc++, so those
can only be checked by the ELF check)."""
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import zipfile

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "scenarios")
CHECK = os.path.join(REPO, "bin", "check-elf-needed")
SYSTEM_LIBS = "/usr/lib/x86_64-linux-gnu"
HIDDEN = ("libsvm.so.3", "libOpenMeshCore.so.9.0", "libmetis.so.5")

if "bpy" in sys.modules:
    pytest.skip("starts its own Blender processes; run from plain Python", allow_module_level=True)


def built(pattern):
    found = sorted(glob.glob(os.path.join(REPO, "build", pattern)))
    if not found:
        pytest.skip("no build/%s; run 'make addon'" % pattern)
    return found[-1]


def legacy_zip():
    return built("hyojo-[0-9]*[0-9].zip")


def extension_zip():
    return built("hyojo-*-linux_x64.zip")


@pytest.mark.parametrize("package", [legacy_zip, extension_zip], ids=["legacy", "extension"])
def test_every_elf_in_the_package_needs_only_glibc_and_its_own_files(package):
    r = subprocess.run([CHECK, package()], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    glibc = re.search(r"oldest glibc: (\d+)\.(\d+)", r.stdout)
    assert glibc and (int(glibc[1]), int(glibc[2])) <= (2, 36), r.stdout  # Debian 12's, or older
    needed = " ".join(line.split(" needs ", 1)[1] for line in r.stdout.splitlines() if " needs " in line)
    for linked_in in ("libstdc++", "libopenblas", "libgfortran", "libsvm", "libOpenMesh"):
        assert linked_in not in needed


def test_the_check_rejects_the_development_module(tmp_path):
    """The check can fail: the development build's module needs Debian's libraries."""
    dev = glob.glob(os.path.join(REPO, "addon", "hyojo", "_native*.so"))
    if not dev:
        pytest.skip("no development module; run make")
    with zipfile.ZipFile(tmp_path / "dev.zip", "w") as z:
        z.write(dev[0], "hyojo/" + os.path.basename(dev[0]))
    r = subprocess.run([CHECK, str(tmp_path / "dev.zip")], capture_output=True, text=True)
    assert r.returncode == 1
    assert "needs libsvm.so.3" in r.stderr and "needs libstdc++.so.6" in r.stderr and "exports" in r.stderr


def test_extension_has_its_manifest_at_the_root_and_the_legacy_zip_a_folder():
    with zipfile.ZipFile(extension_zip()) as z:
        names = z.namelist()
    assert "blender_manifest.toml" in names and "__init__.py" in names
    assert any(n.startswith("_native") for n in names) and {"libmetis.so.5", "libgomp.so.1"} <= set(names)
    with zipfile.ZipFile(legacy_zip()) as z:
        legacy = z.namelist()
    assert sorted("hyojo/" + n for n in names) == sorted(legacy)


def test_zip_works_in_a_blender_that_cannot_see_the_system_libraries(tmp_path):
    if os.geteuid() != 0:
        pytest.skip("hiding the system libraries needs root (a private mount namespace with bind mounts)")
    if not shutil.which("unshare") or not shutil.which("blender"):
        pytest.skip("needs unshare (util-linux) and blender")
    package = legacy_zip()
    empty = tmp_path / "empty.so"
    empty.write_bytes(b"")
    targets = [os.path.realpath(os.path.join(SYSTEM_LIBS, name)) for name in HIDDEN]
    mounts = "".join("mount --bind %s %s && " % (empty, t) for t in targets if os.path.exists(t))
    report = tmp_path / "report.json"
    env = dict(os.environ, BLENDER_USER_SCRIPTS=str(tmp_path / "scripts"), BLENDER_USER_CONFIG=str(tmp_path / "cfg"))
    r = subprocess.run(["unshare", "-m", "sh", "-c", mounts + 'exec "$@"', "sh", "blender", "-b", "--factory-startup",
                        "--python", os.path.join(SCENARIOS, "scenario_hidden_libraries.py"), "--", str(report),
                        package, str(tmp_path)], env=env, capture_output=True, text=True, timeout=600)
    assert report.exists(), r.stdout[-3000:] + r.stderr[-3000:]
    result = json.loads(report.read_text())
    assert "error" not in result, result["error"]
    assert result["system_copies_loadable"] == [], "the system libraries were not hidden"
    assert result["native_file"].startswith(str(tmp_path / "scripts")), "the zip's module must be the one loaded"
    assert result["keys"] == ["aa", "ih", "ou", "ee", "oh", "relaxed", "happy", "blink"]
    assert result["keyframes"] >= 2 * 5  # at least into and out of each of the five vowels
    addon_dir = os.path.dirname(result["native_file"])
    for name in HIDDEN:
        loaded = [m for m in result["mapped"] if os.path.basename(m).startswith(name.split(".so")[0] + ".so")]
        assert all(m.startswith(addon_dir) for m in loaded), "%s came from the system: %s" % (name, loaded)
    assert os.path.join(addon_dir, "libmetis.so.5") in result["mapped"]
