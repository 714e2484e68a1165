"""DataFrames as Parquet blobs (pyarrow, zstd) for the ``trajectories`` table."""

from __future__ import annotations

import io

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

FORMAT = "parquet"


def frame_to_parquet(frame: pd.DataFrame) -> bytes:
    """One DataFrame as a Parquet file in memory (column names and dtypes kept, index dropped)."""
    table = pa.Table.from_pandas(frame, preserve_index=False)
    sink = io.BytesIO()
    pq.write_table(table, sink, compression="zstd")
    return sink.getvalue()


def parquet_to_frame(data: bytes) -> pd.DataFrame:
    return pq.read_table(io.BytesIO(data)).to_pandas()
