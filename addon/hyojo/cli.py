"""bin/hyojo: the command line. Errors are one line on stderr (exit code 2 for a wrong command line, 1 for
a wrong file or value); progress on stderr."""
import json
import os
import sys

import numpy as np

from .cli_types import DATA_EXIT, USAGE_EXIT, OneLineParser, UsageError, number, output_folder, resolution
from .core.errors import HyojoError
from .core.progress import ProgressLine


def _write_json(data, out=None):
    text = json.dumps(data, indent=1, ensure_ascii=False)
    if out:
        from .core.atomic import write_text_atomically
        write_text_atomically(out, text + "\n")
    else:
        print(text)


def cmd_build_model(args):
    from .core.model.model import build_model, build_model_from_folder
    if os.path.abspath(args.out) == os.path.abspath(args.db):
        raise UsageError("--out must be a file, not the database folder")
    progress = None if args.quiet else ProgressLine("build-model")
    options = dict(method=args.method, components=args.components, variance=args.variance, C=args.C,
                   gamma=args.gamma, delta=args.delta)
    _check_prior_arguments(args)
    if args.template or args.template_landmarks:
        if not (args.template and args.template_landmarks):
            raise UsageError("--template and --template-landmarks go together")
    from .core.model.database import is_scan_database
    if args.template or is_scan_database(args.db):
        from .core.scan.pack_template import registration_template
        from .core.scan.registration import register_database
        template, template_landmarks = registration_template(args.db, args.template, args.template_landmarks)
        if template is None and not args.quiet:
            sys.stderr.write("build-model: registering onto the face pack's template, with its shape prior and "
                             "expression blendshapes\n")
        db, reports, failures = register_database(args.db, template, template_landmarks,
                                                  progress=None if args.quiet else ProgressLine("build-model: registering"),
                                                  skip_failed=args.skip_failed, shape_prior=args.shape_prior,
                                                  shape_prior_modes=args.shape_prior_modes,
                                                  shape_prior_weight=args.shape_prior_weight,
                                                  blendshapes=args.blendshapes, jobs=args.jobs)
        for (subject, expression), error in sorted(failures.items()):
            sys.stderr.write("build-model: skipped %s/%s: %s\n" % (subject, expression, error))
        mean = np.mean([r["mean_distance_mm"] for r in reports.values()])
        sys.stderr.write("build-model: registered %d scans (mean distance to the scans %.3f mm)\n"
                         % (len(reports), mean))
        model = build_model(db, progress=progress, **options)
    else:
        registering = [flag for flag in ("shape_prior", "blendshapes", "jobs", "shape_prior_modes", "shape_prior_weight")
                       if getattr(args, flag) not in (None, "")]
        if registering:
            raise UsageError("--%s is for registering raw scans, and %s holds registered meshes"
                             % (registering[0].replace("_", "-"), args.db))
        model, db = build_model_from_folder(args.db, progress=progress, **options)
    if db.missing:
        for subject, names in sorted(db.missing.items()):
            sys.stderr.write("build-model: subject %s lacks %s; those were skipped\n" % (subject, ", ".join(names)))
    model.save(args.out)
    info = model.info()
    sys.stderr.write("build-model: wrote %s (%d subjects, K=%d components, %.1f%% variance, classifier "
                     "cross-validated accuracy %.1f%%)\n"
                     % (args.out, len(info["subjects"]), info["components"], 100 * info["explained_variance"],
                        100 * info["classifier"]["cv_accuracy"]))


