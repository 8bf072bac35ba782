"""The one exception type for bad input, shared by every layer.

``InputError`` is raised for anything the user got wrong (malformed polynomial,
zero normal, tolerance <= 0, unreadable file, ...). The command line turns it
into one line on stderr and exit status 2; the GUI shows it in a dialog or the
report view. Anything else escaping is a bug and keeps its traceback.
"""


class InputError(ValueError):
    """Bad input, with a message meant for the user."""
