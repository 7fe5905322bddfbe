"""No label of a Hyojo sidebar panel is cut off at Blender's default sidebar width, in English or in
Japanese: each panel's draw is recorded (sidebar_layout.RecordingLayout) in the states an artist
meets (no mesh, a keyed face, every voice and frame choice, a model loaded or failed, a render
running), and every text is measured with blf against the width Blender gives it."""
import pytest

bpy = pytest.importorskip("bpy")

import sidebar_layout  # noqa: E402  (blender_tests/, on sys.path as blender_scene is)

LANGUAGES = ("en_US", "ja_JP")
SLIDER_ERROR = "The a slider did nothing: the model file was not found: /home/artist/faces/face.hyojo"


def drawn_checks(context):
    return [check for panel in sidebar_layout.hyojo_panels()
            for check in sidebar_layout.checks(sidebar_layout.draw(panel, context))]


def states(face):
    """Yields once per state of the sidebar worth measuring, with the scene set up for it."""
    scene, wm = bpy.context.scene, bpy.context.window_manager
    view_layer = bpy.context.view_layer
    view_layer.objects.active = None
    yield "no mesh"
    view_layer.objects.active = face
    yield "a keyed face"
    s = scene.hyojo
    s.show_advanced, s.shape_prior = True, "//prior.npz"
    s.model_loaded, s.model_subjects, s.model_method = True, 12, "rbf"
    s.model_components, s.model_explained, s.model_accuracy = 11, 0.951, 0.875
    s.model_error = SLIDER_ERROR
    row = s.database_rows.add()
    row.name, row.present = "s001", "PPPPPPPP"
    wm.hyojo_last_error = "Traceback (most recent call last):\n  File x, line 1\nValueError: " + SLIDER_ERROR
    scene.hyojo_speech.reading_warnings = "東京特許許可局: read by the fallback reader (write it in kana to be sure)"
    from hyojo.blender.landmarks import set_landmarks
    from hyojo.core.fit.landmark_names import PLACED_LANDMARKS
    set_landmarks(face, {name: (0.0, 0.0, 0.0) for name in PLACED_LANDMARKS}, 0.1, face.users_collection)
    face["hyojo_source"] = "/home/artist/db/s001_neutral.obj"  # a database mesh: Save Landmarks shows
    for section in ("database", "model", "landmarks", "expressions", "speech", "render"):
        wm.hyojo_last_error_section = section
        yield "a model, an error in %s, landmarks, advanced settings" % section
    speech, render = scene.hyojo_speech, scene.hyojo_render
    for source in speech.bl_rna.properties["source"].enum_items:
        speech.source = source.identifier
        for start in speech.bl_rna.properties["start"].enum_items:
            speech.start = start.identifier
            yield "voice %s, start %s" % (source.identifier, start.identifier)
    for frames in render.bl_rna.properties["clip_range"].enum_items:
        render.clip_range = frames.identifier
        yield "frames %s" % frames.identifier
    job = wm.hyojo_render_job
    job.running, job.progress, job.status = True, 0.4, "Frame 120/445, 2.1 s a frame, 11 min 22 s left"
    yield "a clip rendering"
    job.running = False


def set_language(language):
    view = bpy.context.preferences.view
    view.language = language
    view.use_translate_interface = language != "en_US"


@pytest.fixture(scope="module")
def face(addon):
    """A small mesh with Hyojo's expression keys (the panels draw the same for any keyed mesh)."""
    from blender_scene import keyed_sphere
    return keyed_sphere()


@pytest.fixture(scope="module")
def cut_off(face):
    """{language: ["where (first state): 'text' needs N px, has M"]} over every state."""
    found = {}
    for language in LANGUAGES:
        set_language(language)
        lines = {}
        for state in states(face):
            for check in drawn_checks(bpy.context):
                need = sidebar_layout.text_width(check.text)
                if need > check.width:
                    lines.setdefault((check.where, check.text), "%s (%s): %r needs %d px, has %d" % (
                        check.where, state, check.text, need, check.width))
        found[language] = sorted(lines.values())
    set_language("en_US")
    return found


@pytest.mark.parametrize("language", LANGUAGES)
def test_no_label_is_cut_off_at_the_default_width(cut_off, language):
    assert not cut_off[language], "\n".join(cut_off[language])


def test_the_measure_finds_a_label_too_long_for_its_cell(addon):
    """What the issue saw: two operators side by side, each cut ("Scan Dat..."); one a row fits."""
    class Panel:
        bl_category = "Hyojo"

        def draw(self, context):
            row = self.layout.row(align=True)
            row.operator("hyojo.scan_database", icon="VIEWZOOM")
            row.operator("hyojo.import_database", icon="IMPORT")
            self.layout.operator("hyojo.scan_database", icon="VIEWZOOM")

    set_language("en_US")
    found = sidebar_layout.checks(sidebar_layout.draw(Panel, bpy.context))
    too_long = [c.text for c in found if sidebar_layout.text_width(c.text) > c.width]
    assert too_long == ["Scan Database", "Import Meshes"]