def cmd_register(args):
    from .core.meshio import read_mesh, write_mesh
    from .core.scan.pack_template import chosen, pack_template
    from .core.scan.registration import read_landmarks, register_files, register_tracked
    from .core.scan.shape_prior import read_blendshapes, read_shape_prior
    _check_prior_arguments(args)
    if bool(args.template) != bool(args.template_landmarks):
        raise UsageError("--template and --template-landmarks go together")
    if args.template:
        template, template_landmarks = read_mesh(args.template), read_landmarks(args.template_landmarks)
        prior_file, shapes_file, modes = chosen(args.shape_prior, None), chosen(args.blendshapes, None), args.shape_prior_modes
    else:  # the face pack, with its prior (and, when tracking, its blendshapes) unless told "none"
        from .core.face_pack import load_face_pack
        from .core.scan.pack_template import PRIOR_MODES
        pack = load_face_pack()
        template, template_landmarks = pack_template(pack)
        prior_file = chosen(args.shape_prior, pack.path)
        shapes_file = chosen(args.blendshapes, pack.path if args.neutral_scan else None)
        modes = args.shape_prior_modes or (PRIOR_MODES if prior_file == pack.path else None)
    prior = None
    if prior_file:
        prior = read_shape_prior(prior_file, template.vertex_count, template_landmarks[2], modes,
                                 args.shape_prior_weight)
    blendshapes = None
    if shapes_file:
        if not args.neutral_scan:
            raise UsageError("--blendshapes is fitted while tracking: it needs --neutral-scan")
        blendshapes = read_blendshapes(shapes_file, template.vertex_count, template_landmarks[2])
    if args.neutral_scan:
        result, _neutral = register_tracked(template, template_landmarks, args.scan, args.landmarks, args.neutral_scan,
                                            args.neutral_landmarks, progress=ProgressLine("register"), shape_prior=prior,
                                            blendshapes=blendshapes)
        vertices = result["vertices"] if args.frame == "scan" else result["vertices_in_neutral_frame"]
    else:
        if args.neutral_landmarks:
            raise UsageError("--neutral-landmarks goes with --neutral-scan")
        result = register_files(template, template_landmarks, args.scan, args.landmarks,
                                progress=ProgressLine("register"), shape_prior=prior)
        vertices = result["vertices"] if args.frame == "scan" else result["vertices_normalized"]
    write_mesh(args.out, vertices, template.face_offsets, template.face_indices, result["colors"])
    report = dict(result["report"], frame=args.frame, out=os.path.abspath(args.out))
    if blendshapes is not None:
        report["blendshape_weights"] = {name: round(float(w), 4)
                                        for name, w in zip(blendshapes.names, result["expression_weights"])}
    if args.report:
        _write_json(report, args.report)
    sys.stderr.write("register: wrote %s (mean distance to the scan %.3f mm, landmarks %.2f mm, unmatched %.1f%%)\n"
                     % (args.out, report["mean_distance_mm"], report["landmark_mean_mm"],
                        100 * report["unmatched_fraction"]))


def _load_face(model, path):
    from .core.meshio import read_mesh
    mesh = read_mesh(path)
    if mesh.vertex_count != model.vertex_count:
        raise HyojoError("%s: %d vertices, the model's template has %d; register the face to the template first"
                         % (path, mesh.vertex_count, model.vertex_count))
    return mesh


def _write_face(model, face_mesh, vertices, path):
    from .core.meshio import write_mesh
    offsets, indices = model.faces
    if len(offsets) <= 1:
        offsets, indices = face_mesh.face_offsets, face_mesh.face_indices
    write_mesh(path, vertices, offsets, indices, face_mesh.colors)


# Frames of one generated sequence: each is a whole mesh in memory and on disk.
MAX_GENERATED_FRAMES = 10000


def cmd_generate(args):
    from .core.model.model import Model
    if args.frames and not args.out_dir:
        raise UsageError("--frames needs --out-dir for the per-frame meshes")
    if not args.out and not args.frames:
        raise UsageError("give --out OUT.obj, or --frames F with --out-dir DIR")
    output_folder(args.out_dir, "--out-dir")
    model = Model.load(args.model)
    face = _load_face(model, args.face)
    if args.frames:
        frames = model.sequence(face.vertices, args.expression, args.strength, args.frames, args.easing, args.a)
        os.makedirs(args.out_dir, exist_ok=True)
        progress = ProgressLine("generate")
        for i, vertices in enumerate(frames):
            path = os.path.join(args.out_dir, "%s_%04d.obj" % (args.expression, i))
            _write_face(model, face, vertices, path)
            progress((i + 1) / len(frames), "frame %d/%d" % (i + 1, len(frames)))
        sys.stderr.write("generate: wrote %d frames to %s\n" % (len(frames), args.out_dir))
    if args.out:
        _write_face(model, face, model.generate(face.vertices, args.expression, args.strength), args.out)
        sys.stderr.write("generate: wrote %s\n" % args.out)


