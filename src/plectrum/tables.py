"""Tables on disk: Parquet for series, CSV for summaries, each with its provenance.

Every table records the parameters and method that produced it (docs/architecture.md, "Tables"):
in the Parquet schema metadata under the key ``plectrum``, and for CSV in a sidecar
``<file>.meta.json``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from . import __version__

__all__ = ["META_KEY", "provenance", "read_table", "write_table"]

META_KEY = b"plectrum"


def provenance(params=None, method=None, extra=None) -> dict:
    """The provenance record a table carries: the library's version, the parameters and the
    method that produced it.

    Parameters
    ----------
    params : Parameters or mapping, optional
        The model [ND]; stored as ``params.as_dict()`` (a mapping: as a dict).
    method : str, optional
        The method that computed the table [ND].
    extra : mapping, optional
        More keys [ND], merged in last (they override the keys above).

    Returns
    -------
    dict
        ``plectrum_version``, then ``params`` and ``method`` where given, then ``extra`` [ND]
        (JSON-serialisable if its inputs are).
    """
    meta = {"plectrum_version": __version__}
    if params is not None:
        meta["params"] = params.as_dict() if hasattr(params, "as_dict") else dict(params)
    if method is not None:
        meta["method"] = method
    if extra:
        meta.update(extra)
    return meta


def write_table(df: pd.DataFrame, path, *, params=None, method=None, extra=None) -> Path:
    """Write ``df`` to ``path`` (.parquet or .csv) with its provenance.

    Parquet keeps the provenance in the schema metadata under ``META_KEY``; CSV in a sidecar
    ``<path>.meta.json``. The parent folder is created if missing; the index is not written.

    Parameters
    ----------
    df : pandas.DataFrame
        The table [ND], its columns in their own units (``plectrum.vocabulary``).
    path : str or os.PathLike
        The file [ND]; its suffix picks the format.
    params, method, extra : optional, keyword-only
        The provenance [ND], as for `provenance`.

    Returns
    -------
    pathlib.Path
        The file written [ND].

    Raises
    ------
    ValueError
        A suffix other than .parquet or .csv.
    """
    path = Path(path)
    if path.suffix not in (".parquet", ".csv"):  # before anything is created on disk
        raise ValueError(f"unsupported table format {path.suffix!r} (use .parquet or .csv)")
    path.parent.mkdir(parents=True, exist_ok=True)
    meta = provenance(params, method, extra)
    if path.suffix == ".parquet":
        table = pa.Table.from_pandas(df, preserve_index=False)
        merged = {**(table.schema.metadata or {}), META_KEY: json.dumps(meta).encode()}
        pq.write_table(table.replace_schema_metadata(merged), path)
    elif path.suffix == ".csv":
        df.to_csv(path, index=False)
        Path(f"{path}.meta.json").write_text(json.dumps(meta, indent=2, sort_keys=True))
    return path


def read_table(path) -> tuple[pd.DataFrame, dict]:
    """Read a table written by `write_table`, with its provenance.

    Parameters
    ----------
    path : str or os.PathLike
        The file [ND]: .parquet, anything else is read as CSV.

    Returns
    -------
    df : pandas.DataFrame
        The table [ND], its columns in their own units.
    provenance : dict
        What `provenance` recorded [ND]; empty if the file has none (a CSV without its
        sidecar, a Parquet file without the key).
    """
    path = Path(path)
    if path.suffix == ".parquet":
        table = pq.read_table(path)
        raw = (table.schema.metadata or {}).get(META_KEY, b"{}")
        return table.to_pandas(), json.loads(raw)
    df = pd.read_csv(path)
    side = Path(f"{path}.meta.json")
    return df, (json.loads(side.read_text()) if side.exists() else {})
