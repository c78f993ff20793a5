"""The one error a bad scene or command-line value raises."""


class SceneError(ValueError):
    """A scene key is missing, unknown, of the wrong type or out of range.

    ``str(err)`` is a single line that names the key and what is accepted;
    command-line front ends print it and exit with status 2.
    """

    def __init__(self, key: str, message: str):
        self.key = key
        super().__init__(f"{key}: {message}" if key else message)
