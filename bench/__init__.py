"""Benchmarks: they print figures; they are not tests."""


def integers(parser, flag: str, text: str, low: int, high: int) -> tuple[int, ...]:
    """The comma-separated integers of a bench's ``flag`` (``--sizes``, ``--components``), each in [low, high];
    otherwise the parser's usage error naming the flag and the value."""
    try:
        values = tuple(int(v) for v in text.split(","))
    except ValueError:
        parser.error(f"{flag} must be comma-separated integers, got {text!r}")
    if not values or any(not low <= v <= high for v in values):
        parser.error(f"{flag} must be integers in [{low}, {high}], got {text!r}")
    return values
