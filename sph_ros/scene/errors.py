"""The one error a bad scene raises: every problem names its field, the value and what is allowed."""


class SceneError(ValueError):
    def __init__(self, problems):
        self.problems = list(problems)  # [(field path, message)]
        lines = [f"{path or '<scene>'}: {msg}" for path, msg in self.problems]
        super().__init__("invalid scene:\n  " + "\n  ".join(lines))
