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
    meta = {"plectrum_version": __version__}
    if params is not None:
        meta["params"] = params.as_dict() if hasattr(params, "as_dict") else dict(params)
    if method is not None:
        meta["method"] = method
    if extra:
        meta.update(extra)
    return meta


def write_table(df: pd.DataFrame, path, *, params=None, method=None, extra=None) -> Path:
    """Write ``df`` to ``path`` (.parquet or .csv) with its provenance."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    meta = provenance(params, method, extra)
    if path.suffix == ".parquet":
        table = pa.Table.from_pandas(df, preserve_index=False)
        merged = {**(table.schema.metadata or {}), META_KEY: json.dumps(meta).encode()}
        pq.write_table(table.replace_schema_metadata(merged), path)
    elif path.suffix == ".csv":
        df.to_csv(path, index=False)
        Path(f"{path}.meta.json").write_text(json.dumps(meta, indent=2, sort_keys=True))
    else:
        raise ValueError(f"unsupported table format {path.suffix!r} (use .parquet or .csv)")
    return path


def read_table(path) -> tuple[pd.DataFrame, dict]:
    """Read a table written by :func:`write_table`; returns (DataFrame, provenance)."""
    path = Path(path)
    if path.suffix == ".parquet":
        table = pq.read_table(path)
        raw = (table.schema.metadata or {}).get(META_KEY, b"{}")
        return table.to_pandas(), json.loads(raw)
    df = pd.read_csv(path)
    side = Path(f"{path}.meta.json")
    return df, (json.loads(side.read_text()) if side.exists() else {})
