"""The 4.2+ extension manifest: the fields, types and values Blender's extension docs require
(docs.blender.org/manual/en/latest/advanced/extensions/getting_started.html, .../tags.html), and
the same version as bl_info, which Blender 3.4-4.1 read."""
import ast
import os
import re
import tomllib

PACKAGE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "addon", "hyojo")
REQUIRED = {"schema_version": str, "id": str, "version": str, "name": str, "tagline": str, "maintainer": str,
            "type": str, "blender_version_min": str, "license": list}
OPTIONAL = {"website": str, "tags": list, "blender_version_max": str, "platforms": list, "wheels": list,
            "permissions": dict, "copyright": list, "build": dict}
ADDON_TAGS = {"3D View", "Add Curve", "Add Mesh", "Animation", "Bake", "Camera", "Compositing", "Development",
              "Game Engine", "Geometry Nodes", "Grease Pencil", "Import-Export", "Lighting", "Material",
              "Modeling", "Mesh", "Node", "Object", "Paint", "Pipeline", "Physics", "Render", "Rigging", "Scene",
              "Sculpt", "Sequencer", "System", "Text Editor", "Tracking", "User Interface", "UV"}
PLATFORMS = {"windows-x64", "windows-arm64", "macos-x64", "macos-arm64", "linux-x64"}
PERMISSIONS = {"files", "network", "clipboard", "camera", "microphone"}
SEMVER = r"(0|[1-9]\d*)\.(0|[1-9]\d*)\.(0|[1-9]\d*)(-[0-9A-Za-z.-]+)?(\+[0-9A-Za-z.-]+)?"


def manifest():
    with open(os.path.join(PACKAGE, "blender_manifest.toml"), "rb") as f:
        return tomllib.load(f)


def bl_info():
    with open(os.path.join(PACKAGE, "__init__.py"), encoding="utf-8") as f:
        tree = ast.parse(f.read())
    return next(ast.literal_eval(n.value) for n in tree.body
                if isinstance(n, ast.Assign) and getattr(n.targets[0], "id", "") == "bl_info")


def test_manifest_has_the_required_fields_of_the_documented_types():
    m = manifest()
    for field, kind in REQUIRED.items():
        assert isinstance(m.get(field), kind), "blender_manifest.toml: %s must be a %s" % (field, kind.__name__)
    unknown = set(m) - set(REQUIRED) - set(OPTIONAL)
    assert not unknown, "blender_manifest.toml: fields Blender does not know: %s" % sorted(unknown)
    for field, kind in OPTIONAL.items():
        assert field not in m or isinstance(m[field], kind), "%s must be a %s" % (field, kind.__name__)


def test_manifest_values_are_what_blender_accepts():
    m = manifest()
    assert m["schema_version"] == "1.0.0"
    assert m["id"].isidentifier() and not m["id"].startswith("_") and not m["id"].endswith("_")
    assert re.fullmatch(SEMVER, m["version"])
    assert m["type"] == "add-on"
    assert len(m["tagline"]) <= 64 and m["tagline"][-1].isalnum(), "tagline: 64 characters, no end punctuation"
    assert set(m["tags"]) <= ADDON_TAGS
    assert m["license"] and all(x.startswith("SPDX:") for x in m["license"])
    assert tuple(int(x) for x in m["blender_version_min"].split(".")) >= (4, 2, 0)
    assert m["platforms"] == ["linux-x64"] and set(m["platforms"]) <= PLATFORMS
    assert m["permissions"] and set(m["permissions"]) <= PERMISSIONS
    for reason in m["permissions"].values():
        assert isinstance(reason, str) and 0 < len(reason) <= 64 and not reason.endswith(".")
    assert all(isinstance(p, str) for p in m["build"]["paths_exclude_pattern"])


def test_bl_info_and_manifest_versions_agree():
    info, m = bl_info(), manifest()
    assert ".".join(map(str, info["version"])) == m["version"]
    assert info["name"] == m["name"] and m["id"] == "hyojo"
    assert info["blender"] >= (3, 4, 0)


def test_the_package_imports_itself_only_relatively():
    """An extension is imported as bl_ext.REPOSITORY.hyojo, so `import hyojo` would find no package
    (or another copy). Job scripts are the exception: they run in their own Blender with the add-on's
    parent folder on sys.path."""
    absolute = []
    for root, dirs, files in os.walk(PACKAGE):
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        for name in files:
            if not name.endswith(".py") or name.endswith("_job.py"):
                continue
            path = os.path.join(root, name)
            with open(path, encoding="utf-8") as f:
                tree = ast.parse(f.read())
            for node in ast.walk(tree):
                names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                         [node.module or ""] if isinstance(node, ast.ImportFrom) and node.level == 0 else [])
                absolute += ["%s:%d" % (os.path.relpath(path, PACKAGE), node.lineno)
                             for n in names if n == "hyojo" or n.startswith("hyojo.")]
    assert not absolute, "absolute imports of the add-on itself: %s" % absolute