def cmd_classify(args):
    from .core.model.model import Model
    model = Model.load(args.model)
    neutral, face = _load_face(model, args.neutral), _load_face(model, args.face)
    probabilities = model.classify(neutral.vertices, face.vertices)
    best = max(probabilities, key=probabilities.get)
    _write_json({"expression": best, "probabilities": probabilities})


def cmd_info(args):
    from .core.model.model import Model
    _write_json(Model.load(args.model).info())


def cmd_sample_db(args):
    from .core.sample.sample_database import write_sample_database
    output_folder(args.out, "--out")
    write_sample_database(args.out, args.subjects, args.seed, progress=ProgressLine("sample-db"),
                          extra_faces=args.new_faces, kind=args.kind, units=args.units, file_format=args.format)
    sys.stderr.write("sample-db: wrote %d subjects x 8 expressions (%s) to %s%s\n"
                     % (args.subjects, "range scans" if args.kind == "scan" else "meshes", args.out,
                        " (+%d new faces in new_faces/)" % args.new_faces if args.new_faces else ""))


def cmd_animate(args):
    sources = [x for x in (args.text, args.script, args.voicevox, args.lab) if x]
    if len(sources) != 1:
        raise UsageError("give exactly one of --text, --script, --voicevox, --lab")
    _check_voice_arguments(args)
    if args.each_line:
        return _animate_each_line(args)
    _animate_one(args)


def _check_voice_arguments(args):
    """--voice espeak and --audio: what each goes with, and where espeak-ng's WAVs are written."""
    if args.audio:
        if not args.text or args.voice or args.wav:
            raise UsageError("--audio LINE.wav lip-syncs to your recording of --text; it takes no --voice or --wav")
    if not args.voice and (args.voice_rate is not None or args.pitch is not None or args.espeak_voice):
        raise UsageError("--voice-rate, --pitch and --espeak-voice set espeak-ng's voice: they need --voice espeak")
    if args.voice:
        if not (args.text or args.script):
            raise UsageError("--voice espeak says --text or --script; VOICEVOX and .lab timing bring their own WAV")
        if args.rate is not None:
            raise UsageError("--rate plans timing in morae a second; espeak-ng's speed is --voice-rate (words a minute)")
        from . import cli_speak
        args.voice_settings = cli_speak.voice_settings(args)
        # the WAV (or per-line WAVs) beside the first output, so the saved .blend finds its sound
        stem = os.path.splitext(args.out or args.render or args.contact_sheet or args.out_dir or "hyojo")[0]
        if args.text and not args.wav:
            args.wav = stem + "_voice.wav"
        args.voice_dir = stem + "_voice" if args.script else None


