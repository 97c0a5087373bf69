"""Shared by the project's figure scripts: the reader of its CSV tables
(fem/io/FORMATS.md style: '# key: value' header lines, one row of column names, data
rows) and an atomic PNG writer.  Scripts elsewhere in the tree import it with

    sys.path.insert(0, <repo>/fem/io/scripts); from granular_tables import ...
"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


class TableError(Exception):
    """A table without a column a figure needs; the message is one line naming the file."""


def read_table(path, required=()):
    """Returns (header dict, list of row dicts with string values).  Raises
    TableError if a name of required is not among the columns."""
    header, rows, columns = {}, [], None
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                if ":" in line:
                    k, v = line[1:].split(":", 1)
                    header[k.strip()] = v.strip()
                continue
            if columns is None:
                columns = [c.strip() for c in line.split(",")]
                continue
            rows.append(dict(zip(columns, (x.strip() for x in line.split(",")))))
    missing = [c for c in required if c not in (columns or [])]
    if missing:
        raise TableError(f"{path}: no column {', '.join(missing)}")
    return header, rows


def read_profile(path):
    """Returns (header dict, dict column -> list of floats) of a profile CSV."""
    header, rows = read_table(path)
    columns = rows[0].keys() if rows else []
    return header, {c: [float(r[c]) for r in rows] for c in columns}


def save(fig, path, dpi=130):
    """Writes the figure to a temporary beside path and renames it: never a partial PNG."""
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=dpi)
    plt.close(fig)
    os.replace(tmp, path)
