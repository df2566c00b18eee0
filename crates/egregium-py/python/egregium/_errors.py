"""The exceptions egregium raises (re-exported by ``egregium``)."""


class Error(Exception):
    """Base class of every error egregium raises; ``str(e)`` is the one-line message the
    ``egregium`` CLI prints (the file, line, element or option at fault)."""


class FileError(Error, OSError):
    """A file that cannot be opened, read or written (an ``OSError``)."""


class InputError(Error, ValueError):
    """Bad input (a ``ValueError``): malformed file contents (the message names the line or
    byte), a mesh an algorithm cannot use (it names the vertex or face), or a bad
    argument (it names the option and its valid values)."""


# Shown as egregium.Error etc. in tracebacks and reprs (they are re-exported there).
for _cls in (Error, FileError, InputError):
    _cls.__module__ = "egregium"
del _cls