def _animate_each_line(args):
    """One clip per script line: OUT_DIR/NNN.blend (+ .mp4 with --render, + .png with --contact-sheet)."""
    import copy
    import tempfile
    from .core.speech.script import read_script
    if not args.script or not args.out_dir:
        raise UsageError("--each-line needs --script and --out-dir")
    output_folder(args.out_dir, "--out-dir")
    lines = read_script(args.script)
    os.makedirs(args.out_dir, exist_ok=True)
    progress = ProgressLine("animate")
    done, failed = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for k, u in enumerate(lines):
            one = copy.copy(args)
            stem = os.path.join(os.path.abspath(args.out_dir), "%03d" % u.line)
            line_script = os.path.join(tmp, "line_%03d.txt" % u.line)
            with open(line_script, "w", encoding="utf-8") as f:
                f.write(("[expression %s %g]" % (u.expression, u.hold)) if u.expression else
                        "%s%s%s" % (u.text, " [smile %g]" % u.smile if u.smile else "",
                                    " [rate %g]" % u.rate if u.rate else ""))
                f.write("\n")
            one.script, one.each_line = line_script, False
            one.out = stem + ".blend"
            one.render = stem + ".mp4" if args.render else None
            one.contact_sheet = stem + ".png" if args.contact_sheet else None
            progress(k / len(lines), "line %d: %s" % (u.line, u.text))
            try:
                _animate_one(one, quiet=True)
                done.append({"line": u.line, "text": u.text, "blend": one.out, "mp4": one.render, "png": one.contact_sheet})
            except (HyojoError, SystemExit) as error:
                failed.append({"line": u.line, "text": u.text, "error": str(error)})
                sys.stderr.write("animate: line %d failed: %s\n" % (u.line, error))
        progress(1.0, "done")
    _write_json({"clips": done, "failed": failed})
    sys.stderr.write("animate: %d clips written to %s, %d lines failed\n" % (len(done), args.out_dir, len(failed)))
    if failed:
        raise SystemExit(3)


def _find_blender():
    import shutil
    blender = shutil.which(os.environ.get("BLENDER", "blender"))
    if not blender:
        raise HyojoError("Blender is not installed (Debian package blender), or set BLENDER to its path")
    return blender


def _animate_one(args, quiet=False):
    import subprocess
    import tempfile
    if not (args.out or args.render or args.contact_sheet or args.export):
        raise UsageError("give --out scene.blend, --render clip.mp4, --contact-sheet sheet.png or --export face.glb")
    if args.render and not args.render.lower().endswith(".mp4"):
        raise UsageError("%s: --render writes MP4 files; name it .mp4" % args.render)
    for path in (args.model, args.face, args.landmarks, args.script, args.voicevox, args.lab, args.audio,
                 None if args.voice else args.wav):
        if path and not os.path.exists(path):
            raise HyojoError("%s: file not found" % path)
    blender = _find_blender()
    if args.export and not args.export.lower().endswith(".glb"):
        raise HyojoError("%s: --export writes binary glTF; name it .glb" % args.export)
    job = {k: (os.path.abspath(v) if isinstance(v, str) and k in ("model", "face", "landmarks", "script", "voicevox",
                                                                    "lab", "wav", "out", "render", "contact_sheet",
                                                                    "export", "audio", "voice_dir")
               else v) for k, v in vars(args).items() if k not in ("run", "command", "each_line", "out_dir")}
    job["resolution"] = [int(x) for x in args.resolution.lower().split("x")]
    with tempfile.TemporaryDirectory() as tmp:
        job_path, summary_path = os.path.join(tmp, "job.json"), os.path.join(tmp, "summary.json")
        job["summary"] = summary_path
        with open(job_path, "w") as f:
            json.dump(job, f)
        script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "jobs", "animate_job.py")
        # The job's lines are passed on as they come: a long render says how far it is.
        r = subprocess.Popen([blender, "-b", "--factory-startup", "--python", script, "--", job_path],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        reasons = []
        for line in r.stderr:
            line = line.rstrip("\n")
            if line.startswith("animate:") or line.startswith("Traceback") or line.startswith("  "):
                if not quiet:
                    sys.stderr.write(line + "\n")
                    sys.stderr.flush()
                if "failed:" in line or "error:" in line:
                    reasons.append(line.split("failed:" if "failed:" in line else "error:", 1)[1].strip())
        r.wait()
        if os.path.exists(summary_path) and not quiet:
            with open(summary_path) as f:
                _write_json(json.load(f))
        if r.returncode == 3:
            raise HyojoError("some lines failed (see above)") if quiet else SystemExit(3)
        if r.returncode != 0:
            raise HyojoError(reasons[0] if reasons else "Blender stopped (exit code %d)" % r.returncode)


def cmd_export(args):
    """A .blend's Hyojo face and its speech to glTF, by Blender's own exporter in a headless Blender."""
    import subprocess
    if not os.path.exists(args.blend):
        raise HyojoError("%s: file not found" % args.blend)
    if not args.out.lower().endswith(".glb"):
        raise HyojoError("%s: the export writes binary glTF; name it .glb" % args.out)
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "jobs", "export_job.py")
    r = subprocess.run([_find_blender(), "-b", "--factory-startup", os.path.abspath(args.blend), "--python", script,
                        "--", os.path.abspath(args.out), *([args.object] if args.object else [])],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    lines = [line for line in r.stderr.splitlines() if line.startswith(("export:", "Traceback", "  "))]
    sys.stderr.write("".join(line + "\n" for line in lines))
    if r.returncode != 0:
        errors = [line.split("error:", 1)[1].strip() for line in lines if "error:" in line]
        raise HyojoError(errors[0] if errors else "Blender stopped (exit code %d)" % r.returncode)
    summary = next(line for line in r.stdout.splitlines() if line.startswith("HYOJO_SUMMARY "))
    _write_json(json.loads(summary.split(" ", 1)[1]))


# The reading corpus ships with the tests, so `bin/hyojo evaluate` finds it in a source checkout only.
JSUT_KANA_IN_SOURCE_TREE = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                                        "blender_tests", "data", "jsut_basic5000", "basic5000_kana.tsv")


