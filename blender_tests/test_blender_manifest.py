"""The add-on's two version declarations (bl_info for 3.4+, blender_manifest.toml for 4.2+) agree."""
import ast
import os
import re

PACKAGE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon", "hyojo")


def test_bl_info_and_manifest_versions_agree():
    with open(os.path.join(PACKAGE, "__init__.py"), encoding="utf-8") as f:
        tree = ast.parse(f.read())
    bl_info = next(ast.literal_eval(n.value) for n in tree.body
                   if isinstance(n, ast.Assign) and getattr(n.targets[0], "id", "") == "bl_info")
    with open(os.path.join(PACKAGE, "blender_manifest.toml"), encoding="utf-8") as f:
        manifest = f.read()
    version = re.search(r'^version = "([^"]+)"', manifest, re.M).group(1)
    assert ".".join(map(str, bl_info["version"])) == version
    assert re.search(r'^id = "hyojo"', manifest, re.M)
    assert bl_info["blender"] >= (3, 4, 0)
    assert tuple(int(x) for x in re.search(r'^blender_version_min = "([^"]+)"', manifest, re.M).group(1).split(".")) >= (4, 2, 0)
