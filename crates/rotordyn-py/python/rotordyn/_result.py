"""The result of a study: columns of a CSV file and its JSON summary."""


class Result(dict):
    """The columns of a CSV file as NumPy arrays keyed by their names, in the file's order, so
    that ``pandas.DataFrame(result)`` is the CSV; the file's JSON summary (a dict) is
    ``result.meta``, also reachable as ``result["meta"]`` (it is not one of the keys).

    Numbers are float64 (a missing value NaN) or int64 arrays, flags bool arrays, text and
    optional flags (None where unknown) object arrays.
    """

    __slots__ = ("meta",)

    def __init__(self, columns, meta):
        super().__init__(columns)
        self.meta = meta

    def __getitem__(self, key):
        if key == "meta" and not dict.__contains__(self, key):
            return self.meta
        return dict.__getitem__(self, key)

    def __repr__(self):
        rows = len(next(iter(self.values()))) if self else 0
        return f"rotordyn.Result({rows} rows, columns {list(self)}, meta keys {list(self.meta)})"

    def __reduce__(self):
        return (Result, (dict(self), self.meta))