def cmd_evaluate(args):
    from .core.model.database import load_database
    from .core.model.evaluation import evaluate
    from .core.model.evaluation_report import write_report
    from .core.model.model import METHODS
    methods = [m for m in args.methods.split(",") if m]
    for m in methods:
        if m not in METHODS:
            raise UsageError("--methods: unknown method %r (use %s)" % (m, ", ".join(METHODS)))
    try:
        strengths = [float(q) for q in args.strengths.split(",") if q]
    except ValueError:
        strengths = [float("nan")]
    if not strengths or not all(np.isfinite(strengths)):
        raise UsageError("--strengths must be finite numbers separated by commas, got %r" % args.strengths)
    output_folder(args.out_dir, "--out-dir")
    db = load_database(args.db, progress=ProgressLine("evaluate: reading"))
    speech = None
    if not args.no_speech:
        from .core.speech.speech_evidence import speech_numbers
        sys.stderr.write("evaluate: reading the speech corpus %s\n" % args.reading_corpus)
        speech = speech_numbers(args.reading_corpus, args.alignment, args.reading_limit)
    report = evaluate(db, methods=methods, strengths=strengths, words=not args.no_words,
                      progress=ProgressLine("evaluate"), max_subjects=args.max_subjects, speech=speech)
    summary = write_report(report, args.out_dir)
    sys.stderr.write("evaluate: wrote %s (report.json, plots)\n" % summary)


def _check_prior_arguments(args):
    for flag in ("shape_prior_modes", "shape_prior_weight"):
        no_prior = (args.shape_prior or "").lower() == "none" or (getattr(args, "template", None) and not args.shape_prior)
        if getattr(args, flag) is not None and no_prior:
            raise UsageError("--%s goes with --shape-prior" % flag.replace("_", "-"))


def _add_prior_arguments(parser):
    parser.add_argument("--shape-prior", metavar="PRIOR.npz",
                        help="identity modes in the template's topology (e.g. ICT-FaceKit's), fitted to each scan "
                             "before the ICP: less sliding on the neck, cheeks and forehead (default with the face "
                             "pack's template: its first 30 modes; 'none': no prior)")
    parser.add_argument("--shape-prior-modes", type=number(int, minimum=1), metavar="K", help="use the prior's first K modes (default all)")
    parser.add_argument("--shape-prior-weight", type=number(above=0), metavar="W",
                        help="how tightly the prior's weights are held to their spread (default 1; lower, e.g. 0.1, "
                             "lets a model that spans your subjects follow the scan more closely)")
    parser.add_argument("--blendshapes", metavar="SHAPES.npz",
                        help="the template's expression blendshapes (e.g. ICT-FaceKit's 53), fitted on the "
                             "subject's neutral before each tracked scan: truer lip, jaw and cheek motion (default "
                             "with the face pack's template: its 53; 'none': none)")


