"""Hyojo's error type: what went wrong, naming the file, subject or field, and what to do."""


class HyojoError(ValueError):
    pass


def native_call(function, *args, **kwargs):
    """Call into the native module, turning its errors into HyojoError with the message intact."""
    from .. import native
    try:
        return function(*args, **kwargs)
    except native.load().Error as error:
        raise HyojoError(str(error)) from None
