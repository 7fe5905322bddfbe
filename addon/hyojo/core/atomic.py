"""Atomic writes from Python: the file is written under a temporary name beside the target, then
renamed onto it, so a reader never sees half a file and a failed write leaves the old one."""
import contextlib
import os
import uuid


@contextlib.contextmanager
def replacing(path):
    """A temporary path beside `path` (same folder, so the rename is atomic; not created) for any
    writer that takes a file name, e.g. Blender's save or render. When the block ends without an
    error it is renamed onto `path`; when it fails it is removed."""
    folder, name = os.path.split(os.path.abspath(path))
    tmp = os.path.join(folder, ".tmp-%s-%s" % (uuid.uuid4().hex[:8], name))
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_text_atomically(path, text):
    """`text` as UTF-8 at `path`, flushed to disk before the rename."""
    with replacing(path) as tmp:
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