def make_parser():
    from .core.model.model import DEFAULT_VARIANCE, METHODS
    p = OneLineParser(prog="hyojo", description="Hyojo: expression models from 3D face databases.")
    sub = p.add_subparsers(dest="command", required=True)

    b = sub.add_parser("build-model", help="build a model from a database folder")
    b.add_argument("--db", required=True, help="database folder (manifest.json or SUBJECT_EXPRESSION.obj|ply)")
    b.add_argument("--out", required=True, help="model file to write (.hyojo)")
    b.add_argument("--method", choices=METHODS, default="rbf",
                   help="transfer vectors: SVM with RBF kernel (default), linear SVM, or Fisher LDA")
    k = b.add_mutually_exclusive_group()
    k.add_argument("--components", type=number(int, minimum=0), default=0, help="number of PCA components")
    k.add_argument("--variance", type=number(above=0, maximum=1), default=DEFAULT_VARIANCE,
                   help="choose components to explain this share of variance (default %g)" % DEFAULT_VARIANCE)
    b.add_argument("--C", type=number(minimum=0), default=0.0, help="SVM C (default: cross-validated)")
    b.add_argument("--gamma", type=number(minimum=0), default=0.0, help="RBF gamma x K*variance (default: cross-validated)")
    b.add_argument("--delta", type=number(minimum=0), default=0.0,
                   help="step length of one unit of strength in PCA units (default: each class's spread)")
    b.add_argument("--template", help="register raw scans onto this template mesh first (default for a scan "
                                      "database: the face pack's, with its shape prior and expression blendshapes)")
    b.add_argument("--template-landmarks", help="the template's landmarks")
    b.add_argument("--skip-failed", action="store_true", help="build from the scans that registered")
    b.add_argument("--jobs", type=number(int, minimum=1), metavar="N",
                   help="register N subjects at a time (default: one per core; each scan gets its share)")
    _add_prior_arguments(b)
    b.add_argument("--quiet", action="store_true", help="no progress lines")
    b.set_defaults(run=cmd_build_model)

    g = sub.add_parser("generate", help="generate an expression for a neutral face in the template topology")
    g.add_argument("--model", required=True)
    g.add_argument("--face", required=True, help="neutral face (OBJ/PLY, template topology)")
    g.add_argument("--expression", required=True, help="a, i, u, e, o, smile_closed, smile_open")
    g.add_argument("--strength", type=number(), default=1.0, help="q: 0 = the class mean, 1 = one step of delta further")
    g.add_argument("--frames", type=number(int, minimum=0, maximum=MAX_GENERATED_FRAMES), default=0, help="write frames 0..F of neutral -> expression")
    g.add_argument("--easing", choices=("sigmoid", "linear"), default="sigmoid")
    g.add_argument("--a", type=number(above=0), default=None, help="sigmoid coefficient (paper eq. 4; default 10)")
    g.add_argument("--out-dir", help="folder for the per-frame meshes")
    g.add_argument("--out", help="mesh of the final expression (OBJ or PLY)")
    g.set_defaults(run=cmd_generate)

    c = sub.add_parser("classify", help="expression probabilities of a face given the same person's neutral")
    c.add_argument("--model", required=True)
    c.add_argument("--neutral", required=True)
    c.add_argument("--face", required=True)
    c.set_defaults(run=cmd_classify)

    i = sub.add_parser("info", help="print what a model holds, as JSON")
    i.add_argument("--model", required=True)
    i.set_defaults(run=cmd_info)

    rg = sub.add_parser("register", help="fit the template to one raw scan (template topology out)")
    rg.add_argument("--template", help="template mesh (default: the face pack's, with its shape prior and, with "
                                       "--neutral-scan, its expression blendshapes)")
    rg.add_argument("--template-landmarks", help="the template's landmarks (with --template)")
    rg.add_argument("--scan", required=True, help="OBJ/PLY mesh or point cloud (PLY without faces, XYZ text: x y z [r g b])")
    rg.add_argument("--landmarks", help="its landmarks (default: SCAN.landmarks.json)")
    rg.add_argument("--out", required=True)
    rg.add_argument("--frame", choices=("scan", "normalized"), default="scan",
                    help="scan: the scan file's own frame; normalized: the paper's landmark frame (with "
                         "--neutral-scan, the neutral's)")
    rg.add_argument("--neutral-scan", help="the same subject's neutral scan: registered first, and this scan is "
                                           "tracked from it (steadier expression motion)")
    rg.add_argument("--neutral-landmarks", help="its landmarks (default: NEUTRAL.landmarks.json)")
    rg.add_argument("--report", help="write the residual report as JSON")
    _add_prior_arguments(rg)
    rg.set_defaults(run=cmd_register)

    sd = sub.add_parser("sample-db", help="write a sample database of people drawn from the built-in face pack")
    sd.add_argument("--out", required=True, help="the folder to write (created)")
    sd.add_argument("--subjects", type=number(int, minimum=1, maximum=1000), default=8)
    sd.add_argument("--seed", type=number(int, minimum=0), default=0)
    sd.add_argument("--new-faces", type=number(int, minimum=0, maximum=1000), default=1,
                    help="neutral faces not in the database (default 1)")
    sd.add_argument("--kind", choices=("mesh", "scan"), default="mesh",
                    help="mesh: registered meshes in the pack's topology; scan: simulated front range scans (own "
                         "topology, random pose, noise) with SCAN.truth.npz ground truth")
    sd.add_argument("--units", choices=("cm", "mm"), default="cm")
    sd.add_argument("--format", choices=("obj", "ply"), default="obj")
    sd.set_defaults(run=cmd_sample_db)

    an = sub.add_parser("animate", help="animate a face in headless Blender: keys, speech, .blend, clip")
    an.add_argument("--model", required=True)
    an.add_argument("--face", required=True, help="neutral face mesh (OBJ/PLY)")
    an.add_argument("--landmarks", help="its landmarks (needed unless it has the template topology)")
    an.add_argument("--text", help="what to say (kana, romaji or kanji)")
    an.add_argument("--script", help="a clip script (.txt, one utterance per line) or subtitles (.srt)")
    an.add_argument("--voicevox", help="VOICEVOX audio_query JSON for the timing")
    an.add_argument("--lab", help=".lab phoneme labels for the timing")
    an.add_argument("--wav", help="the voice, added as a sound strip (and to the MP4); with --voice espeak, "
                                  "where its WAV is written (default beside --out/--render)")
    an.add_argument("--voice", choices=("espeak",),
                    help="say --text or --script with espeak-ng's voice: its WAV as a sound strip, keys in its timing")
    an.add_argument("--audio", metavar="LINE.wav",
                    help="lip sync to your recording of --text: each mora is found in it (refused if it does not match)")
    an.add_argument("--min-confidence", type=number(minimum=0, maximum=1),
                    help="with --audio: refuse a worse match of recording and text (default 0.26)")
    from . import cli_speak
    cli_speak.add_voice_arguments(an, "--voice-rate")
    an.add_argument("--out", help="write the scene as a .blend")
    an.add_argument("--render", help="render an MP4 (H.264) clip")
    an.add_argument("--contact-sheet", help="render a PNG with one tile per mouth target")
    an.add_argument("--export", help="write the face and its speech as glTF (.glb): morph targets and weights")
    an.add_argument("--rate", type=number(above=0, maximum=100), help="morae per second (default 6.5)")
    an.add_argument("--a", type=number(above=0), help="sigmoid coefficient (default 10)")
    an.add_argument("--smile", type=number(minimum=0, maximum=1), default=0.0)
    an.add_argument("--naming", choices=("hyojo", "vrm", "mmd"), default="hyojo")
    an.add_argument("--start-frame", type=number(int, minimum=0, maximum=1048574), default=1)
    an.add_argument("--fps", type=number(int, minimum=1, maximum=240), default=24)
    an.add_argument("--resolution", type=resolution, default="960x720")
    an.add_argument("--engine", choices=("EEVEE", "CYCLES", "WORKBENCH"), default="EEVEE")
    an.add_argument("--view", choices=("front", "three_quarter"), default="front")
    an.add_argument("--samples", type=number(int, minimum=1, maximum=4096), default=16, help="render samples (EEVEE/Cycles)")
    an.add_argument("--captions", action="store_true", help="show the current word and mora in the renders")
    an.add_argument("--no-blinks", action="store_true", help="no blinks during speech (default: natural blinks, "
                                                             "about 26 a minute, from the face pack's eyeBlink shapes)")
    an.add_argument("--each-line", action="store_true",
                    help="with --script: one clip per line, written as OUT_DIR/NNN.blend|mp4|png")
    an.add_argument("--out-dir", help="folder for --each-line clips")
    an.set_defaults(run=cmd_animate)

    ex = sub.add_parser("export", help="a .blend's Hyojo face and speech to glTF (.glb) in headless Blender")
    ex.add_argument("--blend", required=True, help="a scene saved by animate --out or from the add-on")
    ex.add_argument("--out", required=True, help="the .glb to write")
    ex.add_argument("--object", help="the face object (default: the one with Hyojo keys)")
    ex.set_defaults(run=cmd_export)

    ev = sub.add_parser("evaluate", help="leave-one-subject-out evaluation with machine observers")
    ev.add_argument("--db", required=True)
    ev.add_argument("--out-dir", required=True)
    ev.add_argument("--methods", default=",".join(METHODS))
    ev.add_argument("--strengths", default="0,0.5,1,2")
    ev.add_argument("--max-subjects", type=number(int, minimum=1), default=None, help="hold out only the first N subjects")
    ev.add_argument("--no-words", action="store_true", help="skip the ten-word test (lip-reading and DTW observers)")
    ev.add_argument("--no-speech", action="store_true", help="skip the speech numbers (reading, alignment)")
    ev.add_argument("--reading-corpus", default=JSUT_KANA_IN_SOURCE_TREE,
                    help="TSV of id, text, official kana (default: the JSUT basic5000 set in the source tree)")
    ev.add_argument("--reading-limit", type=number(int, minimum=1), default=None, help="read only the corpus's first N sentences")
    ev.add_argument("--alignment", metavar="FILE.json",
                    help="the alignment benchmark's results (mora-boundary error on synthetic recordings)")
    ev.set_defaults(run=cmd_evaluate)

    from . import cli_morae
    cli_morae.add_parser(sub).set_defaults(run=cli_morae.run)
    from . import cli_speak
    cli_speak.add_parser(sub)
    return p


