"""Shared pieces of the plotting scripts (scripts/plot_*.py).

Reading: the tvc-tune CSV files are plain comma-separated tables with one header row; the flight
log adds a version line ("# tvc-flight-log 1") before it. Every numeric column is parsed as float;
a missing file, a missing column or a non-numeric cell is reported with the file, line and column,
and the script exits with status 2 (InputError). A missing matplotlib exits with status 3.

Writing: the figure is rendered into a temporary file next to the target and renamed over it, so
an error never leaves a partial or stale-looking PNG behind.
"""

import csv
import json
import math
import os
import sys
import tempfile

EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 3


class InputError(Exception):
    """Bad or missing input: the message names the file (and line/column) and what is wrong."""


def import_pyplot():
    """Return matplotlib.pyplot on the Agg backend, or exit 3 with a hint if it is missing."""
    try:
        import numpy  # noqa: F401  (matplotlib needs it; the scripts use it directly)
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as err:
        sys.stderr.write(
            f"{os.path.basename(sys.argv[0])}: error: matplotlib/numpy is not available to "
            f"{sys.executable} ({err}); install the distribution's python3-matplotlib and run "
            "the script with that interpreter (e.g. /usr/bin/python3)\n"
        )
        sys.exit(EXIT_NO_MATPLOTLIB)
    return plt


def run(main):
    """Call main(); turn InputError into a one-line message and exit status 2."""
    import_pyplot()  # fail on a missing matplotlib before reading anything
    try:
        main()
    except InputError as err:
        sys.stderr.write(f"{os.path.basename(sys.argv[0])}: error: {err}\n")
        sys.exit(EXIT_BAD_INPUT)


class Table:
    """A CSV table: header names and the raw string cells, with typed column accessors."""

    def __init__(self, path, header, rows, first_data_line):
        self.path = path
        self.header = header
        self.rows = rows
        self.first_data_line = first_data_line

    def __len__(self):
        return len(self.rows)

    def require(self, names):
        missing = [n for n in names if n not in self.header]
        if missing:
            raise InputError(
                f"{self.path}: missing column(s) {', '.join(missing)} "
                f"(header has: {', '.join(self.header)})"
            )

    def _index(self, name):
        self.require([name])
        return self.header.index(name)

    def strings(self, name):
        i = self._index(name)
        return [r[i] for r in self.rows]

    def floats(self, name):
        """The column as a numpy array; 'nan'/'inf' are accepted, anything else non-numeric is not."""
        import numpy as np

        i = self._index(name)
        out = np.empty(len(self.rows))
        for k, r in enumerate(self.rows):
            try:
                out[k] = float(r[i])
            except ValueError:
                raise InputError(
                    f"{self.path}:{self.first_data_line + k}: column {name}: "
                    f"not a number: {r[i]!r}"
                ) from None
        return out


def read_csv(path, version_line=None):
    """Read a CSV table. With version_line, the first line must equal it (the flight log)."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    try:
        with open(path, newline="") as f:
            lines = f.read().splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read: {err}") from None
    start = 0
    if version_line is not None:
        if not lines or lines[0].strip() != version_line:
            got = lines[0].strip() if lines else "an empty file"
            raise InputError(f"{path}:1: expected the version line {version_line!r}, got {got!r}")
        start = 1
    if len(lines) <= start or not lines[start].strip():
        raise InputError(f"{path}:{start + 1}: missing header row")
    reader = csv.reader(lines[start:])
    header = [h.strip() for h in next(reader)]
    rows = []
    for k, row in enumerate(reader):
        line_no = start + 2 + k
        if not row or row[0].lstrip().startswith("#"):  # blank, or a comment (the log's gains line)
            continue
        if len(row) != len(header):
            raise InputError(
                f"{path}:{line_no}: {len(row)} fields, the header has {len(header)}"
            )
        rows.append([c.strip() for c in row])
    return Table(path, header, rows, start + 2)


def read_json(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}: no such file")
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read: {err}") from None
    except json.JSONDecodeError as err:
        raise InputError(f"{path}:{err.lineno}: invalid JSON: {err.msg}") from None


def check_output_path(path):
    """Fail early (before any work) if the PNG cannot be written where asked."""
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise InputError(f"{path}: output directory {directory} does not exist")
    if not path.lower().endswith(".png"):
        raise InputError(f"{path}: output must be a .png file")


def read_table_to_plot(path, output, columns, rows_name):
    """The common start of a one-table plot: the output path (OUTPUT, or PATH with .png) checked,
    the CSV read with COLUMNS required and at least one row ("PATH: no ROWS_NAME (header
    only)" otherwise). Returns (table, output)."""
    output = output or os.path.splitext(path)[0] + ".png"
    check_output_path(output)
    table = read_csv(path)
    table.require(columns)
    if len(table) == 0:
        raise InputError(f"{path}: no {rows_name} (header only)")
    return table, output


def save_figure(fig, path, dpi=110):
    """Render to a temporary file in the target directory, then rename it over the target."""
    directory = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=".plot-", suffix=".png", dir=directory)
    os.close(fd)
    try:
        fig.savefig(tmp, format="png", dpi=dpi)
        # mkstemp makes the file private (0600); give it the permissions a new file would get.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def finite(values):
    import numpy as np

    values = np.asarray(values, dtype=float)
    return values[np.isfinite(values)]


def fmt(value, digits=3):
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.{digits}g}"
