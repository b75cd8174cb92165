"""Input errors shared by every stage: they name the file, the field and the problem (CLI exit status 2)."""

from __future__ import annotations


def one_line(text: str) -> str:
    """text with every non-printable character (newline, tab, NUL, ...) escaped, so a message stays one line
    whatever a hostile file put in a key or a value."""
    text = str(text)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode("ascii") for c in text)


class InputError(ValueError):
    """Bad input in `path` at `field` (dotted, e.g. 'link[2].mass'); the CLI prints it and exits 2.

    The message is always one line: non-printable characters of the path, field or problem are escaped.
    """

    exit_code = 2

    def __init__(self, path, field: str, problem: str):
        self.path, self.field, self.problem = str(path), str(field), str(problem)
        super().__init__(f"{one_line(self.path)}: field '{one_line(self.field)}': {one_line(self.problem)}")