def main(argv=None):
    args = make_parser().parse_args(argv)

    def fail(message, code):
        sys.stderr.write("hyojo %s: error: %s\n" % (args.command, message))
        return code
    try:
        args.run(args)
        sys.stdout.flush()
    except UsageError as error:
        return fail(error, USAGE_EXIT)
    except HyojoError as error:
        return fail(error, DATA_EXIT)
    except BrokenPipeError:
        # The reader went away (`hyojo info | head`): nothing more can be printed, so stdout is
        # pointed at /dev/null for the interpreter's own flush at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return DATA_EXIT
    except KeyboardInterrupt:
        sys.stderr.write("hyojo %s: interrupted\n" % args.command)
        return 130
    except OSError as error:
        return fail("%s: %s" % (error.filename, error.strerror) if error.filename else error, DATA_EXIT)
    except MemoryError:
        return fail("out of memory; try a smaller input or fewer frames", DATA_EXIT)
    except Exception as error:  # noqa: BLE001 - a traceback is no message; HYOJO_DEBUG=1 shows it
        if os.environ.get("HYOJO_DEBUG"):
            raise
        return fail("internal error (%s: %s); run with HYOJO_DEBUG=1 for the traceback and report it"
                    % (type(error).__name__, error), DATA_EXIT)
    return 0


if __name__ == "__main__":
    sys.exit(main())
