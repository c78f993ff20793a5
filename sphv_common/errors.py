"""The errors a bad scene, command-line value or damaged file raises."""


class SceneError(ValueError):
    """A scene key is missing, unknown, of the wrong type or out of range.

    ``str(err)`` is a single line that names the key and what is accepted;
    command-line front ends print it and exit with status 2.
    """

    def __init__(self, key: str, message: str):
        self.key = key
        super().__init__(f"{key}: {message}" if key else message)


class DamagedFile(SceneError):
    """A checkpoint, result or cache entry on disk is truncated or does not match its checksum.

    A subclass of :class:`SceneError` so every front end reports it the same
    way (one line naming the path, exit 2): the run cannot go on from a file it
    cannot trust, and it is the user's call whether to delete it or start fresh.
    """

    def __init__(self, path, problem: str):
        super().__init__(str(path), f"{problem}; refusing to load it (delete it, or start over with --fresh)")
